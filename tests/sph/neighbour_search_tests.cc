// The cell list must return exactly the brute-force neighbour set, also with
// periodic directions and for query points outside the cloud.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <set>
#include <sphcast/sph/neighbour_search.h>
#include <utility>

using namespace sphcast::sph;

namespace
{
  template <int dim>
  std::vector<Vec<dim>>
  random_points(const std::size_t n, const double L, const unsigned seed)
  {
    std::mt19937                     gen(seed);
    std::uniform_real_distribution<> u(-0.2 * L, L);
    std::vector<Vec<dim>>            x(n);
    for (auto &p : x)
      for (int d = 0; d < dim; ++d)
        p[d] = u(gen);
    return x;
  }

  template <int dim>
  void
  compare_with_brute_force(const std::array<bool, dim> &periodic)
  {
    const double  L = 1.0, radius = 0.073;
    auto          x = random_points<dim>(dim == 3 ? 3000 : 2000, L, 42 + dim);
    CellList<dim> cells;
    for (int d = 0; d < dim; ++d)
      if (periodic[d])
        {
          cells.set_periodicity(d, -0.2 * L, L);
        }
    cells.build(x, radius);
    ASSERT_GT(cells.n_cells(), 1u);
    std::size_t n_pairs = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        std::set<std::size_t> found;
        cells.for_each_neighbour(
          i, x, radius, [&](std::size_t j, const Vec<dim> &r, double d) {
            EXPECT_TRUE(found.insert(j).second);
            EXPECT_LT(d, radius);
            EXPECT_NEAR(norm(r), d, 1e-14);
            Vec<dim> rr = x[i] - x[j];
            for (int k = 0; k < dim; ++k)
              if (periodic[k])
                rr[k] -= 1.2 * L * std::round(rr[k] / (1.2 * L));
            EXPECT_NEAR(norm(rr - r), 0., 1e-14);
          });
        std::set<std::size_t> brute;
        for (std::size_t j = 0; j < x.size(); ++j)
          {
            if (j == i)
              continue;
            Vec<dim> r = x[i] - x[j];
            for (int k = 0; k < dim; ++k)
              if (periodic[k])
                r[k] -= 1.2 * L * std::round(r[k] / (1.2 * L));
            if (norm(r) < radius)
              brute.insert(j);
          }
        EXPECT_EQ(found, brute) << "point " << i;
        n_pairs += brute.size();
      }
    // The test means something only if there are many pairs.
    EXPECT_GT(n_pairs, x.size());
  }
} // namespace

TEST(CellList, EqualsBruteForce2D)
{
  compare_with_brute_force<2>({false, false});
}

TEST(CellList, EqualsBruteForce3D)
{
  compare_with_brute_force<3>({false, false, false});
}

TEST(CellList, EqualsBruteForcePeriodic2D)
{
  compare_with_brute_force<2>({true, false});
  compare_with_brute_force<2>({false, true});
  compare_with_brute_force<2>({true, true});
}

TEST(CellList, EqualsBruteForcePeriodic3D)
{
  compare_with_brute_force<3>({true, false, true});
}

TEST(CellList, PointQueriesAndPermutation)
{
  auto         x = random_points<2>(500, 1., 7);
  CellList<2>  cells;
  const double radius = 0.1;
  cells.build(x, radius);
  // Points outside the cloud.
  for (const Vec<2> p :
       {Vec<2>{{-0.25, 0.5}}, Vec<2>{{5., 5.}}, Vec<2>{{1.05, -0.25}}})
    {
      std::size_t n_found = 0, n_brute = 0;
      cells.for_each_point_near(
        p, x, radius, [&](std::size_t, const Vec<2> &, double) { ++n_found; });
      for (const auto &q : x)
        n_brute += norm(p - q) < radius;
      EXPECT_EQ(n_found, n_brute);
    }
  // sorted_indices is a permutation.
  auto s = cells.sorted_indices();
  std::sort(s.begin(), s.end());
  for (std::size_t i = 0; i < s.size(); ++i)
    ASSERT_EQ(s[i], i);
  CellList<2> tiny;
  tiny.set_periodicity(0, 0., 0.2);
  EXPECT_THROW(tiny.build(x, radius), std::invalid_argument);
}
