#ifndef sphcast_common_csv_series_h
#define sphcast_common_csv_series_h

#include <string>
#include <vector>

namespace sphcast
{
  /**
   * A time series written as CSV (probe histories, fill fraction, energy
   * ledgers). Rows are kept in memory and the whole file is rewritten
   * atomically by flush(), so a killed run leaves a complete file.
   */
  class CsvSeries
  {
  public:
    /// @param path file to write; @param columns header names with units.
    CsvSeries(const std::string &path, const std::vector<std::string> &columns);

    /// Append one row; its size must equal the number of columns.
    void
    add_row(const std::vector<double> &values);

    /// Rewrite the file with every row so far.
    void
    flush() const;

    /// Number of rows.
    std::size_t
    n_rows() const
    {
      return rows.size();
    }

    /// The path of the file.
    const std::string &
    path() const
    {
      return file;
    }

    /// Every row so far (a checkpoint stores them).
    const std::vector<std::vector<double>> &
    all_rows() const
    {
      return rows;
    }

    /// Replace the rows (restart: the rows up to the checkpoint, so those a
    /// killed run wrote after it vanish at the next flush()).
    void
    restore_rows(std::vector<std::vector<double>> restored)
    {
      rows = std::move(restored);
    }

  private:
    std::string                      file;
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;
  };
} // namespace sphcast

#endif
