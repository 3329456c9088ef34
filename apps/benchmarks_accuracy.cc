// Speed against error for every verification case, and the hard-case
// stability suite. Every scene is the one the tests assert
// (verification/flow_reference_scenes.h, verification/heat_reference_scenes.h,
// verification/mould_reference_cases.h, apps/verification_cases.h): the bench
// only sweeps its resolution and times it.
#include "benchmarks.h"
#include "verification_cases.h"

#include <array>
#include <cmath>
#include <mpi.h>
#include <sphcast/verification/flow_reference_scenes.h>
#include <sphcast/verification/heat_reference_scenes.h>
#include <sphcast/verification/mould_reference_cases.h>
#include <stdexcept>

namespace sphcast
{
  namespace bench
  {
    namespace
    {
      using namespace sph::reference;

      /// The columns of an SPH sweep: @p leading, then the cost (particles,
      /// steps, wall time, throughput, peak memory), then @p errors.
      std::vector<std::string>
      sph_columns(std::vector<std::string>        leading,
                  const std::vector<std::string> &errors)
      {
        for (const char *c : {"n_particles",
                              "steps",
                              "wall_time_s",
                              "particle_steps_per_second",
                              "peak_memory_bytes"})
          leading.emplace_back(c);
        leading.insert(leading.end(), errors.begin(), errors.end());
        return leading;
      }

      /// A row of sph_columns(): @p leading, @p n_particles over @p n_steps
      /// steps in @p wall [s], their particle-steps per second [1/s], the
      /// peak memory [bytes] now, then @p errors.
      std::vector<double>
      sph_row(std::vector<double>        leading,
              const double               n_particles,
              const double               n_steps,
              const double               wall,
              const std::vector<double> &errors)
      {
        leading.insert(leading.end(),
                       {n_particles,
                        n_steps,
                        wall,
                        n_particles * n_steps / wall,
                        peak_memory()});
        leading.insert(leading.end(), errors.begin(), errors.end());
        return leading;
      }

      /// Poiseuille start-up, 2D, to t = 0.2 s (a quarter of the diffusion
      /// time L^2/nu): L2 error of u_x against resolution.
      BenchTable
      poiseuille(const CommandLine &cl)
      {
        BenchTable t;
        t.columns = sph_columns({"n_across", "dp_m"}, {"l2_error"});
        const std::vector<int> ns = cl.quick ? std::vector<int>{10, 20, 40} :
                                               std::vector<int>{10, 20, 40, 80};
        for (const int n : ns)
          {
            reset_peak_memory();
            auto s = channel_scene(2, n, false);
            if (cl.threads > 0)
              s.n_threads = cl.threads;
            const Stopwatch    watch;
            sph::Simulation<2> sim(s);
            while (sim.time() < 0.2)
              sim.step();
            const double e    = channel_l2_error(sim, false);
            const double wall = watch.seconds();
            const double np   = sim.particles().n_particles();
            t.rows.push_back(sph_row(
              {double(n), channel_width / n}, np, sim.n_steps(), wall, {e}));
          }
        return t;
      }

      /// Martin & Moyce dam break to T = 3: largest front error, late
      /// front speed and residual height against resolution.
      BenchTable
      dam_break(const CommandLine &cl)
      {
        const std::string front = find_file({"data/martin_moyce_1952.csv"});
        const std::string height =
          find_file({"data/martin_moyce_1952_residual_height.csv"});
        if (front.empty() || height.empty())
          throw std::runtime_error("dam_break: data/martin_moyce_1952*.csv "
                                   "not found (run from the repository)");
        BenchTable t;
        t.columns = sph_columns({"n_per_width", "dp_m"},
                                {"front_error",
                                 "front_speed_error",
                                 "residual_height_error"});
        const std::vector<unsigned> ns =
          cl.quick ? std::vector<unsigned>{10, 20} :
                     std::vector<unsigned>{10, 20, 40, 80};
        for (const unsigned n : ns)
          {
            reset_peak_memory();
            const Stopwatch watch;
            const auto      f =
              martin_moyce_dam_break(n, front, height, 3., cl.threads);
            const double wall = watch.seconds();
            double       e    = 0.;
            for (const double x : f.front_error)
              e = std::max(e, std::abs(x));
            t.rows.push_back(sph_row({double(n), 0.05715 / n},
                                     double(f.n_particles),
                                     double(f.n_steps),
                                     wall,
                                     {e,
                                      std::abs(f.speed_sph / f.speed_data - 1.),
                                      f.max_height_error}));
          }
        return t;
      }

