#ifndef sphcast_sph_thermal_property_table_h
#define sphcast_sph_thermal_property_table_h

#include <sphcast/common/units.h>
#include <vector>

namespace sphcast
{
  namespace sph
  {
    /**
     * A temperature-dependent material property, piecewise linear in T,
     * constant beyond the first and last point.
     *
     * Abscissae are temperatures [K] in non-decreasing order. A temperature
     * may appear twice: that is a jump, used for a pure metal whose solid and
     * liquid values differ at the melting point; value(T, w) then blends the
     * two sides with the weight @p w of the upper one (the liquid fraction),
     * so that a particle on the melting plateau gets the mixture value.
     *
     * integral() gives the exact integral of the piecewise-linear function
     * from a reference temperature (273.15 K), which turns a c_p(T) table
     * into sensible enthalpy [J/kg] without quadrature error.
     */
    class ThermalPropertyTable
    {
    public:
      /// Reference temperature of integral(): 0 °C [K].
      static constexpr double reference_temperature = zero_celsius_in_kelvin;

      /// An empty table; valid() is false.
      ThermalPropertyTable() = default;

      /// A constant property @p value [any unit].
      explicit ThermalPropertyTable(double value);

      /**
       * Table through the points (@p temperatures [K], @p values). Throws
       * std::invalid_argument for mismatched or empty arrays, decreasing
       * temperatures, a temperature repeated more than twice, or a
       * non-finite entry.
       */
      ThermalPropertyTable(const std::vector<double> &temperatures,
                           const std::vector<double> &values);

      /// Whether the table holds at least one point.
      bool
      valid() const
      {
        return !t.empty();
      }

      /// Value at @p T [K]; at a jump, the upper (liquid) side.
      double
      value(double T) const;

      /**
       * Value at @p T [K]; at a jump, `(1 - w) lower + w upper` with
       * @p upper_weight w in [0, 1].
       */
      double
      value(double T, double upper_weight) const;

      /// Exact integral of the table from reference_temperature to @p T [K]
      /// [unit * K].
      double
      integral(double T) const;

      /**
       * The temperature [K] at which integral() equals @p target: the exact
       * inverse of the piecewise-quadratic integral. Requires positive
       * values (a c_p table), which make the integral strictly increasing.
       */
      double
      inverse_integral(double target) const;

      /// Smallest value of the table.
      double
      min_value() const;

      /// Largest value of the table.
      double
      max_value() const;

      /// The temperatures [K].
      const std::vector<double> &
      temperatures() const
      {
        return t;
      }

      /// The values.
      const std::vector<double> &
      values() const
      {
        return v;
      }

    private:
      std::vector<double> t;
      std::vector<double> v;
      /// Integral from t[0] to t[k].
      std::vector<double> cumulative;
      /// Integral from t[0] to reference_temperature.
      double reference_offset = 0.;

      /// Integral from t[0] to @p T, with constant extrapolation.
      double
      integral_from_first(double T) const;
    };
  } // namespace sph
} // namespace sphcast

#endif
