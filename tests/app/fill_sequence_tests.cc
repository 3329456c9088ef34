// The fill's indicators of the run: the fill sequence (fill_sequence.csv,
// summary.json last_to_fill), when melt first covers each lattice site of
// the fill region, and the free surface's history (front_meetings.csv,
// summary.json front_meetings and surface_exposure_max_s).
#include <cmath>
#include <command_runner.h>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

using namespace sphcast::testing;

namespace
{
  /// Rows of a CSV of numbers, header dropped.
  std::vector<std::vector<double>>
  read_rows(const std::string &path, std::string &header)
  {
    std::ifstream                    in(path);
    std::vector<std::vector<double>> rows;
    std::getline(in, header);
    for (std::string line; std::getline(in, line);)
      {
        std::vector<double> v;
        std::stringstream   row(line);
        for (std::string cell; std::getline(row, cell, ',');)
          v.push_back(std::stod(cell));
        rows.push_back(v);
      }
    return rows;
  }

  nlohmann::json
  read_json(const std::string &path)
  {
    std::ifstream     in(path);
    std::stringstream t;
    t << in.rdbuf();
    return nlohmann::json::parse(t.str());
  }
} // namespace

// A closed 20 x 20 mm box filled from below: a 4 mm inlet in the middle of
// its floor (a bottom gate) pushes the melt up at 0.3 m/s until the box's
// 400 lattice sites are in (0.333 s). The level rises from the floor, so
// the fill times grow with height, and the last site filled is a top
// corner, where a die caster puts the vent.
TEST(FillSequence, BoxFilledFromBelowFillsLastAtTheTop)
{
  const std::string dir = fresh_directory("fill_sequence_box");
  write_text(dir + "/case.prm",
             "set Dimension = 2\n"
             "set Case name = bottom_fill\n"
             "subsection Time\n  set End time = 0.5\nend\n"
             "subsection Output\n  set Interval = 0.1\n"
             "  set Probe interval = 0.005\nend\n"
             "subsection Geometry\n  set Particle spacing = 0.001\n"
             "  set Container boxes = 0,0 : 0.02,0.02\n"
             "  set Domain = -0.005,-0.005 : 0.025,0.025\nend\n"
             "subsection Inflow\n  set Inlets = 0.01,0 : 0,1 : 0.002\n"
             "  set Speed table = 0:0.3, 0.333:0.3, 0.334:0\nend\n"
             "subsection Flow\n  set Enabled = true\nend\n"
             "subsection Probes\n  set Fill region = 0,0 : 0.02,0.02\nend\n");
  const auto r = run_sphcast("run case.prm --output out", dir);
  ASSERT_EQ(r.exit_status, 0) << r.out << r.err;
  std::string header;
  const auto  rows = read_rows(dir + "/out/fill_sequence.csv", header);
  EXPECT_EQ(header, "x_m,y_m,fill_time_s");
  ASSERT_EQ(rows.size(), 400u);

  // Mean fill time of the bottom, middle and top thirds.
  double      sum[3] = {0., 0., 0.};
  std::size_t n[3] = {0, 0, 0}, never = 0;
  for (const auto &v : rows)
    {
      ASSERT_EQ(v.size(), 3u);
      if (std::isnan(v[2]))
        {
          ++never;
          continue;
        }
      const int third = std::min(2, static_cast<int>(v[1] / (0.02 / 3.)));
      sum[third] += v[2];
      ++n[third];
    }
  ASSERT_GT(n[0], 0u);
  ASSERT_GT(n[1], 0u);
  ASSERT_GT(n[2], 0u);
  const double bottom = sum[0] / n[0], middle = sum[1] / n[1],
               top = sum[2] / n[2];
  std::printf("fill sequence: mean fill time bottom %.3f s, middle %.3f s, "
              "top %.3f s; %zu of 400 sites never filled\n",
              bottom,
              middle,
              top,
              never);
  EXPECT_LT(bottom, middle);
  EXPECT_LT(middle, top);
  EXPECT_LT(never, 12u);

  const auto s = read_json(dir + "/out/summary.json");
  ASSERT_TRUE(s["last_to_fill"].is_object()) << s.dump(1);
  const auto &last = s["last_to_fill"];
  // A top corner: the level reaches the lid last where its two walls meet.
  const double x = last["position_m"][0].get<double>(),
               y = last["position_m"][1].get<double>();
  EXPECT_GT(y, 0.02 - 2e-3) << last.dump();
  EXPECT_TRUE(x < 2e-3 || x > 0.02 - 2e-3) << last.dump();
  EXPECT_EQ(last["sites_never_filled"].get<std::size_t>(), never);
  // The last site's time is the sequence's latest.
  double latest = 0.;
  for (const auto &v : rows)
    if (!std::isnan(v[2]))
      latest = std::max(latest, v[2]);
  EXPECT_NEAR(last["time_s"].get<double>(), latest, 1e-9 * latest);
}

// A level rising quietly up a 10 mm tube, pushed at 0.1 m/s by an inlet
// across its floor: its surface stays flat and is never folded, so no
// fronts meet; the particles that ride the surface up are exposed for the
// whole rise; the meetings' file has its columns and no row.
TEST(FillSequence, QuietlyRisingLevelFoldsNothing)
{
  const std::string dir = fresh_directory("fill_quiet_rise");
  write_text(dir + "/case.prm",
             "set Dimension = 2\n"
             "set Case name = quiet_rise\n"
             "subsection Time\n  set End time = 0.15\nend\n"
             "subsection Output\n  set Interval = 0.05\n"
             "  set Probe interval = 0.005\nend\n"
             "subsection Geometry\n  set Particle spacing = 0.0005\n"
             "  set Container boxes = 0,0 : 0.01,0.02\n"
             "  set Domain = -0.005,-0.005 : 0.015,0.025\nend\n"
             "subsection Inflow\n  set Inlets = 0.005,0 : 0,1 : 0.0045\n"
             "  set Speed table = 0:0.1\nend\n"
             "subsection Flow\n  set Enabled = true\nend\n"
             "subsection Probes\n  set Fill region = 0,0 : 0.01,0.02\nend\n");
  const auto r = run_sphcast("run case.prm --output out", dir);
  ASSERT_EQ(r.exit_status, 0) << r.out << r.err;
  std::string header;
  const auto  rows = read_rows(dir + "/out/front_meetings.csv", header);
  EXPECT_EQ(header,
            "id,time_s,x_m,y_m,temperature_C,solid_fraction,"
            "surface_exposure_s");
  EXPECT_TRUE(rows.empty()) << rows.size() << " meetings";
  const auto s = read_json(dir + "/out/summary.json");
  ASSERT_TRUE(s["front_meetings"].is_object()) << s.dump(1);
  EXPECT_EQ(s["front_meetings"]["particles"].get<std::size_t>(), 0u);
  EXPECT_TRUE(s["front_meetings"]["first_time_s"].is_null());
  EXPECT_TRUE(s["front_meetings"]["coldest"].is_null());
  const double exposed = s["surface_exposure_max_s"].get<double>();
  std::printf("quiet rise: %zu meetings; longest at the surface %.4f s of "
              "0.15 s\n",
              rows.size(),
              exposed);
  EXPECT_GT(exposed, 0.9 * 0.15);
  EXPECT_LE(exposed, 0.15 + 1e-12);
}
