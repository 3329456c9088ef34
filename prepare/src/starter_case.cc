// The starter case of a prepared mould: every choice from the geometry,
// written down with its reason.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sphcast/common/input_error.h>
#include <sphcast/common/units.h>
#include <sphcast/fem/mould_material.h>
#include <sphcast/prepare/starter_case.h>
#include <sphcast/sph/scene_settings.h>
#include <sstream>
#include <stdexcept>

namespace sphcast
{
  namespace prepare
  {
    namespace
    {
      /// A356 (docs/model.md, Materials): the freezing range and the latent
      /// heat the case's Solidification section takes.
      constexpr double a356_solidus              = 557.;
      constexpr double a356_liquidus             = 613.;
      constexpr double a356_latent_heat          = 3.89e5;
      constexpr double a356_liquid_density       = 2400.;
      constexpr double a356_liquid_specific_heat = 1100.;

      /**
       * Fraction of the axis-normal triangle area of @p s that a lattice of
       * spacing @p dp can put half a spacing from its particles: per axis,
       * the area on the best-supported residue of the coordinate modulo dp
       * (SurfaceMesh::aligned_lattice_origin() picks that residue).
       */
      double
      aligned_area_fraction(const TriangleSurface &s, const double dp)
      {
        const auto box  = s.bounding_box();
        double     size = 0.;
        for (int d = 0; d < 3; ++d)
          size = std::max(size, box[1][d] - box[0][d]);
        const double tol     = 1e-6 * size;
        double       aligned = 0., total = 0.;
        for (int d = 0; d < 3; ++d)
          {
            std::map<long long, double> votes;
            for (std::size_t t = 0; t < s.n_triangles(); ++t)
              {
                const auto &tri = s.triangle(t);
                const auto &a = s.vertex(tri[0]), &b = s.vertex(tri[1]),
                           &c = s.vertex(tri[2]);
                if (std::abs(b[d] - a[d]) > tol || std::abs(c[d] - a[d]) > tol)
                  continue;
                const int    e = (d + 1) % 3, f = (d + 2) % 3;
                const double area =
                  0.5 * std::abs((b[e] - a[e]) * (c[f] - a[f]) -
                                 (b[f] - a[f]) * (c[e] - a[e]));
                double r = std::fmod(a[d] - box[0][d], dp);
                if (r < 0.)
                  r += dp;
                if (dp - r <= tol)
                  r = 0.;
                votes[std::llround(r / tol)] += area;
                total += area;
              }
            double best = 0.;
            for (const auto &v : votes)
              best = std::max(best, v.second);
            aligned += best;
          }
        return total > 0. ? aligned / total : 1.;
      }

      /// Distance from @p p to the boundary edges (edges on one triangle)
      /// of the inlet, in the inlet plane [m].
      double
      inscribed_radius(const TriangleSurface &inlet_faces, const Point3 &p)
      {
        std::map<std::pair<unsigned int, unsigned int>, int> count;
        for (std::size_t t = 0; t < inlet_faces.n_triangles(); ++t)
          for (int k = 0; k < 3; ++k)
            ++count[std::minmax(inlet_faces.triangle(t)[k],
                                inlet_faces.triangle(t)[(k + 1) % 3])];
        double r = std::numeric_limits<double>::max();
        for (const auto &e : count)
          if (e.second == 1)
            {
              const auto &a   = inlet_faces.vertex(e.first.first);
              const auto &b   = inlet_faces.vertex(e.first.second);
              double      ab2 = 0., apab = 0.;
              for (int d = 0; d < 3; ++d)
                {
                  ab2 += (b[d] - a[d]) * (b[d] - a[d]);
                  apab += (p[d] - a[d]) * (b[d] - a[d]);
                }
              const double t     = std::clamp(apab / ab2, 0., 1.);
              double       dist2 = 0.;
              for (int d = 0; d < 3; ++d)
                {
                  const double q = a[d] + t * (b[d] - a[d]) - p[d];
                  dist2 += q * q;
                }
              r = std::min(r, std::sqrt(dist2));
            }
        return r;
      }

