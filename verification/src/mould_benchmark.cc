// Time per step of the mould solver against mesh size, for `sphcast bench`.
#include <chrono>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/verification/mould_benchmark.h>

namespace sphcast
{
  namespace fem
  {
    namespace
    {
      template <int dim>
      MouldBenchRow
      run(const unsigned int refinements)
      {
        MouldSettings s;
        s.dim                = dim;
        s.input_file         = "benchmark";
        s.block_size         = {{0.2, 0.1, 0.1}};
        s.block_cells        = {{4, 2, 2}};
        s.cavity_lower       = {{0.05, 0.05, 0.05}};
        s.cavity_upper       = {{0.15, 0.1, 0.1}};
        s.global_refinements = refinements;
        s.materials = {{"mould", mould_material_library().at("silica_sand")}};
        MouldBoundary outer;
        outer.parameter_path            = "benchmark/outer";
        outer.names                     = {"left", "right", "bottom"};
        outer.type                      = BoundaryType::convection;
        outer.temperature               = PiecewiseLinear(293.15);
        outer.heat_transfer_coefficient = PiecewiseLinear(10.);
        outer.emissivity                = 0.8;
        s.boundaries                    = {outer};
        s.cavity_condition.names        = s.cavity_boundaries;
        s.cavity_condition.type         = BoundaryType::melt_contact;
        s.cavity_condition.temperature  = PiecewiseLinear(973.15);
        s.cavity_condition.heat_transfer_coefficient = PiecewiseLinear(500.);
        s.initial_temperature                        = 293.15;
        s.amg_strong_threshold                       = dim == 2 ? 0.25 : 0.5;

        MouldSolver<dim> solver(s, MPI_COMM_WORLD);
        solver.advance(0.5); // first step: setup costs out of the timing
        const unsigned int n_steps = 3;
        const auto         start   = std::chrono::steady_clock::now();
        for (unsigned int i = 0; i < n_steps; ++i)
          solver.advance(0.5);
        const double seconds = std::chrono::duration<double>(
                                 std::chrono::steady_clock::now() - start)
                                 .count();
        return {dim,
                solver.n_dofs(),
                seconds / n_steps,
                solver.last_linear_iterations()};
      }
    } // namespace



    std::vector<MouldBenchRow>
    benchmark_mould(const int dim, const std::vector<unsigned> &refinements)
    {
      std::vector<MouldBenchRow> rows;
      for (const unsigned r : refinements)
        rows.push_back(dim == 2 ? run<2>(r) : run<3>(r));
      return rows;
    }
  } // namespace fem
} // namespace sphcast
