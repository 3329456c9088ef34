// MouldBuilder: moulds built around parts whose volumes, areas and groups
// are known exactly (boxes, whose mesh faces are the geometry), the mesh
// read back by deal.II, and every refusal with its parameter.
#include <box_surface.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <filesystem>
#include <fstream>
#include <gmsh.h>
#include <gtest/gtest.h>
#include <sphcast/common/input_error.h>
#include <sphcast/prepare/mould_builder.h>

using namespace sphcast::prepare;

namespace
{
  const std::string out_dir = std::string(SPHCAST_TEST_OUTPUT_DIR) + "/prepare";

  /// A closed, outward box surface [lo, hi] written as STL to @p file.
  void
  write_box_stl(const std::string &file,
                const Point3      &lo,
                const Point3      &hi,
                const bool         inward = false)
  {
    auto t = sphcast::testing::box_triangles(lo, hi);
    if (inward)
      for (auto &tri : t)
        std::swap(tri[1], tri[2]);
    std::filesystem::create_directories(
      std::filesystem::path(file).parent_path());
    // Written directly: TriangleSurface::write_stl writes outward surfaces.
    std::ofstream o(file);
    o << "solid box\n";
    for (const auto &tri : t)
      {
        o << "facet normal 0 0 0\nouter loop\n";
        for (const auto &p : tri)
          o << "vertex " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        o << "endloop\nendfacet\n";
      }
    o << "endsolid box\n";
  }

  /// A sand mould around the plate 100 x 20 x 40 mm with a 20 x 40 x 20 mm
  /// box sprue standing on it (the inlet at y = 60 mm), margin 20 mm.
  PrepareSettings
  plate_with_sprue(const std::string &name)
  {
    PrepareSettings s;
    s.input_file = out_dir + "/" + name + ".prm";
    s.case_name  = name;
    s.part_file  = out_dir + "/" + name + "_part.stl";
    write_box_stl(s.part_file, {0, 0, 0}, {0.1, 0.02, 0.04});
    s.gating         = {{"Sprue",
                         {Shape::parse("box: 0.04,0.02,0.01 : 0.06,0.06,0.03",
                               s.input_file,
                               "Gating/Sprue",
                               1)}}};
    s.margin         = 0.02;
    s.mould_material = "silica_sand";
    return s;
  }

  /// Read @p msh into deal.II; its measure [m^3].
  double
  mesh_volume(const std::string &msh)
  {
    dealii::Triangulation<3> tria;
    dealii::GridIn<3>        in;
    in.attach_triangulation(tria);
    std::ifstream f(msh);
    in.read_msh(f);
    EXPECT_TRUE(tria.all_reference_cells_are_hyper_cube());
    return dealii::GridTools::volume(tria);
  }

  /// The InputError of building @p s, or an empty parameter if none.
  std::pair<std::string, std::string>
  refusal(const PrepareSettings &s)
  {
    const std::string msh = out_dir + "/" + s.case_name + ".msh";
    const std::string stl = out_dir + "/" + s.case_name + "_cavity.stl";
    std::filesystem::remove(msh);
    std::filesystem::remove(stl);
    try
      {
        MouldBuilder(s).build(msh, stl, [](const PreparedMould &) {});
      }
    catch (const sphcast::InputError &e)
      {
        EXPECT_FALSE(std::filesystem::exists(msh)) << "written before refusing";
        EXPECT_FALSE(std::filesystem::exists(stl)) << "written before refusing";
        return {e.parameter, e.what()};
      }
    return {"", ""};
  }
} // namespace