      /// [m^3] -> [cm^3].
      double
      cm3(const double v)
      {
        return v * 1e6;
      }

      std::string
      point(const Point3 &p, const char *separator = ",")
      {
        std::ostringstream s;
        s << std::setprecision(8) << p[0] << separator << p[1] << separator
          << p[2];
        return s.str();
      }
    } // namespace



    StarterCase::StarterCase(const PrepareSettings &s, const PreparedMould &m)
      : settings(s)
      , mould(m)
    {
      const auto library = fem::mould_material_library();
      for (const auto &material : m.materials)
        if (!library.count(material.second))
          throw InputError(s.input_file,
                           material.first == "chill" ? "Mould/Chill material" :
                                                       "Mould/Mould material",
                           "'" + material.second +
                             "' is not in the material library",
                           fem::mould_material_library_names());

      // The spacing: the thinnest wall over the particles across it, or a
      // little finer where that aligns more of the walls with the lattice.
      if (s.particle_spacing > 0.)
        {
          particle_spacing = s.particle_spacing;
          aligned_fraction = aligned_area_fraction(m.cavity, particle_spacing);
        }
      else
        for (int extra = 0; extra < 4; ++extra)
          {
            const double dp = m.thinnest_wall / (s.particles_across + extra);
            const double f  = aligned_area_fraction(m.cavity, dp);
            if (f > aligned_fraction + 0.01)
              {
                particle_spacing = dp;
                aligned_fraction = f;
              }
          }
      const double dp  = particle_spacing;
      n_melt_particles = m.cavity_volume / (dp * dp * dp);

      // The pour: a disc inscribed in the inlet, half a spacing inside it,
      // pointing into the cavity.
      inlet_centre                         = m.inlet_centre;
      inlet_direction                      = {0., 0., 0.};
      inlet_direction[settings.inlet_axis] = -settings.inlet_sign;
      // The ladle's stream is narrower than the cup: 0.6 of the inlet's
      // inscribed radius lands clear of a cup's sloping walls (a stream to
      // the cup's rim ran up the cone's wall and over the inlet).
      inlet_radius = 0.6 * inscribed_radius(m.inlet, inlet_centre);
      if (!(inlet_radius >= dp))
        throw InputError(s.input_file,
                         "Case/Particle spacing",
                         "the inlet (" + std::to_string(m.inlet_area * 1e6) +
                           " mm^2) takes no pouring disc at a spacing of " +
                           std::to_string(dp * 1e3) + " mm",
                         "a finer spacing or a wider pouring cup or sprue");
      // Pour the cavity but the upper half of the pouring cup, or without
      // a cup the top 5 dp below the inlet: the SPH walls close the inlet
      // with a lid the melt must not reach.
      double cup = 0.;
      for (const auto &g : s.gating)
        if (g.first == "Pouring cup")
          for (const auto &shape : g.second)
            cup += shape.volume();
      pour_volume = cup > 0. ? m.cavity_volume - 0.5 * cup :
                               m.cavity_volume - 5. * dp * m.inlet_area;
      // The rate: the pouring speed through the disc, at most half of what
      // the sprue's narrowest section takes in free fall at the smallest
      // head of the fill, from the inlet down to the highest point of the
      // part and the rest of the gating (when that fills last), so that
      // the cup does not overflow. Half: a sprue 6 particles across
      // delivered 73 cm^3/s of the 166 of free fall in the stepped plate
      // (input/parts/stepped_plate.prm), and the cup ran over with the
      // pour at 71 cm^3/s.
      const int    ia   = s.inlet_axis;
      const double sign = s.inlet_sign;
      double       last = sign > 0 ? m.part_box[1][ia] : m.part_box[0][ia];
      for (const auto &g : s.gating)
        if (g.first != "Pouring cup" && g.first != "Sprue")
          for (const auto &shape : g.second)
            last = sign > 0 ? std::max(last, shape.extent(ia)[1]) :
                              std::min(last, shape.extent(ia)[0]);
      const double head = std::abs(m.inlet_centre[ia] - last);
      // The inlet pours a particle of volume dp^3 from each lattice site
      // of its disc per dp it advances (at a coarse spacing the sites
      // cover more or less than pi r^2).
      disc_area =
        sph::inlet_cross_section<3>(inlet_radius, dp).size() * dp * dp;
      pouring_speed = s.pouring_speed;
      double rate   = disc_area * pouring_speed;
      for (const auto &g : s.gating)
        if (g.first == "Sprue")
          for (const auto &shape : g.second)
            {
              const double r = std::min(shape.r0, shape.r1);
              const double area =
                shape.kind == Shape::Kind::box ?
                  std::min(
                    {(shape.b[0] - shape.a[0]) * (shape.b[1] - shape.a[1]),
                     (shape.b[1] - shape.a[1]) * (shape.b[2] - shape.a[2]),
                     (shape.b[0] - shape.a[0]) * (shape.b[2] - shape.a[2])}) :
                  M_PI * r * r;
              choke_rate =
                std::max(choke_rate, area * std::sqrt(2. * 9.81 * head));
            }
      if (choke_rate > 0. && rate > 0.5 * choke_rate)
        {
          rate          = 0.5 * choke_rate;
          pouring_speed = rate / disc_area;
        }
      pour_time     = pour_volume / rate;
      flow_end_time = pour_time + 0.5;

      // Chvorinov (1940): t = B (V/A)^2 with B = pi/4 (rho L' / (T_f -
      // T_0))^2 / (k rho c)_mould, the metal at its freezing temperature on
      // a semi-infinite mould; L' adds the superheat.
      const auto  &sand = library.at(s.mould_material);
      const double T_f  = 0.5 * (a356_solidus + a356_liquidus);
      const double T_0  = s.mould_temperature;
      const double T_k  = zero_celsius_in_kelvin + 0.5 * (T_f + T_0);
      const double L =
        a356_latent_heat +
        a356_liquid_specific_heat * std::max(0., s.pouring_temperature - T_f);
      const double krc = sand.conductivity.value(T_k) * sand.density *
                         sand.specific_heat.value(T_k);
      mould_constant =
        M_PI / 4. * std::pow(a356_liquid_density * L / (T_f - T_0), 2) / krc;
      // The largest modulus: the part's V/A, or a gating shape's over the
      // area it cools through (a sound riser freezes after the part, and
      // without one a thick sprue may freeze last).
      modulus = m.part_volume / m.part_area;
      for (const auto &g : s.gating)
        if (g.first != "Pouring cup")
          for (const auto &r : g.second)
            modulus = std::max(modulus, r.volume() / r.cooling_area());
      chvorinov_time = mould_constant * modulus * modulus;
      end_time       = std::max(flow_end_time + 1., 3. * chvorinov_time);
    }



