// The verification cases of `sphcast verify`. Each builds its scene from
// input text through the same parameter readers as `sphcast run`, runs it,
// and compares with an analytic solution (DESIGN.md §3). The ctest suite
// (tests/app/verification_tests.cc) asserts the same rows.
#include "verification_cases.h"

#include "case_input.h"
#include "casting_problem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deal.II/base/mpi.h>
#include <iomanip>
#include <limits>
#include <memory>
#include <sphcast/coupling/melt_mould_coupling.h>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/sph/heat_physics_module.h>
#include <sphcast/sph/simulation.h>
#include <sstream>

namespace sphcast
{
  namespace
  {
    std::string
    num(const double x)
    {
      std::ostringstream s;
      s << std::setprecision(12) << x;
      return s.str();
    }

    /// A coupled 2D scene (thermal-only SPH melt, FEM mould) read from
    /// @p text and built as `sphcast run` builds it (CastingProblem).
    struct CoupledScene
    {
      explicit CoupledScene(const std::string &name, const std::string &text)
      {
        declare_case_parameters(prm, CaseKind::run);
        prm.parse_input_from_string(text, name);
        // The coupling is serial in MPI: every rank runs the whole case.
        CastingProblemOptions options;
        options.mpi_communicator = MPI_COMM_SELF;
        problem     = std::make_unique<CastingProblem<2>>(prm, name, options);
        simulation  = &problem->simulation();
        heat_module = problem->heat_module();
        mould       = problem->mould();
        coupler     = problem->coupling();
      }

      /// Weighted mean mould temperature over the interface points whose
      /// position satisfies @p select [K].
      double
      mould_surface_temperature(
        const std::function<bool(const std::array<double, 2> &)> &select) const
      {
        const auto  T   = mould->interface_temperatures();
        const auto &w   = mould->interface_weights();
        const auto &x   = mould->interface_points();
        double      sum = 0., area = 0.;
        for (std::size_t q = 0; q < T.size(); ++q)
          if (select(x[q]))
            {
              sum += w[q] * T[q];
              area += w[q];
            }
        return sum / area;
      }

      /// Mean mould temperature over the interface points [K].
      double
      mould_surface_temperature() const
      {
        const auto  T   = mould->interface_temperatures();
        const auto &w   = mould->interface_weights();
        double      sum = 0., area = 0.;
        for (std::size_t q = 0; q < T.size(); ++q)
          {
            sum += w[q] * T[q];
            area += w[q];
          }
        return sum / area;
      }

      /// Interface area [m^2] (per metre of depth).
      double
      interface_area() const
      {
        double area = 0.;
        for (const double w : mould->interface_weights())
          area += w;
        return area;
      }

      dealii::ParameterHandler                   prm;
      std::unique_ptr<CastingProblem<2>>         problem;
      sph::Simulation<2>                        *simulation = nullptr;
      std::shared_ptr<sph::HeatPhysicsModule<2>> heat_module;
      fem::MouldSolver<2>                       *mould   = nullptr;
      coupling::MeltMouldCoupling<2>            *coupler = nullptr;
    };

    /// One side of a contact problem: constant properties.
    struct Body
    {
      double k, rho, c, T_celsius;
      double
      effusivity() const
      {
        return std::sqrt(k * rho * c);
      }
    };

    /// The prm text of the half_spaces() case (same parameters).
    std::string
    half_spaces_text(const std::string &name,
                     const Body        &melt,
                     const Body        &mould_body,
                     const double       htc,
                     const double       dp,
                     const double       melt_height,
                     const double       mould_depth,
                     const unsigned int mould_cells,
                     const unsigned int sub_steps)
    {
      // The cell list needs a period of at least three support radii.
      const double       W = 8 * dp;
      const double       D = mould_depth;
      std::ostringstream t;
      t << "set Dimension = 2\nset Case name = " << name << "\n"
        << "subsection Geometry\n"
        << "  set Particle spacing = " << num(dp) << "\n"
        << "  set Fluid boxes = 0," << num(D) << " : " << num(W) << ","
        << num(D + melt_height) << "\n"
        << "  set Solid boxes = 0," << num(D - 3 * dp) << " : " << num(W) << ","
        << num(D) << "\n"
        << "  set Domain = 0," << num(D - 4 * dp) << " : " << num(W) << ","
        << num(D + melt_height + dp) << "\n"
        << "  set Periodic = x\n"
        << "end\n"
        << "subsection Flow\n  set Enabled = false\nend\n"
        << "subsection Melt\n  set Density = " << num(melt.rho) << "\nend\n"
        << "subsection Heat\n  set Enabled = true\n"
        << "  set Initial melt temperature = " << num(melt.T_celsius) << "\n"
        << "  set Conductivity table = 0:" << num(melt.k) << "\n"
        << "  set Specific heat table = 0:" << num(melt.c) << "\nend\n"
        << "subsection Solidification\n  set Enabled = false\nend\n"
        << "subsection Coupling\n  set Sub-steps = " << sub_steps << "\n"
        << "  set Interfacial heat transfer coefficient = "
        << (std::isinf(htc) ? std::string("inf") : num(htc)) << "\nend\n"
        << "subsection Mould\n  set Enabled = true\n"
        << "  set Cavity boundaries = top\n"
        << "  set Initial temperature = " << num(mould_body.T_celsius) << "\n"
        << "  subsection Mesh\n    set Source = block\n"
        << "    set Block size = " << num(W) << ", " << num(D) << "\n"
        << "    set Block cells = 1, " << mould_cells << "\n  end\n"
        << "  subsection Materials\n    set Assignment = mould: halfspace\n"
        << "  end\n"
        << "  subsection Material 1\n    set Name = halfspace\n"
        << "    set Density = " << num(mould_body.rho) << "\n"
        << "    set Thermal conductivity = " << num(mould_body.k) << "\n"
        << "    set Specific heat = " << num(mould_body.c) << "\n  end\n"
        << "  subsection Linear solver\n    set Tolerance = 1e-13\n  end\n"
        << "end\n";
      return t.str();
    }