      /// Slab conduction (strip, walls held), alpha t / l^2 = 0.05.
      BenchTable
      slab_conduction(const CommandLine &cl)
      {
        BenchTable t;
        t.columns =
          sph_columns({"n_across", "dp_m"}, {"l2_error", "max_error"});
        const std::vector<unsigned> ns =
          cl.quick ? std::vector<unsigned>{10, 20, 40, 80} :
                     std::vector<unsigned>{10, 20, 40, 80, 160};
        for (const unsigned n : ns)
          {
            reset_peak_memory();
            SceneCost       cost;
            const Stopwatch watch;
            const auto      e    = slab_error(n, 0.05, &cost);
            const double    wall = watch.seconds();
            t.rows.push_back(sph_row({double(n), 0.1 / n},
                                     double(cost.n_particles),
                                     double(cost.n_steps),
                                     wall,
                                     {e.second, e.first}));
          }
        return t;
      }

      /// One-phase Stefan, St = 0.1 and 1: front error at s = l/2.
      BenchTable
      stefan(const CommandLine &cl)
      {
        BenchTable t;
        t.columns =
          sph_columns({"stefan_number", "n_across", "dp_m"}, {"front_error"});
        const std::vector<unsigned> ns =
          cl.quick ? std::vector<unsigned>{10, 20, 40} :
                     std::vector<unsigned>{10, 20, 40, 80};
        for (const double St : {0.1, 1.})
          for (const unsigned n : ns)
            {
              reset_peak_memory();
              SceneCost       cost;
              const Stopwatch watch;
              const auto      e    = stefan_error(St, n, &cost);
              const double    wall = watch.seconds();
              t.rows.push_back(sph_row({St, double(n), 0.1 / n},
                                       double(cost.n_particles),
                                       double(cost.n_steps),
                                       wall,
                                       {std::abs(e.second)}));
            }
        return t;
      }

      /**
       * Explicit against implicit heat integration on the slab (n = 40,
       * Fo = 0.1) and the one-phase Stefan front (n = 40, St = 0.1 and 1):
       * error against wall time over the implicit tolerance.
       */
      BenchTable
      heat_integration(const CommandLine &cl)
      {
        BenchTable t;
        t.columns      = sph_columns({"implicit", "tolerance"}, {"error"});
        t.label_column = "case";
        const std::vector<double> tolerances =
          cl.quick ?
            std::vector<double>{7.5e-3, 7.5e-4} :
            std::vector<double>{7.5e-3, 2.5e-3, 7.5e-4, 2.5e-4, 7.5e-5};
        const auto add = [&](const std::string &name,
                             const bool         implicit,
                             const double       tol,
                             const auto        &scene) {
          reset_peak_memory();
          SceneCost       cost;
          const Stopwatch watch;
          const double    e =
            scene(implicit ? sph::ThermalIntegration::implicit_euler :
                             sph::ThermalIntegration::explicit_euler,
                  implicit ? tol : 7.5e-4, // unused when explicit
                  &cost);
          const double wall = watch.seconds();
          t.rows.push_back(sph_row({implicit ? 1. : 0., implicit ? tol : 0.},
                                   double(cost.n_particles),
                                   double(cost.n_steps),
                                   wall,
                                   {e}));
          t.labels.push_back(name);
        };
        const auto slab = [](const sph::ThermalIntegration integration,
                             const double                  tol,
                             SceneCost                    *cost) {
          return slab_error(40, 0.1, cost, integration, tol).first;
        };
        for (const double St : {0.1, 1.})
          {
            const auto stefan = [St](const sph::ThermalIntegration integration,
                                     const double                  tol,
                                     SceneCost                    *cost) {
              return std::abs(
                stefan_error(St, 40, cost, integration, tol).second);
            };
            const std::string name = St < 0.5 ? "stefan_St0.1" : "stefan_St1";
            add(name, false, 0., stefan);
            for (const double tol : tolerances)
              add(name, true, tol, stefan);
          }
        add("slab", false, 0., slab);
        for (const double tol : tolerances)
          add("slab", true, tol, slab);
        return t;
      }

      std::vector<std::string>
      coupled_columns(const std::string &step_column)
      {
        return {"dp_m",
                "mould_cells",
                "sub_steps",
                step_column,
                "n_particles",
                "n_dofs",
                "sph_steps",
                "fem_steps",
                "wall_time_s",
                "particle_steps_per_second",
                "dof_steps_per_second",
                "peak_memory_bytes",
                "surface_temperature_error",
                "flux_error",
                "scheme",
                "peak_wall_error",
                "wall_history_error"};
      }