    void
    StarterCase::write(const std::string &file,
                       const std::string &msh_name,
                       const std::string &stl_name) const
    {
      const PrepareSettings &s = settings;
      std::ofstream          o(file);
      if (!o)
        throw std::runtime_error("cannot write '" + file + "'");
      o << std::setprecision(6);
      const double dp = particle_spacing;
      o << "# " << s.case_name << ": written by `sphcast prepare "
        << s.input_file << "`.\n"
        << "# The mould mesh " << msh_name << " and the cavity " << stl_name
        << " come from the same gmsh model,\n"
        << "# so the SPH walls and the mould's hole coincide. Every choice "
           "below is\n"
        << "# derived from the geometry; edit any of them, or prepare "
           "again.\n"
        << "#\n"
        << "# Cavity " << cm3(mould.cavity_volume) << " cm^3 (part "
        << cm3(mould.part_volume) << " cm^3), wall "
        << mould.cavity_wall_area * 1e4 << " cm^2, inlet "
        << mould.inlet_area * 1e6 << " mm^2.\n"
        << "# Mould: " << mould.n_cells << " hexahedra, " << mould.n_nodes
        << " nodes, cells " << mould.cavity_cell_size * 1e3
        << " mm at the cavity to " << mould.cell_size * 1e3 << " mm.\n"
        << "#   sphcast run " << s.case_name << ".prm\n"
        << "set Dimension = 3\n"
        << "set Case name = " << s.case_name << "\n\n";

      o << "subsection Time\n"
        << "  # The run stops when the casting is solid; End time is a "
           "backstop,\n"
        << "  # three times Chvorinov's estimate (" << chvorinov_time
        << " s) for the largest modulus V/A,\n"
        << "  # " << modulus * 1e3 << " mm (the part's or a gating shape's).\n"
        << "  set End time        = " << end_time << "\n"
        << "  set Stop when solid = true\n"
        << "  set Time step       = 0.001\n"
        << "end\n\n";

      o << "subsection Output\n"
        << "  set Interval         = " << std::max(0.05, pour_time / 20.)
        << "\n"
        << "  set Interval at rest = " << std::max(1., chvorinov_time / 30.)
        << "\n"
        << "  set Probe interval   = 0.01\n"
        << "  # A checkpoint every 10 min of run time (--restart OUTPUT).\n"
        << "  set Checkpoint wall-clock interval = 600\n"
        << "end\n\n";

      o << "subsection Geometry\n"
        << "  # dp: the cavity's thinnest wall (" << mould.thinnest_wall * 1e3
        << " mm) over " << mould.thinnest_wall / dp << ";\n"
        << "  # the lattice puts " << 100. * aligned_fraction
        << " % of the axis-aligned cavity wall half a spacing from its\n"
        << "  # particles. About " << std::llround(n_melt_particles)
        << " melt particles fill the cavity.\n"
        << "  set Particle spacing = " << dp << "\n"
        << "  set Surface files    = " << stl_name << "\n"
        << "  set Surface role     = Cavity\n"
        << "end\n\n";

      Point3 g{0., 0., 0.};
      g[1] = -9.81;
      o << "subsection Flow\n"
        << "  # The melt rests after the pour and 0.5 s of settling; the run "
           "goes on\n"
        << "  # thermal only.\n"
        << "  set End time          = " << flow_end_time << "\n"
        << "  set Gravity           = " << point(g) << "\n"
        << "  set Viscosity         = Cleary1998\n"
        << "  set Boundary          = Adami2012\n"
        << "  set Slip              = NoSlip\n"
        << "  set Density diffusion = Fourtakas2019\n"
        << "end\n\n";

      o << "subsection Melt\n"
        << "  # " << s.alloy << " liquid (docs/model.md, Materials).\n"
        << "  set Density   = " << a356_liquid_density << "\n"
        << "  set Viscosity = 1.3e-3\n"
        << "end\n\n";

      o << "subsection Inflow\n"
        << "  # A disc of radius " << inlet_radius * 1e3
        << " mm (0.6 of the radius inscribed in the inlet), at "
        << pouring_speed << " m/s";
      if (choke_rate > 0.)
        o << "\n  # (at most half of the " << choke_rate * 1e6
          << " cm^3/s the sprue takes in free fall at the fill's\n"
          << "  # smallest head)";
      o << ":\n  # " << pour_volume * 1e6
        << " cm^3 (the cavity but the upper half of the pouring cup,\n  # or without one the top 5 dp) in "
        << pour_time << " s.\n"
        << "  set Inlets      = " << point(inlet_centre) << " : "
        << point(inlet_direction) << " : " << inlet_radius << "\n"
        << "  set Speed table = 0:" << pouring_speed << ", "
        << std::max(0., pour_time - 0.025) << ":" << pouring_speed << ", "
        << pour_time + 0.025 << ":0\n"
        << "end\n\n";

      o << "subsection Probes\n"
        << "  # The part's box: its fill fraction gives the fill time.\n"
        << "  set Fill region = " << point(mould.part_box[0]) << " : "
        << point(mould.part_box[1]) << "\n";
      if (!s.melt_probes.empty())
        o << "  set Points      = " << s.melt_probes << "\n";
      o << "end\n\n";

      o << "subsection Heat\n"
        << "  set Enabled                  = true\n"
        << "  set Melt material            = " << s.alloy << "\n"
        << "  set Initial melt temperature = " << s.pouring_temperature << "\n"
        << "  # The walls that are not mould (the lid over the inlet) take "
           "no heat.\n"
        << "  subsection Thermal wall\n"
        << "    set Type = Adiabatic\n"
        << "  end\n"
        << "end\n\n";

      o << "subsection Solidification\n"
        << "  set Enabled                     = true\n"
        << "  set Solidus temperature         = " << a356_solidus << "\n"
        << "  set Liquidus temperature        = " << a356_liquidus << "\n"
        << "  set Latent heat                 = " << a356_latent_heat << "\n"
        << "  set Solid fraction model        = Scheil\n"
        << "  set Solvent melting temperature = 660.3\n"
        << "  set Coherency fraction          = 0.6\n"
        << "  set Mushy viscosity model       = KriegerDougherty1959\n"
        << "end\n\n";

      o << "subsection Mould\n"
        << "  set Enabled             = true\n"
        << "  set Initial temperature = " << s.mould_temperature << "\n"
        << "  set Cavity boundaries   = cavity\n";
      if (!s.mould_probes.empty())
        o << "  set Probes = " << s.mould_probes << "\n";
      write_mould_groups(o, msh_name, s.mould_temperature, 10., 0.8);
      o << "end\n\n";

      o << "subsection Coupling\n"
        << "  set Interfacial heat transfer coefficient = " << s.ihtc << "\n"
        << "end\n";
      if (!o)
        throw std::runtime_error("cannot write '" + file + "'");
    }