    /**
     * Two half-spaces suddenly in contact (DESIGN.md §3): an SPH melt strip
     * (periodic, one lattice wide in x... four particles) on an FEM mould
     * column, thermal only. With perfect contact the interface temperature
     * is (e1 T1 + e2 T2)/(e1 + e2) at once and the flux is
     * e1 e2 (T1 - T2)/((e1 + e2) sqrt(pi t)); with a coefficient h the
     * mould surface follows T2 + e1/(e1+e2) (T1 - T2) (1 - F) and the flux
     * h (T1 - T2) F, F = exp(b^2 t) erfc(b sqrt t), b = h (1/e1 + 1/e2).
     */
    std::vector<VerificationCheck>
    half_spaces(const std::string &name,
                const Body        &melt,
                const Body        &mould_body,
                const double       htc,
                const double       dp,
                const double       melt_height,
                const double       mould_depth,
                const unsigned int mould_cells,
                const unsigned int sub_steps,
                const double       end_time,
                CaseCost          *cost = nullptr)
    {
      CoupledScene scene(name,
                         half_spaces_text(name,
                                          melt,
                                          mould_body,
                                          htc,
                                          dp,
                                          melt_height,
                                          mould_depth,
                                          mould_cells,
                                          sub_steps));

      const double e1 = melt.effusivity(), e2 = mould_body.effusivity();
      const double dT = melt.T_celsius - mould_body.T_celsius;
      const double b  = std::isinf(htc) ? 0. : htc * (1. / e1 + 1. / e2);
      // F(t) = exp(b^2 t) erfc(b sqrt t); 0 for perfect contact.
      auto F = [&](const double time) {
        if (std::isinf(htc))
          return 0.;
        const double x = b * std::sqrt(time);
        // For large x the product underflows/overflows separately; use the
        // asymptotic series there.
        if (x > 20.)
          return 1. / (x * std::sqrt(M_PI)) * (1. - 0.5 / (x * x));
        return std::exp(x * x) * std::erfc(x);
      };
      auto exact_surface = [&](const double time) {
        return mould_body.T_celsius + e1 / (e1 + e2) * dT * (1. - F(time));
      };
      // Mean flux over [t0, t1] [W/m^2].
      auto exact_mean_flux = [&](const double t0, const double t1) {
        if (std::isinf(htc))
          return e1 * e2 * dT / ((e1 + e2) * std::sqrt(M_PI)) * 2. *
                 (std::sqrt(t1) - std::sqrt(t0)) / (t1 - t0);
        // Simpson's rule on a smooth integrand.
        const unsigned n = 64;
        double         s = 0.;
        for (unsigned i = 0; i <= n; ++i)
          {
            const double ti = t0 + (t1 - t0) * i / n;
            const double wi = (i == 0 || i == n) ? 1. : (i % 2 ? 4. : 2.);
            s += wi * htc * dT * F(ti);
          }
        return s / (3. * n);
      };

      const double area = scene.interface_area();
      // The wall particles sample the mould at depths of dp/2 to 5 dp/2, so
      // the flux is only as good as the mould's thermal boundary layer
      // sqrt(alpha t) is resolved by them: compare once it spans 2 dp (and
      // after the first fifth of the run). Before that the SPH flux runs
      // ahead of the exact 1/sqrt(t) (docs/verification.md).
      const double alpha_mould = mould_body.k / (mould_body.rho * mould_body.c);
      const double compare_from =
        std::max(0.2 * end_time, 4. * dp * dp / alpha_mould);
      double worst_flux = 0., worst_flux_time = 0.;
      double flux_value = 0., flux_reference = 0.;
      while (scene.coupler->time() < end_time)
        {
          const double t0 = scene.coupler->time();
          scene.coupler->step();
          const double t1 = scene.coupler->time();
          // The flux is compared once the start-up transient of the
          // discretisation (a few coupling steps) is over.
          if (t0 >= compare_from)
            {
              const double q = scene.coupler->last_interface_heat_rate() / area;
              const double qref = exact_mean_flux(t0, t1);
              const double err  = std::abs(q - qref) / std::abs(qref);
              if (err >= worst_flux)
                {
                  worst_flux      = err;
                  worst_flux_time = t1;
                  flux_value      = q;
                  flux_reference  = qref;
                }
            }
        }
      const double t_end = scene.coupler->time();
      const double Ts    = scene.mould_surface_temperature() - 273.15;
      if (cost)
        {
          cost->n_particles = scene.simulation->particles().n_particles();
          cost->n_sph_steps = scene.simulation->n_steps();
          cost->n_dofs      = scene.mould->n_dofs();
          cost->n_fem_steps = scene.coupler->ledger().n_steps();
        }
      const double Ts_ref = exact_surface(t_end);

      std::vector<VerificationCheck> rows;
      rows.push_back(measured_check(name,
                                    "mould surface temperature [°C] at t = " +
                                      num(std::round(t_end * 1000) / 1000) +
                                      " s (error / (T1 - T2))",
                                    Ts,
                                    Ts_ref,
                                    std::abs(Ts - Ts_ref) / std::abs(dT),
                                    0.01));
      rows.push_back(
        measured_check(name,
                       "interface heat flux [W/m^2], worst step from t = " +
                         num(std::round(compare_from * 1000) / 1000) +
                         " s (at " +
                         num(std::round(worst_flux_time * 1000) / 1000) + " s)",
                       flux_value,
                       flux_reference,
                       worst_flux,
                       0.03));
      rows.push_back(
        measured_check(name,
                       "energy ledger, worst coupling step [-]",
                       scene.coupler->ledger().max_step_relative_error(),
                       0.,
                       scene.coupler->ledger().max_step_relative_error(),
                       1e-10));
      return rows;
    }

