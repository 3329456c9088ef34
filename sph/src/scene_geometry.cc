#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sphcast/common/input_error.h>
#include <sphcast/sph/geometry/scene_geometry.h>
#include <sphcast/sph/geometry/surface_mesh.h>
#include <string>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      /// A coordinate for a message: 6 significant digits, no trailing zeros.
      std::string
      format_number(const double x)
      {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), "%.6g", x);
        return buffer;
      }

      /// Signed distance to the box of container @p c [m], negative
      /// inside; an open top reaches up without end.
      template <int dim>
      double
      container_box_distance(const Vec<dim> &x, const Container &c)
      {
        Vec<dim> hi = to_vec<dim>(c.box.upper);
        if (c.open_top)
          hi[dim - 1] = std::numeric_limits<double>::max() / 4;
        return box_distance<dim>(x, to_vec<dim>(c.box.lower), hi);
      }

      template <int dim>
      double
      cylinder_distance(const Vec<dim> &x, const Cylinder &c)
      {
        const Vec<dim> a = to_vec<dim>(c.a);
        if constexpr (dim == 2)
          return norm(x - a) - c.radius;
        else
          {
            const Vec<dim> axis   = to_vec<dim>(c.b) - a;
            const double   length = norm(axis);
            const Vec<dim> e      = (1. / length) * axis;
            const double   s      = dot(x - a, e);
            const double   radial = norm((x - a) - s * e) - c.radius;
            const double   axial  = std::max(-s, s - length);
            if (radial > 0. && axial > 0.)
              return std::sqrt(radial * radial + axial * axial);
            return std::max(radial, axial);
          }
      }

      template <int dim>
      void
      grow(Vec<dim> &lo, Vec<dim> &hi, const Vec<dim> &a, const Vec<dim> &b)
      {
        for (int d = 0; d < dim; ++d)
          {
            lo[d] = std::min(lo[d], std::min(a[d], b[d]));
            hi[d] = std::max(hi[d], std::max(a[d], b[d]));
          }
      }
    } // namespace

    template <int dim>
    SceneGeometry<dim>::SceneGeometry(const SceneSettings &settings,
                                      const std::string   &file)
      : settings_(settings)
    {
      const double dp = settings.particle_spacing;
      accuracy_ =
        (settings.n_wall_layers + 4) * dp + 2. * settings.h_over_dp * dp;
      for (unsigned int s = 0; s < settings.surfaces.size(); ++s)
        surfaces_.emplace_back(std::make_unique<SurfaceMesh<dim>>(
          settings.surfaces[s].file,
          settings.surfaces[s].scale,
          to_vec<dim>(settings.surfaces[s].translation),
          accuracy_,
          file,
          "Geometry/Surface files"));

      for (int d = 0; d < dim; ++d)
        {
          lower_[d] = std::numeric_limits<double>::max();
          upper_[d] = std::numeric_limits<double>::lowest();
        }
      bool have_origin = false;
      auto set_origin  = [&](const Vec<dim> &o) {
        if (!have_origin)
          origin_ = o;
        have_origin = true;
      };
      for (const auto &c : settings.containers)
        {
          grow(lower_,
               upper_,
               to_vec<dim>(c.box.lower),
               to_vec<dim>(c.box.upper));
          set_origin(to_vec<dim>(c.box.lower));
        }
      for (const auto &b : settings.fluid_blocks)
        {
          grow(lower_,
               upper_,
               to_vec<dim>(b.box.lower),
               to_vec<dim>(b.box.upper));
          set_origin(to_vec<dim>(b.box.lower));
        }
      for (const auto &s : surfaces_)
        {
          grow(lower_, upper_, s->lower(), s->upper());
          set_origin(s->aligned_lattice_origin(dp));
        }
      for (const auto &b : settings.solid_boxes)
        grow(lower_, upper_, to_vec<dim>(b.lower), to_vec<dim>(b.upper));
      for (const auto &b : settings.pistons)
        grow(lower_,
             upper_,
             to_vec<dim>(b.box.lower),
             to_vec<dim>(b.box.upper));
      for (const auto &c : settings.cylinders)
        {
          Vec<dim> r;
          for (int d = 0; d < dim; ++d)
            r[d] = c.radius;
          grow(lower_, upper_, to_vec<dim>(c.a) - r, to_vec<dim>(c.a) + r);
          if (dim == 3)
            grow(lower_, upper_, to_vec<dim>(c.b) - r, to_vec<dim>(c.b) + r);
        }
      for (const auto &in : settings.inlets)
        grow(lower_, upper_, to_vec<dim>(in.centre), to_vec<dim>(in.centre));
      if (!is_empty(settings.domain, dim))
        {
          lower_ = to_vec<dim>(settings.domain.lower);
          upper_ = to_vec<dim>(settings.domain.upper);
          set_origin(lower_);
        }
      if (!(lower_[0] <= upper_[0]))
        throw InputError(file,
                         "Geometry/Fluid boxes",
                         "the scene has no fluid, container, surface or domain",
                         "at least one fluid box or a domain");
      if (!have_origin)
        origin_ = lower_;
      check_fluid_blocks(file);
    }

    template <int dim>
    bool
    SceneGeometry<dim>::in_a_container(const Vec<dim> &x) const
    {
      for (const auto &c : settings_.containers)
        if (container_box_distance<dim>(x, c) < 0.)
          return true;
      for (unsigned int s = 0; s < surfaces_.size(); ++s)
        if (settings_.surfaces[s].fluid_inside && surfaces_[s]->inside(x))
          return true;
      return false;
    }

    template <int dim>
    void
    SceneGeometry<dim>::check_fluid_blocks(const std::string &file) const
    {
      // Only scenes whose fluid space is enclosed (tanks or cavities): a
      // fluid box in a scene of planes or a periodic domain has nothing to
      // reach out of. The melt the lattice would put outside every container
      // would be dropped (or fall away) in silence.
      bool enclosed = !settings_.containers.empty();
      for (const auto &sf : settings_.surfaces)
        enclosed = enclosed || sf.fluid_inside;
      if (!enclosed)
        return;
      // A grid of 9 points a side over the box, its corners half a spacing
      // inside (the outermost lattice sites): every one must lie in a
      // container or cavity.
      const double  dp     = settings_.particle_spacing;
      constexpr int n      = 9;
      const auto   &blocks = settings_.fluid_blocks;
      for (std::size_t b = 0; b < blocks.size(); ++b)
        {
          Vec<dim> lo = to_vec<dim>(blocks[b].box.lower),
                   hi = to_vec<dim>(blocks[b].box.upper);
          for (int d = 0; d < dim; ++d)
            {
              const double inset = std::min(0.5 * dp, 0.5 * (hi[d] - lo[d]));
              lo[d] += inset;
              hi[d] -= inset;
            }
          const int n_points = dim == 2 ? n * n : n * n * n;
          for (int k = 0; k < n_points; ++k)
            {
              Vec<dim> x;
              int      rest = k;
              for (int d = 0; d < dim; ++d, rest /= n)
                x[d] = lo[d] + (hi[d] - lo[d]) * (rest % n) / (n - 1.);
              if (in_a_container(x))
                continue;
              std::string where, box;
              for (int d = 0; d < dim; ++d)
                {
                  where += (d ? "," : "") + format_number(x[d]);
                  box += (d ? "," : "") + format_number(blocks[b].box.lower[d]);
                }
              box += " : ";
              for (int d = 0; d < dim; ++d)
                box += (d ? "," : "") + format_number(blocks[b].box.upper[d]);
              throw InputError(file,
                               "Geometry/Fluid boxes",
                               "fluid box " + std::to_string(b + 1) + " (" +
                                 box +
                                 ") reaches outside every container "
                                 "and cavity, at (" +
                                 where + ")",
                               "fluid boxes inside a container box or cavity");
            }
        }
    }

    template <int dim>
    SceneGeometry<dim>::~SceneGeometry() = default;

    template <int dim>
    double
    SceneGeometry<dim>::distance(const Vec<dim> &x) const
    {
      double d = std::numeric_limits<double>::max();
      for (const auto &c : settings_.containers)
        d = std::min(d, -container_box_distance<dim>(x, c));
      for (const auto &b : settings_.solid_boxes)
        d = std::min(
          d, box_distance<dim>(x, to_vec<dim>(b.lower), to_vec<dim>(b.upper)));
      for (const auto &p : settings_.planes)
        {
          const Vec<dim> n = to_vec<dim>(p.normal);
          d = std::min(d, dot(x - to_vec<dim>(p.point), (1. / norm(n)) * n));
        }
      for (const auto &c : settings_.cylinders)
        d = std::min(d,
                     c.solid ? cylinder_distance<dim>(x, c) :
                               -cylinder_distance<dim>(x, c));
      for (unsigned int s = 0; s < surfaces_.size(); ++s)
        {
          const double sd = surfaces_[s]->signed_distance(x);
          d = std::min(d, settings_.surfaces[s].fluid_inside ? -sd : sd);
        }
      return d;
    }

    template <int dim>
    bool
    SceneGeometry<dim>::in_filled_cavity(const Vec<dim> &x) const
    {
      for (unsigned int s = 0; s < surfaces_.size(); ++s)
        if (settings_.surfaces[s].fluid_inside && settings_.surfaces[s].fill &&
            surfaces_[s]->inside(x))
          return true;
      return false;
    }

    template class SceneGeometry<2>;
    template class SceneGeometry<3>;
  } // namespace sph
} // namespace sphcast