    void
    StarterCase::write_mould_groups(std::ostream      &o,
                                    const std::string &msh_name,
                                    const double       outer_temperature,
                                    const double       outer_htc,
                                    const double       emissivity) const
    {
      o << "  subsection Mesh\n"
        << "    set Source = file\n"
        << "    set File   = " << msh_name << "\n"
        << "    set Scale  = 1\n"
        << "  end\n"
        << "  subsection Materials\n"
        << "    set Assignment = ";
      for (std::size_t i = 0; i < mould.materials.size(); ++i)
        o << (i ? ", " : "") << mould.materials[i].first << ": "
          << mould.materials[i].second;
      o << "\n  end\n";
      unsigned int n = 1;
      for (const auto &b : mould.boundaries)
        if (b == "outer")
          {
            o << "  subsection Boundary " << n++ << "\n"
              << "    # Free convection"
              << (emissivity > 0. ? " and radiation" : "")
              << " to the foundry.\n"
              << "    set Name                      = outer\n"
              << "    set Type                      = convection\n"
              << "    set Temperature               = " << outer_temperature
              << "\n"
              << "    set Heat transfer coefficient = " << outer_htc << "\n";
            if (emissivity > 0.)
              o << "    set Emissivity                = " << emissivity << "\n";
            o << "  end\n";
          }
        else if (b == "cooling_channel")
          o << "  subsection Boundary " << n++ << "\n"
            << "    # Water at 30 °C in the cooling channels.\n"
            << "    set Name                      = cooling_channel\n"
            << "    set Type                      = cooling channel\n"
            << "    set Temperature               = 30\n"
            << "    set Heat transfer coefficient = 3000\n"
            << "  end\n";
    }



