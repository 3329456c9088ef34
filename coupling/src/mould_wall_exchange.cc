#include <cmath>
#include <omp.h>
#include <sphcast/coupling/mould_wall_exchange.h>
#include <sphcast/sph/heat_conduction_cleary1999.h>
#include <sphcast/sph/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernel_wendland1995.h>
#include <sphcast/sph/state_io.h>
#include <sphcast/sph/time_table.h>
#include <stdexcept>

namespace sphcast
{
  namespace coupling
  {
    namespace
    {
      template <class T>
      void
      permute(std::vector<T> &v, const std::vector<std::uint32_t> &old_of_new)
      {
        if (v.empty())
          return;
        std::vector<T> w(old_of_new.size());
        for (std::size_t k = 0; k < old_of_new.size(); ++k)
          w[k] = v[old_of_new[k]];
        v.swap(w);
      }
    } // namespace

    template <int dim>
    MouldWallExchange<dim>::MouldWallExchange(
      std::shared_ptr<const sph::HeatPhysicsModule<dim>> thermal,
      const std::uint8_t                                 mould_material,
      const sph::KernelType                              kernel,
      const double                                       particle_spacing)
      : thermal(std::move(thermal))
      , mould_material(mould_material)
      , kernel(kernel)
      , dp(particle_spacing)
    {
      if (!(dp > 0.))
        throw std::invalid_argument("MouldWallExchange: spacing must be > 0");
    }

    template <int dim>
    std::string
    MouldWallExchange<dim>::name() const
    {
      return "coupling_melt_mould_cleary1999";
    }

    template <int dim>
    void
    MouldWallExchange<dim>::initialise(sph::StepContext<dim> &ctx)
    {
      const std::size_t n = ctx.particles.n_particles();
      rate.assign(n, 0.);
      heat.assign(n, 0.);
      if (k_wall.size() != n)
        k_wall.assign(n, 0.);
      if (normals.size() != n)
        normals.assign(n, sph::Vec<dim>());
    }

    template <int dim>
    void
    MouldWallExchange<dim>::set_heat_transfer_coefficient(
      const sph::TimeTable &h)
    {
      htc = h;
    }

    template <int dim>
    void
    MouldWallExchange<dim>::set_surface_normals(std::vector<sph::Vec<dim>> n)
    {
      normals = std::move(n);
    }

    template <int dim>
    void
    MouldWallExchange<dim>::set_wall_conductivity(std::vector<double> k)
    {
      k_wall = std::move(k);
    }

    template <int dim>
    void
    MouldWallExchange<dim>::reset_accumulated_heat()
    {
      std::fill(heat.begin(), heat.end(), 0.);
    }

    template <int dim>
    void
    MouldWallExchange<dim>::renumbered(
      const std::vector<std::uint32_t> &old_index_of_new)
    {
      permute(normals, old_index_of_new);
      permute(k_wall, old_index_of_new);
      permute(rate, old_index_of_new);
      permute(heat, old_index_of_new);
    }

    template <int dim>
    void
    MouldWallExchange<dim>::compute_rates(sph::StepContext<dim> &ctx)
    {
      if (kernel == sph::KernelType::wendland_c2)
        compute_with(sph::WendlandC2Kernel<dim>(ctx.h), ctx);
      else
        compute_with(sph::CubicSplineKernel<dim>(ctx.h), ctx);
    }

