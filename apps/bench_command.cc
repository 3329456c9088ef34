// `sphcast bench [NAME...]`: speed against error. Each benchmark writes CSV
// and JSON rows into the results directory, with the machine and the
// command in bench.json "meta"; scripts/plot_bench.py turns them into the
// log-log plots and scripts/update_docs.py into the docs tables.
#include "benchmarks.h"
#include "commands.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mpi.h>
#include <nlohmann/json.hpp>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/input_error.h>
#include <thread>
#include <unistd.h>

namespace sphcast
{
  namespace
  {
    /// @p s as a CSV field: quoted when it holds a comma or a quote.
    std::string
    csv_field(const std::string &s)
    {
      if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
      std::string q = "\"";
      for (const char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
      return q + "\"";
    }

    /// First line of /proc/cpuinfo's "model name", MemTotal, load average.
    nlohmann::json
    machine()
    {
      nlohmann::json m;
      m["cores"] = std::thread::hardware_concurrency();
      std::ifstream cpu("/proc/cpuinfo");
      std::string   line;
      while (std::getline(cpu, line))
        if (line.rfind("model name", 0) == 0)
          {
            m["cpu"] = line.substr(line.find(':') + 2);
            break;
          }
      std::ifstream mem("/proc/meminfo");
      while (std::getline(mem, line))
        if (line.rfind("MemTotal:", 0) == 0)
          {
            m["memory_bytes"] = 1024. * std::stod(line.substr(9));
            break;
          }
      char host[256] = {};
      if (gethostname(host, sizeof(host) - 1) == 0)
        m["host"] = host;
      return m;
    }

    double
    load_average()
    {
      std::ifstream in("/proc/loadavg");
      double        l = -1.;
      in >> l;
      return l;
    }

    /// The benchmarks the command line names (when it names none, all but
    /// those run only on request); InputError for an unknown name.
    std::vector<Benchmark>
    select_benchmarks(const CommandLine &cl)
    {
      const auto             all = benchmarks();
      std::vector<Benchmark> selected;
      if (cl.arguments.empty())
        for (const auto &b : all)
          if (!b.on_request || cl.quick)
            selected.push_back(b);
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
      return selected;
    }

    /// What the results were measured with: command, machine, date, load.
    nlohmann::json
    bench_meta(const CommandLine &cl, const std::string &dir, const int n_ranks)
    {
      std::string command = "sphcast bench";
      if (cl.quick)
        command += " --quick";
      if (cl.threads > 0)
        command += " --threads " + std::to_string(cl.threads);
      for (const auto &a : cl.arguments)
        command += " " + a;
      command += " --output " + dir;
      if (n_ranks > 1)
        command = "mpirun -np " + std::to_string(n_ranks) + " " + command;
      const std::time_t now = std::time(nullptr);
      char              date[64];
      std::strftime(date,
                    sizeof(date),
                    "%Y-%m-%dT%H:%M:%S%z",
                    std::localtime(&now));
      nlohmann::json meta = {{"command", command},
                             {"quick", cl.quick},
                             {"machine", machine()},
                             {"mpi_ranks", n_ranks},
                             {"threads", cl.threads},
                             {"date", date},
                             {"load_average_start", load_average()}};
#ifdef SPHCAST_VERSION
      meta["version"] = SPHCAST_VERSION;
#endif
      return meta;
    }

    /**
     * Print @p table of benchmark @p b and write it as DIR/NAME.csv and
     * DIR/NAME.json (with @p meta and the wall time @p wall [s]); returns
     * its rows as JSON.
     */
    nlohmann::json
    report_table(const Benchmark      &b,
                 const BenchTable     &table,
                 const std::string    &dir,
                 const nlohmann::json &meta,
                 const double          wall)
    {
      const bool     labelled = !table.label_column.empty();
      nlohmann::json rows     = nlohmann::json::array();
      for (std::size_t i = 0; i < table.rows.size(); ++i)
        {
          const auto    &row = table.rows[i];
          nlohmann::json r   = nlohmann::json::object();
          if (labelled)
            {
              r[table.label_column] = table.labels[i];
              std::cout << "  " << table.labels[i];
            }
          for (std::size_t c = 0; c < table.columns.size(); ++c)
            {
              r[table.columns[c]] = row[c];
              std::cout << "  " << table.columns[c] << '=' << row[c];
            }
          rows.push_back(r);
          std::cout << std::endl;
        }
      write_file_atomically(
        (std::filesystem::path(dir) / (b.name + ".csv")).string(),
        [&table, labelled](std::ostream &out) {
          if (labelled)
            out << table.label_column << ',';
          for (std::size_t c = 0; c < table.columns.size(); ++c)
            out << (c ? "," : "") << table.columns[c];
          out << '\n';
          out.precision(10);
          for (std::size_t i = 0; i < table.rows.size(); ++i)
            {
              if (labelled)
                out << csv_field(table.labels[i]) << ',';
              const auto &row = table.rows[i];
              for (std::size_t c = 0; c < row.size(); ++c)
                out << (c ? "," : "") << row[c];
              out << '\n';
            }
        });
      write_file_atomically(
        (std::filesystem::path(dir) / (b.name + ".json")).string(),
        [&](std::ostream &out) {
          const nlohmann::json doc = {{"benchmark", b.name},
                                      {"description", b.description},
                                      {"wall_time_s", wall},
                                      {"meta", meta},
                                      {"rows", rows}};
          out << doc.dump(2) << '\n';
        });
      return rows;
    }

    /// Merge @p all_rows into DIR/bench.json, so that `sphcast bench NAME`
    /// adds to a full run's results instead of dropping them.
    void
    merge_bench_json(const std::string    &dir,
                     const nlohmann::json &all_rows,
                     const nlohmann::json &meta)
    {
      const auto     json_path = std::filesystem::path(dir) / "bench.json";
      nlohmann::json doc       = nlohmann::json::object();
      if (std::ifstream in(json_path); in)
        try
          {
            doc = nlohmann::json::parse(in);
          }
        catch (const std::exception &)
          {
            doc = nlohmann::json::object();
          }
      if (!doc.contains("benchmarks") || !doc["benchmarks"].is_object())
        doc = {{"benchmarks", nlohmann::json::object()},
               {"meta", nlohmann::json::object()}};
      for (const auto &[name, rows] : all_rows.items())
        {
          doc["benchmarks"][name] = rows;
          doc["meta_of"][name]    = meta;
        }
      doc["meta"] = meta;
      write_file_atomically(json_path.string(), [&doc](std::ostream &out) {
        out << doc.dump(2) << '\n';
      });
    }
  } // namespace

