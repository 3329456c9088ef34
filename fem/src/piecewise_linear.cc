// Piecewise-linear tables: properties in T and boundary data in t.
#include <algorithm>
#include <sphcast/common/list_parsing.h>
#include <sphcast/fem/piecewise_linear.h>
#include <stdexcept>

namespace sphcast
{
  namespace fem
  {
    PiecewiseLinear::PiecewiseLinear(const double value)
      : xs{0.}
      , ys{value}
      , cumulative{0.}
    {}



    PiecewiseLinear::PiecewiseLinear(const std::vector<double> &x,
                                     const std::vector<double> &y)
      : xs(x)
      , ys(y)
    {
      if (x.empty() || x.size() != y.size())
        throw std::invalid_argument(
          "a table needs as many values as abscissae");
      for (std::size_t i = 1; i < x.size(); ++i)
        if (!(x[i] > x[i - 1]))
          throw std::invalid_argument("table abscissae must increase strictly");
      cumulative.resize(xs.size(), 0.);
      for (std::size_t i = 1; i < xs.size(); ++i)
        cumulative[i] =
          cumulative[i - 1] + 0.5 * (ys[i] + ys[i - 1]) * (xs[i] - xs[i - 1]);
    }



    PiecewiseLinear
    PiecewiseLinear::parse(const std::string &text,
                           const double       x_offset,
                           const double       y_offset)
    {
      const std::string t = list_parsing::trim(text);
      if (t.empty())
        throw std::invalid_argument("empty value");
      if (t.find(':') == std::string::npos)
        return PiecewiseLinear(list_parsing::to_number(t) + y_offset);
      std::vector<double> x, y;
      for (const auto &entry : list_parsing::to_table(t))
        {
          x.push_back(entry.first + x_offset);
          y.push_back(entry.second + y_offset);
        }
      return PiecewiseLinear(x, y);
    }



    double
    PiecewiseLinear::value(const double x) const
    {
      if (x <= xs.front())
        return ys.front();
      if (x >= xs.back())
        return ys.back();
      const auto   i = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      const double s = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
      return ys[i - 1] + s * (ys[i] - ys[i - 1]);
    }



    double
    PiecewiseLinear::slope(const double x) const
    {
      if (xs.size() < 2 || x < xs.front() || x >= xs.back())
        return 0.;
      const auto i = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      return (ys[i] - ys[i - 1]) / (xs[i] - xs[i - 1]);
    }



    double
    PiecewiseLinear::primitive(const double x) const
    {
      if (x <= xs.front())
        return ys.front() * (x - xs.front());
      if (x >= xs.back())
        return cumulative.back() + ys.back() * (x - xs.back());
      const auto   i  = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      const double dx = x - xs[i - 1];
      const double v  = value(x);
      return cumulative[i - 1] + 0.5 * (ys[i - 1] + v) * dx;
    }



    double
    PiecewiseLinear::integral(const double a, const double b) const
    {
      // Both ends on one linear piece (or both beyond the same end of the
      // table): the trapezoid is exact and keeps the digits of a short
      // interval, which the difference of two primitives of the size of the
      // whole integral from the table's start would lose.
      const auto piece = [this](const double x) {
        return std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
      };
      if (piece(a) == piece(b))
        return 0.5 * (value(a) + value(b)) * (b - a);
      return primitive(b) - primitive(a);
    }



    bool
    PiecewiseLinear::is_constant() const
    {
      return std::all_of(ys.begin(), ys.end(), [&](const double v) {
        return v == ys.front();
      });
    }



    double
    PiecewiseLinear::min_value() const
    {
      return *std::min_element(ys.begin(), ys.end());
    }
  } // namespace fem
} // namespace sphcast
