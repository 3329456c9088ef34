// The ETA of the progress line: a casting run's flow phase (acoustic step)
// and thermal phase (heat step, melt at rest) are estimated each at its own
// pace.
#include <cmath>
#include <gtest/gtest.h>
#include <sphcast/common/progress.h>

using sphcast::ProgressEstimator;

namespace
{
  /**
   * A synthetic casting run shaped like input/gravity_plate_2d.prm: 1000 s
   * simulated, the flow until 3 s at a 1e-4 s step costing 3 ms of wall
   * time each, then the thermal phase at a heat step costing 1 ms each (no
   * continuity and momentum: cheaper than a flow step). With
   * outer_cost > 0 the steps are grouped into coupling steps (K = 200 flow
   * steps; in the thermal phase the coupling step's length limit, 0.1 s)
   * whose mould solve costs outer_cost each.
   */
  struct TwoPhaseRun
  {
    double        end_time   = 1000.;
    double        flow_end   = 3.;
    double        flow_step  = 1e-4;
    double        flow_cost  = 3e-3;
    double        heat_step  = 5e-3;
    double        heat_cost  = 1e-3;
    unsigned long flow_k     = 200;
    double        outer_dt   = 0.1;
    double        outer_cost = 0.;
    double        start_time = 0.;

    /**
     * Run from start_time to the simulated time @p t, recording every
     * step into @p e when given; returns the wall time taken [s].
     */
    double
    run(const double t, ProgressEstimator *e = nullptr) const
    {
      // Times from step counts, so that no rounding adds a step.
      const unsigned long heat_k =
        static_cast<unsigned long>(std::llround(outer_dt / heat_step));
      const unsigned long n_flow =
        static_cast<unsigned long>(std::llround(flow_end / flow_step));
      unsigned long k = static_cast<unsigned long>(
        std::llround(std::min(start_time, flow_end) / flow_step));
      unsigned long j = static_cast<unsigned long>(
        std::llround(std::max(0., start_time - flow_end) / heat_step));
      auto time = [&]() {
        return k < n_flow ? k * flow_step : flow_end + j * heat_step;
      };
      double        wall = 0., outer_wall = 0.;
      unsigned long steps = 0, outer = 0, in_group = 0;
      if (e)
        e->record(wall, time(), steps, outer, outer_wall);
      while (time() < t - 1e-9)
        {
          const bool flow = k < n_flow;
          if (flow)
            ++k;
          else
            ++j;
          wall += flow ? flow_cost : heat_cost;
          ++steps;
          if (++in_group == (flow ? flow_k : heat_k) || (flow && k == n_flow))
            {
              in_group = 0;
              ++outer;
              wall += outer_cost;
              outer_wall += outer_cost;
            }
          if (e)
            e->record(wall, time(), steps, outer, outer_wall);
        }
      return wall;
    }

    /// The total wall time the estimator predicts at simulated time @p t
    /// (elapsed plus remaining) [s], told the phases when @p phases and
    /// the coupling step when @p outer.
    double
    predicted_total(const double t,
                    const bool   phases = true,
                    const bool   outer  = true) const
    {
      ProgressEstimator e(end_time);
      if (phases)
        {
          e.set_phase_end(flow_end);
          e.set_later_step(heat_step, outer ? outer_dt : 0.);
        }
      const double wall = run(t, &e);
      return wall + e.remaining();
    }
  };
} // namespace

// Throughout the flow phase (from 0.03 % of the run) the predicted total
// lies within a factor 3.5 of the true one: the thermal phase is priced at
// the flow's cost per step (3x the thermal one here), never at the flow's
// pace (5000x slower in simulated time per wall second).
TEST(ProgressEstimator, TwoPhaseRunPredictedWithinAFactorDuringTheFlow)
{
  const TwoPhaseRun run;
  const double      total = run.run(run.end_time);
  ASSERT_NEAR(total, 289.4, 1e-6);
  for (const double t : {0.3, 1.0, 2.0, 2.9})
    {
      const double predicted = run.predicted_total(t);
      EXPECT_LT(predicted, 3.5 * total) << "t = " << t;
      EXPECT_GT(predicted, total / 3.5) << "t = " << t;
    }
}

// One rate for the whole run (no phases told) extrapolates the flow's pace
// over the thermal phase: the failure the phases are there to avoid (the
// main case printed "ETA 58 949 s" and finished in 14 minutes).
TEST(ProgressEstimator, OneRateOverBothPhasesIsOrdersOfMagnitudeOff)
{
  const TwoPhaseRun run;
  const double      total = run.run(run.end_time);
  EXPECT_GT(run.predicted_total(2.9, false), 30. * total);
}

// A coupled run whose thermal phase is mostly mould solves (a coupling
// step of 0.1 s is 5 heat steps, one of 200 flow steps): priced per
// coupling step, the thermal phase is predicted within 20 % during the
// flow, on the long side; priced per SPH step it came out 4x short.
TEST(ProgressEstimator, CoupledThermalPhasePricedPerCouplingStep)
{
  TwoPhaseRun run;
  run.heat_step      = 0.02;
  run.outer_cost     = 0.1;
  const double total = run.run(run.end_time);
  ASSERT_NEAR(total, 90. + 15. + 49.85 + 997., 1e-3 * total);
  for (const double t : {0.5, 2.9})
    {
      const double predicted = run.predicted_total(t);
      EXPECT_LT(predicted, 1.2 * total) << "t = " << t;
      EXPECT_GT(predicted, total) << "t = " << t;
      EXPECT_LT(run.predicted_total(t, true, false), total / 3.) << "t = " << t;
    }
}

// Once the thermal phase runs, its measured rate takes over: the
// prediction is then exact for a steady phase.
TEST(ProgressEstimator, ThermalPhaseAtItsMeasuredRate)
{
  const TwoPhaseRun run;
  const double      total = run.run(run.end_time);
  for (const double t : {3.5, 100., 900.})
    EXPECT_NEAR(run.predicted_total(t), total, 1e-6 * total) << "t = " << t;
}

// The rate is the recent one: a flow phase whose steps grow three times
// dearer halfway (a cavity filling up) is priced at the dearer cost.
TEST(ProgressEstimator, FollowsTheRecentRate)
{
  ProgressEstimator e(10.);
  double            wall = 0.;
  for (int k = 0; k <= 1000; ++k)
    {
      const double t = 0.005 * k;
      e.record(wall, t, k);
      wall += k < 500 ? 1. : 3.;
    }
  // 1000 steps of 3 s left.
  EXPECT_NEAR(e.remaining(), 3000., 1e-6 * 3000.);
}

// A restart measures from where it starts, not from t = 0: its first
// record's wall time is this run's origin.
TEST(ProgressEstimator, RestartMeasuresFromItsStart)
{
  TwoPhaseRun run;
  run.start_time    = 500.;
  const double rest = run.run(run.end_time);
  EXPECT_NEAR(run.predicted_total(600.), rest, 1e-6 * rest);
}

// No rate before the second record; one phase only when the phase end
// lies outside the run.
TEST(ProgressEstimator, NoEstimateWithoutARate)
{
  ProgressEstimator e(10.);
  EXPECT_TRUE(std::isnan(e.remaining()));
  e.record(0., 0., 0);
  EXPECT_TRUE(std::isnan(e.remaining()));
  e.set_phase_end(20.);
  e.record(1., 1., 10);
  EXPECT_NEAR(e.remaining(), 9., 1e-12);
}
