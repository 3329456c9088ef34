// The `sphcast` command: one entry point, one sub-command per job.
#include "commands.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <iostream>
#include <sphcast/common/input_error.h>

int
main(int argc, char **argv)
{
  // Bad command lines and input files must fail with status 2 before MPI or
  // PETSc have printed anything.
  sphcast::CommandLine command_line;
  try
    {
      command_line = sphcast::parse_command_line(argc, argv);
    }
  catch (const sphcast::InputError &e)
    {
      std::cerr << "sphcast: error: " << e.what() << '\n'
                << "Try 'sphcast --help'.\n";
      return 2;
    }

  dealii::deal_II_exceptions::disable_abort_on_exception();
  dealii::Utilities::MPI::MPI_InitFinalize mpi(
    argc,
    argv,
    command_line.threads == 0 ? dealii::numbers::invalid_unsigned_int :
                                command_line.threads);
  try
    {
      return sphcast::run_command(command_line);
    }
  catch (const sphcast::InputError &e)
    {
      std::cerr << "sphcast: error: " << e.what() << '\n';
      return 2;
    }
  catch (const dealii::ExceptionBase &e)
    {
      std::cerr << "sphcast: error: ";
      e.print_info(std::cerr);
      std::cerr << '\n';
      return 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "sphcast: error: " << e.what() << '\n';
      return 1;
    }
}