    void
    StarterCase::write_die_cycling(const std::string &file,
                                   const std::string &msh_name) const
    {
      const PrepareSettings &s = settings;
      std::ofstream          o(file);
      if (!o)
        throw std::runtime_error("cannot write '" + file + "'");
      o << std::setprecision(6);
      // Die-surface probes: the part's centre, 1 mm into the die beyond the
      // cavity along the parting axis (or z) on either side.
      const int axis   = s.parting_axis >= 0 ? s.parting_axis : 2;
      Point3    centre = {0.5 * (mould.part_box[0][0] + mould.part_box[1][0]),
                          0.5 * (mould.part_box[0][1] + mould.part_box[1][1]),
                          0.5 * (mould.part_box[0][2] + mould.part_box[1][2])};
      Point3    below = centre, above = centre;
      below[axis] = mould.cavity_box[0][axis] - 0.001;
      above[axis] = mould.cavity_box[1][axis] + 0.001;
      o << "# " << s.case_name << "_cycling: written by `sphcast prepare "
        << s.input_file << "`.\n"
        << "# Die cycling of the prepared die to its periodic state, on the\n"
        << "# mesh of the casting case: the cavity wall follows a die-casting\n"
        << "# cycle (fill, solidification, die open, spray, closed idle), the\n"
        << "# cooling channels take water at 30 °C. The cycle's heat transfer\n"
        << "# coefficients and temperatures are those of\n"
        << "# input/mould_die_cycling_2d.prm.\n"
        << "#   sphcast mould " << s.case_name << "_cycling.prm\n"
        << "set Dimension = 3\n"
        << "set Case name = " << s.case_name << "_cycling\n\n"
        << "subsection Time\n"
        << "  set Time step = 0.25\n"
        << "end\n\n"
        << "subsection Output\n"
        << "  set Interval       = 29.5\n"
        << "  set Probe interval = 0.25\n"
        << "end\n\n"
        << "subsection Mould\n"
        << "  set Initial temperature = 200\n"
        << "  set Cavity boundaries   = cavity\n"
        << "  set Probes = die_surface_below: " << point(below, ", ")
        << "; die_surface_above: " << point(above, ", ");
      if (!s.mould_probes.empty())
        o << "; " << s.mould_probes;
      o << "\n";
      write_mould_groups(o, msh_name, 40., 15., 0.);
      o << "  subsection Die cycling\n"
        << "    set Number of cycles = 30\n"
        << "    set Phases = fill: 0.25, 40000, 660; solidification: 6, 8000, "
           "580; open: 4, 20, 40; spray: 1.5, 2500, 30; closed: 3, 300, 150\n"
        << "  end\n"
        << "  subsection Time integration\n"
        << "    set Scheme = theta\n"
        << "    set Theta  = 0.5\n"
        << "  end\n"
        << "end\n";
      if (!o)
        throw std::runtime_error("cannot write '" + file + "'");
    }



