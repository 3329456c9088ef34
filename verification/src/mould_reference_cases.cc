// The FEM reference cases of the tests and of `sphcast bench`.
#include <cmath>
#include <sphcast/fem/mould_settings.h>
#include <sphcast/fem/mould_solver.h>
#include <sphcast/verification/mould_reference_cases.h>

namespace sphcast
{
  namespace fem
  {
    ManufacturedResult
    manufactured_solution(const unsigned int degree,
                          const unsigned int n,
                          const MPI_Comm     comm)
    {
      constexpr double pi = M_PI;
      MouldMaterial    unit;
      unit.name          = "unit";
      unit.density       = 1.;
      unit.conductivity  = PiecewiseLinear(1.);
      unit.specific_heat = PiecewiseLinear(1.);
      MouldSettings s;
      s.dim                    = 2;
      s.input_file             = "manufactured";
      s.block_size             = {{1., 1., 1.}};
      s.block_cells            = {{n, n, 1}};
      s.materials              = {{"mould", unit}};
      s.cavity_condition.names = s.cavity_boundaries;
      s.fe_degree              = degree;
      s.linear_tolerance       = 1e-13;
      MouldBoundary outer;
      outer.parameter_path            = "manufactured/outer";
      outer.names                     = {"outer"};
      outer.type                      = BoundaryType::temperature;
      outer.temperature               = PiecewiseLinear(300.);
      outer.heat_transfer_coefficient = PiecewiseLinear(0.);
      outer.heat_flux                 = PiecewiseLinear(0.);
      outer.emissivity                = 0.;
      s.boundaries                    = {outer};
      s.initial_temperature           = 300.;
      const double   A                = 50.;
      MouldSolver<2> solver(s, comm);
      solver.set_heat_source([A](const std::array<double, 2> &x, double) {
        return 2. * pi * pi * A * std::sin(pi * x[0]) * std::sin(pi * x[1]);
      });
      solver.advance(1e8);
      ManufacturedResult r;
      r.l2_error = solver.l2_error([A](const std::array<double, 2> &x) {
        return 300. + A * std::sin(pi * x[0]) * std::sin(pi * x[1]);
      });
      r.n_dofs   = solver.n_dofs();
      return r;
    }
  } // namespace fem
} // namespace sphcast