    /// Amplitude of the zig-zag in a time series that starts at the
    /// initial value: over every step b whose direction differs from both
    /// its neighbours a and c, the smallest of |a|, |b|, |c| [same unit].
    /// A physical peak, however coarsely sampled, turns once (a, then b
    /// and c the other way) and counts nothing; an overshooting or unstable
    /// staggered coupling turns back and forth.
    double
    oscillation(const std::vector<double> &v)
    {
      double worst = 0.;
      for (std::size_t n = 3; n < v.size(); ++n)
        {
          const double a = v[n - 2] - v[n - 3], b = v[n - 1] - v[n - 2],
                       c = v[n] - v[n - 1];
          if (a * b < 0. && b * c < 0.)
            worst = std::max(worst,
                             std::min({std::abs(a), std::abs(b), std::abs(c)}));
        }
      return worst;
    }

    /// The prm text of a periodic melt slab [0, W] x [D, D + L] at rest on
    /// an FEM block [0, W] x [0, D] whose top is the cavity; thermal only.
    struct SlabOnBlock
    {
      double      dp = 5e-4, width = 4e-3, melt_height = 0.01, depth = 0.01;
      unsigned    cells_x = 1, cells_y = 20, sub_steps = 5;
      double      melt_celsius = 700., mould_celsius = 200.;
      Body        melt{90., 2400., 1100., 700.};
      std::string htc    = "inf";
      std::string scheme = "Explicit";
      /// Extra solid boxes (a lid) and the heat module's thermal wall.
      std::string solid_above;
      std::string wall_type    = "Adiabatic";
      double      wall_celsius = 200.;
      /// Mould materials, boundaries and material boxes (prm text).
      std::string mould_materials;
      std::string mould_boundaries;
      std::string material_boxes;

      std::string
      text(const std::string &name) const
      {
        const double       W = width, D = depth, L = melt_height;
        const double       top = D + L + (solid_above.empty() ? dp : 4 * dp);
        std::ostringstream t;
        t << "set Dimension = 2\nset Case name = " << name << "\n"
          << "subsection Geometry\n"
          << "  set Particle spacing = " << num(dp) << "\n"
          << "  set Fluid boxes = 0," << num(D) << " : " << num(W) << ","
          << num(D + L) << "\n"
          << "  set Solid boxes = 0," << num(D - 3 * dp) << " : " << num(W)
          << "," << num(D) << solid_above << "\n"
          << "  set Domain = 0," << num(D - 4 * dp) << " : " << num(W) << ","
          << num(top) << "\n"
          << "  set Periodic = x\n"
          << "end\n"
          << "subsection Flow\n  set Enabled = false\nend\n"
          << "subsection Melt\n  set Density = " << num(melt.rho) << "\nend\n"
          << "subsection Heat\n  set Enabled = true\n"
          << "  set Initial melt temperature = " << num(melt_celsius) << "\n"
          << "  set Conductivity table = 0:" << num(melt.k) << "\n"
          << "  set Specific heat table = 0:" << num(melt.c) << "\n"
          << "  subsection Thermal wall\n    set Type = " << wall_type << "\n"
          << "    set Temperature = " << num(wall_celsius) << "\n  end\n"
          << "end\n"
          << "subsection Solidification\n  set Enabled = false\nend\n"
          << "subsection Coupling\n  set Sub-steps = " << sub_steps << "\n"
          << "  set Interfacial heat transfer coefficient = " << htc << "\n"
          << "  set Scheme = " << scheme << "\n"
          << "  set Tolerance = 0.001\n  set Max iterations = 50\n"
          << "end\n"
          << "subsection Mould\n  set Enabled = true\n"
          << "  set Cavity boundaries = top\n"
          << "  set Initial temperature = " << num(mould_celsius) << "\n"
          << "  subsection Mesh\n    set Source = block\n"
          << "    set Block size = " << num(W) << ", " << num(D) << "\n"
          << "    set Block cells = " << cells_x << ", " << cells_y << "\n"
          << "    set Material boxes = " << material_boxes << "\n  end\n"
          << mould_materials << mould_boundaries
          << "  subsection Linear solver\n    set Tolerance = 1e-13\n  end\n"
          << "end\n";
        return t.str();
      }
    };

    /// Prm text of one user mould material section.
    std::string
    material_section(const unsigned i, const std::string &name, const Body &b)
    {
      std::ostringstream t;
      t << "  subsection Material " << i << "\n    set Name = " << name
        << "\n    set Density = " << num(b.rho)
        << "\n    set Thermal conductivity = " << num(b.k)
        << "\n    set Specific heat = " << num(b.c) << "\n  end\n";
      return t.str();
    }

