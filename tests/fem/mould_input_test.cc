// Mould input: tables, material library, parameter parsing and errors,
// gmsh meshes with named physical groups.
#include "mould_test_cases.h"

#include <deal.II/base/parameter_handler.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <numeric>
#include <sphcast/common/input_error.h>
#include <sphcast/fem/mould_solver.h>

using namespace sphcast::fem;
using namespace sphcast::fem::testing;

TEST(MouldInput, PiecewiseLinearTableAndIntegral)
{
  const PiecewiseLinear f =
    PiecewiseLinear::parse("0: 900, 1500: 1275", 273.15);
  EXPECT_DOUBLE_EQ(f.value(273.15 + 750.), 1087.5);
  EXPECT_DOUBLE_EQ(f.value(0.), 900.);     // held below the table
  EXPECT_DOUBLE_EQ(f.value(5000.), 1275.); // and above
  EXPECT_DOUBLE_EQ(f.slope(500.), 0.25);
  // e(T) = 900 T + 0.125 T^2 (T in °C) inside the table
  const double T = 600.;
  EXPECT_NEAR(f.integral(273.15, 273.15 + T), 900. * T + 0.125 * T * T, 1e-8);
  EXPECT_NEAR(f.integral(273.15 + 1500., 273.15 + 1600.), 127500., 1e-8);
  EXPECT_THROW(PiecewiseLinear::parse("1: 2, 1: 3"), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear::parse("abc"), std::invalid_argument);
  EXPECT_TRUE(PiecewiseLinear::parse("7").is_constant());
}



TEST(MouldInput, SilicaSandFollowsDesignLinearForms)
{
  const auto sand = mould_material_library().at("silica_sand");
  EXPECT_DOUBLE_EQ(sand.density, 1600.);
  EXPECT_NEAR(sand.conductivity.value(273.15 + 400.),
              0.65 - 2.5e-4 * 400.,
              1e-14);
  EXPECT_NEAR(sand.specific_heat.value(273.15 + 400.),
              900. + 0.25 * 400.,
              1e-12);
}



namespace
{
  dealii::ParameterHandler &
  declared(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Dimension", "2", dealii::Patterns::Integer(2, 3));
    declare_mould_parameters(prm, true);
    return prm;
  }

  MouldSettings
  parse(const std::string &text)
  {
    dealii::ParameterHandler prm;
    declared(prm).parse_input_from_string(text);
    return parse_mould_parameters(prm, "case.prm", true);
  }

  std::string
  error_of(const std::string &text)
  {
    try
      {
        parse(text);
      }
    catch (const sphcast::InputError &e)
      {
        return e.parameter + " | " + e.what();
      }
    return "no error";
  }
} // namespace



TEST(MouldInput, ParsesACompleteCase)
{
  const MouldSettings s = parse(R"(
subsection Mould
  set Initial temperature = 150
  set Probes = tc1: 0.01, 0.02; tc2: 0.1, 0.05
  subsection Mesh
    set Block size = 0.2, 0.1
    set Block cells = 20, 10
    set Cavity = 0.05, 0.05, 0.15, 0.1
  end
  subsection Materials
    set Assignment = mould: h13_hot
  end
  subsection Material 1
    set Name = h13_hot
    set Base = h13_steel
    set Thermal conductivity = 20: 24, 600: 28
  end
  subsection Boundary 1
    set Name = left, right, bottom
    set Type = convection
    set Temperature = 0: 20, 60: 40
    set Heat transfer coefficient = 15
    set Emissivity = 0.7
  end
  subsection Cavity
    set Melt temperature = 0: 680, 20: 600
    set Interfacial heat transfer coefficient = 0: 8000, 5: 3000
  end
  subsection Time integration
    set Scheme = theta
    set Theta = 0.5
  end
end
)");
  EXPECT_EQ(s.dim, 2);
  EXPECT_DOUBLE_EQ(s.initial_temperature, 423.15);
  ASSERT_EQ(s.probes.size(), 2u);
  EXPECT_DOUBLE_EQ(s.probes[1].second[1], 0.05);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_DOUBLE_EQ(s.materials[0].second.density, 7800.);
  EXPECT_NEAR(s.materials[0].second.conductivity.value(273.15 + 310.),
              26.,
              1e-12);
  ASSERT_EQ(s.boundaries.size(), 1u);
  EXPECT_EQ(s.boundaries[0].names.size(), 3u);
  EXPECT_DOUBLE_EQ(s.boundaries[0].temperature.value(30.), 303.15);
  EXPECT_EQ(s.cavity_condition.type, BoundaryType::melt_contact);
  EXPECT_DOUBLE_EQ(s.cavity_condition.temperature.value(10.), 273.15 + 640.);
  EXPECT_DOUBLE_EQ(s.theta, 0.5);
  EXPECT_DOUBLE_EQ(s.cavity_upper[1], 0.1);
}



