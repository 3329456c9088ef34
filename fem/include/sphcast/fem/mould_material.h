#ifndef sphcast_fem_mould_material_h
#define sphcast_fem_mould_material_h

#include <map>
#include <sphcast/common/units.h>
#include <sphcast/fem/piecewise_linear.h>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace sphcast
{
  namespace fem
  {
    /// Reference temperature of the stored energy: 0 °C [K].
    constexpr double energy_reference_temperature = zero_celsius_in_kelvin;

    /**
     * Thermal properties of one mould material: constant density and
     * temperature-dependent conductivity and specific heat, each a
     * piecewise-linear table in T [K].
     *
     * A case defines or overrides one in a `Mould/Material N` subsection
     * (declare_parameters(), parse_parameters()); the tables there are
     * written in °C.
     */
    struct MouldMaterial
    {
      /// Library or user name.
      std::string name;
      /// Density [kg/m^3].
      double density = 0.;
      /// Thermal conductivity k(T) [W/(m K)], T in K.
      PiecewiseLinear conductivity;
      /// Specific heat capacity c_p(T) [J/(kg K)], T in K.
      PiecewiseLinear specific_heat;

      /**
       * Specific energy e(T) = integral of c_p from 0 °C to @p T [J/kg];
       * exact for the piecewise-linear c_p, so that the stored energy the
       * solver reports and the one it conserves are the same quantity.
       */
      double
      specific_energy(const double T) const
      {
        return specific_heat.integral(energy_reference_temperature, T);
      }

      /**
       * Change of specific energy from @p T_from to @p T_to, e(T_to) -
       * e(T_from) [J/kg], computed as one integral of c_p over the short
       * interval rather than as the difference of two energies of the size
       * of the whole content (which would lose the digits of a small step).
       */
      double
      specific_energy_change(const double T_from, const double T_to) const
      {
        return specific_heat.integral(T_from, T_to);
      }

      /// Whether k and c_p are constant (the heat equation is then linear).
      bool
      is_linear() const
      {
        return conductivity.is_constant() && specific_heat.is_constant();
      }

      /// Declare the entries of one `Material N` subsection; @p prm is
      /// inside that subsection.
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read one `Material N` subsection (@p prm inside it, declared by
       * declare_parameters()), whose input path is @p path (e.g.
       * `Mould/Material 1`). An empty `Name` leaves the section unused and
       * returns false. Otherwise this becomes the material `Name`: the
       * entries given, the others from `Base` (or from the material of the
       * same name) in @p known, the library and the sections read before;
       * returns true. Throws sphcast::InputError(@p file, `PATH/ENTRY`, ...)
       * for an unknown base, a missing property of a new material or a value
       * out of range.
       */
      bool
      parse_parameters(dealii::ParameterHandler                   &prm,
                       const std::string                          &file,
                       const std::string                          &path,
                       const std::map<std::string, MouldMaterial> &known);
    };

    /**
     * The built-in material library, by name: silica_sand (linear forms
     * k = 0.65 - 2.5e-4 T[°C], c_p = 900 + 0.25 T[°C], tabulated on
     * 0..1500 °C), h13_steel, copper, a356_solid, a356_liquid and water
     * (values and their sources: docs/model.md, Materials). A case may
     * override any of them.
     */
    std::map<std::string, MouldMaterial>
    mould_material_library();

    /// The names of mould_material_library(), comma-separated, in
    /// alphabetical order (for documentation and error messages).
    std::string
    mould_material_library_names();
  } // namespace fem
} // namespace sphcast

#endif
