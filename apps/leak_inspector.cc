// Health checks of `sphcast run`: non-finite states and leaked particles.
#include "leak_inspector.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

namespace sphcast
{
  template <int dim>
  std::string
  first_non_finite(const sph::Particles<dim> &p)
  {
    auto report = [&](std::size_t i, const char *what, double v) {
      std::ostringstream s;
      s << "particle " << p.id[i] << " (index " << i << "): " << what << " = "
        << v;
      return s.str();
    };
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        for (int d = 0; d < dim; ++d)
          {
            if (!std::isfinite(p.position[i][d]))
              return report(i, "position", p.position[i][d]);
            if (!std::isfinite(p.velocity[i][d]))
              return report(i, "velocity", p.velocity[i][d]);
          }
        if (!std::isfinite(p.density[i]))
          return report(i, "density", p.density[i]);
        if (!std::isfinite(p.pressure[i]))
          return report(i, "pressure", p.pressure[i]);
        if (p.heat_enabled && !std::isfinite(p.temperature[i]))
          return report(i, "temperature", p.temperature[i]);
      }
    return "";
  }



  template <int dim>
  LeakInspector<dim>::LeakInspector(const sph::Simulation<dim> &simulation,
                                    const std::string          &input_file)
    : sim(simulation)
    , file(input_file)
  {}



  template <int dim>
  typename LeakInspector<dim>::Worst
  LeakInspector<dim>::find()
  {
    const sph::SceneSettings &s  = sim.settings();
    const double              dp = sim.particle_spacing();
    if (!geometry)
      {
        geometry = std::make_unique<sph::SceneGeometry<dim>>(s, file);
        // The box the simulation's own count uses (with its wall
        // layers: a thin plate's 10 % alone lay inside its walls).
        std::tie(lo, hi) = sim.domain();
      }
    const auto &p = sim.particles();
    Worst       w;
    for (std::size_t i = 0; i < p.n_particles(); ++i)
      {
        if (p.kind[i] != sph::ParticleKind::fluid)
          continue;
        double depth = 0.;
        bool   out   = false;
        for (int d = 0; d < dim; ++d)
          if (!s.periodic[d])
            {
              depth = std::max(
                {depth, lo[d] - p.position[i][d], p.position[i][d] - hi[d]});
              out = out || p.position[i][d] < lo[d] || p.position[i][d] > hi[d];
            }
        if (!out)
          {
            const double dist = geometry->distance(p.position[i]);
            if (dist < -0.5 * dp)
              depth = -dist;
          }
        if (depth > w.depth)
          w = {depth, i, out};
      }
    return w;
  }



  template <int dim>
  std::string
  LeakInspector<dim>::describe(const Worst &w) const
  {
    const auto        &p = sim.particles();
    std::ostringstream m;
    m << "particle " << p.id[w.index] << " at (";
    for (int d = 0; d < dim; ++d)
      m << (d ? ", " : "") << p.position[w.index][d];
    m << ") m, speed " << norm(p.velocity[w.index]) << " m/s, " << 1e3 * w.depth
      << " mm " << (w.outside ? "outside the domain" : "inside a wall");
    return m.str();
  }



  template std::string
  first_non_finite(const sph::Particles<2> &);
  template std::string
  first_non_finite(const sph::Particles<3> &);
  template class LeakInspector<2>;
  template class LeakInspector<3>;
} // namespace sphcast