TEST(MouldInput, ErrorsNameTheParameter)
{
  EXPECT_NE(
    error_of(
      "subsection Mould\nsubsection Materials\nset Assignment = mould: cheese\nend\nend\n")
      .find(
        "Mould/Materials/Assignment | case.prm: Mould/Materials/Assignment: unknown material 'cheese' (allowed: a356_liquid"),
    std::string::npos)
    << error_of(
         "subsection Mould\nsubsection Materials\nset Assignment = mould: cheese\nend\nend\n");
  EXPECT_NE(
    error_of(
      "subsection Mould\nsubsection Boundary 2\nset Name = top\nset Heat transfer coefficient = 0: 10, 0: 20\nend\nend\n")
      .find("Mould/Boundary 2/Heat transfer coefficient"),
    std::string::npos)
    << error_of(
         "subsection Mould\nsubsection Boundary 2\nset Name = top\nset Heat transfer coefficient = 0: 10, 0: 20\nend\nend\n");
  EXPECT_NE(error_of("subsection Mould\nset Probes = a: 0.1\nend\n")
              .find("Mould/Probes"),
            std::string::npos)
    << error_of("subsection Mould\nset Probes = a: 0.1\nend\n");
  EXPECT_NE(
    error_of(
      "subsection Mould\nsubsection Boundary 1\nset Name = cavity\nset Type = convection\nend\nend\n")
      .find("is a cavity boundary"),
    std::string::npos)
    << error_of(
         "subsection Mould\nsubsection Boundary 1\nset Name = cavity\nset Type = convection\nend\nend\n");
  EXPECT_NE(
    error_of("subsection Mould\nsubsection Mesh\nset Source = file\nend\nend\n")
      .find("Mould/Mesh/File"),
    std::string::npos)
    << error_of(
         "subsection Mould\nsubsection Mesh\nset Source = file\nend\nend\n");
  EXPECT_NE(
    error_of(
      "subsection Mould\nsubsection Boundary 1\nset Name = top\nset Type = radiation\nend\nend\n")
      .find("Emissivity"),
    std::string::npos)
    << error_of(
         "subsection Mould\nsubsection Boundary 1\nset Name = top\nset Type = radiation\nend\nend\n");
  EXPECT_NE(
    error_of(
      "subsection Mould\nsubsection Material 1\nset Name = foam\nset Density = 30\nend\nend\n")
      .find("Mould/Material 1/Thermal conductivity"),
    std::string::npos)
    << error_of(
         "subsection Mould\nsubsection Material 1\nset Name = foam\nset Density = 30\nend\nend\n");
}



