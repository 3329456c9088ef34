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

      // Only the mould walls within reach of the melt exchange heat. The
      // melt pass marks them, and the wall pass walks those instead of
      // every wall of the mould: while a casting fills, the walls outnumber
      // the melt (gravity plate at 0.2 s: 1008 walls, 336 melt) and walking
      // all of them made this module 8 % of a step. The pairs and their
      // summation order are those of a pass over every wall (a wall with no
      // melt in reach has a rate of exactly 0), so the rates are bitwise the
      // same.
      std::vector<unsigned char> near_melt(n, 0);
      // The simulation's thread count, and one thread for small scenes: a
      // parallel region's fork and barrier cost more than the loop there,
      // and on a loaded machine a barrier waits for a descheduled thread
      // (perf of the gravity plate at 0.1 s: 87 % of the samples spinning
      // in libgomp).
      const int  n_threads = ctx.settings.n_threads > 0 ?
                               static_cast<int>(ctx.settings.n_threads) :
                               omp_get_max_threads();
      const bool parallel  = n >= 8192 && n_threads > 1;
#pragma omp parallel for num_threads(n_threads) if (parallel) schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        {
                 double q_i = 0.;
                 // Melt in the casting only: the inlet buffer (still in the ladle)
                 // exchanges no heat with the mould.
                 if (p.kind[i] == sph::ParticleKind::fluid ||
              p.kind[i] == sph::ParticleKind::frozen)
            {
                     const double k_i = melt_conductivity(i);
                     const double V_i = p.mass[i] / p.density[i];
                     ctx.cells.for_each_neighbour(
                i,
                p.position,
                radius,
                [&](const std::size_t    j,
                    const sph::Vec<dim> &r_ij,
                    const double         r) {
                  if (!is_mould_wall(p, j) || r == 0.)
                    return;
#pragma omp atomic write
                  near_melt[j]     = 1;
                  const double d_n = std::abs(sph::dot(r_ij, normals[j]));
                  const double K =
                    sph::series_pair_conductance(k_i, k_wall[j], h_now, d_n);
                  q_i += sph::pair_heat_rate(V_i,
                                             V_wall,
                                             K,
                                             p.temperature[i],
                                             p.temperature[j],
                                             r,
                                             w.gradient_factor(r),
                                             eta2);
                });
              p.enthalpy_rate[i] += q_i / p.mass[i];
            }
          rate[i] = q_i;
        }

#pragma omp parallel for num_threads(n_threads) if (parallel) \
  schedule(static) reduction(+ : total)
      for (std::size_t i = 0; i < n; ++i)
        {
          double q_i = 0.;
          if (near_melt[i] && is_mould_wall(p, i))
            {
              ctx.cells.for_each_neighbour(
                i,
                p.position,
                radius,
                [&](const std::size_t    j,
                    const sph::Vec<dim> &r_ij,
                    const double         r) {
                  if ((p.kind[j] != sph::ParticleKind::fluid &&
                       p.kind[j] != sph::ParticleKind::frozen) ||
                      r == 0.)
                    return;
                  const double k_j = melt_conductivity(j);
                  const double V_j = p.mass[j] / p.density[j];
                  const double d_n = std::abs(sph::dot(r_ij, normals[i]));
                  // Same argument order as from the melt side, so that K
                  // and the product of volumes are bitwise the same.
                  const double K =
                    sph::series_pair_conductance(k_j, k_wall[i], h_now, d_n);
                  q_i -= sph::pair_heat_rate(V_j,
                                             V_wall,
                                             K,
                                             p.temperature[j],
                                             p.temperature[i],
                                             r,
                                             w.gradient_factor(r),
                                             eta2);
                });
              total += q_i;
              rate[i] = q_i;
            }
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
