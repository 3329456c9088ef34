// The melt's heat on a cavity wall whose mould faces are finer than the
// particle spacing: spread over each wall particle's footprint
// (coupling::InterfaceFootprints), not piled onto one quadrature point.
#include <algorithm>
#include <cmath>
#include <command_runner.h>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace sphcast::testing;

namespace
{
  /// The prm text of a 30 x 30 mm cavity of melt at rest (700 °C, k 90,
  /// rho 2400, c 1100) in a sand block (20 °C, k 0.6, rho 1600, c 900),
  /// perfect contact, dp = 1 mm, 2 s, the block in @p cells_x by
  /// @p cells_y cells (40 x 50 mm).
  std::string
  sand_cavity(const unsigned int cells_x, const unsigned int cells_y)
  {
    return "set Dimension = 2\nset Case name = sand_floor\n"
           "subsection Time\n  set End time = 2\nend\n"
           "subsection Output\n  set Interval = 1\n"
           "  set Probe interval = 0.05\nend\n"
           "subsection Geometry\n  set Particle spacing = 0.001\n"
           "  set Container boxes = 0.005,0.01 : 0.035,0.04\n"
           "  set Fluid boxes = 0.005,0.01 : 0.035,0.04\n"
           "  set Domain = 0,0.005 : 0.04,0.046\nend\n"
           "subsection Flow\n  set Enabled = false\nend\n"
           "subsection Melt\n  set Density = 2400\nend\n"
           "subsection Heat\n  set Enabled = true\n"
           "  set Initial melt temperature = 700\n"
           "  set Conductivity table = 0:90\n"
           "  set Specific heat table = 0:1100\n"
           "  subsection Thermal wall\n    set Type = Adiabatic\n  end\n"
           "end\n"
           "subsection Coupling\n"
           "  set Interfacial heat transfer coefficient = inf\nend\n"
           "subsection Mould\n  set Enabled = true\n"
           "  set Cavity boundaries = cavity\n"
           "  set Initial temperature = 20\n"
           "  subsection Mesh\n    set Source = block\n"
           "    set Block size = 0.04, 0.05\n"
           "    set Block cells = " +
           std::to_string(cells_x) + ", " + std::to_string(cells_y) +
           "\n    set Cavity = 0.005, 0.01, 0.035, 0.04\n  end\n"
           "  subsection Materials\n    set Assignment = mould: sand\n"
           "  end\n"
           "  subsection Material 1\n    set Name = sand\n"
           "    set Density = 1600\n    set Thermal conductivity = 0.6\n"
           "    set Specific heat = 900\n  end\n"
           "end\n";
  }

  /// What the floor's interface points reached.
  struct Floor
  {
    /// Hottest point of the floor's middle 20 mm, and of the whole wall
    /// [°C].
    double middle = -1e9, hottest = -1e9;
    /// Largest difference between neighbouring points of the floor's
    /// middle [K].
    double      jump = 0.;
    std::size_t n    = 0;
  };

  Floor
  run_floor(const std::string &name,
            const unsigned int cx,
            const unsigned int cy)
  {
    const std::string dir = fresh_directory(name);
    write_text(dir + "/case.prm", sand_cavity(cx, cy));
    const auto r = run_sphcast("run case.prm --threads 1 --output out", dir);
    EXPECT_EQ(r.exit_status, 0) << r.out << r.err;
    std::ifstream in(dir + "/out/mould_wall_peaks.csv");
    std::string   line;
    std::getline(in, line);
    EXPECT_EQ(line, "x_m,y_m,peak_temperature_C,peak_time_s,heat_J");
    std::vector<std::pair<double, double>> floor;
    Floor                                  f;
    while (std::getline(in, line))
      {
        std::stringstream   row(line);
        std::vector<double> v;
        for (std::string cell; std::getline(row, cell, ',');)
          v.push_back(std::stod(cell));
        if (v.size() != 5u)
          continue;
        f.hottest = std::max(f.hottest, v[2]);
        if (std::abs(v[1] - 0.01) < 1e-9 && v[0] > 0.01 && v[0] < 0.03)
          floor.emplace_back(v[0], v[2]);
      }
    std::sort(floor.begin(), floor.end());
    for (std::size_t k = 0; k < floor.size(); ++k)
      {
        f.middle = std::max(f.middle, floor[k].second);
        if (k > 0)
          f.jump =
            std::max(f.jump, std::abs(floor[k].second - floor[k - 1].second));
      }
    f.n = floor.size();
    return f;
  }
} // namespace

// The floor of a melt at rest in sand, its mould faces half the particle
// spacing. Two half-spaces in contact meet at T_i = (e_m T_m + e_s T_s) /
// (e_m + e_s) = 661.3 °C, which no point of the wall may pass (the melt's
// side walls only cool it); neighbouring points of the floor must differ by
// less than 0.2 % of Delta T; and the floor's middle must be within 5 % of
// Delta T of T_i at 2 s (the sand's thermal layer, 0.9 mm, is under-resolved
// by the 1 mm particles and 0.5 mm cells: 2.6 % below). Heat piled onto the
// quadrature point nearest each wall particle gave 746 °C every millimetre
// with 615 °C between, above the 700 °C melt. With faces of one spacing
// (40 x 50 cells) the floor's middle reads 616 °C: the cells then resolve
// the sand's layer less well.
TEST(InterfaceFootprint, SandFloorFinerThanTheSpacingHeatsEvenly)
{
  const Floor  f   = run_floor("interface_footprint_sand", 80, 100);
  const double e_m = std::sqrt(90. * 2400. * 1100.),
               e_s = std::sqrt(0.6 * 1600. * 900.);
  const double T_i = (e_m * 700. + e_s * 20.) / (e_m + e_s), dT = 680.;
  std::printf("sand floor at 2 s, faces dp/2: %zu points, middle %.2f °C, "
              "largest neighbour jump %.3f K, hottest on the wall %.2f °C; "
              "half-spaces %.2f °C\n",
              f.n,
              f.middle,
              f.jump,
              f.hottest,
              T_i);
  ASSERT_GT(f.n, 70u);
  EXPECT_LT(f.hottest, T_i + 1e-3 * dT);
  EXPECT_LT(f.jump, 0.002 * dT);
  EXPECT_GT(f.middle, T_i - 0.05 * dT);
}
