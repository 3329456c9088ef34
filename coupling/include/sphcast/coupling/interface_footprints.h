#ifndef sphcast_coupling_interface_footprints_h
#define sphcast_coupling_interface_footprints_h

#include <array>
#include <cstddef>
#include <sphcast/sph/vec.h>
#include <utility>
#include <vector>

namespace sphcast
{
  namespace coupling
  {
    /**
     * Where on the cavity wall each mould wall particle's heat goes: its
     * footprint, the interface points (the mould's face quadrature points)
     * nearer to its column of wall particles than to any other, so that
     * the heat of a column arrives as a uniform flux over the patch of
     * wall it stands for.
     *
     * Each interface point belongs to its nearest wall particle, which is
     * one of the first row behind the wall; a particle deeper in the
     * column deposits into the footprint of the first-row particle
     * nearest to the interface point nearest to it. The shares are the
     * points' quadrature weights over the footprint's: a column's heat
     * is spread as a flux, and the shares of every particle sum to one
     * (nothing is lost or made). A column that owns no point (the mould's
     * faces coarser than the particle spacing) deposits into the footprint
     * of the column owning its nearest point; a particle whose nearest
     * point has no particle within two spacings deposits at that point.
     *
     * Heat put on the nearest point alone piles a spacing's worth of heat
     * onto one quadrature point where the faces are finer than the spacing:
     * an 8 mm channel of A356 in sand at dp = 1 mm on 0.5 mm faces then
     * showed hot spots of 746 °C under a 700 °C melt every millimetre,
     * with 615 °C between them (docs/verification.md).
     */
    template <int dim>
    class InterfaceFootprints
    {
    public:
      /**
       * The footprints of wall particles at @p particle [m], each with its
       * nearest interface point @p nearest_point, over the interface
       * points @p points [m] with quadrature weights @p weights (m in 2D,
       * m^2 in 3D), for the particle spacing @p dp [m]. @p periodic and
       * @p period: the scene's periodic directions and their [lower,
       * upper) [m].
       */
      InterfaceFootprints(
        const std::vector<sph::Vec<dim>>              &particle,
        const std::vector<unsigned int>               &nearest_point,
        const std::vector<std::array<double, dim>>    &points,
        const std::vector<double>                     &weights,
        double                                         dp,
        const std::array<bool, dim>                   &periodic,
        const std::pair<sph::Vec<dim>, sph::Vec<dim>> &period);

      /// Number of wall particles.
      std::size_t
      n_particles() const
      {
        return start.size() - 1;
      }

      /// The interface points and shares of particle @p s.
      std::pair<const unsigned int *, const double *>
      shares(const std::size_t s, std::size_t &n) const
      {
        n = start[s + 1] - start[s];
        return {point.data() + start[s], share.data() + start[s]};
      }

      /**
       * Add @p value times the shares of particle @p s into
       * @p per_point (one entry per interface point).
       */
      void
      spread(const std::size_t    s,
             const double         value,
             std::vector<double> &per_point) const
      {
        for (std::size_t k = start[s]; k < start[s + 1]; ++k)
          per_point[point[k]] += value * share[k];
      }

      /// Number of particles whose nearest interface point has no particle
      /// within two spacings (they deposit at that point).
      std::size_t
      n_without_footprint() const
      {
        return n_fallback;
      }

    private:
      std::vector<std::size_t>  start;
      std::vector<unsigned int> point;
      std::vector<double>       share;
      std::size_t               n_fallback = 0;
    };
  } // namespace coupling
} // namespace sphcast

#endif
