#ifndef sphcast_apps_run_output_h
#define sphcast_apps_run_output_h

#include <deal.II/base/parameter_handler.h>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sphcast/common/csv_series.h>
#include <string>

namespace sphcast
{
  /**
   * The output directory of one run: the parameters used, a log, CSV time
   * series, ParaView series and `summary.json`. Created only after the input
   * has been validated, so bad input writes nothing. Every file is written
   * atomically.
   */
  class RunOutput
  {
  public:
    /// Create @p directory (and parents) for the case @p case_name; with
    /// @p continue_log (restart) the log is appended to, not truncated.
    RunOutput(const std::string &directory,
              const std::string &case_name,
              bool               continue_log = false);

    /// The directory [path].
    const std::string &
    directory() const
    {
      return dir;
    }

    /// Path of @p name inside the directory.
    std::string
    path(const std::string &name) const;

    /// Write the complete parameter set used as `parameters.prm`.
    void
    write_parameters(const dealii::ParameterHandler &prm) const;

    /// Write one line to the log file and to standard output.
    void
    log(const std::string &line);

    /// A CSV series `name.csv`, created on first use with @p columns.
    CsvSeries &
    csv(const std::string &name, const std::vector<std::string> &columns);

    /// Flush every CSV series to disk.
    void
    flush_csv() const;

    /// The contents of `summary.json`, to be filled by the command.
    nlohmann::json &
    summary()
    {
      return summary_json;
    }

    /// Write `summary.json` (atomically).
    void
    write_summary() const;

  private:
    std::string                                       dir;
    std::ofstream                                     log_file;
    std::map<std::string, std::unique_ptr<CsvSeries>> series;
    nlohmann::json                                    summary_json;
  };
} // namespace sphcast

#endif
