#ifndef sphcast_prepare_prepare_settings_h
#define sphcast_prepare_prepare_settings_h

#include <array>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace sphcast
{
  namespace prepare
  {
    /// A point or a vector in the case's frame [m].
    using Point3 = std::array<double, 3>;

    /**
     * One solid primitive of the gating, a chill or a cooling channel, in
     * the case's frame [m]. Written in the input as
     * - `box: x0,y0,z0 : x1,y1,z1` (two opposite corners),
     * - `cylinder: x,y,z : dx,dy,dz : r` (the centre of one end, the axis
     *   vector to the other end's centre, the radius),
     * - `cone: x,y,z : dx,dy,dz : r0 : r1` (radius r0 at the first end, r1
     *   at the other; a pouring cup is a cone widening upwards).
     */
    struct Shape
    {
      /// Which primitive.
      enum class Kind
      {
        box,
        cylinder,
        cone
      };
      Kind kind = Kind::box;
      /// box: lower corner; cylinder and cone: centre of the first end [m].
      Point3 a{};
      /// box: upper corner; cylinder and cone: axis to the second end [m].
      Point3 b{};
      /// Radii of the two ends [m] (a cylinder has r0 = r1).
      double r0 = 0., r1 = 0.;
      /// The parameter it came from and its place in the list, for messages
      /// (`Gating/Risers, item 2`).
      std::string origin;

      /**
       * Parse one item of a shape list.
       * @throws sphcast::InputError (file @p file, parameter @p parameter)
       *   for a malformed item, a zero extent or a non-positive radius.
       */
      static Shape
      parse(const std::string &text,
            const std::string &file,
            const std::string &parameter,
            unsigned int       index);

      /// The extent of the shape along axis @p d: {min, max} [m].
      std::array<double, 2>
      extent(int d) const;

      /// Volume [m^3].
      double
      volume() const;

      /**
       * The area through which the shape cools as a feeder on a casting
       * [m^2]: all of it but the face it stands on (a box's lower face
       * along y, a cylinder's or a cone's first end).
       */
      double
      cooling_area() const;
    };

    /// What surrounds the cavity.
    enum class MouldKind
    {
      /// A sand box with a margin around the cavity, poured from the top.
      sand,
      /// A steel die in two halves split by a parting plane, with cooling
      /// channels, filled through a gate on one of its faces.
      die
    };

    /**
     * Everything `sphcast prepare` reads from its input file: the part, the
     * gating, the mould and the starter case's choices. Declared and parsed
     * here, next to the code that uses it (MouldBuilder, StarterCase).
     *
     * The frame is the case's: metres, y up (gravity along -y), the part
     * placed by `Part/Scale` and `Part/Translation`, every shape given
     * directly in that frame.
     */
    struct PrepareSettings
    {
      /// The input file, for messages and for resolving relative paths.
      std::string input_file;
      /// `Case name`: names the outputs (`NAME.msh`, `NAME_cavity.stl`,
      /// `NAME.prm`).
      std::string case_name;

      /// Part surface: STL (closed, oriented) or STEP (read by OpenCASCADE),
      /// resolved against the input file's folder.
      std::string part_file;
      /// Part/Scale: the part file's unit in metres (0.001 for mm).
      double part_scale = 1.;
      /// Part/Translation, applied after the scale [m].
      Point3 part_translation{};

      /// The gating: every shape becomes cavity, fused with the part. Each
      /// list is one role (pouring cup, sprue, runners, gates, risers,
      /// overflows) so that messages and the report can name them.
      std::vector<std::pair<std::string, std::vector<Shape>>> gating;
      /// Gating/Gating file: the user's own gating as a closed STL (in the
      /// part's unit and placement), fused like the primitives; empty: none.
      std::string gating_file;

      MouldKind kind = MouldKind::sand;
      /// Mould/Margin: mould material around the cavity's bounding box [m].
      double margin = 0.04;
      /// Mould/Chills: boxes or cylinders of chill material [m]; each must
      /// touch the cavity.
      std::vector<Shape> chills;
      /// Mould/Chill material: the library material of the chills.
      std::string chill_material = "copper";
      /// Mould/Mould material: the library material of the sand or die.
      std::string mould_material;
      /// Mould/Cooling channels (die only): cylinders drilled through the
      /// die [m]; none may cut the cavity.
      std::vector<Shape> channels;
      /// Mould/Parting plane (die only): axis (0, 1, 2) and coordinate [m]
      /// of the plane that splits the die into its halves; axis -1: none.
      int    parting_axis  = -1;
      double parting_value = 0.;
      /// Mould/Inlet side: the mould face the melt enters through, as axis
      /// and sign (sand: top, +y; die: the shot sleeve's face). The mould
      /// box ends flush with the cavity there, so the cavity's faces in
      /// that plane are the opening.
      int inlet_axis = 1;
      int inlet_sign = 1;
      /// Mould/Cell size: the mould's cells far from the cavity [m]; 0:
      /// the margin.
      double cell_size = 0.;
      /// Mould/Cavity cell size: the mould's cells at the cavity wall [m];
      /// 0: the cavity's thinnest wall, at most a third of the margin.
      double cavity_cell_size = 0.;

      /// Case/Particles across the thinnest wall: sets the particle spacing
      /// dp (the wall from ray casting the cavity surface).
      double particles_across = 6.;
      /// Case/Particle spacing [m]; 0: from the line above.
      double particle_spacing = 0.;
      /// Case/Alloy: the melt material of the library (A356).
      std::string alloy = "A356";
      /// Case/Pouring temperature [°C].
      double pouring_temperature = 700.;
      /// Case/Initial mould temperature [°C].
      double mould_temperature = 20.;
      /// Case/Pouring speed: the melt's speed through the inlet [m/s].
      double pouring_speed = 0.3;
      /// Case/Interfacial heat transfer coefficient [W/(m^2 K)].
      double ihtc = 500.;
      /// Case/Melt probes and Case/Mould probes: `name: x, y, z; ...` [m].
      std::string melt_probes, mould_probes;

      /// Declare every entry (top level and subsections).
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read @p prm (declared by declare_parameters()) from @p file.
       * @throws sphcast::InputError for every value a prepare cannot use.
       */
      void
      parse_parameters(dealii::ParameterHandler &prm, const std::string &file);
    };
  } // namespace prepare
} // namespace sphcast

#endif
