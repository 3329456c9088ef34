#ifndef sphcast_fem_mould_boundary_h
#define sphcast_fem_mould_boundary_h

#include <sphcast/common/units.h>
#include <sphcast/fem/piecewise_linear.h>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace sphcast
{
  namespace fem
  {
    /// What a boundary condition prescribes.
    enum class BoundaryType
    {
      /// No heat flow.
      adiabatic,
      /// Prescribed temperature T(t).
      temperature,
      /// Prescribed heat flux q(t) into the mould [W/m^2].
      heat_flux,
      /// q = h(t) (T_inf(t) - T) + eps sigma (T_inf^4 - T^4).
      convection,
      /// q = eps sigma (T_inf^4 - T^4).
      radiation,
      /// Convection to the coolant of a channel: h(t), T_coolant(t).
      cooling_channel,
      /// Melt in contact through an interfacial heat-transfer coefficient:
      /// q = h(t) (T_melt(t) - T).
      melt_contact
    };

    /// The input name of @p type (`convection`, `cooling channel`, ...).
    std::string
    boundary_type_name(const BoundaryType type);

    /**
     * One boundary condition, applied to every boundary named in @p names.
     *
     * It reads itself from a `Mould/Boundary N` subsection
     * (declare_parameters(), parse_parameters()) or, in stand-alone mould
     * runs, from `Mould/Cavity` (declare_cavity_parameters(),
     * parse_cavity_parameters()). Temperatures are given in °C and held in
     * K.
     */
    struct MouldBoundary
    {
      /// Where it came from in the input, e.g. `Mould/Boundary 2`.
      std::string parameter_path;
      /// Boundary names (gmsh physical names or generated names).
      std::vector<std::string> names;
      /// The kind of condition.
      BoundaryType type = BoundaryType::adiabatic;
      /// Prescribed, ambient, coolant or melt temperature T(t) [K]; 20 °C
      /// unless given.
      PiecewiseLinear temperature = PiecewiseLinear(celsius_to_kelvin(20.));
      /// Heat flux into the mould q(t) [W/m^2].
      PiecewiseLinear heat_flux = PiecewiseLinear(0.);
      /// Heat-transfer coefficient h(t) [W/(m^2 K)].
      PiecewiseLinear heat_transfer_coefficient = PiecewiseLinear(0.);
      /// Emissivity for radiation (also added to convection when > 0) [-].
      double emissivity = 0.;

      /// Declare the entries of one `Boundary N` subsection; @p prm is
      /// inside that subsection.
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read one `Boundary N` subsection (@p prm inside it, declared by
       * declare_parameters()), whose input path is @p path (e.g.
       * `Mould/Boundary 2`). An empty `Name` leaves @p names empty and the
       * section unused; otherwise the type, temperature, heat flux,
       * heat-transfer coefficient and emissivity are read and checked.
       * Throws sphcast::InputError(@p file, `PATH/ENTRY`, ...). Whether
       * a boundary is named twice is for the caller, who sees all sections.
       */
      void
      parse_parameters(dealii::ParameterHandler &prm,
                       const std::string        &file,
                       const std::string        &path);

      /// Declare the entries of `Mould/Cavity` (stand-alone runs: the melt
      /// temperature history and the IHTC); @p prm is inside it.
      static void
      declare_cavity_parameters(dealii::ParameterHandler &prm);

      /**
       * Read `Mould/Cavity` (@p prm inside it) into this condition, whose
       * input path is @p path: a melt temperature history makes it
       * melt_contact with the interfacial heat-transfer coefficient; an
       * empty one leaves it as it is (adiabatic). @p names are the caller's
       * (the cavity boundaries). Throws sphcast::InputError.
       */
      void
      parse_cavity_parameters(dealii::ParameterHandler &prm,
                              const std::string        &file,
                              const std::string        &path);
    };
  } // namespace fem
} // namespace sphcast

#endif