      /// `Coupling/Scheme` of the bench rows, by their `scheme` column:
      /// 0 Explicit, 1 Implicit, 2 Auto (the default).
      const std::array<const char *, 3> scheme_names = {"Explicit",
                                                        "Implicit",
                                                        "Auto"};

      /// A row of the coupled half-spaces at @p dp with @p cells mould
      /// cells, @p K SPH steps per coupling step (0: chosen by the
      /// coupling) and scheme_names[@p scheme].
      std::vector<double>
      coupled_row(const double   dp,
                  const unsigned cells,
                  const unsigned K,
                  const unsigned scheme = 2)
      {
        reset_peak_memory();
        CaseCost        cost;
        const Stopwatch watch;
        const auto      rows = coupled_half_spaces_a356_h13(
          dp, cells, K, scheme_names[scheme], &cost);
        const double wall = watch.seconds();
        return {dp,
                double(cells),
                double(K),
                cost.n_fem_steps > 0 ? 1.0 / cost.n_fem_steps : 0.,
                double(cost.n_particles),
                double(cost.n_dofs),
                double(cost.n_sph_steps),
                double(cost.n_fem_steps),
                wall,
                double(cost.n_particles) * cost.n_sph_steps / wall,
                double(cost.n_dofs) * cost.n_fem_steps / wall,
                peak_memory(),
                rows.at(0).error,
                rows.at(1).error,
                double(scheme),
                rows.at(3).error,
                rows.at(5).error};
      }

      /// Coupled half-spaces A356/H13 (1 s): resolution, K = 5.
      BenchTable
      coupled_half_spaces(const CommandLine &cl)
      {
        BenchTable t;
        t.columns = coupled_columns("dt_coupling_s");
        const std::vector<double> dps =
          cl.quick ? std::vector<double>{1e-3, 5e-4} :
                     std::vector<double>{1e-3, 5e-4, 2.5e-4};
        for (const double dp : dps)
          t.rows.push_back(
            coupled_row(dp, static_cast<unsigned>(std::lround(0.08 / dp)), 0));
        return t;
      }

      /**
       * Coupled half-spaces at dp = 0.5 mm: error against wall time over
       * the coupling step K x dt and the schemes (sub_steps 0: the default,
       * K chosen by the coupling).
       */
      BenchTable
      coupled_half_spaces_coupling_step(const CommandLine &cl)
      {
        BenchTable t;
        t.columns = coupled_columns("coupling_step_s");
        const std::vector<unsigned> Ks =
          cl.quick ? std::vector<unsigned>{1, 5, 20} :
                     std::vector<unsigned>{1, 2, 5, 10, 20, 50, 100};
        for (const unsigned scheme : {0u, 1u})
          for (const unsigned K : Ks)
            t.rows.push_back(coupled_row(5e-4, 160, K, scheme));
        t.rows.push_back(coupled_row(5e-4, 160, 0, 2));
        return t;
      }

      /// FEM manufactured solution, Q1 and Q2.
      BenchTable
      fem_manufactured(const CommandLine &cl)
      {
        BenchTable t;
        t.columns = {"degree",
                     "cells_per_side",
                     "n_dofs",
                     "wall_time_s",
                     "dof_steps_per_second",
                     "peak_memory_bytes",
                     "l2_error"};
        for (const unsigned degree : {1u, 2u})
          {
            std::vector<unsigned> ns = degree == 1 ?
                                         std::vector<unsigned>{8, 16, 32, 64} :
                                         std::vector<unsigned>{4, 8, 16, 32};
            if (cl.quick)
              ns.pop_back();
            for (const unsigned n : ns)
              {
                reset_peak_memory();
                const Stopwatch watch;
                const auto      r =
                  fem::manufactured_solution(degree, n, MPI_COMM_SELF);
                const double wall = watch.seconds();
                // One (steady) backward-Euler step.
                t.rows.push_back({double(degree),
                                  double(n),
                                  double(r.n_dofs),
                                  wall,
                                  r.n_dofs / wall,
                                  peak_memory(),
                                  r.l2_error});
              }
          }
        return t;
      }

      /// Add a pass/fail row: @p value against @p limit (at most, or at
      /// least with @p at_least).
      void
      check(BenchTable        &t,
            const std::string &label,
            const double       value,
            const double       limit,
            const double       wall,
            const bool         at_least = false)
      {
        const bool pass =
          std::isfinite(value) && (at_least ? value >= limit : value <= limit);
        t.labels.push_back(label);
        t.rows.push_back(
          {pass ? 1. : 0., value, limit, at_least ? 1. : 0., wall});
      }

