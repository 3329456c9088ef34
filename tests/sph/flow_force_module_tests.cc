// A force as a physics module (PhysicsModule::add_accelerations): a uniform
// body force added by a module enters both kicks and the step, and a box
// of melt falls freely under it exactly; so a new force is a new file, not
// an edit of the momentum loop.
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <memory>
#include <sphcast/sph/physics_module.h>
#include <sphcast/sph/simulation.h>
#include <sphcast/verification/flow_reference_scenes.h>

using namespace sphcast::sph;

namespace
{
  /// A uniform acceleration @p g [m/s^2] on every fluid particle.
  class UniformBodyForce : public PhysicsModule<2>
  {
  public:
    explicit UniformBodyForce(const Vec<2> &g)
      : g_(g)
    {}

    std::string
    name() const override
    {
      return "uniform_body_force";
    }

    void
    add_accelerations(StepContext<2> &ctx) override
    {
      Particles<2> &p = ctx.particles;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (p.kind[i] == ParticleKind::fluid)
          p.acceleration[i] += g_;
    }

  private:
    Vec<2> g_;
  };

  /// reference::periodic_melt_box() (no wall, no free surface, c0 fixed)
  /// with gravity @p gravity_y [m/s^2] and Molteni's density diffusion.
  /// (Fourtakas' diffusion and Adami's walls use Flow/Gravity itself, which
  /// a module's force does not enter; see PhysicsModule::add_accelerations.)
  SceneSettings
  box(const double gravity_y)
  {
    SceneSettings s     = reference::periodic_melt_box(2);
    s.gravity           = {{0., gravity_y, 0.}};
    s.density_diffusion = DensityDiffusion::molteni2009;
    return s;
  }

  /// Position of every particle by its id [m].
  std::map<std::uint64_t, Vec<2>>
  by_id(const Simulation<2> &sim)
  {
    std::map<std::uint64_t, Vec<2>> m;
    const auto                     &p = sim.particles();
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      m[p.id[i]] = p.position[i];
    return m;
  }

  /// Largest distance between the particles of @p a and @p b of the same
  /// id [m].
  double
  largest_offset(const Simulation<2> &a, const Simulation<2> &b)
  {
    const auto pa = by_id(a), pb = by_id(b);
    EXPECT_EQ(pa.size(), pb.size());
    double d = 0.;
    for (const auto &[id, x] : pa)
      d = std::max(d, norm(x - pb.at(id)));
    return d;
  }
} // namespace

TEST(FlowForceModule, BodyForceModuleGivesFreeFallOfAPeriodicBox)
{
  // A periodic box at rest on its lattice, no gravity of the flow's own
  // (gravity would also initialise a hydrostatic density): the module's
  // uniform acceleration is the only force.
  Simulation<2> with_module(box(0.));
  Simulation<2> without(box(0.));
  const auto    start = by_id(with_module);
  Vec<2>        g;
  g[1] = -9.81;
  with_module.add_module(std::make_shared<UniformBodyForce>(g));
  for (int k = 0; k < 300; ++k)
    {
      with_module.step();
      without.step();
    }
  const double t  = with_module.time();
  const double dp = 1e-3;
  ASSERT_GT(t, 0.);
  // The whole box falls by g t^2 / 2 (exact for kick-drift-kick steps
  // under a constant force, whatever their sizes) and keeps its shape.
  const double fall = 0.5 * 9.81 * t * t;
  ASSERT_GT(fall, 0.05 * dp);
  for (const auto &[id, x] : by_id(with_module))
    {
      EXPECT_NEAR(x[0], start.at(id)[0], 1e-9 * dp);
      EXPECT_NEAR(start.at(id)[1] - x[1], fall, 1e-6 * fall);
    }
  // Without the module the box stays where it is: the check can fail.
  EXPECT_LT(largest_offset(without, with_module), fall * 1.000001);
  for (const auto &[id, x] : by_id(without))
    EXPECT_LT(norm(x - start.at(id)), 1e-9 * dp);
}
