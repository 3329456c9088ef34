#ifndef sphcast_sph_equation_of_state_tait_h
#define sphcast_sph_equation_of_state_tait_h

#include <cmath>

namespace sphcast
{
  namespace sph
  {
    /**
     * Tait's equation of state for a weakly compressible liquid (seed
     * eq. 21 with the density ratio the right way up, eq. 22):
     * `P = B ((rho/rho0)^gamma - 1)`, `B = c0^2 rho0 / gamma`, so that the
     * sound speed at rho0 is c0.
     */
    class TaitEquationOfState
    {
    public:
      /**
       * @param rho0  reference density [kg/m^3]
       * @param c0    artificial sound speed [m/s]
       * @param gamma exponent [-] (7 for water and liquid metal)
       */
      TaitEquationOfState(const double rho0,
                          const double c0,
                          const double gamma)
        : rho0_(rho0)
        , gamma_(gamma)
        , B_(c0 * c0 * rho0 / gamma)
        , integer_gamma_(gamma == 7.)
      {}

      /// Pressure P(rho) [Pa].
      double
      pressure(const double rho) const
      {
        const double s = rho / rho0_;
        if (integer_gamma_)
          {
            // gamma = 7 by multiplication: pow() is ten times slower and
            // this runs once per particle per step.
            const double s2 = s * s;
            return B_ * (s2 * s2 * s2 * s - 1.);
          }
        return B_ * (std::pow(s, gamma_) - 1.);
      }

      /// Density at pressure @p p [kg/m^3] (inverse of pressure()).
      double
      density(const double p) const
      {
        const double s = p / B_ + 1.;
        return s > 0. ? rho0_ * std::pow(s, 1. / gamma_) : 0.;
      }

      /**
       * Elastic energy per unit mass stored by compression from rho0 to
       * @p rho, `e = ∫ P/rho^2 drho` [J/kg]; with it, kinetic + potential +
       * elastic energy is conserved by the inviscid equations.
       */
      double
      specific_elastic_energy(const double rho) const
      {
        const double s = rho / rho0_;
        return B_ / rho0_ *
               ((std::pow(s, gamma_ - 1.) - 1.) / (gamma_ - 1.) + 1. / s - 1.);
      }

      /// Stiffness B [Pa].
      double
      stiffness() const
      {
        return B_;
      }

      /// Reference density rho0 [kg/m^3].
      double
      reference_density() const
      {
        return rho0_;
      }

    private:
      double rho0_;
      double gamma_;
      double B_;
      bool   integer_gamma_;
    };
  } // namespace sph
} // namespace sphcast

#endif
