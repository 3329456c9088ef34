// The front door: --help, --version, params.
#include <command_runner.h>
#include <gtest/gtest.h>

using namespace sphcast::testing;

TEST(CommandLine, HelpListsEverySubCommand)
{
  const auto r = run_sphcast("--help", fresh_directory("help"));
  EXPECT_EQ(r.exit_status, 0);
  for (const char *c : {"run", "mould", "verify", "bench", "params", "--set",
                        "--threads", "--output", "--version"})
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
      // deal.II's Text format: each entry with its default, its pattern
      // (the allowed range) and its documentation.
      EXPECT_NE(r.out.find("End time"), std::string::npos);
      EXPECT_NE(r.out.find("[Double 0"), std::string::npos);
      EXPECT_NE(r.out.find("Simulated time at which the run stops [s]"),
                std::string::npos);
      // No entry without documentation: every "set X = Y" line of the Text
      // output is followed by its documentation.
      std::istringstream lines(r.out);
      std::string        line, previous;
      unsigned int       n_entries = 0, n_undocumented = 0;
      std::vector<std::string> block;
      while (std::getline(lines, line))
        {
          if (line.find("set ") != std::string::npos &&
              line.find(" = ") != std::string::npos)
            {
              ++n_entries;
              std::string next;
              std::getline(lines, next); // (Possible values: ...)
              if (next.find("(") == std::string::npos)
                ++n_undocumented;
              std::string doc;
              std::getline(lines, doc);
              if (doc.find_first_not_of(" ") == std::string::npos)
                ++n_undocumented;
            }
        }
      EXPECT_GT(n_entries, 5u);
      EXPECT_EQ(n_undocumented, 0u);
    }
}
