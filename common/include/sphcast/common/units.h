#ifndef sphcast_common_units_h
#define sphcast_common_units_h

namespace sphcast
{
  /**
   * 0 °C in kelvin [K]. sphcast computes in kelvin throughout; inputs,
   * logs and output columns for people use °C, and convert at the edge
   * with the functions below, so that the offset is written down once.
   */
  constexpr double zero_celsius_in_kelvin = 273.15;

  /// The temperature @p celsius [°C] in kelvin [K].
  constexpr double
  celsius_to_kelvin(const double celsius)
  {
    return celsius + zero_celsius_in_kelvin;
  }

  /// The temperature @p kelvin [K] in °C [°C].
  constexpr double
  kelvin_to_celsius(const double kelvin)
  {
    return kelvin - zero_celsius_in_kelvin;
  }
} // namespace sphcast

#endif
