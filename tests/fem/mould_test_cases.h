#ifndef sphcast_tests_fem_mould_test_cases_h
#define sphcast_tests_fem_mould_test_cases_h

// Small mould set-ups shared by the FEM tests (serial and MPI).
#include <sphcast/fem/mould_settings.h>
#include <string>

namespace sphcast
{
  namespace fem
  {
    namespace testing
    {
      /// A material with constant properties.
      inline MouldMaterial
      constant_material(const std::string &name,
                        const double       rho,
                        const double       k,
                        const double       cp)
      {
        MouldMaterial m;
        m.name          = name;
        m.density       = rho;
        m.conductivity  = PiecewiseLinear(k);
        m.specific_heat = PiecewiseLinear(cp);
        return m;
      }

      /// A generated block of @p material, no cavity, no boundary condition.
      inline MouldSettings
      block(const int                          dim,
            const std::array<double, 3>       &size,
            const std::array<unsigned int, 3> &cells,
            const MouldMaterial               &material)
      {
        MouldSettings s;
        s.dim                    = dim;
        s.input_file             = "test";
        s.block_size             = size;
        s.block_cells            = cells;
        s.materials              = {{"mould", material}};
        s.cavity_condition.names = s.cavity_boundaries;
        return s;
      }

      /// A boundary condition on @p names.
      inline MouldBoundary
      condition(const std::vector<std::string> &names,
                const BoundaryType              type,
                const double                    temperature = 293.15,
                const double                    h           = 0.,
                const double                    flux        = 0.,
                const double                    emissivity  = 0.)
      {
        MouldBoundary b;
        b.parameter_path            = "test/" + names.front();
        b.names                     = names;
        b.type                      = type;
        b.temperature               = PiecewiseLinear(temperature);
        b.heat_transfer_coefficient = PiecewiseLinear(h);
        b.heat_flux                 = PiecewiseLinear(flux);
        b.emissivity                = emissivity;
        return b;
      }

      /**
       * The energy-ledger case: nonlinear silica sand around a cavity with a
       * cooling melt, a prescribed-temperature side, convection plus
       * radiation, a heat flux and an adiabatic side.
       */
      inline MouldSettings
      ledger_case(const int dim)
      {
        MouldSettings s = block(dim,
                                {{0.12, 0.08, 0.06}},
                                {{12, 8, 3}},
                                mould_material_library().at("silica_sand"));
        s.cavity_lower  = {{0.03, 0.03, 0.02}};
        s.cavity_upper  = {{0.09, 0.06, 0.04}};
        s.boundaries    = {
             condition({"left"}, BoundaryType::temperature, 293.15),
             condition({"right"}, BoundaryType::convection, 303.15, 20., 0., 0.8),
             condition({"top"}, BoundaryType::heat_flux, 293.15, 0., 500.)};
        s.cavity_condition.type = BoundaryType::melt_contact;
        s.cavity_condition.temperature =
          PiecewiseLinear({0., 30.}, {973.15, 873.15});
        s.cavity_condition.heat_transfer_coefficient =
          PiecewiseLinear({0., 10., 30.}, {2000., 1000., 500.});
        s.initial_temperature = 373.15;
        s.nonlinear_tolerance = 1e-9;
        s.linear_tolerance    = 1e-12;
        s.probes              = {{"near_cavity", {{0.025, 0.045, 0.03}}},
                                 {"middle", {{0.06, 0.07, 0.03}}},
                                 {"corner", {{0.11, 0.01, 0.01}}}};
        return s;
      }
    } // namespace testing
  }   // namespace fem
} // namespace sphcast

#endif
