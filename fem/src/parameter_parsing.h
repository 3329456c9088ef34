#ifndef sphcast_fem_parameter_parsing_h
#define sphcast_fem_parameter_parsing_h

// Internal to sphcast_fem: what the readers of `subsection Mould` (settings,
// materials, boundaries) share.
#include <sphcast/common/input_error.h>
#include <sphcast/fem/piecewise_linear.h>
#include <stdexcept>
#include <string>

namespace sphcast
{
  namespace fem
  {
    namespace internal
    {
      /**
       * Parse the number or table @p text of @p parameter, add @p x_offset to
       * its abscissae and @p y_offset to its values (°C to K), and check its
       * values against @p lower_bound (excluded when @p bound_is_strict).
       * Throws InputError(@p file, @p parameter, ..., @p allowed).
       */
      inline PiecewiseLinear
      parse_table(const std::string &file,
                  const std::string &parameter,
                  const std::string &text,
                  const double       x_offset,
                  const double       y_offset,
                  const double       lower_bound,
                  const bool         bound_is_strict,
                  const std::string &allowed)
      {
        PiecewiseLinear f;
        try
          {
            f = PiecewiseLinear::parse(text, x_offset, y_offset);
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, parameter, e.what(), allowed);
          }
        const double m = f.min_value();
        if (m < lower_bound || (bound_is_strict && m == lower_bound))
          throw InputError(file,
                           parameter,
                           "value out of range in '" + text + "'",
                           allowed);
        return f;
      }

    } // namespace internal
  }   // namespace fem
} // namespace sphcast

#endif
