/**
 * @file
 * Inflow and outflow: inlet buffers (layers of particles that move at the
 * inlet's speed and turn into fluid when they cross the inlet plane, with
 * new layers emitted behind them) and outlets (boxes that remove fluid and
 * book its mass as removed).
 */
#include "simulation_implementation.h"

#include <sphcast/common/input_error.h>
#include <sphcast/sph/time_table.h>

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    std::vector<std::array<double, 2>>
    inlet_cross_section(const double radius, const double dp)
    {
      std::vector<std::array<double, 2>> sites;
      const int m = static_cast<int>(std::round(2. * radius / dp));
      for (int a = 0; a < m; ++a)
        {
          const double u = (a + 0.5) * dp - 0.5 * m * dp;
          if constexpr (dim == 2)
            sites.push_back({u, 0.});
          else
            for (int b = 0; b < m; ++b)
              {
                const double v = (b + 0.5) * dp - 0.5 * m * dp;
                if (u * u + v * v < radius * radius)
                  sites.push_back({u, v});
              }
        }
      return sites;
    }

    template std::vector<std::array<double, 2>>
    inlet_cross_section<2>(double, double);
    template std::vector<std::array<double, 2>>
    inlet_cross_section<3>(double, double);

    // Inlet cross-sections: the lattice across each inlet, dp apart, within
    // its radius (3D) or its width (2D).
    template <int dim>
    void
    Simulation<dim>::Implementation::build_inlets(const std::string &file)
    {
      for (const auto &in : s.inlets)
        {
          InletState st;
          st.centre   = to_vec<dim>(in.centre);
          st.n        = unit<dim>(to_vec<dim>(in.direction));
          st.material = in.material;
          if (!(in.radius > 0.) || !(norm(to_vec<dim>(in.direction)) > 0.))
            throw InputError(file,
                             "Inflow/Inlets",
                             "inlet radius and direction must be non-zero",
                             "radius > 0");
          const auto t = tangents<dim>(st.n);
          if (static_cast<int>(std::round(2. * in.radius / dp)) < 1)
            throw InputError(file,
                             "Inflow/Inlets",
                             "inlet narrower than one particle spacing",
                             "radius >= dp/2");
          for (const auto &uv : inlet_cross_section<dim>(in.radius, dp))
            if constexpr (dim == 2)
              st.cross_section.push_back(uv[0] * t[0]);
            else
              st.cross_section.push_back(uv[0] * t[0] + uv[1] * t[1]);
          st.area = st.cross_section.size() * std::pow(dp, dim - 1);
          inlets.push_back(st);
        }
    }

    template <int dim>
    bool
    Simulation<dim>::Implementation::in_inlet_buffer(const Vec<dim> &x) const
    {
      for (std::size_t k = 0; k < inlets.size(); ++k)
        {
          const Vec<dim> r  = x - inlets[k].centre;
          const double   sn = dot(r, inlets[k].n);
          const double   rr = norm(r - sn * inlets[k].n);
          // The buffer's outermost sites lie dp/2 inside the inlet's
          // edge and the first wall column dp/2 outside it; a quarter
          // spacing keeps that column (a gap there lets melt escape
          // beside the buffer) and still clears sites off the lattice.
          if (sn > -(n_layers + 1.) * dp && sn < 0.5 * dp &&
              rr < s.inlets[k].radius + 0.25 * dp)
            return true;
        }
      return false;
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::add_initial_inlet_layers()
    {
      if (!inlets.empty())
        inlet_of.assign(p.n_particles(), 0);
      for (std::size_t k = 0; k < inlets.size(); ++k)
        {
          for (unsigned l = 0; l < n_layers; ++l)
            add_inlet_layer(k, -(l + 0.5) * dp);
          // s_last follows the rearmost layer, from which the next one is
          // spaced. (It started at the front layer, -dp/2, which made the
          // first step emit n_layers - 1 layers on top of existing ones:
          // coincident pairs feel no force from each other, travelled as
          // double-mass particles and were driven into the floor, the
          // 'leaks' of FlowScene.InflowOutflowMassLedger.)
          inlets[k].s_last = -(n_layers - 0.5) * dp;
        }
    }

    template <int dim>
    double
    Simulation<dim>::Implementation::inlet_speed(const std::size_t k,
                                                 const double      t) const
    {
      if (s.inlets[k].flow_rate > 0.)
        return s.inlets[k].flow_rate / inlets[k].area;
      return table_value(s.inlets[k].speed_table, t);
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::add_inlet_layer(const std::size_t k,
                                                     const double      s_layer)
    {
      const InletState &st         = inlets[k];
      const double      rho0       = eos[st.material].reference_density();
      const Vec<dim>    v          = inlet_speed(k, time) * st.n;
      p.viscosity_of_new_particles = mu[st.material];
      for (const auto &c : st.cross_section)
        {
          p.add(st.centre + c + s_layer * st.n,
                v,
                rho0,
                rho0 * V0,
                ParticleKind::inlet,
                st.material);
          inlet_of.push_back(k + 1);
          if (!piston_of.empty())
            piston_of.push_back(0);
        }
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::inflow_outflow(const double dt)
    {
      const std::size_t n = p.n_particles();
      // Outlets remove fluid; inlet buffer particles that crossed the inlet
      // plane become fluid.
      bool                       removed = false;
      std::vector<std::uint32_t> keep;
      if (!s.outlets.empty())
        {
          keep.reserve(n);
          for (std::size_t i = 0; i < n; ++i)
            {
              bool out = false;
              if (p.kind[i] == ParticleKind::fluid)
                for (const auto &b : s.outlets)
                  if (in_box<dim>(p.position[i], b))
                    out = true;
              if (out)
                {
                  mass_removed += p.mass[i];
                  removed = true;
                }
              else
                keep.push_back(static_cast<std::uint32_t>(i));
            }
        }
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == ParticleKind::inlet)
          {
            const auto &st = inlets[inlet_of[i] - 1];
            if (dot(p.position[i] - st.centre, st.n) > 0.)
              {
                p.kind[i]   = ParticleKind::fluid;
                inlet_of[i] = 0;
                mass_injected += p.mass[i];
              }
          }
      if (removed)
        renumber(keep);
      // New layers at the back of each inlet buffer.
      for (std::size_t k = 0; k < inlets.size(); ++k)
        {
          const double speed = inlet_speed(k, time + dt);
          inlets[k].s_last += inlet_speed(k, time + 0.5 * dt) * dt;
          const double      s_min = -(n_layers - 0.5) * dp;
          const std::size_t begin = p.n_particles();
          while (inlets[k].s_last - dp >= s_min - 1e-9 * dp)
            {
              inlets[k].s_last -= dp;
              add_inlet_layer(k, inlets[k].s_last);
            }
          // Buffer particles move at the table's speed.
          for (std::size_t i = 0; i < p.n_particles(); ++i)
            if (p.kind[i] == ParticleKind::inlet && inlet_of[i] == k + 1)
              p.velocity[i] = speed * inlets[k].n;
          const std::size_t end = p.n_particles();
          if (end > begin)
            {
              wall_viscous_velocity.resize(end);
              cells_valid          = false;
              StepContext<dim> ctx = context();
              for (auto &m : modules)
                m->added(ctx, begin, end);
            }
        }
    }

    template void
    Simulation<2>::Implementation::build_inlets(const std::string &);
    template bool
    Simulation<2>::Implementation::in_inlet_buffer(const Vec<2> &) const;
    template void
    Simulation<2>::Implementation::add_initial_inlet_layers();
    template double
    Simulation<2>::Implementation::inlet_speed(std::size_t, double) const;
    template void
    Simulation<2>::Implementation::add_inlet_layer(const std::size_t,
                                                   const double);
    template void
    Simulation<2>::Implementation::inflow_outflow(double);
    template void
    Simulation<3>::Implementation::build_inlets(const std::string &);
    template bool
    Simulation<3>::Implementation::in_inlet_buffer(const Vec<3> &) const;
    template void
    Simulation<3>::Implementation::add_initial_inlet_layers();
    template double
    Simulation<3>::Implementation::inlet_speed(std::size_t, double) const;
    template void
    Simulation<3>::Implementation::add_inlet_layer(const std::size_t,
                                                   const double);
    template void
    Simulation<3>::Implementation::inflow_outflow(double);
  } // namespace sph
} // namespace sphcast
