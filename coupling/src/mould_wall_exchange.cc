#include <cmath>
#include <omp.h>
#include <sphcast/coupling/mould_wall_exchange.h>
#include <sphcast/sph/heat/heat_conduction_cleary1999.h>
#include <sphcast/sph/kernels/kernel_cubic_spline_monaghan1992.h>
#include <sphcast/sph/kernels/kernel_wendland1995.h>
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
      conductance.assign(n, 0.);
      conductance_time.assign(n, 0.);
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
      std::fill(conductance_time.begin(), conductance_time.end(), 0.);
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
      permute(conductance, old_index_of_new);
      permute(conductance_time, old_index_of_new);
    }

    template <int dim>
    void
    MouldWallExchange<dim>::compute_rates(sph::StepContext<dim> &ctx)
    {
      // The melt's conduction holds its rates over this flow step: the
      // exchange holds its own with them (the melt's enthalpy rate still
      // holds this module's share, the walls' in `rate`).
      if (thermal->holds_rates())
        return;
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
      if (rate.size() != n || heat.size() != n || k_wall.size() != n ||
          conductance.size() != n)
        throw std::logic_error("MouldWallExchange: particle count changed "
                               "without notice");
      const double h_now  = htc.empty() ?
                              std::numeric_limits<double>::infinity() :
                              sph::table_value(htc, ctx.time);
      const double eta2   = 0.01 * ctx.h * ctx.h;
      const double radius = w.support_radius();
      const double V_wall = std::pow(dp, dim);
      // The melt's k(T, f_s) as the thermal solver evaluated it in this
      // step's compute_rates() (which runs before this module's): the
      // property model is not evaluated twice.
      const std::vector<double> &k_melt = thermal->solver().last_conductivity();
      if (k_melt.size() != n)
        throw std::logic_error("MouldWallExchange: runs after the thermal "
                               "solver's compute_rates()");

      // Each melt-wall pair once: +Q to the melt particle, -Q to the wall
      // (bitwise opposite, so the ledger closes to round-off). The fluid
      // melt's pairs come from the conduction pass, which visits them in
      // its own neighbour scan; frozen melt shares the walls' cell group
      // and is scanned here (few particles while the cavity fills).
      const auto &fluid_pairs = thermal->solver().last_coupled_pairs();
      frozen_pairs.clear();
      for (std::size_t i = 0; i < n; ++i)
        if (p.kind[i] == sph::ParticleKind::frozen)
          ctx.cells.for_each_neighbour_in_group(
            i,
            sph::boundary_cell_group,
            p.position,
            radius,
            [&](const std::size_t    j,
                const sph::Vec<dim> &r_ij,
                const double         r) {
              if (is_mould_wall(p, j))
                frozen_pairs.push_back({static_cast<std::uint32_t>(i),
                                        static_cast<std::uint32_t>(j),
                                        r_ij,
                                        r});
            });

      // The simulation's thread count, and one thread for small scenes: a
      // parallel region's fork and barrier cost more than the loop there,
      // and on a loaded machine a barrier waits for a descheduled thread
      // (perf of the gravity plate at 0.1 s: 87 % of the samples spinning
      // in libgomp).
      const int n_threads = ctx.settings.n_threads > 0 ?
                              static_cast<int>(ctx.settings.n_threads) :
                              omp_get_max_threads();
      const int n_team    = n >= 8192 ? n_threads : 1;
      // With several threads one accumulator per thread over both
      // particles, summed in thread order (reproducible for a given thread
      // count); pairs are split in contiguous ranges.
      std::fill(rate.begin(), rate.end(), 0.);
      std::fill(conductance.begin(), conductance.end(), 0.);
      thread_rate.assign(n_team > 1 ? n_team * n : 0, 0.);
      thread_conductance.assign(n_team > 1 ? n_team * n : 0, 0.);
      const std::size_t n_fluid_pairs = fluid_pairs.size();
      const std::size_t n_pairs       = n_fluid_pairs + frozen_pairs.size();
#pragma omp parallel num_threads(n_team) if (n_team > 1)
      {
        const std::size_t offset = std::size_t(omp_get_thread_num()) * n;
        double *const     q =
          n_team > 1 ? thread_rate.data() + offset : rate.data();
        double *const g =
          n_team > 1 ? thread_conductance.data() + offset : conductance.data();
#pragma omp for schedule(static)
        for (std::size_t k = 0; k < n_pairs; ++k)
          {
            const sph::CoupledWallPair<dim> &pair =
              k < n_fluid_pairs ? fluid_pairs[k] :
                                  frozen_pairs[k - n_fluid_pairs];
            const std::size_t i = pair.melt, j = pair.wall;
            const double      r = pair.distance;
            if (r == 0.)
              continue;
            const double d_n = std::abs(sph::dot(pair.r, normals[j]));
            const double K =
              sph::series_pair_conductance(k_melt[i], k_wall[j], h_now, d_n);
            const double V_i = p.mass[i] / p.density[i];
            const double F   = w.gradient_factor(r);
            const double Q   = sph::pair_heat_rate(
              V_i, V_wall, K, p.temperature[i], p.temperature[j], r, F, eta2);
            q[i] += Q;
            q[j] -= Q;
            // The pair's heat rate per kelvin of T_i - T_w (> 0), on both
            // sides: the wall's for the step control, the melt's for the
            // implicit heat step's Jacobian.
            const double G =
              sph::pair_heat_rate(V_i, V_wall, K, 0., 1., r, F, eta2);
            g[j] += G;
            g[i] += G;
          }
      }
      if (n_team > 1)
        for (std::size_t i = 0; i < n; ++i)
          for (int t = 0; t < n_team; ++t)
            {
              rate[i] += thread_rate[t * n + i];
              conductance[i] += thread_conductance[t * n + i];
            }
      // Melt in the casting only (fluid, frozen): the inlet buffer, still
      // in the ladle, has no pairs.
      double total = 0.;
      for (std::size_t i = 0; i < n; ++i)
        if (rate[i] != 0.)
          {
            if (is_mould_wall(p, i))
              total += rate[i];
            else
              p.enthalpy_rate[i] += rate[i] / p.mass[i];
          }
      last_rate = total;
    }

    template <int dim>
    void
    MouldWallExchange<dim>::add_implicit_heat(sph::StepContext<dim> &ctx,
                                              std::vector<double>   &diagonal)
    {
      compute_rates(ctx);
      const sph::Particles<dim> &p = ctx.particles;
      for (std::size_t i = 0; i < p.n_particles(); ++i)
        if (conductance[i] != 0. && !is_mould_wall(p, i))
          diagonal[i] += conductance[i];
    }

    template <int dim>
    void
    MouldWallExchange<dim>::integrate(sph::StepContext<dim> &ctx)
    {
      const double dt = ctx.time_step;
      for (std::size_t i = 0; i < heat.size(); ++i)
        {
          heat[i] += rate[i] * dt;
          conductance_time[i] += conductance[i] * dt;
        }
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
      archive.put_reals(prefix + "conductance", conductance);
      archive.put_reals(prefix + "conductance_time", conductance_time);
      archive.put_real(prefix + "last_rate", last_rate);
    }

    template <int dim>
    void
    MouldWallExchange<dim>::load_state(const StateArchive &archive,
                                       const std::string  &prefix)
    {
      normals     = sph::state_io::get_vecs<dim>(archive, prefix + "normals");
      k_wall      = archive.reals(prefix + "wall_conductivity");
      rate        = archive.reals(prefix + "rate");
      heat        = archive.reals(prefix + "heat");
      conductance = archive.reals(prefix + "conductance");
      conductance_time = archive.reals(prefix + "conductance_time");
      last_rate        = archive.real(prefix + "last_rate");
    }

    template class MouldWallExchange<2>;
    template class MouldWallExchange<3>;
  } // namespace coupling
} // namespace sphcast