TEST(MouldBuilder, SandMouldAroundAPlateAndSprueHasTheExactVolumesAndGroups)
{
  const PrepareSettings s        = plate_with_sprue("plate_sprue");
  const std::string     msh      = out_dir + "/plate_sprue.msh";
  const std::string     stl      = out_dir + "/plate_sprue_cavity.stl";
  bool                  accepted = false;
  const PreparedMould   m =
    MouldBuilder(s).build(msh, stl, [&](const PreparedMould &) {
      accepted = true;
    });
  EXPECT_TRUE(accepted);
  // Plate 8e-5 m^3 and sprue 1.6e-5 m^3; planar faces make the mesh exact.
  EXPECT_NEAR(m.cavity_volume, 9.6e-5, 1e-15);
  EXPECT_NEAR(m.part_volume, 8e-5, 1e-15);
  EXPECT_EQ(m.cavity.check(), "");
  // The inlet is the sprue's 20 x 20 mm top, on the mould's top face.
  EXPECT_NEAR(m.inlet_area, 4e-4, 1e-15);
  EXPECT_NEAR(m.inlet_centre[0], 0.05, 1e-12);
  EXPECT_NEAR(m.inlet_centre[1], 0.06, 1e-12);
  EXPECT_NEAR(m.inlet_centre[2], 0.02, 1e-12);
  // Wall: the plate's 0.0136 m^2 less the sprue's foot, plus its sides.
  EXPECT_NEAR(m.cavity_wall_area, 0.0136 - 4e-4 + 4 * 0.02 * 0.04, 1e-14);
  EXPECT_NEAR(m.thinnest_wall, 0.02, 1e-9);
  // Block 140 x 80 x 80 mm, flush with the sprue on top, less the cavity.
  const double sand = 0.14 * 0.08 * 0.08 - 9.6e-5;
  ASSERT_EQ(m.group_volume.count("sand"), 1u);
  EXPECT_NEAR(m.group_volume.at("sand"), sand, 1e-12);
  EXPECT_EQ(m.boundaries,
            (std::vector<std::string>{"cavity", "inlet", "outer"}));
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].second, "silica_sand");
  EXPECT_GT(m.n_cells, 100u);
  // deal.II reads the hexahedra and their volume is the sand's.
  EXPECT_NEAR(mesh_volume(msh), sand, 1e-12);
  // The cavity written for the SPH walls is that surface.
  EXPECT_TRUE(std::filesystem::exists(stl));
}

TEST(MouldBuilder, StepPartGivesTheSameMouldAsItsStl)
{
  PrepareSettings s = plate_with_sprue("step_part");
  // The same plate as a STEP solid, in mm, written by OpenCASCADE.
  s.part_file  = out_dir + "/step_part.step";
  s.part_scale = 0.001;
  gmsh::initialize();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::model::add("part");
  gmsh::model::occ::addBox(0, 0, 0, 100, 20, 40);
  gmsh::model::occ::synchronize();
  gmsh::write(s.part_file);
  gmsh::finalize();
  const PreparedMould m =
    MouldBuilder(s).build(out_dir + "/step_part.msh",
                          out_dir + "/step_part_cavity.stl",
                          [](const PreparedMould &) {});
  EXPECT_NEAR(m.part_volume, 8e-5, 1e-15);
  EXPECT_NEAR(m.part_area, 0.0136, 1e-15);
  EXPECT_NEAR(m.cavity_volume, 9.6e-5, 1e-15);
  EXPECT_NEAR(m.inlet_area, 4e-4, 1e-15);
  EXPECT_NEAR(m.group_volume.at("sand"), 0.14 * 0.08 * 0.08 - 9.6e-5, 1e-12);
}

TEST(MouldBuilder, DieHalvesAndCoolingChannelsAreTheirOwnGroups)
{
  PrepareSettings s = plate_with_sprue("die");
  // A 4 mm plate in z, gated from below (the shot sleeve's face y = -20 mm).
  write_box_stl(s.part_file, {0, 0, 0}, {0.1, 0.04, 0.004});
  s.kind   = MouldKind::die;
  s.gating = {
    {"Gates",
     {Shape::parse(
       "box: 0.04,-0.02,0 : 0.06,0,0.004", s.input_file, "Gating/Gates", 1)}}};
  s.inlet_axis     = 1;
  s.inlet_sign     = -1;
  s.parting_axis   = 2;
  s.parting_value  = 0.002;
  s.mould_material = "h13_steel";
  // Through the whole die along z, 10 mm above the plate.
  s.channels = {Shape::parse("cylinder: 0.05,0.05,-0.05 : 0,0,0.1 : 0.004",
                             s.input_file,
                             "Mould/Cooling channels",
                             1)};
  const PreparedMould m = MouldBuilder(s).build(out_dir + "/die.msh",
                                                out_dir + "/die_cavity.stl",
                                                [](const PreparedMould &) {});
  EXPECT_NEAR(m.cavity_volume, 0.1 * 0.04 * 0.004 + 0.02 * 0.02 * 0.004, 1e-15);
  EXPECT_NEAR(m.inlet_area, 0.02 * 0.004, 1e-15);
  // Block x -20 ... 120, y -20 (flush) ... 60, z -20 ... 24 mm; the
  // channel is a hole through its 44 mm.
  const double block   = 0.14 * 0.08 * 0.044;
  const double channel = M_PI * 0.004 * 0.004 * 0.044;
  ASSERT_EQ(m.group_volume.count("moving_half"), 1u);
  ASSERT_EQ(m.group_volume.count("fixed_half"), 1u);
  EXPECT_NEAR(m.group_volume.at("moving_half") +
                m.group_volume.at("fixed_half"),
              block - m.cavity_volume - channel,
              1e-9 * block);
  // The parting plane halves the channel and the 4 mm cavity.
  EXPECT_NEAR(m.group_volume.at("moving_half"),
              0.14 * 0.08 * 0.022 - m.cavity_volume / 2 - channel / 2,
              1e-9 * block);
  EXPECT_EQ(
    m.boundaries,
    (std::vector<std::string>{"cavity", "inlet", "outer", "cooling_channel"}));
}

