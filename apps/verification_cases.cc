// The verification cases of `sphcast verify`. Each builds its scene from
// input text through the same parameter readers as `sphcast run`, runs it,
// and compares with an analytic solution (DESIGN.md §3). The ctest suite
// (tests/app/verification_tests.cc) asserts the same rows.
#include "verification_cases.h"

#include "case_input.h"
#include "coupling_parameters.h"
#include "heat_parameters.h"
#include "sph_parameters.h"

#include <sphcast/coupling/melt_mould_coupling.h>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/sph/heat_physics_module.h>
#include <sphcast/sph/simulation.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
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
    /// @p text by the readers of `sphcast run`.
    struct CoupledScene
    {
      explicit CoupledScene(const std::string &name, const std::string &text)
      {
        declare_case_parameters(prm, CaseKind::run);
        prm.parse_input_from_string(text, name);
        sph::SceneSettings scene = parse_sph_parameters(prm, name);
        scene.dimension          = 2;
        const sph::HeatSettings heat = parse_heat_parameters(prm, name);
        scene.heat_enabled           = true;
        scene.solidification_enabled = heat.solidification.enabled;
        const coupling::CouplingSettings cs =
          parse_coupling_parameters(prm, name);
        const fem::MouldSettings ms =
          fem::parse_mould_parameters(prm, name, false);

        simulation = std::make_unique<sph::Simulation<2>>(scene);
        heat_module = std::make_shared<sph::HeatPhysicsModule<2>>(heat);
        // The solver exists once the module is added; the coupling is then
        // the only path between melt and mould.
        simulation->add_module(heat_module);
        heat_module->solver().set_wall_type(cs.mould_material,
                                            sph::ThermalWallType::adiabatic,
                                            0.);
        // The coupling is serial in MPI: every rank runs the whole case.
        mould = std::make_unique<fem::MouldSolver<2>>(ms, MPI_COMM_SELF);
        coupler = std::make_unique<coupling::MeltMouldCoupling<2>>(
          *simulation, heat_module, *mould, cs);
      }

      /// Mean mould temperature over the interface points [K].
      double
      mould_surface_temperature() const
      {
        const auto T = mould->interface_temperatures();
        const auto &w = mould->interface_weights();
        double     sum = 0., area = 0.;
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

      dealii::ParameterHandler                        prm;
      std::unique_ptr<sph::Simulation<2>>             simulation;
      std::shared_ptr<sph::HeatPhysicsModule<2>>      heat_module;
      std::unique_ptr<fem::MouldSolver<2>>            mould;
      std::unique_ptr<coupling::MeltMouldCoupling<2>> coupler;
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
                const double       end_time)
    {
      // The cell list needs a period of at least three support radii.
      const double W = 8 * dp;
      const double D = mould_depth;
      std::ostringstream t;
      t << "set Dimension = 2\nset Case name = " << name << "\n"
        << "subsection Geometry\n"
        << "  set Particle spacing = " << num(dp) << "\n"
        << "  set Fluid boxes = 0," << num(D) << " : " << num(W) << ","
        << num(D + melt_height) << "\n"
        << "  set Solid boxes = 0," << num(D - 3 * dp) << " : " << num(W)
        << "," << num(D) << "\n"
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
      CoupledScene scene(name, t.str());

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
      const double alpha_mould =
        mould_body.k / (mould_body.rho * mould_body.c);
      const double compare_from =
        std::max(0.2 * end_time, 4. * dp * dp / alpha_mould);
      double       worst_flux = 0., worst_flux_time = 0.;
      double       flux_value = 0., flux_reference = 0.;
      while (scene.coupler->time() < end_time)
        {
          const double t0 = scene.coupler->time();
          scene.coupler->step();
          const double t1 = scene.coupler->time();
          // The flux is compared once the start-up transient of the
          // discretisation (a few coupling steps) is over.
          if (t0 >= compare_from)
            {
              const double q    = scene.coupler->last_interface_heat_rate() / area;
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
      const double t_end  = scene.coupler->time();
      const double Ts     = scene.mould_surface_temperature() - 273.15;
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
      rows.push_back(measured_check(
        name,
        "interface heat flux [W/m^2], worst step from t = " +
          num(std::round(compare_from * 1000) / 1000) + " s (at " +
          num(std::round(worst_flux_time * 1000) / 1000) + " s)",
        flux_value,
        flux_reference,
        worst_flux,
        0.03));
      rows.push_back(measured_check(name,
                                    "energy ledger, worst coupling step [-]",
                                    scene.coupler->ledger().max_step_relative_error(),
                                    0.,
                                    scene.coupler->ledger().max_step_relative_error(),
                                    1e-10));
      return rows;
    }

    const Body a356_liquid{90., 2400., 1100., 700.};
    const Body h13_die{27., 7800., 460., 200.};
    // DESIGN.md §4 sand at 20 °C, held constant for the analytic solution.
    const Body silica_sand{0.645, 1600., 905., 20.};
  } // namespace

  std::vector<VerificationCase>
  verification_cases()
  {
    std::vector<VerificationCase> cases;
    cases.push_back(
      {"coupled_half_spaces_a356_h13",
       "SPH A356 melt on an FEM H13 die, perfect contact (DESIGN.md §3)",
       [](const bool quick) {
         return half_spaces("coupled_half_spaces_a356_h13",
                            a356_liquid,
                            h13_die,
                            std::numeric_limits<double>::infinity(),
                            quick ? 5e-4 : 2.5e-4,
                            0.03,
                            0.02,
                            quick ? 160 : 320,
                            quick ? 5 : 10,
                            1.0);
       }});
    cases.push_back(
      {"coupled_half_spaces_a356_sand",
       "SPH A356 melt on an FEM silica sand mould, perfect contact",
       [](const bool quick) {
         return half_spaces("coupled_half_spaces_a356_sand",
                            a356_liquid,
                            silica_sand,
                            std::numeric_limits<double>::infinity(),
                            quick ? 5e-4 : 2.5e-4,
                            0.06,
                            0.01,
                            quick ? 200 : 400,
                            quick ? 5 : 10,
                            5.0);
       }});
    cases.push_back(
      {"coupled_half_spaces_a356_h13_htc5000",
       "SPH A356 melt on an FEM H13 die through h = 5000 W/(m^2 K)",
       [](const bool quick) {
         return half_spaces("coupled_half_spaces_a356_h13_htc5000",
                            a356_liquid,
                            h13_die,
                            5000.,
                            quick ? 5e-4 : 2.5e-4,
                            0.03,
                            0.02,
                            quick ? 160 : 320,
                            quick ? 5 : 10,
                            1.0);
       }});
    return cases;
  }
} // namespace sphcast
