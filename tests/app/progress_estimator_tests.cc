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
   * time each, then the thermal phase at a 5 ms step costing 1 ms each
   * (no continuity and momentum: cheaper than a flow step). Total wall
   * time 90 + 199.4 = 289.4 s.
   */
  struct TwoPhaseRun
  {
    double end_time   = 1000.;
    double flow_end   = 3.;
    double flow_step  = 1e-4;
    double flow_cost  = 3e-3;
    double heat_step  = 5e-3;
    double heat_cost  = 1e-3;
    double start_time = 0.;

    /// Wall time [s] the run has taken at simulated time @p t (from
    /// start_time).
    double
    wall_at(const double t) const
    {
      auto wall_from_zero = [&](const double s) {
        if (s <= flow_end)
          return s / flow_step * flow_cost;
        return flow_end / flow_step * flow_cost +
               (s - flow_end) / heat_step * heat_cost;
      };
      return wall_from_zero(t) - wall_from_zero(start_time);
    }

    /// Steps taken at simulated time @p t (from 0).
    unsigned long
    steps_at(const double t) const
    {
      if (t <= flow_end)
        return static_cast<unsigned long>(std::llround(t / flow_step));
      return static_cast<unsigned long>(
        std::llround(flow_end / flow_step + (t - flow_end) / heat_step));
    }

    /// Feed @p e with this run's records every step up to simulated time
    /// @p t.
    void
    feed(ProgressEstimator &e, const double t) const
    {
      double s = start_time;
      e.record(wall_at(s), s, steps_at(s));
      while (s < t - 1e-12)
        {
          s = std::min(t, s + (s < flow_end - 1e-12 ? flow_step : heat_step));
          if (s > flow_end - 1e-9 && s < flow_end + 1e-9)
            s = flow_end;
          e.record(wall_at(s), s, steps_at(s));
        }
    }
  };

  /// The total wall time the estimator predicts at simulated time @p t:
  /// elapsed plus remaining [s].
  double
  predicted_total(const TwoPhaseRun &run, const double t, const bool phases)
  {
    ProgressEstimator e(run.end_time);
    if (phases)
      {
        e.set_phase_end(run.flow_end);
        e.set_later_step(run.heat_step);
      }
    run.feed(e, t);
    return run.wall_at(t) + e.remaining();
  }
} // namespace

// Throughout the flow phase (from 0.03 % of the run) the predicted total
// lies within a factor 3.5 of the true one: the thermal phase is priced at
// the flow's cost per step (3x the thermal one here), never at the flow's
// pace (5000x slower in simulated time per wall second).
TEST(ProgressEstimator, TwoPhaseRunPredictedWithinAFactorDuringTheFlow)
{
  const TwoPhaseRun run;
  const double      total = run.wall_at(run.end_time);
  ASSERT_NEAR(total, 289.4, 1e-6);
  for (const double t : {0.3, 1.0, 2.0, 2.9})
    {
      const double predicted = predicted_total(run, t, true);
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
  const double      total = run.wall_at(run.end_time);
  EXPECT_GT(predicted_total(run, 2.9, false), 30. * total);
}

// Once the thermal phase runs, its measured rate takes over: the
// prediction is then exact for a steady phase.
TEST(ProgressEstimator, ThermalPhaseAtItsMeasuredRate)
{
  const TwoPhaseRun run;
  const double      total = run.wall_at(run.end_time);
  for (const double t : {3.5, 100., 900.})
    EXPECT_NEAR(predicted_total(run, t, true), total, 1e-6 * total)
      << "t = " << t;
}

// A restart measures from where it starts, not from t = 0: its first
// record's wall time is this run's origin.
TEST(ProgressEstimator, RestartMeasuresFromItsStart)
{
  TwoPhaseRun run;
  run.start_time         = 500.;
  const double      rest = run.wall_at(run.end_time);
  ProgressEstimator e(run.end_time);
  e.set_phase_end(run.flow_end);
  e.set_later_step(run.heat_step);
  run.feed(e, 600.);
  EXPECT_NEAR(run.wall_at(600.) + e.remaining(), rest, 1e-6 * rest);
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
