// InterfaceFootprints: where a mould wall particle's heat lands on the
// cavity wall.
#include <cmath>
#include <gtest/gtest.h>
#include <sphcast/coupling/interface_footprints.h>
#include <vector>

using namespace sphcast;
using namespace sphcast::coupling;

namespace
{
  /// A 2D wall along y = 0, the mould below: three rows of wall particles
  /// at dp (x = (i + 1/2) dp, y = -(r + 1/2) dp) over [0, n dp], and the
  /// two Gauss points of each of the faces of length @p face over it.
  struct FlatWall
  {
    std::vector<sph::Vec<2>>           particle;
    std::vector<unsigned int>          nearest;
    std::vector<std::array<double, 2>> points;
    std::vector<double>                weights;

    FlatWall(const unsigned int n, const double dp, const double face)
    {
      const double g = 0.5 / std::sqrt(3.);
      for (double x0 = 0.; x0 < n * dp - 1e-12; x0 += face)
        for (const double t : {0.5 - g, 0.5 + g})
          {
            points.push_back({x0 + t * face, 0.});
            weights.push_back(0.5 * face);
          }
      for (unsigned int r = 0; r < 3; ++r)
        for (unsigned int i = 0; i < n; ++i)
          {
            sph::Vec<2> x;
            x[0] = (i + 0.5) * dp;
            x[1] = -(r + 0.5) * dp;
            particle.push_back(x);
            unsigned int best = 0;
            for (unsigned int q = 1; q < points.size(); ++q)
              if (std::abs(points[q][0] - x[0]) <
                  std::abs(points[best][0] - x[0]))
                best = q;
            nearest.push_back(best);
          }
    }

    InterfaceFootprints<2>
    footprints(const double dp) const
    {
      sph::Vec<2> lo, hi;
      return InterfaceFootprints<2>(
        particle, nearest, points, weights, dp, {false, false}, {lo, hi});
    }
  };
} // namespace

// Faces of a quarter spacing (8 points per column): every particle spreads
// its heat over its column's 8 points by their weights, so one joule per
// particle arrives as a uniform flux, 3 J per dp of wall, with nothing lost.
TEST(InterfaceFootprints, FinerFacesTakeAUniformFlux)
{
  const double        dp = 1e-3;
  const FlatWall      wall(10, dp, 0.25 * dp);
  const auto          fp = wall.footprints(dp);
  std::vector<double> heat(wall.points.size(), 0.);
  for (std::size_t s = 0; s < fp.n_particles(); ++s)
    {
      std::size_t n  = 0;
      const auto  sh = fp.shares(s, n);
      EXPECT_EQ(n, 8u);
      double sum = 0.;
      for (std::size_t k = 0; k < n; ++k)
        sum += sh.second[k];
      EXPECT_NEAR(sum, 1., 1e-15);
      fp.spread(s, 1., heat);
    }
  EXPECT_EQ(fp.n_without_footprint(), 0u);
  double total = 0.;
  for (std::size_t q = 0; q < heat.size(); ++q)
    {
      total += heat[q];
      // Flux = heat / weight: 3 J over dp everywhere.
      EXPECT_NEAR(heat[q] / wall.weights[q], 3. / dp, 1e-9 / dp) << q;
    }
  EXPECT_NEAR(total, 30., 1e-12);
}

// Faces of two spacings (one Gauss point per column, on every other
// column's side): each column deposits at the point it owns or, owning
// none, at its nearest point, so the heat keeps its place to a face and
// sums to the particles' total.
TEST(InterfaceFootprints, CoarserFacesKeepTheNearestPoint)
{
  const double        dp = 1e-3;
  const FlatWall      wall(8, dp, 2. * dp);
  const auto          fp = wall.footprints(dp);
  std::vector<double> heat(wall.points.size(), 0.);
  for (std::size_t s = 0; s < fp.n_particles(); ++s)
    {
      std::size_t n  = 0;
      const auto  sh = fp.shares(s, n);
      ASSERT_EQ(n, 1u);
      EXPECT_EQ(sh.second[0], 1.);
      // The point it deposits at is within a face of it.
      EXPECT_LT(std::abs(wall.points[sh.first[0]][0] - wall.particle[s][0]),
                2. * dp);
      fp.spread(s, 1., heat);
    }
  double total = 0.;
  for (const double h : heat)
    total += h;
  EXPECT_NEAR(total, 24., 1e-12);
  // Eight points, each owned by one column: 3 J each.
  for (const double h : heat)
    EXPECT_NEAR(h, 3., 1e-12);
}
