#ifndef sphcast_apps_verification_scene_h
#define sphcast_apps_verification_scene_h

// The scenes the coupled verification cases of `sphcast verify` share: a
// CastingProblem read from prm text, constant-property bodies and the
// slab-on-block case text. Used by verification_cases.cc and
// verification_coupled_cases.cc only.
#include "case_input.h"
#include "casting_problem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <sphcast/common/units.h>
#include <sphcast/common/verification.h>
#include <sstream>
#include <string>
#include <vector>

namespace sphcast
{
  namespace verification
  {
    /// @p x with 12 significant digits, for prm text.
    inline std::string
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
      /// Read the case @p name from @p text and build it (the mould on
      /// MPI_COMM_SELF).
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

    /// The hottest cavity-wall temperature [°C] after each coupling step.
    struct WallHistory
    {
      std::vector<double> time, temperature;
    };

    /// Record the hottest interface temperature of @p scene after a
    /// coupling step into @p h.
    inline void
    record_wall(const CoupledScene &scene, WallHistory &h)
    {
      double T = -std::numeric_limits<double>::infinity();
      for (const double Ti : scene.mould->interface_temperatures())
        T = std::max(T, Ti);
      h.time.push_back(scene.coupler->time());
      h.temperature.push_back(kelvin_to_celsius(T));
    }

    /// @p h at time @p t, linear between its records (constant before the
    /// first).
    inline double
    wall_at(const WallHistory &h, const double t)
    {
      const auto it = std::lower_bound(h.time.begin(), h.time.end(), t);
      if (it == h.time.begin())
        return h.temperature.front();
      if (it == h.time.end())
        return h.temperature.back();
      const std::size_t k = it - h.time.begin();
      const double      w = (t - h.time[k - 1]) / (h.time[k] - h.time[k - 1]);
      return (1. - w) * h.temperature[k - 1] + w * h.temperature[k];
    }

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

    /// The prm text of a periodic melt slab [0, W] x [D, D + L] at rest on
    /// an FEM block [0, W] x [0, D] whose top is the cavity; thermal only.
    struct SlabOnBlock
    {
      double dp = 5e-4, width = 4e-3, melt_height = 0.01, depth = 0.01;
      /// SPH steps per coupling step (0: the default, chosen by the
      /// coupling).
      unsigned    cells_x = 1, cells_y = 20, sub_steps = 5;
      double      melt_celsius = 700., mould_celsius = 200.;
      Body        melt{90., 2400., 1100., 700.};
      std::string htc = "inf";
      /// Coupling/Scheme; empty: the default.
      std::string scheme = "Explicit";
      /// Extra solid boxes (a lid) and the heat module's thermal wall.
      std::string solid_above;
      std::string wall_type    = "Adiabatic";
      double      wall_celsius = 200.;
      /// Heat/Integration at rest; empty: the default.
      std::string integration;
      /// Mould materials, boundaries and material boxes (prm text).
      std::string mould_materials;
      std::string mould_boundaries;
      std::string material_boxes;

      /// The prm text of the case @p name.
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
          << (integration.empty() ?
                std::string() :
                "  set Integration at rest = " + integration + "\n")
          << "end\n"
          << "subsection Solidification\n  set Enabled = false\nend\n"
          << "subsection Coupling\n";
        // 0 and empty: K and the scheme as the defaults choose them.
        if (sub_steps > 0)
          t << "  set Sub-steps = " << sub_steps << "\n";
        if (!scheme.empty())
          t << "  set Scheme = " << scheme << "\n";
        t << "  set Interfacial heat transfer coefficient = " << htc << "\n"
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
    inline std::string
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
     * Filling an empty cavity at spacing @p dp [m] with @p cells_per_mm
     * mould cells per mm and @p sub_steps SPH steps per coupling step, to
     * @p end_time [s] (verification_coupled_cases.cc).
     */
    std::vector<VerificationCheck>
    filling(const std::string &name,
            double             dp,
            unsigned int       cells_per_mm,
            unsigned int       sub_steps,
            double             end_time);

    /**
     * The copper chill beside sand under A356 through h = 1e5 W/(m^2 K),
     * explicit at @p K_ok and @p K_big sub-steps and implicit at @p K_big
     * (verification_coupled_cases.cc).
     */
    std::vector<VerificationCheck>
    chill_case(const std::string &name,
               double             dp,
               unsigned int       cells_y,
               unsigned int       K_ok,
               unsigned int       K_big,
               double             end_time);
  } // namespace verification
} // namespace sphcast

#endif
