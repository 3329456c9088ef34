// Kernel normalisation, lattice partition of unity and antisymmetry for the
// cubic spline (Monaghan 1992) and Wendland C2 (1995) kernels.
#include <cmath>
#include <gtest/gtest.h>
#include <sphcast/sph/kernels/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernels/kernel_wendland1995.h>
#include <sphcast/sph/vec.h>

using namespace sphcast::sph;

namespace
{
  constexpr double pi = 3.14159265358979323846;

  // ∫W over R^dim as a radial integral with composite Simpson (2000 panels):
  // exact to ~1e-12 for the piecewise polynomials, since the breakpoints
  // r = h and r = 2h are panel edges.
  template <class Kernel>
  double
  radial_integral(const Kernel &k, const int dim)
  {
    const int    n  = 2000;
    const double a  = k.support_radius();
    const double dr = a / n;
    double       s  = 0;
    for (int i = 0; i <= n; ++i)
      {
        const double r = i * dr;
        const double shell =
          dim == 1 ? 2. : (dim == 2 ? 2. * pi * r : 4. * pi * r * r);
        const double w = (i == 0 || i == n) ? 1. : (i % 2 ? 4. : 2.);
        s += w * shell * k.value(r);
      }
    return s * dr / 3.;
  }

  // Lattice sums at an arbitrary point of a square lattice of spacing dp with
  // h = 1.3 dp: sum V W ~ 1 and sum V grad W ~ 0.
  template <int dim, class Kernel>
  void
  lattice_sums(const Kernel   &k,
               const double    dp,
               const Vec<dim> &offset,
               double         &unity,
               Vec<dim>       &gradient)
  {
    const int    m = static_cast<int>(std::ceil(k.support_radius() / dp)) + 1;
    const double V = std::pow(dp, dim);
    unity          = 0;
    gradient       = Vec<dim>();
    std::array<int, 3> idx{};
    const int          count = static_cast<int>(std::pow(2 * m + 1, dim));
    for (int c = 0; c < count; ++c)
      {
        int rem = c;
        for (int d = 0; d < dim; ++d)
          {
            idx[d] = rem % (2 * m + 1) - m;
            rem /= 2 * m + 1;
          }
        Vec<dim> r;
        for (int d = 0; d < dim; ++d)
          r[d] = offset[d] - idx[d] * dp;
        const double rn = norm(r);
        unity += V * k.value(rn);
        gradient += (V * k.gradient_factor(rn)) * r;
      }
  }
} // namespace

TEST(Kernel, CubicSplineIntegratesToOne)
{
  EXPECT_NEAR(radial_integral(CubicSplineKernel<1>(0.37), 1), 1., 1e-10);
  EXPECT_NEAR(radial_integral(CubicSplineKernel<2>(0.37), 2), 1., 1e-10);
  EXPECT_NEAR(radial_integral(CubicSplineKernel<3>(0.37), 3), 1., 1e-10);
}

TEST(Kernel, WendlandIntegratesToOne)
{
  EXPECT_NEAR(radial_integral(WendlandC2Kernel<1>(0.37), 1), 1., 1e-10);
  EXPECT_NEAR(radial_integral(WendlandC2Kernel<2>(0.37), 2), 1., 1e-10);
  EXPECT_NEAR(radial_integral(WendlandC2Kernel<3>(0.37), 3), 1., 1e-10);
}

TEST(Kernel, SupportAndContinuity)
{
  const CubicSplineKernel<2> c(0.01);
  const WendlandC2Kernel<3>  w(0.01);
  EXPECT_DOUBLE_EQ(c.support_radius(), 0.02);
  EXPECT_DOUBLE_EQ(w.support_radius(), 0.02);
  EXPECT_EQ(c.value(0.02), 0.);
  EXPECT_EQ(w.gradient_factor(0.021), 0.);
  // The spline's pieces meet at r = h with equal value and slope.
  const double e = 1e-9;
  EXPECT_NEAR(c.value(0.01 - e), c.value(0.01 + e), 1e-3);
  EXPECT_NEAR(c.gradient_factor(0.01 - e),
              c.gradient_factor(0.01 + e),
              1e-5 * std::abs(c.gradient_factor(0.01)));
}

