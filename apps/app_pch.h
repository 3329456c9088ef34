// Precompiled header of sphcast_app: the deal.II headers every command uses.
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <nlohmann/json.hpp>
