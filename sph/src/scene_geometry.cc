#include <algorithm>
#include <cmath>
#include <limits>
#include <sphcast/common/input_error.h>
#include <sphcast/sph/scene_geometry.h>
#include <sphcast/sph/surface_mesh.h>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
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
    }

    template <int dim>
    SceneGeometry<dim>::~SceneGeometry() = default;

    template <int dim>
    double
    SceneGeometry<dim>::distance(const Vec<dim> &x) const
    {
      double d = std::numeric_limits<double>::max();
      for (const auto &c : settings_.containers)
        {
          Vec<dim> hi = to_vec<dim>(c.box.upper);
          if (c.open_top)
            hi[dim - 1] = std::numeric_limits<double>::max() / 4;
          d = std::min(d, -box_distance<dim>(x, to_vec<dim>(c.box.lower), hi));
        }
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
