#ifndef sphcast_prepare_starter_case_h
#define sphcast_prepare_starter_case_h

#include <ostream>
#include <sphcast/prepare/mould_builder.h>
#include <sphcast/prepare/prepare_settings.h>
#include <string>

namespace sphcast
{
  namespace prepare
  {
    /**
     * The case `sphcast run` takes for a prepared mould, every choice
     * derived from the geometry and written down with its reason:
     * - the particle spacing from the thinnest wall, among the few near it
     *   the one that puts most of the cavity's axis-aligned wall half a
     *   spacing from the lattice (as dummy-particle walls want);
     * - the pour: a disc of 0.6 of the radius inscribed in the inlet face
     *   (the ladle's stream, clear of the cup's walls), at the pouring
     *   speed or at half the sprue's choke if that is less, for as long as
     *   the cavity takes (the pouring cup to half its height), then the
     *   melt settles and rests;
     * - the run ends when the casting is solid (Time/Stop when solid), with
     *   an End time of three times Chvorinov's estimate for the largest
     *   modulus (the part's or a gating shape's) as the backstop;
     * - materials, mould boundaries and probes.
     */
    class StarterCase
    {
    public:
      /**
       * Derive the choices from @p settings and the built @p mould (both
       * copied).
       * @throws sphcast::InputError for a material the library lacks or an
       *   inlet too narrow for a pouring disc at the spacing.
       */
      StarterCase(const PrepareSettings &settings, const PreparedMould &mould);

      /// Particle spacing dp [m].
      double particle_spacing = 0.;
      /// Fraction of the cavity's axis-aligned wall area that the lattice
      /// puts half a spacing from its particles [-].
      double aligned_fraction = 0.;
      /// Inlet disc: centre [m], inward direction, radius [m].
      Point3 inlet_centre{}, inlet_direction{};
      double inlet_radius = 0.;
      /// The disc's lattice sites times dp^2: the area the inflow pours
      /// through [m^2].
      double disc_area = 0.;
      /// Speed through the inlet disc [m/s]: Case/Pouring speed, or less
      /// where the sprue's choke takes less.
      double pouring_speed = 0.;
      /// What the sprue's narrowest section takes in free fall at the
      /// fill's smallest head, from the inlet to the highest point of the
      /// part, runners, gates, risers and overflows [m^3/s] (0: no sprue
      /// shape).
      double choke_rate = 0.;
      /// Volume to pour [m^3] and when the pour stops [s].
      double pour_volume = 0., pour_time = 0.;
      /// Flow/End time: the pour and 0.5 s of settling [s].
      double flow_end_time = 0.;
      /// Chvorinov's estimate for the largest modulus and the case's End
      /// time [s].
      double chvorinov_time = 0., end_time = 0.;
      /// The largest modulus V/A of the part and its gating shapes but the
      /// pouring cup [m].
      double modulus = 0.;
      /// Chvorinov's mould constant B of t = B (V/A)^2 [s/m^2].
      double mould_constant = 0.;
      /// Expected melt particles in the full cavity.
      double n_melt_particles = 0.;

      /**
       * Write the case to @p file; @p msh_name and @p stl_name are the mesh
       * and the cavity, relative to the case's folder.
       */
      void
      write(const std::string &file,
            const std::string &msh_name,
            const std::string &stl_name) const;

      /**
       * For a die: write the stand-alone mould case @p file (`sphcast
       * mould`), die cycling on the same mesh to its periodic state: the
       * cavity wall follows the phases of a die-casting cycle (fill,
       * solidification, die open, spray, closed), the cooling channels
       * take water, probes 1 mm behind the cavity wall in each half.
       */
      void
      write_die_cycling(const std::string &file,
                        const std::string &msh_name) const;

      /// A JSON object of the choices and the geometry (prepare.json).
      std::string
      report_json() const;

    private:
      /// The Mesh, Materials and Boundary subsections of `subsection
      /// Mould`: the outer faces at @p outer_temperature [°C] by convection
      /// @p outer_htc [W/(m^2 K)] and radiation @p emissivity (0: none),
      /// the cooling channels with water.
      void
      write_mould_groups(std::ostream      &o,
                         const std::string &msh_name,
                         double             outer_temperature,
                         double             outer_htc,
                         double             emissivity) const;

      PrepareSettings settings;
      PreparedMould   mould;
    };
  } // namespace prepare
} // namespace sphcast

#endif
