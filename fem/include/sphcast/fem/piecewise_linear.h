#ifndef sphcast_fem_piecewise_linear_h
#define sphcast_fem_piecewise_linear_h

#include <string>
#include <vector>

namespace sphcast
{
  namespace fem
  {
    /**
     * A function of one variable given by a table of points and linear
     * interpolation between them, held constant outside the table. Used for
     * temperature-dependent properties (k(T), c_p(T), abscissa in K) and for
     * time histories of boundary data (abscissa in s).
     *
     * A single value makes a constant. Held-constant ends (rather than linear
     * extrapolation) keep a property table from going negative when a case
     * leaves the range the data were measured in.
     */
    class PiecewiseLinear
    {
    public:
      /// The constant @p value (any unit).
      PiecewiseLinear(const double value = 0.);

      /**
       * The table (@p x[i], @p y[i]); @p x must be strictly increasing and
       * non-empty, otherwise std::invalid_argument.
       */
      PiecewiseLinear(const std::vector<double> &x,
                      const std::vector<double> &y);

      /**
       * Parse `VALUE` or `X1: Y1, X2: Y2, ...` and add @p x_offset to every
       * abscissa and @p y_offset to every value (°C to K). Throws
       * std::invalid_argument with a readable message for malformed text.
       */
      static PiecewiseLinear
      parse(const std::string &text,
            const double       x_offset = 0.,
            const double       y_offset = 0.);

      /// The value at @p x.
      double
      value(const double x) const;

      /// The derivative at @p x (0 outside the table and for a constant).
      double
      slope(const double x) const;

      /**
       * The exact integral of the function from @p a to @p b. Within one
       * piece of the table it is the trapezoid of the two values, so that a
       * short interval keeps its relative precision.
       */
      double
      integral(const double a, const double b) const;

      /// Whether the function is the same everywhere.
      bool
      is_constant() const;

      /// Smallest value of the table.
      double
      min_value() const;

      /// Abscissae of the table.
      const std::vector<double> &
      abscissae() const
      {
        return xs;
      }

      /// Values of the table.
      const std::vector<double> &
      values() const
      {
        return ys;
      }

    private:
      /// Integral from the first abscissa to @p x.
      double
      primitive(const double x) const;

      std::vector<double> xs;
      std::vector<double> ys;
      /// primitive() at each abscissa.
      std::vector<double> cumulative;
    };
  } // namespace fem
} // namespace sphcast

#endif