namespace
{
  MouldSettings
  gmsh_case(const int dim)
  {
    MouldSettings s = parse("set Dimension = " + std::to_string(dim) + R"(
subsection Mould
  set Probes = )" +
                            (dim == 2 ? std::string("tc: 0.1, 0.03") :
                                        std::string("tc: 0.1, 0.03, 0.03")) +
                            R"(
  subsection Mesh
    set Source = file
    set File = meshes/mould_chill_)" +
                            std::to_string(dim) + R"(d.msh
    set Scale = 0.001
  end
  subsection Materials
    set Assignment = sand: silica_sand, chill: copper
  end
  subsection Boundary 1
    set Name = outer
    set Type = convection
  end
  subsection Cavity
    set Melt temperature = 680
  end
end
)");
    s.input_file    = std::string(SPHCAST_SOURCE_DIR) + "/input/mould_case.prm";
    s.mesh_file     = std::string(SPHCAST_SOURCE_DIR) +
                  "/input/meshes/mould_chill_" + std::to_string(dim) + "d.msh";
    return s;
  }

  template <int dim>
  std::string
  mesh_error(const MouldSettings &s)
  {
    try
      {
        MouldSolver<dim> solver(s, MPI_COMM_SELF);
      }
    catch (const sphcast::InputError &e)
      {
        return e.what();
      }
    return "no error";
  }
} // namespace



TEST(MouldInput, ReadsGmshMeshWithNamedGroups2d)
{
  MouldSolver<2> solver(gmsh_case(2), MPI_COMM_SELF);
  EXPECT_EQ(solver.n_cells(), 96u);
  const auto &w = solver.interface_weights();
  // cavity 100 mm x 40 mm
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.), 0.28, 1e-14);
  solver.advance(1.);
  // the chill (copper, 20 mm under the cavity) conducts heat away faster
  // than sand: its probe has warmed, which it could not if the material
  // ids were lost
  EXPECT_GT(solver.probe_temperatures()[0], 293.15 + 1e-3);
}



TEST(MouldInput, ReadsGmshMeshWithNamedGroups3d)
{
  MouldSolver<3> solver(gmsh_case(3), MPI_COMM_SELF);
  EXPECT_EQ(solver.n_cells(), 288u);
  const auto &w = solver.interface_weights();
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.), 0.28 * 0.06, 1e-14);
}



TEST(MouldInput, MeshErrors)
{
  MouldSettings s      = gmsh_case(2);
  s.materials[1].first = "riser";
  std::string e        = mesh_error<2>(s);
  EXPECT_NE(e.find("has no material group 'riser'"), std::string::npos) << e;
  EXPECT_NE(e.find("mould_chill_2d.msh"), std::string::npos) << e;

  s                     = gmsh_case(2);
  s.boundaries[0].names = {"outer", "feeder"};
  e                     = mesh_error<2>(s);
  EXPECT_NE(e.find("has no boundary group 'feeder'"), std::string::npos) << e;
  EXPECT_NE(e.find("Mould/Boundary 1/Name"), std::string::npos) << e;

  s = gmsh_case(2);
  s.materials.pop_back();
  e = mesh_error<2>(s);
  EXPECT_NE(e.find("without a material: chill"), std::string::npos) << e;

  s           = gmsh_case(2);
  s.mesh_file = "/nonexistent/mould.msh";
  e           = mesh_error<2>(s);
  EXPECT_NE(e.find("cannot open mesh file"), std::string::npos) << e;

  const std::string bogus =
    std::string(SPHCAST_TEST_OUTPUT_DIR) + "/not_a_mesh.msh";
  std::filesystem::create_directories(SPHCAST_TEST_OUTPUT_DIR);
  std::ofstream(bogus) << "solid cube\nfacet normal 0 0 1\n";
  s.mesh_file = bogus;
  e           = mesh_error<2>(s);
  EXPECT_NE(e.find("is not a gmsh mesh"), std::string::npos) << e;

  s                  = gmsh_case(2);
  s.probes[0].second = {{1., 1., 0.}};
  e                  = mesh_error<2>(s);
  EXPECT_NE(e.find("probe 'tc'"), std::string::npos) << e;
}
