// The fluid-wall pair formulas the wall models share: Monaghan's (1994)
// repulsion (repulsive walls, contact backstop) and the Zhang (2017) impact
// pressure of dummy walls.
#include <cmath>
#include <gtest/gtest.h>
#include <sphcast/sph/vec.h>
#include <sphcast/sph/walls/repulsion_monaghan1994.h>
#include <sphcast/sph/walls/wall_impact_pressure_zhang2017.h>

using namespace sphcast::sph;

// Zero at r0 in force and energy, repulsive inside, and the force is minus
// the energy's gradient (what makes the contact energy part of the
// conserved sum in Diagnostics).
TEST(WallPairTerms, RepulsionMonaghan1994IsTheGradientOfItsEnergy)
{
  const double                   D = 2.5, r0 = 0.01, m = 0.3;
  const RepulsionMonaghan1994<2> f(D, r0);
  EXPECT_EQ(f.range(), r0);

  const Vec<2> at_r0{{0., r0}};
  EXPECT_NEAR(norm(f.acceleration(at_r0, r0 * r0)), 0., 1e-12);
  EXPECT_NEAR(f.energy(m, r0 * r0), 0., 1e-15);

  for (const double r : {0.5 * r0, 0.75 * r0, 0.95 * r0})
    {
      const Vec<2> x{{0.6 * r, 0.8 * r}};
      const Vec<2> a = f.acceleration(x, r * r);
      const double q = r0 / r;
      // Along x_fluid - x_wall, of magnitude D (q^12 - q^4) / r.
      EXPECT_GT(dot(a, x), 0.);
      EXPECT_NEAR(norm(a),
                  D * (std::pow(q, 12) - std::pow(q, 4)) / r,
                  1e-9 * norm(a));
      // -dE/dr by central differences equals m |a|.
      const double dr = 1e-6 * r;
      const double dE =
        f.energy(m, (r + dr) * (r + dr)) - f.energy(m, (r - dr) * (r - dr));
      EXPECT_NEAR(-dE / (2. * dr), m * norm(a), 1e-5 * m * norm(a));
      EXPECT_GT(f.energy(m, r * r), 0.);
    }
}

// p* - p_mean = beta rho_mean u_n with beta = min(3 (u_L - u_R), c0),
// u_L - u_R twice the approach speed; nothing for a separating pair.
TEST(WallPairTerms, WallImpactPressureZhang2017ActsOnApproachOnly)
{
  const double rho_i = 2400., rho_j = 2450., rn = 0.5e-3;
  const Vec<3> r{{0., 0., rn}}; // fluid particle above the wall particle
  const Vec<3> v_wall{{0.3, 0., 0.}};

  for (const double c0 : {100., 1.})
    {
      const WallImpactPressureZhang2017<3> zhang(c0);
      const double                         c_before = 1.7;

      double       c = c_before;
      const Vec<3> away{{5., 0., 2.}};
      zhang.add_to(c, away, v_wall, r, rn, rho_i, 1. / rho_i, rho_j);
      EXPECT_EQ(c, c_before);

      const Vec<3> towards{{5., 0., -2.}}; // 2 m/s into the wall
      zhang.add_to(c, towards, v_wall, r, rn, rho_i, 1. / rho_i, rho_j);
      const double du   = 4.;
      const double beta = std::min(3. * du, c0);
      EXPECT_NEAR(c - c_before,
                  beta * 0.5 * (rho_i + rho_j) * du / (rho_i * rho_j),
                  1e-12 * (c - c_before));
    }
}