// gradient_factor is dW/dr / r: compare with a central difference of value().
TEST(Kernel, GradientFactorIsDerivative)
{
  const CubicSplineKernel<2> c(0.02);
  const WendlandC2Kernel<2>  w(0.02);
  const CubicSplineKernel<3> c3(0.02);
  const WendlandC2Kernel<1>  w1(0.02);
  for (double r = 0.001; r < 0.04; r += 0.00137)
    {
      const double e = 1e-7;
      EXPECT_NEAR((c.value(r + e) - c.value(r - e)) / (2 * e) / r,
                  c.gradient_factor(r),
                  1e-5 * std::abs(c.gradient_factor(0)));
      EXPECT_NEAR((w.value(r + e) - w.value(r - e)) / (2 * e) / r,
                  w.gradient_factor(r),
                  1e-5 * std::abs(w.gradient_factor(0)));
      EXPECT_NEAR((c3.value(r + e) - c3.value(r - e)) / (2 * e) / r,
                  c3.gradient_factor(r),
                  1e-5 * std::abs(c3.gradient_factor(0)));
      EXPECT_NEAR((w1.value(r + e) - w1.value(r - e)) / (2 * e) / r,
                  w1.gradient_factor(r),
                  1e-5 * std::abs(w1.gradient_factor(0)));
    }
}

// On a lattice with h = 1.3 dp the sums reproduce 1 and 0 to the
// discretisation error of the lattice (measured: ~1e-3 for the spline).
TEST(Kernel, LatticePartitionOfUnity2D)
{
  const double               dp = 0.001;
  const CubicSplineKernel<2> c(1.3 * dp);
  const WendlandC2Kernel<2>  w(1.3 * dp);
  for (const Vec<2> off : {Vec<2>{{0., 0.}}, Vec<2>{{0.3e-3, 0.11e-3}}})
    {
      double u;
      Vec<2> g;
      lattice_sums<2>(c, dp, off, u, g);
      EXPECT_NEAR(u, 1., 5e-3);
      lattice_sums<2>(w, dp, off, u, g);
      EXPECT_NEAR(u, 1., 2e-2);
    }
  // Exactly at a lattice node the gradient sum cancels by symmetry.
  double u;
  Vec<2> g;
  lattice_sums<2>(c, dp, Vec<2>{{0., 0.}}, u, g);
  EXPECT_LT(norm(g) * c.h(), 1e-12);
  lattice_sums<2>(c, dp, Vec<2>{{0.3e-3, 0.11e-3}}, u, g);
  EXPECT_LT(norm(g) * c.h(), 2e-2);
}

TEST(Kernel, LatticePartitionOfUnity3D)
{
  const double               dp = 0.001;
  const CubicSplineKernel<3> c(1.3 * dp);
  const WendlandC2Kernel<3>  w(1.3 * dp);
  double                     u;
  Vec<3>                     g;
  lattice_sums<3>(c, dp, Vec<3>{{0., 0., 0.}}, u, g);
  EXPECT_NEAR(u, 1., 5e-3);
  EXPECT_LT(norm(g) * c.h(), 1e-12);
  lattice_sums<3>(w, dp, Vec<3>{{0.2e-3, 0.4e-3, 0.1e-3}}, u, g);
  EXPECT_NEAR(u, 1., 3e-2);
  lattice_sums<3>(c, dp, Vec<3>{{0.2e-3, 0.4e-3, 0.1e-3}}, u, g);
  EXPECT_NEAR(u, 1., 5e-3);
  EXPECT_LT(norm(g) * c.h(), 2e-2);
}