      /// The jet into a gap (issue 3), at the default and with the Riemann wall
      /// pressure.
      void
      stability_jets(BenchTable &t)
      {
        // Issue 3's requirements, unchanged, for two set-ups: the default
        // (Adami walls, c0 = 10 v: FAILS, the water hammer alone is v/c0)
        // and the Riemann wall pressure at c0 = 20 v (passes).
        for (const bool riemann : {false, true})
          {
            const std::string name =
              riemann ? "hpdc_jet_gap_zhang2017_c0_20v/" : "hpdc_jet_gap/";
            const Stopwatch watch;
            const auto      f    = riemann ?
                                     jet_into_gap(1e-3,
                                          1.5e-3,
                                          sph::WallImpactPressure::zhang2017,
                                          1000.) :
                                     jet_into_gap(1e-3, 1.5e-3);
            const double    wall = watch.seconds();
            check(t, name + "finite", f.finite ? 1. : 0., 1., wall, true);
            check(
              t, name + "max_leaked_particles", double(f.max_leaked), 0., wall);
            check(
              t, name + "max_density_error", f.max_density_error, 0.03, wall);
            check(t,
                  name + "fluid_particle_steps_behind_baffle",
                  double(f.through_gap),
                  1.,
                  wall,
                  true);
            check(
              t, name + "mass_ledger_error", f.mass_ledger_error, 1e-12, wall);
          }
      }

      /// The copper chills: SPH against A356, and the coupled chill beside
      /// sand.
      void
      stability_chills(BenchTable &t, const CommandLine &cl)
      {
        {
          const Stopwatch watch;
          const auto      f    = copper_chill_against_a356(3.);
          const double    wall = watch.seconds();
          check(
            t, "copper_chill_a356_sph/sane", f.sane ? 1. : 0., 1., wall, true);
          check(t,
                "copper_chill_a356_sph/undershoot_below_25C_K",
                std::max(0., 298.15 - f.T_lo),
                0.5,
                wall);
          check(t,
                "copper_chill_a356_sph/overshoot_above_680C_K",
                std::max(0., f.T_hi - 953.15),
                0.5,
                wall);
          check(t,
                "copper_chill_a356_sph/energy_ledger",
                std::abs(f.ledger),
                1e-12,
                wall);
          check(t,
                "copper_chill_a356_sph/solid_fraction_at_chill_face",
                f.f_near,
                1.,
                wall,
                true);
        }
        {
          // The coupled chill beside sand (FEM mould, h = 1e5): the
          // verification case's own checks.
          for (const auto &c : verification_cases())
            if (c.name == "coupled_chill_sand_htc1e5")
              {
                const Stopwatch watch;
                const auto      rows = c.run(cl.quick);
                const double    wall = watch.seconds();
                for (const auto &r : rows)
                  {
                    t.labels.push_back("coupled_chill_sand/" + r.quantity);
                    t.rows.push_back(
                      {r.passed() ? 1. : 0., r.error, r.tolerance, 0., wall});
                  }
              }
        }
      }

      /// Narrow freezing ranges, lever rule and Scheil.
      void
      stability_freezing(BenchTable &t)
      {
        for (const auto model : {sph::SolidFractionModel::lever_rule,
                                 sph::SolidFractionModel::scheil})
          {
            const Stopwatch   watch;
            const auto        f    = narrow_freezing_range(model, 20.);
            const double      wall = watch.seconds();
            const std::string name =
              model == sph::SolidFractionModel::scheil ? "scheil" : "lever";
            check(t,
                  "freezing_range_1K_" + name + "/sane",
                  f.sane ? 1. : 0.,
                  1.,
                  wall,
                  true);
            check(t,
                  "freezing_range_1K_" + name + "/largest_temperature_rise_K",
                  f.overshoot,
                  0.5,
                  wall);
            check(t,
                  "freezing_range_1K_" + name + "/mean_solid_fraction",
                  f.mean_solid_fraction,
                  0.1,
                  wall,
                  true);
          }
      }

