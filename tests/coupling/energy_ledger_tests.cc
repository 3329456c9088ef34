// The coupling's energy ledger on hand-made steps whose imbalance is known
// exactly (binary fractions, so that no rounding enters the expectations).
#include <gtest/gtest.h>
#include <limits>
#include <sphcast/coupling/energy_ledger.h>

using sphcast::coupling::EnergyLedger;

TEST(CouplingEnergyLedger, ClosedStepHasNoImbalance)
{
  EnergyLedger l;
  l.start(1000., 500.);
  // The melt loses 8 J, the mould keeps 6 J, 2 J leave through its base.
  EXPECT_EQ(l.record(-8., 6., 2.), 0.);
  EXPECT_EQ(l.max_step_relative_error(), 0.);
  EXPECT_EQ(l.run_relative_error(), 0.);
  EXPECT_EQ(l.melt_energy_change(), -8.);
  EXPECT_EQ(l.mould_energy_change(), 6.);
  EXPECT_EQ(l.outer_heat_loss(), 2.);
  EXPECT_EQ(l.n_steps(), 1u);
}

TEST(CouplingEnergyLedger, ImbalanceIsRelativeToTheLargestFlow)
{
  EnergyLedger l;
  l.start(0., 0.);
  // 0.25 J missing out of 8 J exchanged.
  EXPECT_DOUBLE_EQ(l.record(-8., 7.75, 0.), 0.25 / 8.);
  EXPECT_DOUBLE_EQ(l.last_step_relative_error(), 0.25 / 8.);
  EXPECT_DOUBLE_EQ(l.last_step_absolute_error(), 0.25);
  EXPECT_DOUBLE_EQ(l.max_step_absolute_error(), 0.25);
  // A later exact step keeps the worst one.
  EXPECT_EQ(l.record(-4., 4., 0.), 0.);
  EXPECT_DOUBLE_EQ(l.max_step_relative_error(), 0.25 / 8.);
  EXPECT_DOUBLE_EQ(l.run_relative_error(), 0.25 / 12.);
}

TEST(CouplingEnergyLedger, SteadyThroughFlowIsScaledByTheHeatThatMoved)
{
  // Steady composite wall: neither body changes, 100 J come in at the lid
  // and leave at the mould's base, so the net outer loss is 0 and only the
  // exchanged heat gives the step a scale.
  EnergyLedger l;
  l.start(0., 0.);
  const double e = l.record(0.5, 0., 0., 100.);
  EXPECT_DOUBLE_EQ(e, 0.5 / 100.);
  // Without the hint the same step reads as a total failure.
  EnergyLedger m;
  m.start(0., 0.);
  EXPECT_DOUBLE_EQ(m.record(0.5, 0., 0.), 1.);
}

TEST(CouplingEnergyLedger, InterfaceClosure)
{
  EnergyLedger l;
  l.start(0., 0.);
  l.record(-8., 8., 0.);
  // The melt lost 8 J to the mould, 7.5 J were deposited.
  EXPECT_DOUBLE_EQ(l.record_interface(8., 7.5), 0.5 / 8.);
  EXPECT_DOUBLE_EQ(l.last_step_interface_mismatch(), 0.5);
  // Poured-in enthalpy that was subtracted from the melt's change sets the
  // scale of a step without contact.
  EXPECT_DOUBLE_EQ(l.record_interface(0.25, 0., 1024.), 0.25 / 1024.);
  EXPECT_DOUBLE_EQ(l.max_step_interface_error(), 0.5 / 8.);
  EXPECT_EQ(l.record_interface(0., 0.), 0.);
}

TEST(CouplingEnergyLedger, NonFiniteStepIsNeverHidden)
{
  EnergyLedger l;
  l.start(0., 0.);
  l.record(-1., std::numeric_limits<double>::quiet_NaN(), 0.);
  EXPECT_FALSE(l.max_step_relative_error() < 1.);
}