    std::string
    StarterCase::report_json() const
    {
      nlohmann::json j;
      j["case_name"]                         = settings.case_name;
      j["part_volume_m3"]                    = mould.part_volume;
      j["cavity_volume_m3"]                  = mould.cavity_volume;
      j["cavity_wall_area_m2"]               = mould.cavity_wall_area;
      j["inlet_area_m2"]                     = mould.inlet_area;
      j["inlet_centre_m"]                    = mould.inlet_centre;
      j["thinnest_wall_m"]                   = mould.thinnest_wall;
      j["mould_cells"]                       = mould.n_cells;
      j["mould_nodes"]                       = mould.n_nodes;
      j["cavity_cell_size_m"]                = mould.cavity_cell_size;
      j["cell_size_m"]                       = mould.cell_size;
      j["group_volume_m3"]                   = mould.group_volume;
      j["gating_volume_m3"]                  = mould.gating_volume;
      j["boundaries"]                        = mould.boundaries;
      j["particle_spacing_m"]                = particle_spacing;
      j["aligned_wall_fraction"]             = aligned_fraction;
      j["melt_particles"]                    = n_melt_particles;
      j["inlet_radius_m"]                    = inlet_radius;
      j["inlet_lattice_area_m2"]             = disc_area;
      j["pouring_speed_m_per_s"]             = pouring_speed;
      j["sprue_choke_m3_per_s"]              = choke_rate;
      j["pour_volume_m3"]                    = pour_volume;
      j["pour_time_s"]                       = pour_time;
      j["flow_end_time_s"]                   = flow_end_time;
      j["chvorinov_mould_constant_s_per_m2"] = mould_constant;
      j["chvorinov_time_s"]                  = chvorinov_time;
      j["part_area_m2"]                      = mould.part_area;
      j["largest_modulus_m"]                 = modulus;
      j["end_time_s"]                        = end_time;
      return j.dump(2);
    }
  } // namespace prepare
} // namespace sphcast