    /**
     * Steady composite wall (DESIGN.md §3): an SPH melt slab of thickness
     * L1 between a fixed-temperature lid (SPH wall particles outside the
     * mould, which must stay the heat settings' fixed walls) and an FEM
     * block of thickness L2 held at T2 at its bottom. In steady state the
     * flux is q = (T1 - T2)/(L1/k1 + 1/h + L2/k2) and the mould surface is at
     * T2 + q L2/k2.
     */
    std::vector<VerificationCheck>
    composite_wall(const std::string &name,
                   const Body        &mould_body,
                   const double       htc,
                   const double       dp,
                   const double       melt_height,
                   const double       mould_depth,
                   const unsigned int mould_cells,
                   const unsigned int sub_steps,
                   const double       end_time)
    {
      const double T1 = 700., T2 = 100.;
      SlabOnBlock  c;
      c.dp          = dp;
      c.width       = 8 * dp;
      c.melt_height = melt_height;
      c.depth       = mould_depth;
      c.cells_y     = mould_cells;
      c.sub_steps   = sub_steps;
      // Start between the two ends: the transient is the slab's slowest
      // mode whatever the start, but a start near the answer shortens it.
      c.melt_celsius  = 0.5 * (T1 + T2);
      c.mould_celsius = 0.5 * (T1 + T2);
      c.htc           = std::isinf(htc) ? std::string("inf") : num(htc);
      c.solid_above   = "; 0," + num(mould_depth + melt_height) + " : " +
                      num(c.width) + "," +
                      num(mould_depth + melt_height + 3 * dp);
      c.wall_type       = "FixedTemperature";
      c.wall_celsius    = T1;
      c.mould_materials = "  subsection Materials\n    set Assignment = "
                          "mould: block\n  end\n" +
                          material_section(1, "block", mould_body);
      c.mould_boundaries = "  subsection Boundary 1\n    set Name = bottom\n"
                           "    set Type = temperature\n"
                           "    set Temperature = " +
                           num(T2) + "\n  end\n";
      CoupledScene scene(name, c.text(name));

      const double R1     = melt_height / c.melt.k;
      const double Rh     = std::isinf(htc) ? 0. : 1. / htc;
      const double R2     = mould_depth / mould_body.k;
      const double q_ref  = (T1 - T2) / (R1 + Rh + R2);
      const double Ti_ref = T2 + q_ref * R2;
      const double area   = scene.interface_area();

      std::vector<double> history;
      while (scene.coupler->time() < end_time)
        {
          scene.coupler->step();
          history.push_back(scene.mould_surface_temperature() - 273.15);
        }
      const double Ti = history.back();
      // Steadiness: the change over the last tenth of the run.
      const double drift =
        std::abs(Ti - history[history.size() - 1 - history.size() / 10]);
      const double q = scene.coupler->last_interface_heat_rate() / area;
      // The lid is 3 layers of W/dp particles, all outside the mould.
      const double n_lid = 3. * std::round(c.width / dp);

      std::vector<VerificationCheck> rows;
      rows.push_back(measured_check(
        name,
        "wall particles outside the mould kept as fixed walls [-]",
        static_cast<double>(scene.coupler->n_other_wall_particles()),
        n_lid,
        std::abs(scene.coupler->n_other_wall_particles() - n_lid),
        0.));
      rows.push_back(
        measured_check(name,
                       "steady interface temperature [°C] at t = " +
                         num(std::round(scene.coupler->time() * 100) / 100) +
                         " s (error / (T1 - T2))",
                       Ti,
                       Ti_ref,
                       std::abs(Ti - Ti_ref) / (T1 - T2),
                       0.01));
      rows.push_back(relative_check(
        name, "steady interface heat flux [W/m^2]", q, q_ref, 0.02));
      rows.push_back(measured_check(
        name,
        "steadiness: interface temperature change over the last tenth "
        "of the run / (T1 - T2)",
        drift,
        0.,
        drift / (T1 - T2),
        1e-3));
      rows.push_back(
        measured_check(name,
                       "energy ledger, worst coupling step [-]",
                       scene.coupler->ledger().max_step_relative_error(),
                       0.,
                       scene.coupler->ledger().max_step_relative_error(),
                       1e-10));
      return rows;
    }

    /// Initial temperature of the filling case's mould [°C].
    constexpr double filling_mould_celsius = 200.;

