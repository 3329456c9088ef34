#include "run_output.h"

#include <filesystem>
#include <iostream>
#include <sphcast/common/atomic_file.h>

namespace sphcast
{
  RunOutput::RunOutput(const std::string &directory,
                       const std::string &case_name,
                       const bool         continue_log)
    : dir(directory)
  {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
      throw std::runtime_error("cannot create the output directory " + dir +
                               ": " + ec.message());
    // The log is the one file appended as the run goes: a killed run keeps
    // every line up to the kill, which is what a log is for.
    log_file.open(path("log.txt"),
                  continue_log ? std::ios::app : std::ios::trunc);
    summary_json["case"] = case_name;
  }

  std::string
  RunOutput::path(const std::string &name) const
  {
    return (std::filesystem::path(dir) / name).string();
  }

  void
  RunOutput::write_parameters(const dealii::ParameterHandler &prm) const
  {
    write_file_atomically(path("parameters.prm"), [&prm](std::ostream &out) {
      prm.print_parameters(out, dealii::ParameterHandler::ShortPRM);
    });
  }

  void
  RunOutput::log(const std::string &line)
  {
    std::cout << line << '\n' << std::flush;
    log_file << line << '\n' << std::flush;
  }

  CsvSeries &
  RunOutput::csv(const std::string              &name,
                 const std::vector<std::string> &columns)
  {
    auto it = series.find(name);
    if (it == series.end())
      it = series
             .emplace(name,
                      std::make_unique<CsvSeries>(path(name + ".csv"), columns))
             .first;
    return *it->second;
  }

  void
  RunOutput::flush_csv() const
  {
    for (const auto &s : series)
      s.second->flush();
  }

  void
  RunOutput::write_summary() const
  {
    write_file_atomically(path("summary.json"), [this](std::ostream &out) {
      out << summary_json.dump(2) << '\n';
    });
  }
} // namespace sphcast
