#ifndef sphcast_sph_heat_settings_h
#define sphcast_sph_heat_settings_h

#include <sphcast/common/units.h>
#include <sphcast/sph/heat/melt_properties.h>

namespace sphcast
{
  namespace sph
  {
    /// How the solid fraction follows temperature between solidus and
    /// liquidus.
    enum class SolidFractionModel
    {
      /// Equilibrium solidification on a linear phase diagram (lever rule).
      lever_rule,
      /// No diffusion in the solid, complete mixing in the liquid (Scheil
      /// 1942); the liquid left at the solidus freezes there as eutectic.
      scheil
    };

    /// How the melt viscosity rises with solid fraction.
    enum class MushyViscosityModel
    {
      /// Liquid viscosity up to the coherency fraction.
      none,
      /// Krieger & Dougherty (1959) suspension viscosity.
      krieger_dougherty1959
    };

    /// What the wall particles of the scene do thermally.
    enum class ThermalWallType
    {
      /// Held at the wall temperature, in perfect contact with the melt.
      fixed_temperature,
      /// No heat crosses the wall.
      adiabatic,
      /// At the wall temperature behind an interfacial heat-transfer
      /// coefficient (the mould's role until the FEM coupling exists).
      heat_transfer_coefficient,
      /// The wall particles are a solid material (a chill, a mould) with
      /// their own enthalpy, conducting like the melt.
      conducting,
      /// A mould whose exchange with the melt a coupling module evaluates
      /// (the FEM mould): the conduction sum takes no heat across it, but
      /// hands over the pairs of fluid melt with these walls that its
      /// neighbour scan visits (HeatConductionCleary1999::compute()).
      coupled
    };

    /// How the enthalpy equation is integrated in time while the melt rests
    /// (past Flow/End time, or in a scene without flow).
    enum class ThermalIntegration
    {
      /// Explicit Euler at the diffusive limit `C h^2/alpha`.
      explicit_euler,
      /**
       * Backward Euler in the enthalpy, Newton on H with T(H), at a step
       * chosen by an estimate of its local error (ThermalSolver::
       * solve_implicit(), ImplicitStepControl). The step's heat is
       * evaluated once more at the converged temperatures and added as in
       * the explicit scheme, so energy is conserved to round-off whatever
       * the Newton tolerance.
       */
      implicit_euler,
      /**
       * Implicit once a flowing melt has come to rest (past Flow/End time);
       * explicit in a scene that never flows, which starts from a sudden
       * contact at t = 0 (the coupled half-spaces: their wall temperature's
       * first 0.1 s, checked at 2 % of Delta T, deviated by 3.7 % with the
       * implicit step).
       */
      automatic
    };

    /// The SPH kernel the conduction sum uses (the flow's kernel).
    enum class ThermalKernel
    {
      cubic_spline_monaghan1992,
      wendland_c2_1995
    };

    /// Solidification of the melt. Temperatures in K, SI units.
    struct SolidificationSettings
    {
      /// Track solid fraction and release latent heat.
      bool enabled = false;
      /// Solidus T_s [K]; equal to the liquidus for a pure metal.
      double solidus_temperature = celsius_to_kelvin(557.);
      /// Liquidus T_l [K].
      double liquidus_temperature = celsius_to_kelvin(613.);
      /// Latent heat of fusion L [J/kg].
      double latent_heat = 3.89e5;
      /// Lever rule or Scheil.
      SolidFractionModel model = SolidFractionModel::lever_rule;
      /**
       * Melting point of the pure solvent T_m [K] (660.3 °C for Al): with
       * the liquidus and solidus it fixes the linear phase diagram, whose
       * partition coefficient is `k = (T_m - T_l)/(T_m - T_s)`.
       */
      double solvent_melting_temperature = celsius_to_kelvin(660.3);
      /// Solid fraction at which a fluid particle becomes frozen [-].
      double coherency_fraction = 0.6;
      /// Whether particles freeze (stop moving) at the coherency fraction.
      bool freeze_at_coherency = true;
      /// A frozen particle flows again below coherency minus this [-], so
      /// that a particle at the threshold does not flicker.
      double remelt_hysteresis = 0.05;
      /// Viscosity of the mushy zone.
      MushyViscosityModel viscosity_model =
        MushyViscosityModel::krieger_dougherty1959;
      /// Maximum packing fraction f_max of Krieger–Dougherty [-].
      double maximum_packing_fraction = 0.64;
      /// Intrinsic viscosity [eta] of Krieger–Dougherty [-] (2.5: spheres).
      double intrinsic_viscosity = 2.5;
      /// Cap of mu/mu_liquid [-], reached before f_max.
      double maximum_viscosity_ratio = 1e4;
      /**
       * End of feeding, where cooling rate, temperature gradient and the
       * Niyama criterion are recorded: the temperature
       * `T_s + fraction (T_l - T_s)` [-] (Carlson & Beckermann 2009 use
       * 0.1). A temperature rather than a solid fraction, because a
       * fraction may fall on an isothermal eutectic plateau, where the
       * cooling rate is zero and the criterion infinite.
       */
      double feeding_end_temperature_fraction = 0.1;
    };

    /// Thermal walls of the scene. Temperatures in K.
    struct ThermalWallSettings
    {
      /// Fixed temperature, adiabatic, heat-transfer coefficient, conducting.
      ThermalWallType type = ThermalWallType::fixed_temperature;
      /// Wall temperature [K] (initial temperature of a conducting wall).
      double temperature = celsius_to_kelvin(200.);
      /// Interfacial heat-transfer coefficient h [W/(m^2 K)].
      double heat_transfer_coefficient = 5000.;
      /// Material of a conducting wall.
      MeltProperties material = MeltProperties::from_library("H13");
    };

    /// Everything the SPH heat and solidification model reads from input.
    struct HeatSettings
    {
      /// Solve the enthalpy equation at all.
      bool enabled = false;
      /// Initial melt temperature [K].
      double initial_temperature = celsius_to_kelvin(700.);
      /// The melt's properties.
      MeltProperties melt = MeltProperties::from_library("A356");
      /// Thermal walls.
      ThermalWallSettings wall;
      /// Solidification.
      SolidificationSettings solidification;
      /// C in the time-step limit `dt <= C h^2/alpha` [-].
      double time_step_factor = 0.1;
      /// The time integration while the melt rests.
      ThermalIntegration integration_at_rest = ThermalIntegration::automatic;
      /**
       * Implicit integration: the local error allowed per step, a
       * particle's enthalpy error over its c_p, as a share of the scene's
       * temperature span at the first implicit step [-].
       */
      double implicit_tolerance = 7.5e-4;
      /**
       * While the melt flows: the conduction rates are evaluated anew once
       * the fastest melt particle may have moved this share of h since
       * their last evaluation (or the explicit step limit C h^2/alpha has
       * passed), and held over the flow steps in between [-]; 0: evaluated
       * every flow step.
       */
      double evaluation_displacement = 0.1;
    };
  } // namespace sph
} // namespace sphcast

#endif