    /// The prm text of the filling case (see filling()).
    std::string
    filling_text(const std::string &name,
                 const double       dp,
                 const unsigned int cells_per_mm,
                 const unsigned int sub_steps)
    {
      // Block 50 x 30 mm, cavity 30 x 20 mm open at the top; the SPH
      // container matches the cavity, its side walls rise 15 mm above the
      // block (those are no mould: adiabatic walls of the heat module). The
      // inlet pours gently from 10 mm above the bottom, so that the melt
      // spreads over the bottom without climbing the side walls.
      const double       T_mould = filling_mould_celsius, T_melt = 700.;
      std::ostringstream t;
      t << "set Dimension = 2\nset Case name = " << name << "\n"
        << "subsection Geometry\n"
        << "  set Particle spacing = " << num(dp) << "\n"
        << "  set Container boxes = 0.01,0.01 : 0.04,0.045\n"
        << "  set Open top = true\n"
        << "  set Domain = 0.005,0.005 : 0.045,0.046\n"
        << "end\n"
        << "subsection Inflow\n  set Inlets = 0.02,0.02 : 0,-1 : 0.002\n"
        << "  set Speed table = 0:0.3\nend\n"
        << "subsection Flow\n  set Enabled = true\nend\n"
        << "subsection Melt\n  set Density = 2400\nend\n"
        << "subsection Heat\n  set Enabled = true\n"
        << "  set Initial melt temperature = " << num(T_melt) << "\n"
        << "  set Conductivity table = 0:90\n"
        << "  set Specific heat table = 0:1100\n"
        << "  subsection Thermal wall\n    set Type = Adiabatic\n  end\n"
        << "end\n"
        << "subsection Solidification\n  set Enabled = false\nend\n"
        << "subsection Coupling\n  set Sub-steps = " << sub_steps << "\n"
        << "  set Interfacial heat transfer coefficient = 5000\nend\n"
        << "subsection Mould\n  set Enabled = true\n"
        << "  set Cavity boundaries = cavity\n"
        << "  set Initial temperature = " << num(T_mould) << "\n"
        << "  subsection Mesh\n    set Source = block\n"
        << "    set Block size = 0.05, 0.03\n"
        << "    set Block cells = " << 50 * cells_per_mm << ", "
        << 30 * cells_per_mm << "\n"
        << "    set Cavity = 0.01, 0.01, 0.04, 0.03\n  end\n"
        << "  subsection Materials\n    set Assignment = mould: h13_steel\n  end\n"
        // The ledger checks the FEM to its solver tolerances: the library
        // H13's c_p(T) needs the Picard loop converged well below the
        // default 1e-6 K, or the stored energy lags the deposited heat by
        // ~1e-6 relative.
        << "  subsection Time integration\n    set Nonlinear tolerance = 1e-10\n"
        << "  end\n"
        << "  subsection Linear solver\n    set Tolerance = 1e-13\n  end\n"
        << "end\n";
      return t.str();
    }

    /// Where the filling case's mould got heat (filling()).
    struct Wetting
    {
      /// The largest heat into an interface point the melt never came
      /// within @p reach of [J/m], and how many such points there are.
      double   dry_heat;
      unsigned n_dry;
      /// The heat-weighted surface temperature rise under the melt [K].
      double wet_rise;
      /// The largest surface temperature change 5 mm from every heated
      /// point [K], and how many such points there are.
      double   far_change;
      unsigned n_far;
    };

    /// The Wetting of @p scene after the filling run: @p closest is each
    /// interface point's closest approach of melt [m], @p reach the distance
    /// beyond which melt cannot heat a point [m], @p T_mould the mould's
    /// initial temperature [°C].
    Wetting
    wetting(const CoupledScene        &scene,
            const std::vector<double> &closest,
            const double               reach,
            const double               T_mould)
    {
      const auto &points   = scene.mould->interface_points();
      const auto &heat     = scene.coupler->interface_heat_by_point();
      const auto  T        = scene.mould->interface_temperatures();
      double      dry_heat = 0., wet_rise = 0., wet_weight = 0.;
      unsigned    n_dry = 0, n_far = 0;
      for (std::size_t q = 0; q < points.size(); ++q)
        if (closest[q] > reach)
          {
            ++n_dry;
            dry_heat = std::max(dry_heat, std::abs(heat[q]));
          }
        else if (heat[q] > 0.)
          {
            wet_rise += heat[q] * (T[q] - 273.15 - T_mould);
            wet_weight += heat[q];
          }
      // Far: 5 mm (about 7 sqrt(alpha t) of H13 at 0.06 s) from every
      // point that got heat.
      double far_change = 0.;
      for (std::size_t q = 0; q < points.size(); ++q)
        {
          double d_min = std::numeric_limits<double>::infinity();
          for (std::size_t r = 0; r < points.size(); ++r)
            if (heat[r] != 0.)
              d_min = std::min(d_min,
                               std::hypot(points[q][0] - points[r][0],
                                          points[q][1] - points[r][1]));
          if (d_min > 5e-3)
            {
              ++n_far;
              far_change =
                std::max(far_change, std::abs(T[q] - 273.15 - T_mould));
            }
        }
      return {dry_heat,
              n_dry,
              wet_weight > 0. ? wet_rise / wet_weight : 0.,
              far_change,
              n_far};
    }