    template <int dim>
    template <class Kernel>
    void
    MouldWallExchange<dim>::compute_with(const Kernel          &w,
                                         sph::StepContext<dim> &ctx)
    {
      sph::Particles<dim> &p = ctx.particles;
      const std::size_t    n = p.n_particles();
      if (rate.size() != n || heat.size() != n || k_wall.size() != n)
        throw std::logic_error("MouldWallExchange: particle count changed "
                               "without notice");
      const double h_now  = htc.empty() ?
                              std::numeric_limits<double>::infinity() :
                              sph::table_value(htc, ctx.time);
      const double eta2   = 0.01 * ctx.h * ctx.h;
      const double radius = w.support_radius();
      const double V_wall = std::pow(dp, dim);
      const bool   has_fs = !p.solid_fraction.empty();
      double       total  = 0.;

      auto melt_conductivity = [&](const std::size_t i) {
        const sph::ThermalState s{p.temperature[i],
                                  has_fs ? p.solid_fraction[i] : 0.};
        return thermal->solver().model(p, i).conductivity(s);
      };

      // Each melt-wall pair once, from the melt side: the pair adds +Q to
      // the melt particle and -Q to the wall (bitwise opposite, so the
      // ledger closes to round-off), where a second pass from every wall
      // near the melt evaluated it again. The melt scans only the cell-list
      // groups that hold mould walls (the simulation's group 1: walls,
      // frozen melt, inlet), not the fluid cells around it.
      const auto               &sorted = ctx.cells.sorted_indices();
      std::vector<unsigned int> wall_groups;
      for (unsigned int g = 0; g < ctx.cells.n_groups(); ++g)
        {
          const auto range = ctx.cells.group_range(g);
          for (std::size_t k = range.first; k < range.second; ++k)
            if (is_mould_wall(p, sorted[k]))
              {
                wall_groups.push_back(g);
                break;
              }
        }
      // The simulation's thread count, and one thread for small scenes: a
      // parallel region's fork and barrier cost more than the loop there,
      // and on a loaded machine a barrier waits for a descheduled thread
      // (perf of the gravity plate at 0.1 s: 87 % of the samples spinning
      // in libgomp).
      const int n_threads = ctx.settings.n_threads > 0 ?
                              static_cast<int>(ctx.settings.n_threads) :
                              omp_get_max_threads();
      const int n_team    = n >= 8192 ? n_threads : 1;
      // The walls' share: with several threads one accumulator per thread,
      // summed in thread order (reproducible for a given thread count).
      std::fill(rate.begin(), rate.end(), 0.);
      std::vector<double> thread_wall_rate(n_team > 1 ? n_team * n : 0, 0.);
#pragma omp parallel num_threads(n_team) if (n_team > 1)
      {
        double *const wall_rate =
          n_team > 1 ?
            thread_wall_rate.data() + std::size_t(omp_get_thread_num()) * n :
            rate.data();
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
          {
            // Melt in the casting only: the inlet buffer (still in the
            // ladle) exchanges no heat with the mould.
            if (p.kind[i] != sph::ParticleKind::fluid &&
                p.kind[i] != sph::ParticleKind::frozen)
              continue;
            double q_i = 0.;
            // k(T) of the melt only for particles that meet a mould wall:
            // the property evaluation (Kirchhoff form, mushy state) costs
            // more than the scan, and most melt is away from the walls.
            double       k_i = -1.;
            const double V_i = p.mass[i] / p.density[i];
            for (const unsigned int g : wall_groups)
              ctx.cells.for_each_neighbour_in_group(
                i,
                g,
                p.position,
                radius,
                [&](const std::size_t    j,
                    const sph::Vec<dim> &r_ij,
                    const double         r) {
                  if (!is_mould_wall(p, j) || r == 0.)
                    return;
                  if (k_i < 0.)
                    k_i = melt_conductivity(i);
                  const double d_n = std::abs(sph::dot(r_ij, normals[j]));
                  const double K =
                    sph::series_pair_conductance(k_i, k_wall[j], h_now, d_n);
                  const double Q = sph::pair_heat_rate(V_i,
                                                       V_wall,
                                                       K,
                                                       p.temperature[i],
                                                       p.temperature[j],
                                                       r,
                                                       w.gradient_factor(r),
                                                       eta2);
                  q_i += Q;
                  wall_rate[j] -= Q;
                });
            p.enthalpy_rate[i] += q_i / p.mass[i];
            rate[i] = q_i;
          }
      }
      for (std::size_t i = 0; i < n; ++i)
        if (is_mould_wall(p, i))
          {
            for (int t = 0; t < n_team && n_team > 1; ++t)
              rate[i] += thread_wall_rate[t * n + i];
            total += rate[i];
          }
      last_rate = total;
    }

    template <int dim>
    void
    MouldWallExchange<dim>::integrate(sph::StepContext<dim> &ctx)
    {
      const double dt = ctx.time_step;
      for (std::size_t i = 0; i < heat.size(); ++i)
        heat[i] += rate[i] * dt;
    }

    template <int dim>
    void
    MouldWallExchange<dim>::save_state(StateArchive      &archive,
                                       const std::string &prefix) const
    {
      sph::state_io::put_vecs<dim>(archive, prefix + "normals", normals);
      archive.put_reals(prefix + "wall_conductivity", k_wall);
      archive.put_reals(prefix + "rate", rate);
      archive.put_reals(prefix + "heat", heat);
      archive.put_real(prefix + "last_rate", last_rate);
    }

    template <int dim>
    void
    MouldWallExchange<dim>::load_state(const StateArchive &archive,
                                       const std::string  &prefix)
    {
      normals   = sph::state_io::get_vecs<dim>(archive, prefix + "normals");
      k_wall    = archive.reals(prefix + "wall_conductivity");
      rate      = archive.reals(prefix + "rate");
      heat      = archive.reals(prefix + "heat");
      last_rate = archive.real(prefix + "last_rate");
    }

    template class MouldWallExchange<2>;
    template class MouldWallExchange<3>;
  } // namespace coupling
} // namespace sphcast
