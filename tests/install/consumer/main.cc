// Uses the installed sphcast package: a header-only part (the cubic spline
// kernel of sph/) and a compiled part (fem's piecewise-linear table, which
// pulls in the fem library and deal.II through the exported link interface).
// Exit status 0 only if both give their known answers.
#include <cmath>
#include <cstdio>
#include <sphcast/fem/piecewise_linear.h>
#include <sphcast/sph/kernels/kernel_cubic_spline_monaghan1992.h>

int
main()
{
  // Partition of unity on a square lattice of spacing dp at h = 1.3 dp:
  // sum_j W(r_ij) dp^2 = 1 within 1e-2.
  const double                             dp = 1e-3;
  const sphcast::sph::CubicSplineKernel<2> kernel(1.3 * dp);
  double                                   sum = 0.;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      sum += kernel.value(dp * std::hypot(double(i), double(j))) * dp * dp;

  const auto   table = sphcast::fem::PiecewiseLinear::parse("0: 10, 2: 30");
  const double mid   = table.value(1.);

  std::printf("kernel sum %.6f, table(1) = %.3f\n", sum, mid);
  return (std::abs(sum - 1.) < 1e-2 && std::abs(mid - 20.) < 1e-12) ? 0 : 1;
}