    /**
     * Filling an empty cavity: an inlet pours A356 into an open-top box
     * cavity of a generated H13 block; flow, heat and coupling together.
     * The ledger must close every coupling step; the interface points the
     * melt never came near must get no heat at all (wetting), and the mould
     * surface far from every heated point must stay at its initial
     * temperature.
     */
    std::vector<VerificationCheck>
    filling(const std::string &name,
            const double       dp,
            const unsigned int cells_per_mm,
            const unsigned int sub_steps,
            const double       end_time)
    {
      const double T_mould = filling_mould_celsius;
      CoupledScene scene(name, filling_text(name, dp, cells_per_mm, sub_steps));

      const auto  &points = scene.mould->interface_points();
      const double h      = scene.simulation->smoothing_length();
      // A wall particle deposits into its nearest interface point and sits
      // at most ~2.5 dp behind the surface; it takes heat only from melt
      // within 2h. So melt farther than 2h + 3 dp plus the point spacing
      // from a point can never heat it.
      const double        spacing = 1e-3 / cells_per_mm;
      const double        reach   = 2 * h + 3 * dp + spacing;
      std::vector<double> closest(points.size(),
                                  std::numeric_limits<double>::infinity());
      // Per step: the interface closure where the step exchanges enough
      // for double precision to resolve 1e-10 of it, and everywhere against
      // the resolution of the states (sum m H of the melt, the mould's
      // stored energy): H ~ 1e6 J/kg and T ~ 500 K are doubles, so each
      // sub-step rounds a particle's m H at ~1e-16 of itself.
      const coupling::EnergyLedger &ledger = scene.coupler->ledger();
      double   worst_resolved = 0., worst_closure_floor = 0., worst_mould = 0.;
      unsigned n_resolved = 0;
      while (scene.coupler->time() < end_time)
        {
          const double t_before = scene.coupler->time();
          scene.coupler->step();
          const double Q = scene.coupler->last_interface_heat_rate() *
                           (scene.coupler->time() - t_before);
          const double melt_content =
            std::abs(scene.heat_module->solver().ledger().content);
          const double mould_content = std::abs(scene.mould->stored_energy());
          if (std::abs(Q) >= 1e-6 * melt_content)
            {
              ++n_resolved;
              worst_resolved =
                std::max(worst_resolved,
                         ledger.last_step_interface_mismatch() / std::abs(Q));
            }
          worst_closure_floor =
            std::max(worst_closure_floor,
                     ledger.last_step_interface_mismatch() / melt_content);
          worst_mould =
            std::max(worst_mould,
                     ledger.last_step_absolute_error() / mould_content);
          const auto &p = scene.simulation->particles();
          for (std::size_t q = 0; q < points.size(); ++q)
            for (std::size_t i = 0; i < p.n_particles(); ++i)
              if (p.kind[i] != sph::ParticleKind::wall)
                {
                  const double dx = p.position[i][0] - points[q][0];
                  const double dy = p.position[i][1] - points[q][1];
                  closest[q] =
                    std::min(closest[q], std::sqrt(dx * dx + dy * dy));
                }
        }
      const auto [dry_heat, n_dry, wet_rise, far_change, n_far] =
        wetting(scene, closest, reach, T_mould);

      std::vector<VerificationCheck> rows;
      rows.push_back(measured_check(
        name,
        "melt loss = heat deposited, worst of the " + num(n_resolved) +
          " coupling steps exchanging >= 1e-6 of the melt's enthalpy [-]",
        worst_resolved,
        0.,
        n_resolved > 0 ? worst_resolved : 1.,
        1e-10));
      rows.push_back(
        measured_check(name,
                       "melt loss = heat deposited, every one of " +
                         num(ledger.n_steps()) +
                         " steps: |loss - deposited| / melt enthalpy [-]",
                       worst_closure_floor,
                       0.,
                       worst_closure_floor,
                       1e-14));
      rows.push_back(measured_check(
        name,
        "energy ledger with the mould's stored energy, every step: "
        "|melt + mould + outer| / mould content [-]",
        worst_mould,
        0.,
        worst_mould,
        1e-13));
      rows.push_back(measured_check(name,
                                    "energy ledger, whole run [-]",
                                    ledger.run_relative_error(),
                                    0.,
                                    ledger.run_relative_error(),
                                    1e-10));
      rows.push_back(measured_check(
        name,
        "heat into the " + num(n_dry) + " of " + num(points.size()) +
          " interface points the melt never reached [J/m] (must be 0)",
        dry_heat,
        0.,
        n_dry > 0 ? dry_heat : 1.,
        0.));
      rows.push_back(measured_check(name,
                                    "mould surface temperature change at the " +
                                      num(n_far) +
                                      " points 5 mm from any heated one [K]",
                                    far_change,
                                    0.,
                                    n_far > 0 ? far_change : 1.,
                                    0.01));
      // Wetted points heat up by the contact temperature's share: with h =
      // 5000 the surface rises by tens of K in 0.1 s; 10 K shows the heat
      // went where the melt is.
      rows.push_back(measured_check(
        name,
        "heat-weighted surface temperature rise under the melt [K] "
        "(must exceed 10)",
        wet_rise,
        10.,
        wet_rise > 10. ? 0. : 1.,
        0.));
      return rows;
    }

    /// Result of one run of the chill scene.
    struct ChillRun
    {
      double              osc_copper = 0., osc_sand = 0.;
      double              T_copper = 0., T_sand = 0.;
      double              ledger      = 0.;
      unsigned int        unconverged = 0, max_iterations = 0, steps = 0;
      double              mean_iterations = 0.;
      double              wall_s          = 0.;
      std::vector<double> T_copper_history, T_sand_history;
    };

