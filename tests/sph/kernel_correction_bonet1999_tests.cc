// Bonet & Lok (1999) corrected gradient: exact for linear fields on a
// randomly perturbed lattice with random volumes and at the free surface of
// a block (corners included), 2D and 3D; the uncorrected difference form is
// shown to fail the same check there.
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>
#include <sphcast/sph/kernels/kernel_correction_bonet1999.h>
#include <sphcast/sph/kernels/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernels/kernel_wendland1995.h>

using namespace sphcast::sph;

namespace
{
  template <int dim, class Kernel>
  void
  check_linear(const Kernel &W,
               const double  dp,
               const int     n_side,
               const double  jitter)
  {
    std::mt19937_64                        rng(20240601 + dim);
    std::uniform_real_distribution<double> u(-1., 1.);
    std::vector<Vec<dim>>                  x;
    std::vector<double>                    V;
    // A block of n_side^dim lattice points, each moved by up to
    // jitter * dp per direction, volumes dp^dim (1 +- 0.3): its outer
    // layers are a free surface.
    const int total = static_cast<int>(std::pow(n_side, dim));
    for (int k = 0; k < total; ++k)
      {
        Vec<dim> p;
        int      rest = k;
        for (int d = 0; d < dim; ++d)
          {
            p[d] = (rest % n_side + 0.5 + jitter * u(rng)) * dp;
            rest /= n_side;
          }
        x.push_back(p);
        V.push_back(std::pow(dp, dim) * (1. + 0.3 * u(rng)));
      }
    // f = 3 + a·x with O(1) gradient components of both signs [K/m].
    Vec<dim> a;
    for (int d = 0; d < dim; ++d)
      a[d] = (d == 0 ? 2. : d == 1 ? -5. : 7.) * 1e3;
    std::vector<double> f;
    for (const auto &p : x)
      f.push_back(3. + dot(a, p));

    CellList<dim> cells;
    cells.build(x, W.support_radius());
    std::vector<Vec<dim>> g;
    const std::size_t     singular = corrected_gradient_bonet1999<dim>(
      cells, x, V, f, W, [](std::size_t) { return true; }, g);
    EXPECT_EQ(singular, 0u);
    double err = 0., err_plain_surface = 0.;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        err = std::max(err, norm(g[i] - a) / norm(a));
        // Uncorrected, at the surface layer.
        bool surface = false;
        for (int d = 0; d < dim; ++d)
          surface |= x[i][d] < dp || x[i][d] > (n_side - 1) * dp;
        if (!surface)
          continue;
        KernelCorrectionBonet1999<dim> c;
        cells.for_each_neighbour(
          i,
          x,
          W.support_radius(),
          [&](std::size_t j, const Vec<dim> &r, double rn) {
            c.add(r, W.gradient_factor(rn), V[j], f[j] - f[i]);
          });
        err_plain_surface =
          std::max(err_plain_surface,
                   norm(c.uncorrected_gradient() - a) / norm(a));
      }
    std::printf(
      "  %dD, %d^%d particles, jitter %.2f dp: corrected max rel. error "
      "%.2e, uncorrected at the surface %.2f\n",
      dim,
      n_side,
      dim,
      jitter,
      err,
      err_plain_surface);
    EXPECT_LT(err, 1e-10);
    EXPECT_GT(err_plain_surface, 0.1);
  }
} // namespace

TEST(KernelCorrectionBonet1999, LinearFieldExact2D)
{
  const double dp = 1e-3;
  check_linear<2>(CubicSplineKernel<2>(1.3 * dp), dp, 14, 0.0);
  check_linear<2>(CubicSplineKernel<2>(1.3 * dp), dp, 14, 0.3);
  check_linear<2>(WendlandC2Kernel<2>(1.3 * dp), dp, 14, 0.3);
}

TEST(KernelCorrectionBonet1999, LinearFieldExact3D)
{
  const double dp = 1e-3;
  check_linear<3>(CubicSplineKernel<3>(1.3 * dp), dp, 8, 0.0);
  check_linear<3>(CubicSplineKernel<3>(1.3 * dp), dp, 8, 0.3);
  check_linear<3>(WendlandC2Kernel<3>(1.3 * dp), dp, 8, 0.3);
}

// Two particles: the moment has rank one; gradient() falls back to the
// uncorrected sum instead of dividing by zero, and says so.
TEST(KernelCorrectionBonet1999, SingularMomentFallsBack)
{
  const CubicSplineKernel<2>   W(1.3e-3);
  KernelCorrectionBonet1999<2> c;
  const Vec<2>                 r{{-1e-3, 0.}};
  c.add(r, W.gradient_factor(1e-3), 1e-6, 1.);
  EXPECT_FALSE(c.invertible());
  const Vec<2> g = c.gradient();
  EXPECT_EQ(g[0], c.uncorrected_gradient()[0]);
  EXPECT_TRUE(std::isfinite(g[0]) && std::isfinite(g[1]));
}
