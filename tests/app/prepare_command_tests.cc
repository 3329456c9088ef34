// `sphcast prepare` then `sphcast run`: a part STL to a solidified 3D
// casting, and the refusals of bad geometry in one line.
#include <box_surface.h>
#include <command_runner.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace sphcast::testing;

namespace
{
  /// A box part [lo, hi] in mm as ASCII STL; @p drop_last leaves it open.
  std::string
  box_stl(const std::array<double, 3> &lo,
          const std::array<double, 3> &hi,
          const bool                   drop_last = false)
  {
    auto triangles = box_triangles(lo, hi);
    if (drop_last)
      triangles.pop_back();
    std::ostringstream o;
    o << "solid part\n";
    for (const auto &t : triangles)
      {
        o << "facet normal 0 0 0\nouter loop\n";
        for (const auto &p : t)
          o << "vertex " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        o << "endloop\nendfacet\n";
      }
    o << "endsolid part\n";
    return o.str();
  }

  /// A 48 x 12 x 32 mm plate with a 20 x 20 mm sprue standing on its end,
  /// up to y = 60 mm, at dp = 4 mm (about 600 melt particles).
  const std::string small_plate      = R"(set Case name = small_plate
subsection Part
  set File  = plate.stl
  set Scale = 0.001
end
subsection Gating
  set Sprue = box: 0.028,0.012,0.006 : 0.048,0.06,0.026
)";
  const std::string small_plate_rest = R"(end
subsection Mould
  set Margin = 0.02
end
subsection Case
  set Particle spacing = 0.004
  set Melt probes  = centre = 0.024,0.006,0.016
  set Mould probes = below: 0.024, -0.005, 0.016
end
)";

  nlohmann::json
  read_json(const std::string &file)
  {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  }
} // namespace

TEST(PrepareCommand, SmallPlateFromItsStlToASolidCasting)
{
  const std::string dir = fresh_directory("prepare_small_plate");
  write_text(dir + "/plate.stl", box_stl({0, 0, 0}, {48, 12, 32}));
  write_text(dir + "/plate.prm", small_plate + small_plate_rest);
  const auto p = run_sphcast("prepare plate.prm --output prep", dir);
  ASSERT_EQ(p.exit_status, 0) << p.err;
  for (const auto *f : {"small_plate.prm",
                        "small_plate.msh",
                        "small_plate_cavity.stl",
                        "prepare.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/prep/" + f)) << f;
  const auto prepared = read_json(dir + "/prep/prepare.json");
  // Plate 18 432 mm^3 and sprue 20 x 48 x 20 mm: planar, so exact.
  EXPECT_NEAR(prepared["cavity_volume_m3"].get<double>(), 3.7632e-5, 1e-15);
  EXPECT_NEAR(prepared["thinnest_wall_m"].get<double>(), 0.012, 1e-9);
  EXPECT_NEAR(prepared["particle_spacing_m"].get<double>(), 0.004, 1e-15);

  // The prepared case runs as written, from the pour to the solid casting,
  // and stops there.
  const auto r =
    run_sphcast("run small_plate.prm --output ../run", dir + "/prep");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_EQ(s["leaked_particles"].get<long>(), 0);
  ASSERT_TRUE(s["fill_time_s"].is_number()) << "the plate never filled";
  ASSERT_TRUE(s["time_to_full_solidification_s"].is_number())
    << "the casting never became solid";
  const double solid = s["time_to_full_solidification_s"].get<double>();
  EXPECT_NEAR(s["end_time_s"].get<double>(), solid, 1e-9)
    << "Time/Stop when solid did not stop the run";
  EXPECT_LT(solid, prepared["end_time_s"].get<double>());
  EXPECT_EQ(s["mass_balance_relative_error"].get<double>(), 0.);
  EXPECT_LT(std::abs(s["energy_balance_relative_error"].get<double>()), 1e-9);
  // Chvorinov's rule with ideal contact is the fastest a sand mould
  // freezes; the interface resistance (500 W/m^2K) and the 20 mm of sand
  // heating through make the casting slower, not twice as slow.
  const double chvorinov = prepared["chvorinov_time_s"].get<double>();
  EXPECT_GT(solid, chvorinov);
  EXPECT_LT(solid, 2. * chvorinov);
  // The sprue (modulus 4.5 mm) stands on the plate's end (3.7 mm): the
  // hot spot, last to freeze, is in the sprue's footprint, not in the
  // plate's far end.
  ASSERT_TRUE(s["last_to_freeze"].is_object());
  // (Its crossing is interpolated within the last step.)
  const double last = s["last_to_freeze"]["solid_time_s"].get<double>();
  EXPECT_LE(last, solid);
  EXPECT_GT(last, 0.9 * solid);
  const double x = s["last_to_freeze"]["position_m"][0].get<double>();
  EXPECT_GT(x, 0.028);
  EXPECT_LT(x, 0.048);
}

