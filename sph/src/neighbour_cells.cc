/**
 * @file
 * The cell list over the particles: built before every flow evaluation
 * (with the per-particle smoothing lengths of seed eq. 20, which set its
 * support, under a variable smoothing length), and the renumbering that
 * follows a reorder by cell or an outflow.
 */
#include "simulation_implementation.h"

namespace sphcast
{
  namespace sph
  {
    using namespace internal;

    template <int dim>
    void
    Simulation<dim>::Implementation::build_cells()
    {
      // Group 0 the fluid, group 1 everything that bounds it (see CellList):
      // the rate loops below rely on it, and build_cells() runs before every
      // flow evaluation, after the kinds of the step are known.
      const std::size_t n = p.n_particles();
      if (s.variable_smoothing_length)
        {
          // Seed eq. 20 from the current densities; the walls keep h0.
          h_of.assign(n, h);
          double h_max = h, h_low = h;
          for (std::size_t i = 0; i < n; ++i)
            if (p.kind[i] == ParticleKind::fluid)
              {
                const double rho0 = eos[p.material[i]].reference_density();
                h_of[i] =
                  std::min(h_cap, h * std::pow(rho0 / p.density[i], 1. / dim));
                h_max = std::max(h_max, h_of[i]);
                h_low = std::min(h_low, h_of[i]);
              }
          h_min   = h_low;
          support = 2. * h_max;
        }
      cells.build(
        p.position,
        support,
        2,
        [this](const std::size_t i) {
          return p.kind[i] == ParticleKind::fluid ? fluid_cell_group :
                                                    boundary_cell_group;
        },
        n_threads);
      cells_valid = true;
    }

    template <int dim>
    void
    Simulation<dim>::Implementation::renumber(
      const std::vector<std::uint32_t> &old_of_new)
    {
      p.renumber(old_of_new);
      auto permute = [&](auto &a) {
        if (a.empty())
          return;
        std::remove_reference_t<decltype(a)> b(old_of_new.size());
        for (std::size_t k = 0; k < old_of_new.size(); ++k)
          b[k] = a[old_of_new[k]];
        a.swap(b);
      };
      permute(wall_viscous_velocity);
      permute(piston_of);
      permute(inlet_of);
      permute(leak_clearance);
      for (auto &m : modules)
        m->renumbered(old_of_new);
      cells_valid = false;
    }

    template void
    Simulation<2>::Implementation::build_cells();
    template void
    Simulation<2>::Implementation::renumber(const std::vector<std::uint32_t> &);
    template void
    Simulation<3>::Implementation::build_cells();
    template void
    Simulation<3>::Implementation::renumber(const std::vector<std::uint32_t> &);
  } // namespace sph
} // namespace sphcast
