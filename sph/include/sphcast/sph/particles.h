#ifndef sphcast_sph_particles_h
#define sphcast_sph_particles_h

#include <cstdint>
#include <sphcast/sph/vec.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * What a particle is. Fluid particles move; wall particles are fixed (or
     * move with a prescribed motion, a piston) and carry extrapolated pressure
     * and velocity (Adami, Hu, Adams 2012); frozen particles are melt that has
     * passed the coherency solid fraction: they no longer move but stay in the
     * thermal problem. Inlet particles are emitted fluid still inside the
     * inlet's buffer: they move at the prescribed inflow velocity, act on the
     * fluid like a moving wall and become fluid when they cross the inlet.
     */
    enum class ParticleKind : std::uint8_t
    {
      fluid  = 0,
      wall   = 1,
      frozen = 2,
      inlet  = 3
    };

    /**
     * The particles of a scene as a typed structure of arrays.
     *
     * Every array has n_particles() entries, or none when the physics that
     * owns it is switched off: the thermal arrays are empty in an isothermal
     * scene, so an unused physics costs no memory. Units are SI throughout.
     */
    template <int dim>
    struct Particles
    {
      /// Position [m].
      std::vector<Vec<dim>> position;
      /// Velocity [m/s].
      std::vector<Vec<dim>> velocity;
      /// Acceleration of the current step [m/s^2].
      std::vector<Vec<dim>> acceleration;
      /// Density [kg/m^3].
      std::vector<double> density;
      /// Rate of change of density [kg/(m^3 s)].
      std::vector<double> density_rate;
      /// Pressure [Pa].
      std::vector<double> pressure;
      /// Mass [kg] (per unit depth in 2D: kg/m).
      std::vector<double> mass;
      /// Fluid, wall or frozen.
      std::vector<ParticleKind> kind;
      /// Material index into the scene's material list.
      std::vector<std::uint8_t> material;
      /// Identifier that survives reordering and removal.
      std::vector<std::uint64_t> id;

      /// Specific enthalpy [J/kg]; empty without heat.
      std::vector<double> enthalpy;
      /// Rate of change of specific enthalpy [W/kg]; empty without heat.
      std::vector<double> enthalpy_rate;
      /// Temperature [K]; empty without heat.
      std::vector<double> temperature;
      /// Solid fraction [-]; empty without solidification.
      std::vector<double> solid_fraction;
      /**
       * Dynamic viscosity of each particle [Pa s]; empty without
       * solidification. When present, the viscous term and the viscous step
       * limit use it instead of the material's constant mu, so a mushy
       * particle (mu raised by the solid fraction) flows more slowly. The
       * heat module refreshes it every step (ThermalSolver::viscosity()).
       */
      std::vector<double> viscosity;

      /// Number of particles of every kind.
      std::size_t
      n_particles() const
      {
        return position.size();
      }

      /// Set when the scene solves the enthalpy equation.
      bool heat_enabled = false;
      /// Set when the scene tracks solid fraction.
      bool solidification_enabled = false;

      /// Append one particle; thermal fields only when enabled.
      void
      add(const Vec<dim>    &x,
          const Vec<dim>    &v,
          const double       rho,
          const double       m,
          const ParticleKind k,
          const std::uint8_t mat,
          const double       h = 0.,
          const double       T = 0.)
      {
        position.push_back(x);
        velocity.push_back(v);
        acceleration.push_back(Vec<dim>());
        density.push_back(rho);
        density_rate.push_back(0.);
        pressure.push_back(0.);
        mass.push_back(m);
        kind.push_back(k);
        material.push_back(mat);
        id.push_back(next_id++);
        if (heat_enabled)
          {
            enthalpy.push_back(h);
            enthalpy_rate.push_back(0.);
            temperature.push_back(T);
          }
        if (solidification_enabled)
          {
            solid_fraction.push_back(0.);
            // The liquid value until the heat module sets the mushy one.
            viscosity.push_back(viscosity_of_new_particles);
          }
      }

      /// Viscosity given to particles added while solidification is on
      /// [Pa s]; Simulation sets the material's liquid value.
      double viscosity_of_new_particles = 0.;

      /**
       * Renumber every array: new index k takes the particle that had index
       * old_index_of_new[k]. Entries not named are dropped, so this also
       * removes particles.
       */
      void
      renumber(const std::vector<std::uint32_t> &old_index_of_new)
      {
        permute(position, old_index_of_new);
        permute(velocity, old_index_of_new);
        permute(acceleration, old_index_of_new);
        permute(density, old_index_of_new);
        permute(density_rate, old_index_of_new);
        permute(pressure, old_index_of_new);
        permute(mass, old_index_of_new);
        permute(kind, old_index_of_new);
        permute(material, old_index_of_new);
        permute(id, old_index_of_new);
        permute(enthalpy, old_index_of_new);
        permute(enthalpy_rate, old_index_of_new);
        permute(temperature, old_index_of_new);
        permute(solid_fraction, old_index_of_new);
        permute(viscosity, old_index_of_new);
      }

      /// Bytes held by the arrays.
      std::size_t
      memory_consumption() const
      {
        return position.capacity() * sizeof(Vec<dim>) * 3 +
               (density.capacity() + density_rate.capacity() +
                pressure.capacity() + mass.capacity() + enthalpy.capacity() +
                enthalpy_rate.capacity() + temperature.capacity() +
                solid_fraction.capacity() + viscosity.capacity()) *
                 sizeof(double) +
               kind.capacity() + material.capacity() +
               id.capacity() * sizeof(std::uint64_t);
      }

      /// Next identifier handed out by add().
      std::uint64_t next_id = 0;

    private:
      template <class T>
      static void
      permute(std::vector<T> &a, const std::vector<std::uint32_t> &old_of_new)
      {
        if (a.empty())
          return;
        std::vector<T> b(old_of_new.size());
        for (std::size_t k = 0; k < old_of_new.size(); ++k)
          b[k] = a[old_of_new[k]];
        a.swap(b);
      }
    };
  } // namespace sph
} // namespace sphcast

#endif
