#ifndef sphcast_sph_repulsion_monaghan1994_h
#define sphcast_sph_repulsion_monaghan1994_h

#include <sphcast/sph/vec.h>

namespace sphcast
{
  namespace sph
  {
    /**
     * Monaghan's (1994) Lennard-Jones-like repulsion between a fluid
     * particle and a wall particle closer than r0:
     * `a = D ((r0/r)^12 - (r0/r)^4) r / r^2`, zero at and beyond r0.
     * The repulsive wall model (BoundaryModel::monaghan1994) applies it
     * with r0 = dp, the contact backstop behind dummy walls
     * (WallContactForce::monaghan1994) with r0 = 3/4 dp.
     */
    template <int dim>
    class RepulsionMonaghan1994
    {
    public:
      /**
       * @param D  strength [m^2/s^2] (0.1 c0^2 in the flow solver)
       * @param r0 range: the distance at which the force vanishes [m]
       */
      RepulsionMonaghan1994(const double D, const double r0)
        : D_(D)
        , r0_(r0)
      {}

      /// Range r0 [m].
      double
      range() const
      {
        return r0_;
      }

      /**
       * Acceleration of the fluid particle [m/s^2] for a pair at
       * @p r = x_fluid - x_wall with |r|^2 = @p r2 > 0, r < range().
       */
      Vec<dim>
      acceleration(const Vec<dim> &r, const double r2) const
      {
        const double q2 = r0_ * r0_ / r2, q4 = q2 * q2, q12 = q4 * q4 * q4;
        return (D_ * (q12 - q4) / r2) * r;
      }

      /**
       * Potential energy of a particle of mass @p m in the pair [J]:
       * `m D ((q^12 - 1)/12 - (q^4 - 1)/4)`, q = r0/r; zero at r0, so the
       * force switches on without a jump in energy.
       */
      double
      energy(const double m, const double r2) const
      {
        const double q2 = r0_ * r0_ / r2, q4 = q2 * q2, q12 = q4 * q4 * q4;
        return m * D_ * ((q12 - 1.) / 12. - (q4 - 1.) / 4.);
      }

    private:
      double D_, r0_;
    };
  } // namespace sph
} // namespace sphcast

#endif