  int
  run_bench_command(const CommandLine &cl)
  {
    const std::vector<Benchmark> selected = select_benchmarks(cl);
    // Under mpirun (mould_fem on 2 ranks) every rank measures, rank 0
    // reports.
    int rank = 0, n_ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &n_ranks);
    const bool        report = rank == 0;
    const std::string dir =
      cl.output_directory.empty() ? "results/bench" : cl.output_directory;
    if (report)
      std::filesystem::create_directories(dir);
    nlohmann::json meta = bench_meta(cl, dir, n_ranks);

    nlohmann::json all_rows   = nlohmann::json::object();
    nlohmann::json wall_times = nlohmann::json::object();
    int            n_failed   = 0;
    for (const auto &b : selected)
      {
        if (report)
          std::cout << "bench " << b.name << ": " << b.description << std::endl;
        const auto start = std::chrono::steady_clock::now();
        BenchTable table;
        try
          {
            table = b.run(cl);
          }
        catch (const std::exception &e)
          {
            // One broken benchmark must not cost the others their results.
            if (report)
              std::cout << "  FAILED: " << e.what() << std::endl;
            all_rows[b.name] = {{"error", e.what()}};
            ++n_failed;
            continue;
          }
        wall_times[b.name] = std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - start)
                               .count();
        if (report)
          all_rows[b.name] =
            report_table(b, table, dir, meta, wall_times[b.name]);
      }
    if (!report)
      return n_failed == 0 ? 0 : 1;
    meta["load_average_end"]       = load_average();
    meta["benchmark_wall_times_s"] = wall_times;
    merge_bench_json(dir, all_rows, meta);
    std::cout << "results in " << dir << std::endl;
    return n_failed == 0 ? 0 : 1;
  }
} // namespace sphcast
