/**
 * @file
 * Particle generation: the lattice of spacing dp over the geometry and its
 * wall layers, on which every site becomes a wall, piston or fluid
 * particle (or nothing), with the hydrostatic initial density of the fluid
 * blocks. Inlet buffers (inflow_outflow.cc), the leak-check domain and the
 * fill region's sites (diagnostics.cc) are set up from here too.
 */
#include "simulation_implementation.h"

#include <sphcast/common/input_error.h>
#include <sphcast/sph/scene_settings.h>

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    void
    Simulation<dim>::Implementation::build_particles(const std::string &file)
    {
      const auto range = lattice_range(file);
      build_inlets(file);
      fill_lattice(file, range.first, range.second);
      add_initial_inlet_layers();

      if (p.n_particles() == 0 || (n_fluid_of(p) == 0 && s.inlets.empty()))
        throw InputError(file,
                         "Geometry/Fluid boxes",
                         "the scene holds no fluid particle",
                         "fluid boxes inside the fluid space, or an inlet");

      set_leak_domain();
      build_fill_sites(file);
      if (fill_capacity > 0)
        surface_history = std::make_unique<FreeSurfaceHistory<dim>>();
      wall_viscous_velocity.assign(p.n_particles(), Vec<dim>());
    }

    template <int dim>
    std::pair<std::array<long long, dim>, std::array<long long, dim>>
    Simulation<dim>::Implementation::lattice_range(const std::string &file)
    {
      const SceneGeometry<dim> &G    = *geometry;
      const double              wall = n_layers * dp;
      Vec<dim>                  lo = G.lower(), hi = G.upper();
      // Periodic directions hold no wall layers beyond the period.
      for (int d = 0; d < dim; ++d)
        if (!s.periodic[d])
          {
            lo[d] -= wall;
            hi[d] += wall;
          }
      // Lattice index range covering [lo, hi].
      std::array<long long, dim> i0, i1;
      double                     n_points = 1.;
      for (int d = 0; d < dim; ++d)
        {
          i0[d] = static_cast<long long>(
            std::floor((lo[d] - G.lattice_origin()[d]) / dp - 0.5));
          i1[d] = static_cast<long long>(
            std::ceil((hi[d] - G.lattice_origin()[d]) / dp - 0.5));
          n_points *= static_cast<double>(i1[d] - i0[d] + 1);
        }
      if (n_points > 4. * s.max_particles)
        throw InputError(file,
                         "Geometry/Particle spacing",
                         "the scene spans " + std::to_string(n_points) +
                           " lattice points at this spacing (limit " +
                           std::to_string(s.max_particles) +
                           " particles); check the spacing and surface scale",
                         "a spacing giving at most 'Maximum particles'");
      for (int d = 0; d < dim; ++d)
        if (s.periodic[d])
          {
            if (is_empty(s.domain, dim))
              throw InputError(file,
                               "Geometry/Periodic",
                               "periodic directions need a domain box",
                               "set Domain");
            const double L = s.domain.upper[d] - s.domain.lower[d];
            const double k = L / dp;
            if (std::abs(k - std::round(k)) > 1e-6 * k)
              throw InputError(
                file,
                "Geometry/Periodic",
                "the periodic extent " + std::to_string(L) +
                  " m is not a whole number of particle spacings",
                "domain extent = integer x Particle spacing");
            cells.set_periodicity(d, s.domain.lower[d], s.domain.upper[d]);
          }
      return {i0, i1};
    }

    template <int dim>
    std::vector<double>
    Simulation<dim>::Implementation::fluid_block_tops() const
    {
      const Vec<dim>      gdir = unit<dim>(g);
      std::vector<double> block_top(s.fluid_blocks.size(), inf);
      for (std::size_t b = 0; b < s.fluid_blocks.size(); ++b)
        {
          const Vec<dim> lo_b = to_vec<dim>(s.fluid_blocks[b].box.lower),
                         hi_b = to_vec<dim>(s.fluid_blocks[b].box.upper);
          double top          = inf;
          for (int c = 0; c < (1 << dim); ++c)
            {
              Vec<dim> corner;
              for (int d = 0; d < dim; ++d)
                corner[d] = (c >> d) & 1 ? hi_b[d] : lo_b[d];
              top = std::min(top, dot(corner, gdir));
            }
          block_top[b] = top;
        }
      return block_top;
    }

    // Each lattice site becomes a piston particle (inside a piston's box),
    // a wall particle (within the wall layers, except where an inlet's
    // buffer opens the wall), a fluid particle (in a fluid block or a
    // filled cavity, at the hydrostatic density of its block's depth) or
    // nothing.
    template <int dim>
    void
    Simulation<dim>::Implementation::fill_lattice(
      const std::string                &file,
      const std::array<long long, dim> &i0,
      const std::array<long long, dim> &i1)
    {
      const SceneGeometry<dim>  &G          = *geometry;
      const double               wall       = n_layers * dp;
      const bool                 any_piston = !s.pistons.empty();
      const Vec<dim>             gdir       = unit<dim>(g);
      const std::vector<double>  block_top  = fluid_block_tops();
      std::array<long long, dim> idx        = i0;
      for (;;)
        {
          Vec<dim> x;
          for (int d = 0; d < dim; ++d)
            x[d] = G.lattice_origin()[d] + (idx[d] + 0.5) * dp;
          bool inside_domain = true;
          for (int d = 0; d < dim; ++d)
            if (s.periodic[d] &&
                (x[d] < s.domain.lower[d] || x[d] >= s.domain.upper[d]))
              inside_domain = false;
          int piston = -1;
          for (std::size_t k = 0; k < s.pistons.size(); ++k)
            if (in_box<dim>(x, s.pistons[k].box))
              piston = static_cast<int>(k);
          if (inside_domain)
            {
              const double dist = G.distance(x);
              if (piston >= 0)
                {
                  p.add(x,
                        Vec<dim>(),
                        eos[0].reference_density(),
                        eos[0].reference_density() * V0,
                        ParticleKind::wall,
                        0);
                  if (any_piston)
                    piston_of.push_back(piston + 1);
                }
              else if (dist <= 0. && dist > -wall)
                {
                  if (!in_inlet_buffer(x))
                    {
                      p.add(x,
                            Vec<dim>(),
                            eos[0].reference_density(),
                            eos[0].reference_density() * V0,
                            ParticleKind::wall,
                            0);
                      if (any_piston)
                        piston_of.push_back(0);
                    }
                }
              else if (dist > 0.4 * dp)
                {
                  int block = -1;
                  for (std::size_t b = 0; b < s.fluid_blocks.size(); ++b)
                    if (in_box<dim>(x, s.fluid_blocks[b].box))
                      block = static_cast<int>(b);
                  const bool cavity = block < 0 && G.in_filled_cavity(x);
                  if (block >= 0 || cavity)
                    {
                      const unsigned mat =
                        block >= 0 ? s.fluid_blocks[block].material : 0;
                      if (mat >= eos.size())
                        throw InputError(file,
                                         "Geometry/Fluid boxes",
                                         "material index out of range",
                                         "0 .. number of materials - 1");
                      const double rho0  = eos[mat].reference_density();
                      double       depth = 0.;
                      // A resting (thermal-only) scene has no pressure
                      // field: keep rho0, which the conduction reads.
                      if (block >= 0 && norm(g) > 0. && s.flow_enabled)
                        depth = dot(x, gdir) - block_top[block];
                      const double rho =
                        eos[mat].density(rho0 * norm(g) * depth);
                      p.add(x,
                            block >= 0 ?
                              to_vec<dim>(s.fluid_blocks[block].velocity) :
                              Vec<dim>(),
                            rho,
                            rho0 * V0,
                            ParticleKind::fluid,
                            mat);
                      if (any_piston)
                        piston_of.push_back(0);
                      mass_injected += rho0 * V0;
                    }
                }
            }
          if (p.n_particles() > s.max_particles)
            throw InputError(file,
                             "Geometry/Particle spacing",
                             "more than " + std::to_string(s.max_particles) +
                               " particles",
                             "a coarser spacing or a smaller scale");
          int d = 0;
          for (; d < dim; ++d)
            {
              if (++idx[d] <= i1[d])
                break;
              idx[d] = i0[d];
            }
          if (d == dim)
            break;
        }
    }

    template void
    Simulation<2>::Implementation::build_particles(const std::string &);
    template std::pair<std::array<long long, 2>, std::array<long long, 2>>
    Simulation<2>::Implementation::lattice_range(const std::string &);
    template std::vector<double>
    Simulation<2>::Implementation::fluid_block_tops() const;
    template void
    Simulation<2>::Implementation::fill_lattice(
      const std::string &,
      const std::array<long long, 2> &,
      const std::array<long long, 2> &);
    template void
    Simulation<3>::Implementation::build_particles(const std::string &);
    template std::pair<std::array<long long, 3>, std::array<long long, 3>>
    Simulation<3>::Implementation::lattice_range(const std::string &);
    template std::vector<double>
    Simulation<3>::Implementation::fluid_block_tops() const;
    template void
    Simulation<3>::Implementation::fill_lattice(
      const std::string &,
      const std::array<long long, 3> &,
      const std::array<long long, 3> &);
  } // namespace sph
} // namespace sphcast
