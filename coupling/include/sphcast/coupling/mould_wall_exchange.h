#ifndef sphcast_coupling_mould_wall_exchange_h
#define sphcast_coupling_mould_wall_exchange_h

#include <cstdint>
#include <limits>
#include <memory>
#include <sphcast/sph/heat/heat_physics_module.h>
#include <sphcast/sph/heat/implicit_heat_term.h>
#include <sphcast/sph/physics_module.h>
#include <sphcast/sph/scene_settings.h>
#include <vector>

namespace sphcast
{
  namespace coupling
  {
    /**
     * Heat exchange between melt particles and the SPH wall particles that
     * stand for the mould near the cavity, by seed eq. (24) (Cleary &
     * Monaghan 1999): each melt–mould pair conducts with
     * `K = 4 k_i k_j/(k_i + k_j)`, each side's conductivity at its own
     * temperature, optionally in series with an interfacial heat-transfer
     * coefficient h (sph::series_pair_conductance with the pair's distance
     * along the mould's surface normal).
     *
     * The mould wall particles carry the FEM temperature at their position
     * and the mould's conductivity there (set_wall_state(), once per
     * coupling step); MeltMouldCoupling makes their material
     * sph::ThermalWallType::coupled, so that this module is the only path
     * between melt and mould. Each pair is evaluated once, with bitwise
     * opposite results on its two particles: the heat a melt particle loses
     * is exactly the heat booked on its wall partner, and accumulated_heat()
     * hands that to the mould. The fluid melt's pairs are those the thermal
     * solver's conduction pass met in its own neighbour scan
     * (ThermalSolver::last_coupled_pairs()), and the melt's k(T) is the one
     * it evaluated (ThermalSolver::last_conductivity()); only frozen melt
     * is scanned here.
     *
     * Runs after the thermal solver's compute_rates() (it adds to the melt's
     * enthalpy_rate) and accumulates the wall heat with the same explicit
     * Euler step the thermal solver integrates with.
     */
    template <int dim>
    class MouldWallExchange : public sph::PhysicsModule<dim>,
                              public sph::ImplicitHeatTerm<dim>
    {
    public:
      /**
       * @param thermal        the melt's heat module (for k of the melt)
       * @param mould_material material index of the mould wall particles
       * @param kernel         the scene's kernel
       * @param particle_spacing dp [m] (a wall particle's volume is dp^dim)
       */
      MouldWallExchange(
        std::shared_ptr<const sph::HeatPhysicsModule<dim>> thermal,
        std::uint8_t                                       mould_material,
        sph::KernelType                                    kernel,
        double                                             particle_spacing);

      std::string
      name() const override;

      void
      initialise(sph::StepContext<dim> &ctx) override;

      void
      compute_rates(sph::StepContext<dim> &ctx) override;

      /// compute_rates() at the implicit heat step's iterate, and each melt
      /// particle's conductance to the mould walls as its diagonal.
      void
      add_implicit_heat(sph::StepContext<dim> &ctx,
                        std::vector<double>   &diagonal) override;

      void
      integrate(sph::StepContext<dim> &ctx) override;

      void
      renumbered(const std::vector<std::uint32_t> &old_index_of_new) override;

      /// An inlet appended melt particles [begin, end): the per-particle
      /// arrays grow with them (melt books no heat here, so zeros).
      void
      added(sph::StepContext<dim> &, std::size_t, std::size_t end) override
      {
        rate.resize(end, 0.);
        heat.resize(end, 0.);
        conductance.resize(end, 0.);
        conductance_time.resize(end, 0.);
        k_wall.resize(end, 0.);
        normals.resize(end, sph::Vec<dim>());
      }

      /**
       * Interfacial heat-transfer coefficient h(t) [W/(m^2 K)] as a time
       * table; an empty table (the default) is perfect contact.
       */
      void
      set_heat_transfer_coefficient(const sph::TimeTable &h);

      /**
       * Outward unit normal of the mould surface (pointing into the cavity)
       * nearest to each particle, for the series resistance; only read for
       * mould wall particles. Indexed like the particles.
       */
      void
      set_surface_normals(std::vector<sph::Vec<dim>> normals);

      /**
       * Set the mould state seen by the melt: @p conductivity [W/(m K)] of
       * every particle (only mould wall entries are read; their temperature
       * is the particles' temperature array, which the caller sets).
       */
      void
      set_wall_conductivity(std::vector<double> conductivity);

      /// Heat booked on each particle since the last reset [J] (J/m in 2D);
      /// nonzero only on mould wall particles.
      const std::vector<double> &
      accumulated_heat() const
      {
        return heat;
      }

      /**
       * Conductance of each mould wall particle to the melt, integrated over
       * the SPH steps since the last reset, `sum_steps dt sum_pairs G_iw`
       * [J/K] (J/(m K) in 2D), G_iw the pair's heat rate per kelvin of
       * T_i - T_w. With accumulated_heat() Q_w it gives the stiffness of a
       * coupling step: a mould that warms by dT_w over the step has closed
       * the share dT_w G / Q_w of the temperature difference that drove
       * the heat (MeltMouldCoupling).
       */
      const std::vector<double> &
      accumulated_conductance() const
      {
        return conductance_time;
      }
      /// Zero accumulated_heat() and accumulated_conductance().
      void
      reset_accumulated_heat();

      /// Whether particle @p i is a mould wall particle.
      bool
      is_mould_wall(const sph::Particles<dim> &p, std::size_t i) const
      {
        return p.kind[i] == sph::ParticleKind::wall &&
               p.material[i] == mould_material;
      }

      /// Heat flowing from the melt into the mould at the last
      /// compute_rates() [W] (W/m in 2D).
      double
      heat_rate_into_mould() const
      {
        return last_rate;
      }

      /// The per-particle arrays (conductivity and normals the melt sees,
      /// rates, accumulated heat) and the last heat rate.
      void
      save_state(StateArchive      &archive,
                 const std::string &prefix) const override;

      /// Restore what save_state() stored.
      void
      load_state(const StateArchive &archive,
                 const std::string  &prefix) override;

    private:
      std::shared_ptr<const sph::HeatPhysicsModule<dim>> thermal;
      std::uint8_t                                       mould_material;
      sph::KernelType                                    kernel;
      double                                             dp;
      sph::TimeTable                                     htc;
      std::vector<sph::Vec<dim>>                         normals;
      std::vector<double>                                k_wall;
      std::vector<double>                                rate;
      std::vector<double>                                heat;
      /// Pair conductance summed per wall particle at the last
      /// compute_rates() [W/K], and its time integral [J/K].
      std::vector<double> conductance, conductance_time;
      double              last_rate = 0.;
      /// Per-thread rates of the last compute_rates() (kept to avoid an
      /// allocation per step).
      std::vector<double> thread_rate, thread_conductance;
      /// Frozen melt-mould wall pairs of the last compute_rates().
      std::vector<sph::CoupledWallPair<dim>> frozen_pairs;

      template <class Kernel>
      void
      compute_with(const Kernel &w, sph::StepContext<dim> &ctx);
    };
  } // namespace coupling
} // namespace sphcast

#endif
