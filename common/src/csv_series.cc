#include <iomanip>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/csv_series.h>
#include <stdexcept>

namespace sphcast
{
  CsvSeries::CsvSeries(const std::string              &path,
                       const std::vector<std::string> &columns)
    : file(path)
    , columns(columns)
  {}

  void
  CsvSeries::add_row(const std::vector<double> &values)
  {
    if (values.size() != columns.size())
      throw std::logic_error("CsvSeries " + file + ": row of " +
                             std::to_string(values.size()) + " values for " +
                             std::to_string(columns.size()) + " columns");
    rows.push_back(values);
  }

  void
  CsvSeries::flush() const
  {
    write_file_atomically(file, [this](std::ostream &out) {
      for (std::size_t c = 0; c < columns.size(); ++c)
        out << (c ? "," : "") << columns[c];
      out << '\n' << std::setprecision(10);
      for (const auto &row : rows)
        {
          for (std::size_t c = 0; c < row.size(); ++c)
            out << (c ? "," : "") << row[c];
          out << '\n';
        }
    });
  }
} // namespace sphcast