TEST(PrepareCommand, GatingThatMissesThePartIsRefusedInOneLine)
{
  const std::string dir = fresh_directory("prepare_floating_riser");
  write_text(dir + "/plate.stl", box_stl({0, 0, 0}, {48, 12, 32}));
  write_text(dir + "/plate.prm",
             small_plate +
               "  set Risers = cylinder: 0.01,0.02,0.016 : 0,0.01,0 : 0.005\n" +
               small_plate_rest);
  const auto r = run_sphcast("prepare plate.prm --output prep", dir);
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("plate.prm: Gating/Risers, item 1"), std::string::npos)
    << r.err;
  EXPECT_NE(r.err.find("does not touch the part"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/prep"));
}

TEST(PrepareCommand, OpenPartIsRefusedWithThePlace)
{
  const std::string dir = fresh_directory("prepare_open_part");
  write_text(dir + "/plate.stl", box_stl({0, 0, 0}, {48, 12, 32}, true));
  write_text(dir + "/plate.prm", small_plate + small_plate_rest);
  const auto r = run_sphcast("prepare plate.prm --output prep", dir);
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("Part/File"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is not closed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(") m"), std::string::npos) << "no place: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/prep"));
}

// A prepared die, cycled on its own mesh: the cycle-to-cycle change of the
// die temperatures shrinks towards the periodic state.
TEST(PrepareCommand, PreparedDieCyclesTowardsItsPeriodicState)
{
  const std::string dir = fresh_directory("prepare_die_cycling");
  write_text(dir + "/plate.stl", box_stl({0, 0, 0}, {60, 40, 4}));
  write_text(dir + "/die.prm", R"(set Case name = small_die
subsection Part
  set File  = plate.stl
  set Scale = 0.001
end
subsection Gating
  set Gates = box: 0.02,-0.02,0 : 0.04,0,0.004
end
subsection Mould
  set Kind             = die
  set Margin           = 0.03
  set Parting plane    = z = 0.002
  set Cooling channels = cylinder: 0.015,0.055,-0.04 : 0,0,0.09 : 0.004; cylinder: 0.045,0.055,-0.04 : 0,0,0.09 : 0.004
end
subsection Case
  set Particle spacing = 0.001
end
)");
  const auto p = run_sphcast("prepare die.prm --output prep", dir);
  ASSERT_EQ(p.exit_status, 0) << p.err;
  ASSERT_TRUE(std::filesystem::exists(dir + "/prep/small_die_cycling.prm"));
  const auto r = run_sphcast("mould small_die_cycling.prm --output ../cycles "
                             "--set \"Mould/Die cycling/Number of cycles=6\"",
                             dir + "/prep");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto s = read_json(dir + "/cycles/summary.json");
  EXPECT_LT(std::abs(s["energy_balance_relative_error"].get<double>()), 1e-9);
  const auto &cycles = s["cycles"];
  ASSERT_EQ(cycles.size(), 6u);
  const double first = cycles[1]["max_change_K"].get<double>();
  const double last  = cycles[5]["max_change_K"].get<double>();
  EXPECT_GT(first, 5.) << "the die hardly heats";
  EXPECT_LT(last, 0.5 * first) << "no approach to a periodic state";
  // The die surface behind the cavity ends every cycle between the spray
  // (30 °C) and the melt (660 °C).
  for (const auto &c : cycles)
    for (const auto *probe : {"die_surface_below", "die_surface_above"})
      {
        const double T = c["probes_C"][probe].get<double>();
        EXPECT_GT(T, 30.) << probe;
        EXPECT_LT(T, 660.) << probe;
      }
}
