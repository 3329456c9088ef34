// `sphcast prepare PART.prm`: a part, its gating and a mould kind in; the
// mould mesh, the SPH cavity and a starter case out.
#include "prepare_command.h"

#include "case_input.h"

#include <deal.II/base/parameter_handler.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sphcast/common/atomic_file.h>
#include <sphcast/common/input_error.h>
#include <sphcast/prepare/mould_builder.h>
#include <sphcast/prepare/prepare_settings.h>
#include <sphcast/prepare/starter_case.h>

namespace sphcast
{
  int
  run_prepare_command(const CommandLine &command_line)
  {
    if (command_line.arguments.size() != 1)
      throw InputError("command line",
                       "prepare",
                       "needs exactly one input file",
                       "sphcast prepare PART.prm [--output DIR] [--set ...]");
    const std::string        file = command_line.arguments[0];
    dealii::ParameterHandler prm;
    prepare::PrepareSettings::declare_parameters(prm);
    read_case_file(prm, file, command_line);
    prepare::PrepareSettings settings;
    settings.parse_parameters(prm, file);

    const std::filesystem::path dir =
      command_line.output_directory.empty() ?
        std::filesystem::path("prepared") / settings.case_name :
        std::filesystem::path(command_line.output_directory);
    const std::string name = settings.case_name;
    const std::string msh  = name + ".msh";
    const std::string stl  = name + "_cavity.stl";

    std::cout << "sphcast prepare " << file << ": building the cavity and the "
              << "mould with gmsh (OpenCASCADE)\n";
    std::unique_ptr<prepare::StarterCase> starter;
    const prepare::MouldBuilder           builder(settings);
    const prepare::PreparedMould          mould =
      builder.build((dir / msh).string(),
                    (dir / stl).string(),
                    [&](const prepare::PreparedMould &m) {
                      starter =
                        std::make_unique<prepare::StarterCase>(settings, m);
                    });
    starter->write((dir / (name + ".prm")).string(), msh, stl);
    if (settings.kind == prepare::MouldKind::die)
      starter->write_die_cycling((dir / (name + "_cycling.prm")).string(), msh);
    write_file_atomically((dir / "prepare.json").string(),
                          [&](std::ostream &o) {
                            o << starter->report_json() << '\n';
                          });

    std::cout << "  cavity " << mould.cavity_volume * 1e6 << " cm^3, wall "
              << mould.cavity_wall_area * 1e4 << " cm^2, thinnest wall "
              << mould.thinnest_wall * 1e3 << " mm\n"
              << "  mould  " << mould.n_cells << " hexahedra, " << mould.n_nodes
              << " nodes\n"
              << "  case   dp = " << starter->particle_spacing * 1e3
              << " mm, about " << static_cast<long>(starter->n_melt_particles)
              << " melt particles, pour " << starter->pour_time
              << " s, Chvorinov " << starter->chvorinov_time << " s\n"
              << "written: " << (dir / (name + ".prm")).string() << ", " << msh
              << ", " << stl << ", prepare.json\n"
              << "next:    sphcast run " << (dir / (name + ".prm")).string()
              << "\n";
    return 0;
  }
} // namespace sphcast
