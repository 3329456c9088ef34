// `sphcast bench [NAME...]`: speed against error. Each benchmark writes CSV
// and JSON rows into the results directory; scripts/plot_bench.py turns them
// into the log-log plots and docs tables.
#include "benchmarks.h"
#include "commands.h"

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/input_error.h>

namespace sphcast
{
  int
  run_bench_command(const CommandLine &cl)
  {
    const auto             all = benchmarks();
    std::vector<Benchmark> selected;
    if (cl.arguments.empty())
      selected = all;
    for (const auto &name : cl.arguments)
      {
        bool found = false;
        for (const auto &b : all)
          if (b.name == name)
            {
              selected.push_back(b);
              found = true;
            }
        if (!found)
          {
            std::string names;
            for (const auto &b : all)
              names += (names.empty() ? "" : ", ") + b.name;
            throw InputError("command line",
                             "bench " + name,
                             "unknown benchmark",
                             names);
          }
      }
    const std::string dir =
      cl.output_directory.empty() ? "results/bench" : cl.output_directory;
    std::filesystem::create_directories(dir);

    nlohmann::json all_rows = nlohmann::json::object();
    for (const auto &b : selected)
      {
        std::cout << "bench " << b.name << ": " << b.description << std::endl;
        const BenchTable table = b.run(cl);
        nlohmann::json   rows  = nlohmann::json::array();
        for (const auto &row : table.rows)
          {
            nlohmann::json r = nlohmann::json::object();
            for (std::size_t c = 0; c < table.columns.size(); ++c)
              r[table.columns[c]] = row[c];
            rows.push_back(r);
            for (std::size_t c = 0; c < row.size(); ++c)
              std::cout << (c ? "  " : "  ") << table.columns[c] << '='
                        << row[c];
            std::cout << std::endl;
          }
        all_rows[b.name] = rows;
        write_file_atomically(
          (std::filesystem::path(dir) / (b.name + ".csv")).string(),
          [&table](std::ostream &out) {
            for (std::size_t c = 0; c < table.columns.size(); ++c)
              out << (c ? "," : "") << table.columns[c];
            out << '\n';
            out.precision(10);
            for (const auto &row : table.rows)
              {
                for (std::size_t c = 0; c < row.size(); ++c)
                  out << (c ? "," : "") << row[c];
                out << '\n';
              }
          });
      }
    write_file_atomically((std::filesystem::path(dir) / "bench.json").string(),
                          [&all_rows](std::ostream &out) {
                            out << all_rows.dump(2) << '\n';
                          });
    std::cout << "results in " << dir << std::endl;
    return 0;
  }
} // namespace sphcast
