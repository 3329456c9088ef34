// Heat and solidification input: units converted at the door, contradictory
// settings rejected with the file, the parameter and what is allowed.
#include "case_input.h"
#include "heat_parameters.h"

#include <command_runner.h>
#include <gtest/gtest.h>
#include <sphcast/common/input_error.h>

using namespace sphcast;

namespace
{
  sph::HeatSettings
  parse(const std::string &text)
  {
    const std::string dir =
      sphcast::testing::fresh_directory("heat_parameters");
    const std::string file = dir + "/case.prm";
    sphcast::testing::write_text(file, text);
    dealii::ParameterHandler prm;
    declare_case_parameters(prm, CaseKind::run);
    read_case_file(prm, file, CommandLine());
    return parse_heat_parameters(prm, file);
  }

  /// The InputError parse() throws for @p text.
  std::string
  rejection(const std::string &text)
  {
    try
      {
        parse(text);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(HeatParameters, TemperaturesAreReadInCelsius)
{
  const auto h = parse("subsection Heat\n set Enabled = true\n"
                       " set Initial melt temperature = 700\nend\n"
                       "subsection Solidification\n set Enabled = true\n"
                       " set Solidus temperature = 557\n"
                       " set Liquidus temperature = 613\nend\n");
  EXPECT_TRUE(h.enabled);
  EXPECT_NEAR(h.initial_temperature, 973.15, 1e-12);
  EXPECT_NEAR(h.solidification.solidus_temperature, 830.15, 1e-12);
  EXPECT_NEAR(h.solidification.liquidus_temperature, 886.15, 1e-12);
}

TEST(HeatParameters, SolidusAboveLiquidusIsRejected)
{
  const std::string e =
    rejection("subsection Heat\n set Enabled = true\nend\n"
              "subsection Solidification\n set Enabled = true\n"
              " set Solidus temperature = 620\n"
              " set Liquidus temperature = 613\nend\n");
  EXPECT_NE(e.find("case.prm"), std::string::npos) << e;
  EXPECT_NE(e.find("Solidification/Solidus temperature"), std::string::npos)
    << e;
  EXPECT_NE(e.find("allowed"), std::string::npos) << e;
}

TEST(HeatParameters, MalformedTableIsRejected)
{
  const std::string e =
    rejection("subsection Heat\n set Enabled = true\n"
              " set Conductivity table = 0:90, banana\nend\n");
  EXPECT_NE(e.find("Heat/Conductivity table"), std::string::npos) << e;
}

TEST(HeatParameters, NegativeTableValueIsRejected)
{
  const std::string e = rejection("subsection Heat\n set Enabled = true\n"
                                  " set Specific heat table = 0:-1000\nend\n");
  EXPECT_NE(e.find("Heat/Specific heat table"), std::string::npos) << e;
}