    /**
     * A356 melt at rest on a mould whose top is a copper chill (k = 390,
     * left half) beside silica sand (k = 0.6, right half), through
     * h = 1e5 W/(m^2 K): run to @p end_time with K = @p sub_steps and the
     * coupling @p scheme, return the oscillation of the mean mould surface
     * temperature over each part.
     */
    ChillRun
    chill_run(const std::string &name,
              const std::string &scheme,
              const double       dp,
              const unsigned int cells_y,
              const unsigned int sub_steps,
              const double       end_time)
    {
      const auto  t0 = std::chrono::steady_clock::now();
      SlabOnBlock c;
      c.dp             = dp;
      c.width          = 16 * dp;
      c.melt_height    = 0.02;
      c.depth          = 0.01;
      c.cells_x        = 16;
      c.cells_y        = cells_y;
      c.sub_steps      = sub_steps;
      c.htc            = "1e5";
      c.scheme         = scheme;
      c.mould_celsius  = 20.;
      c.material_boxes = "chill: 0, 0, " + num(8 * dp) + ", 0.01";
      c.mould_materials =
        "  subsection Materials\n    set Assignment = mould: sand_0.6, "
        "chill: copper_chill\n  end\n" +
        material_section(1, "sand_0.6", Body{0.6, 1600., 900., 20.}) +
        material_section(2, "copper_chill", Body{390., 8900., 385., 20.});
      CoupledScene scene(name, c.text(name));
      const double half        = 8 * dp;
      auto         copper_side = [&](const std::array<double, 2> &x) {
        return x[0] < half;
      };
      auto sand_side = [&](const std::array<double, 2> &x) {
        return x[0] > half;
      };
      // The histories start at the initial state, so that an overshoot on
      // the first step counts as a turn.
      std::vector<double> Tc{scene.mould_surface_temperature(copper_side)};
      std::vector<double> Ts{scene.mould_surface_temperature(sand_side)};
      ChillRun            r;
      unsigned long       iterations = 0;
      while (scene.coupler->time() < end_time)
        {
          scene.coupler->step();
          Tc.push_back(scene.mould_surface_temperature(copper_side));
          Ts.push_back(scene.mould_surface_temperature(sand_side));
          iterations += scene.coupler->last_iterations();
          r.max_iterations =
            std::max(r.max_iterations, scene.coupler->last_iterations());
          if (!std::isfinite(Tc.back()) || !std::isfinite(Ts.back()) ||
              std::abs(Ts.back()) > 1e5)
            break;
        }
      r.T_copper_history = Tc;
      r.T_sand_history   = Ts;
      r.steps            = Tc.size() - 1;
      r.osc_copper       = oscillation(Tc);
      r.osc_sand         = oscillation(Ts);
      r.T_copper         = Tc.back() - 273.15;
      r.T_sand           = Ts.back() - 273.15;
      r.ledger           = scene.coupler->ledger().max_step_relative_error();
      r.unconverged      = scene.coupler->n_unconverged_steps();
      r.mean_iterations  = static_cast<double>(iterations) / r.steps;
      r.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
      return r;
    }

    /**
     * The hard interface (issue 6): copper chill beside sand under the melt
     * through h = 1e5 W/(m^2 K). Explicit coupling at K_ok sub-steps (a
     * coupling step below the measured limit), explicit at K_big (beyond
     * it: the chill's surface temperature overshoots and zig-zags), and the
     * implicit scheme at K_big, which must be free of that zig-zag and
     * agree with the explicit run at K_ok. tau_h = 1/b^2, b = h (1/e_melt +
     * 1/e_copper), is the analytic time scale of the copper interface.
     */
    std::vector<VerificationCheck>
    chill_case(const std::string &name,
               const double       dp,
               const unsigned int cells_y,
               const unsigned int K_ok,
               const unsigned int K_big,
               const double       end_time)
    {
      const Body   melt{90., 2400., 1100., 700.};
      const Body   copper{390., 8900., 385., 20.};
      const double b =
        1e5 * (1. / melt.effusivity() + 1. / copper.effusivity());
      const double tau_h = 1. / (b * b);
      // The SPH step of this scene: 0.1 h^2/alpha of the melt.
      const double   h  = 1.3 * dp;
      const double   dt = 0.1 * h * h * melt.rho * melt.c / melt.k;
      const ChillRun ok =
        chill_run(name, "Explicit", dp, cells_y, K_ok, end_time);
      const ChillRun big =
        chill_run(name, "Explicit", dp, cells_y, K_big, end_time);
      const ChillRun imp =
        chill_run(name, "Implicit", dp, cells_y, K_big, end_time);
      auto dt_text = [&](const unsigned K) {
        return "K = " + num(K) +
               ", Dt = " + num(std::round(K * dt / tau_h * 10) / 10) + " tau_h";
      };
      const double dT = 700. - 20.;

      std::vector<VerificationCheck> rows;
      rows.push_back(
        measured_check(name,
                       "explicit, " + dt_text(K_ok) +
                         ": zig-zag of the chill's surface temperature [K]",
                       ok.osc_copper,
                       0.,
                       ok.osc_copper,
                       1.));
      rows.push_back(
        measured_check(name,
                       "explicit, " + dt_text(K_ok) +
                         ": zig-zag of the sand's surface temperature [K]",
                       ok.osc_sand,
                       0.,
                       ok.osc_sand,
                       1.));
      // The case must be stiff for the next rows to mean anything.
      rows.push_back(
        measured_check(name,
                       "explicit, " + dt_text(K_big) +
                         ": the chill's surface zig-zags (must exceed 1 K)",
                       big.osc_copper,
                       1.,
                       big.osc_copper > 1. ? 0. : 1.,
                       0.));
      rows.push_back(
        measured_check(name,
                       "implicit, " + dt_text(K_big) +
                         ": zig-zag of the chill's surface temperature [K]",
                       imp.osc_copper,
                       0.,
                       imp.osc_copper,
                       1.));
      rows.push_back(
        measured_check(name,
                       "implicit, " + dt_text(K_big) +
                         ": zig-zag of the sand's surface temperature [K]",
                       imp.osc_sand,
                       0.,
                       imp.osc_sand,
                       1.));
      rows.push_back(
        measured_check(name,
                       "implicit: coupling steps not converged to 1e-3 K in 50 "
                       "iterations (mean " +
                         num(std::round(imp.mean_iterations * 10) / 10) +
                         ", max " + num(imp.max_iterations) + ")",
                       imp.unconverged,
                       0.,
                       imp.unconverged,
                       0.));
      rows.push_back(
        measured_check(name,
                       "implicit at K = " + num(K_big) +
                         " against explicit at K = " + num(K_ok) +
                         ": chill surface at t = " + num(end_time) +
                         " s [°C] (error / (T1 - T2))",
                       imp.T_copper,
                       ok.T_copper,
                       std::abs(imp.T_copper - ok.T_copper) / dT,
                       0.01));
      rows.push_back(measured_check(name,
                                    "implicit at K = " + num(K_big) +
                                      " against explicit at K = " + num(K_ok) +
                                      ": sand surface at t = " + num(end_time) +
                                      " s [°C] (error / (T1 - T2))",
                                    imp.T_sand,
                                    ok.T_sand,
                                    std::abs(imp.T_sand - ok.T_sand) / dT,
                                    0.01));
      rows.push_back(measured_check(name,
                                    "implicit: energy ledger, worst coupling "
                                    "step [-]",
                                    imp.ledger,
                                    0.,
                                    imp.ledger,
                                    1e-10));
      return rows;
    }

