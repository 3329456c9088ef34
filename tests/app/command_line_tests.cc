// The front door: --help, --version, params.
#include <command_runner.h>
#include <gtest/gtest.h>
#include <sstream>
#include <vector>

using namespace sphcast::testing;

TEST(CommandLine, HelpListsEverySubCommand)
{
  const auto r = run_sphcast("--help", fresh_directory("help"));
  EXPECT_EQ(r.exit_status, 0);
  for (const char *c : {"run",
                        "mould",
                        "verify",
                        "bench",
                        "params",
                        "--set",
                        "--threads",
                        "--output",
                        "--version"})
    EXPECT_NE(r.out.find(c), std::string::npos) << c;
}

TEST(CommandLine, VersionPrintsTheVersion)
{
  const auto r = run_sphcast("--version", fresh_directory("version"));
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_EQ(r.out.rfind("sphcast ", 0), 0u) << r.out;
}

TEST(CommandLine, ParamsDocumentsEveryParameter)
{
  for (const std::string which : {"run", "mould"})
    {
      const auto r = run_sphcast("params " + which, fresh_directory("params"));
      ASSERT_EQ(r.exit_status, 0) << r.err;
      EXPECT_NE(r.out.find("Time/End time = 1.0"), std::string::npos);
      EXPECT_NE(r.out.find("allowed: [Double 0"), std::string::npos);
      EXPECT_NE(r.out.find("Simulated time at which the run stops [s]"),
                std::string::npos);
      // Every entry: "Section/Name = default", then its allowed values,
      // then a documentation line that is not empty.
      std::istringstream       lines(r.out);
      std::string              line;
      unsigned int             n_entries = 0;
      std::vector<std::string> undocumented;
      while (std::getline(lines, line))
        if (!line.empty() && line[0] != ' ' &&
            line.rfind("Parameters of", 0) != 0 &&
            line.find(" = ") != std::string::npos)
          {
            ++n_entries;
            std::string allowed, doc;
            std::getline(lines, allowed);
            std::getline(lines, doc);
            if (allowed.find("    allowed: ") != 0 ||
                doc.find_first_not_of(' ') == std::string::npos)
              undocumented.push_back(line);
          }
      EXPECT_GT(n_entries, 20u);
      EXPECT_TRUE(undocumented.empty())
        << undocumented.size() << " undocumented, first: "
        << (undocumented.empty() ? "" : undocumented.front());
    }
}
