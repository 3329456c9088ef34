// `sphcast verify [NAME...]`: the verification suite as a table and as
// verify.json; exit status 1 if any row fails.
#include "commands.h"
#include "verification_cases.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/input_error.h>

namespace sphcast
{
  int
  run_verify_command(const CommandLine &cl)
  {
    const auto                    all = verification_cases();
    std::vector<VerificationCase> selected;
    if (cl.arguments.empty())
      selected = all;
    for (const auto &name : cl.arguments)
      {
        bool found = false;
        for (const auto &c : all)
          if (c.name == name)
            {
              selected.push_back(c);
              found = true;
            }
        if (!found)
          {
            std::string names;
            for (const auto &c : all)
              names += (names.empty() ? "" : ", ") + c.name;
            throw InputError("command line",
                             "verify " + name,
                             "unknown verification case",
                             names);
          }
      }

    const std::string dir =
      cl.output_directory.empty() ? "results/verify" : cl.output_directory;
    std::filesystem::create_directories(dir);

    std::vector<VerificationCheck> rows;
    nlohmann::json                 cases = nlohmann::json::array();
    std::printf("%-34s %-40s %12s %12s %10s %10s %s\n",
                "case",
                "quantity",
                "value",
                "reference",
                "error",
                "tolerance",
                "pass");
    for (const auto &c : selected)
      {
        const auto   start  = std::chrono::steady_clock::now();
        auto         result = c.run(cl.quick);
        const double wall   = std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - start)
                              .count();
        for (auto &r : result)
          {
            r.wall_time_s = wall;
            std::printf("%-34s %-40s %12.5g %12.5g %10.3g %10.3g %s\n",
                        r.case_name.c_str(),
                        r.quantity.c_str(),
                        r.value,
                        r.reference,
                        r.error,
                        r.tolerance,
                        r.passed() ? "yes" : "NO");
            cases.push_back({{"case", r.case_name},
                             {"quantity", r.quantity},
                             {"value", r.value},
                             {"reference", r.reference},
                             {"error", r.error},
                             {"tolerance", r.tolerance},
                             {"pass", r.passed()},
                             {"wall_time_s", wall}});
            rows.push_back(r);
          }
        std::fflush(stdout);
      }

    unsigned int n_failed = 0;
    for (const auto &r : rows)
      n_failed += r.passed() ? 0 : 1;
    const nlohmann::json doc = {{"checks", cases},
                                {"n_checks", rows.size()},
                                {"n_failed", n_failed},
                                {"quick", cl.quick}};
    write_file_atomically((std::filesystem::path(dir) / "verify.json").string(),
                          [&doc](std::ostream &out) {
                            out << doc.dump(2) << '\n';
                          });
    std::printf("%zu checks, %u failed; verify.json in %s\n",
                rows.size(),
                n_failed,
                dir.c_str());
    return n_failed == 0 && !rows.empty() ? 0 : 1;
  }
} // namespace sphcast