    const Body a356_liquid{90., 2400., 1100., 700.};
    const Body h13_die{27., 7800., 460., 200.};
    // DESIGN.md §4 sand at 20 °C, held constant for the analytic solution.
    const Body silica_sand{0.645, 1600., 905., 20.};

    /**
     * The half_spaces() case @p name: A356 melt @p melt_height [m] on
     * @p mould_body @p mould_depth [m] deep through @p htc [W/(m^2 K)], to
     * @p end_time [s]; quick: dp = 0.5 mm, @p quick_cells mould cells and
     * 5 sub-steps, else dp = 0.25 mm, twice the cells and 10 sub-steps.
     */
    VerificationCase
    half_spaces_case(const std::string &name,
                     const std::string &description,
                     const Body        &mould_body,
                     const double       htc,
                     const double       melt_height,
                     const double       mould_depth,
                     const unsigned int quick_cells,
                     const double       end_time)
    {
      return {name, description, [=](const bool quick) {
                return half_spaces(name,
                                   a356_liquid,
                                   mould_body,
                                   htc,
                                   quick ? 5e-4 : 2.5e-4,
                                   melt_height,
                                   mould_depth,
                                   quick ? quick_cells : 2 * quick_cells,
                                   quick ? 5 : 10,
                                   end_time);
              }};
    }
  } // namespace

  std::vector<VerificationCheck>
  coupled_half_spaces_a356_h13(const double       dp,
                               const unsigned int mould_cells,
                               const unsigned int sub_steps,
                               CaseCost          *cost)
  {
    return half_spaces("coupled_half_spaces_a356_h13",
                       a356_liquid,
                       h13_die,
                       std::numeric_limits<double>::infinity(),
                       dp,
                       0.03,
                       0.02,
                       mould_cells,
                       sub_steps,
                       1.0,
                       cost);
  }

  std::vector<VerificationCase>
  verification_cases()
  {
    std::vector<VerificationCase> cases;
    constexpr double perfect_contact = std::numeric_limits<double>::infinity();
    cases.push_back(half_spaces_case(
      "coupled_half_spaces_a356_h13",
      "SPH A356 melt on an FEM H13 die, perfect contact (DESIGN.md §3)",
      h13_die,
      perfect_contact,
      0.03,
      0.02,
      160,
      1.0));
    cases.push_back(half_spaces_case(
      "coupled_half_spaces_a356_sand",
      "SPH A356 melt on an FEM silica sand mould, perfect contact",
      silica_sand,
      perfect_contact,
      0.06,
      0.01,
      200,
      5.0));
    cases.push_back(half_spaces_case(
      "coupled_half_spaces_a356_h13_htc5000",
      "SPH A356 melt on an FEM H13 die through h = 5000 W/(m^2 K)",
      h13_die,
      5000.,
      0.03,
      0.02,
      160,
      1.0));
    cases.push_back(
      {"coupled_composite_wall_a356_h13",
       "Steady composite wall: SPH A356 slab under a fixed-temperature lid "
       "on an FEM H13 block held at its bottom (series resistances)",
       [](const bool quick) {
         return composite_wall("coupled_composite_wall_a356_h13",
                               h13_die,
                               std::numeric_limits<double>::infinity(),
                               quick ? 1e-3 : 5e-4,
                               0.01,
                               0.004,
                               quick ? 20 : 40,
                               quick ? 5 : 10,
                               quick ? 20. : 20.);
       }});
    cases.push_back(
      {"coupled_filling_a356_h13",
       "An inlet fills an empty H13 cavity with A356 (flow, heat, "
       "coupling): ledger every step, no heat where the melt is not",
       [](const bool quick) {
         return filling("coupled_filling_a356_h13",
                        quick ? 1e-3 : 5e-4,
                        quick ? 1 : 2,
                        10,
                        0.06);
       }});
    cases.push_back(
      {"coupled_chill_sand_htc1e5",
       "Copper chill beside sand under A356 through h = 1e5 W/(m^2 K): "
       "explicit limit and the implicit scheme",
       [](const bool quick) {
         return chill_case("coupled_chill_sand_htc1e5",
                           quick ? 5e-4 : 2.5e-4,
                           quick ? 50 : 100,
                           quick ? 20 : 40,
                           quick ? 50 : 200,
                           quick ? 2. : 1.);
       }});
    return cases;
  }
} // namespace sphcast
