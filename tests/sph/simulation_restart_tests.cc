// Simulation::save_state()/load_state(): a simulation restored from a state
// continues bitwise as the one that saved it (issue 7): particles in their
// order, inflow, outflow, freezing, probes, the heat module's ledger and
// casting records.
#include <cstring>
#include <gtest/gtest.h>
#include <memory>
#include <sphcast/common/state_archive.h>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/simulation.h>

using namespace sphcast;
using namespace sphcast::sph;

namespace
{
  /**
   * A 2D tank poured through an inlet, emptied through an outlet box, with
   * walls held at 100 °C below the solidus of a fast-conducting melt: in a
   * few hundred steps particles are emitted, removed, reordered, turn mushy
   * and freeze at the coherency fraction.
   */
  SceneSettings
  poured_tank()
  {
    SceneSettings s;
    s.dimension        = 2;
    const double dp    = 0.002;
    s.particle_spacing = dp;
    s.containers.push_back({Box{{0, 0, 0}, {0.06, 0.06, 0}}, false});
    s.fluid_blocks.push_back({Box{{0, 0, 0}, {0.06, 0.01, 0}}, 0, {}});
    Inlet in;
    in.centre      = {0.02, 0.04, 0};
    in.direction   = {0, -1, 0};
    in.radius      = 0.005;
    in.speed_table = {{0., 1.}};
    s.inlets.push_back(in);
    s.outlets.push_back(Box{{0.05, 0, 0}, {0.06, 0.06, 0}});
    s.fill_region = Box{{0, 0, 0}, {0.04, 0.012, 0}};
    s.probes.push_back({"floor", {0.02, 0.015, 0}});
    s.sound_speed      = 20.;
    s.reorder_interval = 7;
    // As the run command sets them: the particles then carry the mushy
    // viscosity array from the start.
    s.heat_enabled           = true;
    s.solidification_enabled = true;
    return s;
  }

  HeatSettings
  freezing_melt()
  {
    HeatSettings heat;
    heat.enabled                    = true;
    heat.initial_temperature        = 610.;
    heat.melt.name                  = "constant";
    heat.melt.density               = 1000.;
    heat.melt.conductivity          = ThermalPropertyTable(2000.);
    heat.melt.specific_heat         = ThermalPropertyTable(1000.);
    heat.melt.viscosity             = ThermalPropertyTable(1e-3);
    heat.wall.type                  = ThermalWallType::fixed_temperature;
    heat.wall.temperature           = 400.;
    auto &sol                       = heat.solidification;
    sol.enabled                     = true;
    sol.solidus_temperature         = 500.;
    sol.liquidus_temperature        = 600.;
    sol.solvent_melting_temperature = 700.;
    sol.model                       = SolidFractionModel::lever_rule;
    sol.latent_heat                 = 1e4;
    return heat;
  }

  struct PouredRun
  {
    std::unique_ptr<Simulation<2>>        sim;
    std::shared_ptr<HeatPhysicsModule<2>> heat;
  };

  PouredRun
  make_run()
  {
    PouredRun r;
    r.sim  = std::make_unique<Simulation<2>>(poured_tank());
    r.heat = std::make_shared<HeatPhysicsModule<2>>(freezing_melt());
    r.sim->add_module(r.heat);
    return r;
  }

  /// Every entry of @p a equals that of @p b bit for bit.
  void
  expect_bitwise_equal(const StateArchive &a, const StateArchive &b)
  {
    ASSERT_EQ(a.n_entries(), b.n_entries());
    for (const auto &[name, v] : a.real_entries())
      {
        ASSERT_TRUE(b.contains(name)) << name;
        const auto &w = b.reals(name);
        ASSERT_EQ(v.size(), w.size()) << name;
        EXPECT_EQ(std::memcmp(v.data(), w.data(), v.size() * sizeof(double)), 0)
          << name;
      }
    for (const auto &[name, v] : a.integer_entries())
      EXPECT_EQ(v, b.integers(name)) << name;
    for (const auto &[name, v] : a.text_entries())
      EXPECT_EQ(v, b.text(name)) << name;
  }
} // namespace

// Save after 150 steps, run on 150; a fresh simulation loaded from the
// state and run 150 steps ends in the same state, every array and counter.
TEST(SimulationRestart, SaveLoadContinueIsBitwise)
{
  PouredRun a = make_run();
  for (int k = 0; k < 150; ++k)
    a.sim->step();
  StateArchive saved;
  a.sim->save_state(saved);
  for (int k = 0; k < 150; ++k)
    a.sim->step();

  PouredRun b = make_run();
  b.sim->load_state(saved);
  EXPECT_EQ(b.sim->time(), saved.real("sph/time"));
  for (int k = 0; k < 150; ++k)
    b.sim->step();

  StateArchive end_a, end_b;
  a.sim->save_state(end_a);
  b.sim->save_state(end_b);
  expect_bitwise_equal(end_a, end_b);
  EXPECT_EQ(a.sim->time(), b.sim->time());
  EXPECT_EQ(a.sim->n_steps(), 300u);
  const auto da = a.sim->diagnostics(), db = b.sim->diagnostics();
  EXPECT_EQ(da.mass_inside, db.mass_inside);
  EXPECT_EQ(da.fill_fraction, db.fill_fraction);
  EXPECT_EQ(a.heat->solver().ledger().imbalance(),
            b.heat->solver().ledger().imbalance());

  // The scene did what the restart must carry: inflow, outflow, freezing.
  const auto &p = a.sim->particles();
  EXPECT_GT(da.mass_injected, saved.reals("sph/mass_ledger")[0]);
  EXPECT_GT(da.mass_removed, 0.);
  EXPECT_GT(a.heat->solver().n_frozen(), 0u);
  EXPECT_GT(p.next_id, saved.integer("sph/particles/next_id"));
}

// A state of another scene is refused, not half loaded.
TEST(SimulationRestart, RefusesAnotherScene)
{
  PouredRun a = make_run();
  a.sim->step();
  StateArchive saved;
  a.sim->save_state(saved);
  SceneSettings other = poured_tank();
  other.probes.clear();
  Simulation<2> b(other);
  b.add_module(std::make_shared<HeatPhysicsModule<2>>(freezing_melt()));
  EXPECT_THROW(b.load_state(saved), std::runtime_error);
}