      /// The long runs: a resting water column and a long dam break.
      void
      stability_long_runs(BenchTable &t, const CommandLine &cl)
      {
        {
          // The 20 s of a resting water column (quick: 2 s) at the
          // spacing of the viscous test's column (H/40; the 20 s test runs
          // H/20): hydrostatic pressure, velocities that die out, no leak.
          const double       t_end = cl.quick ? 2.0 : 20.0;
          const Stopwatch    watch;
          sph::SceneSettings s = hydrostatic_column_scene(40, 1e-3);
          if (cl.threads > 0)
            s.n_threads = cl.threads;
          const auto        f    = settle_hydrostatic_column(s, t_end);
          const double      wall = watch.seconds();
          const std::string name =
            "water_column_" + std::to_string(int(t_end * 10)) + "ds";
          check(t, name + "/finite", f.finite ? 1. : 0., 1., wall, true);
          check(
            t, name + "/max_leaked_particles", double(f.max_leaked), 0., wall);
          check(
            t, name + "/rms_pressure_error", f.rms_pressure_error, 0.02, wall);
          // Decay is the 20 s figure; 2 s is still the settling.
          if (!cl.quick)
            {
              check(t,
                    name + "/max_speed_second_half_over_early",
                    f.max_speed_second_half / f.max_speed_early,
                    0.1,
                    wall);
              check(t,
                    name + "/max_speed_last_quarter_m_per_s",
                    f.max_speed_last_quarter,
                    1e-3,
                    wall);
              check(t,
                    name + "/final_over_largest_kinetic_energy",
                    f.final_kinetic / f.max_kinetic,
                    1e-4,
                    wall);
            }
        }
        {
          // The 20 s (quick: 1.5 times the test's 0.4 s): sloshing and
          // impacts keep going, energy may only fall, no particle may leak.
          const double      t_end = cl.quick ? 0.6 : 20.0;
          const Stopwatch   watch;
          const auto        f    = closed_tank_energy(20, t_end);
          const double      wall = watch.seconds();
          const std::string name =
            "long_dam_break_" + std::to_string(int(t_end * 10)) + "ds";
          check(t, name + "/max_energy_growth", f.max_growth, 1e-3, wall);
          check(
            t, name + "/max_leaked_particles", double(f.max_leaked), 0., wall);
          check(t,
                name + "/max_kinetic_energy_over_E0",
                f.max_kinetic,
                0.05,
                wall,
                true);
          check(t, name + "/final_energy_change", f.final_change, 0., wall);
          // The contact backstop's stored energy: a backstop that takes
          // part of an impact's load, not the wall (the test's bound).
          check(t,
                name + "/max_wall_contact_energy_over_E0",
                f.max_contact,
                1e-2,
                wall);
        }
      }

      /// The hard cases: pass or fail with their figures.
      BenchTable
      stability(const CommandLine &cl)
      {
        BenchTable t;
        t.label_column = "check";
        t.columns      = {
               "passed", "value", "limit", "limit_is_minimum", "wall_time_s"};
        stability_jets(t);
        stability_chills(t, cl);
        stability_freezing(t);
        stability_long_runs(t, cl);
        return t;
      }
    } // namespace

    std::vector<Benchmark>
    accuracy_benchmarks()
    {
      return {
        {"poiseuille",
         "SPH Poiseuille start-up (2D, t = 0.2 s): L2 error of u_x against "
         "resolution",
         poiseuille},
        {"dam_break",
         "SPH dam break against Martin & Moyce (1952) to T = 3: front, "
         "front speed and residual height errors against resolution",
         dam_break},
        {"slab_conduction",
         "SPH slab conduction (Fo = 0.05): L2 and max error of theta "
         "against resolution",
         slab_conduction},
        {"stefan",
         "SPH one-phase Stefan (St = 0.1, 1): front error at s = l/2 "
         "against resolution",
         stefan},
        {"heat_integration",
         "SPH heat, explicit against implicit (backward Euler) over its "
         "tolerance: slab (Fo = 0.1) and Stefan front (St = 0.1, 1) errors "
         "against wall time, n = 40",
         heat_integration},
        {"coupled_half_spaces",
         "SPH A356 on an FEM H13 die (1 s): surface temperature and flux "
         "errors against resolution (K = 5)",
         coupled_half_spaces},
        {"coupled_half_spaces_coupling_step",
         "the same at dp = 0.5 mm against the coupling step K dt",
         coupled_half_spaces_coupling_step},
        {"fem_manufactured",
         "FEM steady manufactured solution, Q1 and Q2: L2 error against "
         "DoFs",
         fem_manufactured},
        {"stability",
         "hard cases: HPDC jet into a thin gap, copper chill (SPH; and "
         "beside sand, coupled), 1 K freezing range, 20 s water column "
         "at rest, long closed dam break: pass or fail with the figures",
         stability}};
    }
  } // namespace bench
} // namespace sphcast