TEST(MouldBuilder, ChillIsItsOwnMaterialGroup)
{
  PrepareSettings s = plate_with_sprue("chill");
  // 10 mm of chill against the plate's far end.
  s.chills              = {Shape::parse(
    "box: 0.1,0,0 : 0.11,0.02,0.04", s.input_file, "Mould/Chills", 1)};
  const PreparedMould m = MouldBuilder(s).build(out_dir + "/chill.msh",
                                                out_dir + "/chill_cavity.stl",
                                                [](const PreparedMould &) {});
  ASSERT_EQ(m.group_volume.count("chill"), 1u);
  EXPECT_NEAR(m.group_volume.at("chill"), 0.01 * 0.02 * 0.04, 1e-15);
  EXPECT_NEAR(m.group_volume.at("sand"),
              0.14 * 0.08 * 0.08 - 9.6e-5 - 8e-6,
              1e-12);
  bool copper = false;
  for (const auto &mat : m.materials)
    copper = copper || (mat.first == "chill" && mat.second == "copper");
  EXPECT_TRUE(copper);
}

TEST(MouldBuilder, BadGeometryIsRefusedWithItsParameterBeforeAnythingIsWritten)
{
  {
    // A riser floating 10 mm above the plate.
    PrepareSettings s = plate_with_sprue("floating_riser");
    s.gating.push_back(
      {"Risers",
       {Shape::parse("cylinder: 0.015,0.03,0.02 : 0,0.01,0 : 0.005",
                     s.input_file,
                     "Gating/Risers",
                     1)}});
    const auto r = refusal(s);
    EXPECT_EQ(r.first, "Gating/Risers, item 1") << r.second;
    EXPECT_NE(r.second.find("does not touch"), std::string::npos) << r.second;
  }
  {
    PrepareSettings s = plate_with_sprue("parting_nothing");
    s.kind            = MouldKind::die;
    s.parting_axis    = 2;
    s.parting_value   = 0.05; // the cavity spans z = 0 ... 40 mm
    const auto r      = refusal(s);
    EXPECT_EQ(r.first, "Mould/Parting plane") << r.second;
    EXPECT_NE(r.second.find("passes through nothing"), std::string::npos)
      << r.second;
  }
  {
    PrepareSettings s = plate_with_sprue("chill_apart");
    s.chills          = {Shape::parse(
      "box: 0.105,0,0 : 0.11,0.02,0.04", s.input_file, "Mould/Chills", 1)};
    const auto r      = refusal(s);
    EXPECT_EQ(r.first, "Mould/Chills, item 1") << r.second;
    EXPECT_NE(r.second.find("does not touch the cavity"), std::string::npos)
      << r.second;
  }
  {
    PrepareSettings s = plate_with_sprue("channel_through_cavity");
    s.kind            = MouldKind::die;
    s.channels   = {Shape::parse("cylinder: 0.02,0.01,-0.05 : 0,0,0.2 : 0.003",
                               s.input_file,
                               "Mould/Cooling channels",
                               1)};
    const auto r = refusal(s);
    EXPECT_EQ(r.first, "Mould/Cooling channels, item 1") << r.second;
    EXPECT_NE(r.second.find("cuts the cavity"), std::string::npos) << r.second;
  }
  {
    PrepareSettings s = plate_with_sprue("inward_part");
    write_box_stl(s.part_file, {0, 0, 0}, {0.1, 0.02, 0.04}, true);
    const auto r = refusal(s);
    EXPECT_EQ(r.first, "Part/File") << r.second;
    EXPECT_NE(r.second.find("inward"), std::string::npos) << r.second;
  }
}
