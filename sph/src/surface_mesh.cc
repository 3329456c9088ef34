#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sphcast/common/input_error.h>
#include <sphcast/sph/geometry/surface_mesh.h>
#include <sstream>

namespace sphcast
{
  namespace sph
  {
    namespace
    {
      Vec<3>
      cross(const Vec<3> &a, const Vec<3> &b)
      {
        return Vec<3>{{a[1] * b[2] - a[2] * b[1],
                       a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]}};
      }

      // Closest point on triangle abc to p (Ericson, Real-Time Collision
      // Detection, 5.1.5), returned as squared distance.
      double
      facet_distance2(const Vec<3> &p, const std::array<Vec<3>, 3> &t)
      {
        const Vec<3> &a = t[0], &b = t[1], &c = t[2];
        const Vec<3>  ab = b - a, ac = c - a, ap = p - a;
        const double  d1 = dot(ab, ap), d2 = dot(ac, ap);
        if (d1 <= 0. && d2 <= 0.)
          return norm_square(ap);
        const Vec<3> bp = p - b;
        const double d3 = dot(ab, bp), d4 = dot(ac, bp);
        if (d3 >= 0. && d4 <= d3)
          return norm_square(bp);
        const double vc = d1 * d4 - d3 * d2;
        if (vc <= 0. && d1 >= 0. && d3 <= 0.)
          return norm_square(ap - (d1 / (d1 - d3)) * ab);
        const Vec<3> cp = p - c;
        const double d5 = dot(ab, cp), d6 = dot(ac, cp);
        if (d6 >= 0. && d5 <= d6)
          return norm_square(cp);
        const double vb = d5 * d2 - d1 * d6;
        if (vb <= 0. && d2 >= 0. && d6 <= 0.)
          return norm_square(ap - (d2 / (d2 - d6)) * ac);
        const double va = d3 * d6 - d5 * d4;
        if (va <= 0. && (d4 - d3) >= 0. && (d5 - d6) >= 0.)
          {
            const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
            return norm_square(bp - w * (c - b));
          }
        const double denom = 1. / (va + vb + vc);
        return norm_square(ap - (vb * denom) * ab - (vc * denom) * ac);
      }

      double
      facet_distance2(const Vec<2> &p, const std::array<Vec<2>, 2> &s)
      {
        const Vec<2> ab = s[1] - s[0];
        const double L2 = norm_square(ab);
        double       t  = L2 > 0. ? dot(p - s[0], ab) / L2 : 0.;
        t               = std::clamp(t, 0., 1.);
        return norm_square(p - s[0] - t * ab);
      }

      std::vector<std::array<Vec<3>, 3>>
      read_stl(const std::string &name,
               const std::string &input,
               const std::string &parameter)
      {
        std::ifstream in(name, std::ios::binary);
        if (!in)
          throw InputError(input,
                           parameter,
                           "cannot open surface file '" + name + "'",
                           "a readable STL file");
        std::string bytes((std::istreambuf_iterator<char>(in)),
                          std::istreambuf_iterator<char>());
        std::vector<std::array<Vec<3>, 3>> triangles;
        // Binary: 80-byte header, uint32 count, 50 bytes per triangle. Some
        // exporters write "solid" into binary headers, so decide by size.
        if (bytes.size() >= 84)
          {
            std::uint32_t n;
            std::memcpy(&n, bytes.data() + 80, 4);
            if (bytes.size() == 84 + 50 * static_cast<std::size_t>(n))
              {
                triangles.resize(n);
                for (std::uint32_t t = 0; t < n; ++t)
                  for (int v = 0; v < 3; ++v)
                    for (int d = 0; d < 3; ++d)
                      {
                        float f;
                        std::memcpy(&f,
                                    bytes.data() + 84 + 50 * t + 12 + 12 * v +
                                      4 * d,
                                    4);
                        triangles[t][v][d] = f;
                      }
                return triangles;
              }
          }
        std::istringstream    text(bytes);
        std::string           word;
        std::array<Vec<3>, 3> tri;
        int                   n_vertex = 0;
        while (text >> word)
          if (word == "vertex")
            {
              for (int d = 0; d < 3; ++d)
                if (!(text >> tri[n_vertex][d]))
                  throw InputError(input,
                                   parameter,
                                   "malformed vertex in ASCII STL '" + name +
                                     "'",
                                   "vertex x y z");
              if (++n_vertex == 3)
                {
                  triangles.push_back(tri);
                  n_vertex = 0;
                }
            }
        if (n_vertex != 0)
          throw InputError(input,
                           parameter,
                           "ASCII STL '" + name + "' ends inside a facet",
                           "facets of three vertices");
        return triangles;
      }

      std::vector<std::array<Vec<2>, 2>>
      read_polyline(const std::string &name,
                    const std::string &input,
                    const std::string &parameter)
      {
        std::ifstream in(name);
        if (!in)
          throw InputError(input,
                           parameter,
                           "cannot open polyline file '" + name + "'",
                           "a readable file of 'x y' lines");
        std::vector<Vec<2>> points;
        std::string         line;
        unsigned            line_no = 0;
        while (std::getline(in, line))
          {
            ++line_no;
            const auto hash = line.find('#');
            if (hash != std::string::npos)
              line.erase(hash);
            for (char &c : line)
              if (c == ',')
                c = ' ';
            std::istringstream s(line);
            Vec<2>             p;
            if (!(s >> p[0]))
              continue;
            if (!(s >> p[1]))
              throw InputError(input,
                               parameter,
                               "line " + std::to_string(line_no) + " of '" +
                                 name + "' has one number",
                               "'x y' per line");
            points.push_back(p);
          }
        std::vector<std::array<Vec<2>, 2>> segments;
        for (std::size_t k = 0; k + 1 < points.size(); ++k)
          segments.push_back({points[k], points[k + 1]});
        return segments;
      }
    } // namespace

    template <int dim>
    SurfaceMesh<dim>::SurfaceMesh(const std::string &file,
                                  const double       scale,
                                  const Vec<dim>    &translation,
                                  const double       band,
                                  const std::string &input_file,
                                  const std::string &parameter)
      : band_(band)
    {
      if constexpr (dim == 3)
        facets = read_stl(file, input_file, parameter);
      else
        facets = read_polyline(file, input_file, parameter);
      if (facets.size() < (dim == 3 ? 4u : 3u))
        throw InputError(input_file,
                         parameter,
                         "surface '" + file +
                           "' has too few facets to enclose a volume",
                         dim == 3 ? "a closed STL surface" :
                                    "a closed polyline");
      for (auto &f : facets)
        for (auto &v : f)
          v = scale * v + translation;
      for (int d = 0; d < dim; ++d)
        {
          lower_[d] = std::numeric_limits<double>::max();
          upper_[d] = std::numeric_limits<double>::lowest();
        }
      for (const auto &f : facets)
        for (const auto &v : f)
          for (int d = 0; d < dim; ++d)
            {
              lower_[d] = std::min(lower_[d], v[d]);
              upper_[d] = std::max(upper_[d], v[d]);
            }
      const double size = norm(upper_ - lower_);
      const double tol  = 1e-7 * size;

      // Closedness. Weld vertices on a grid of the tolerance, then every
      // edge must be shared by exactly two facets.
      if constexpr (dim == 2)
        {
          if (norm(facets.front()[0] - facets.back()[1]) > tol)
            throw InputError(
              input_file,
              parameter,
              "polyline '" + file +
                "' is not closed (last point differs from the first)",
              "a closed polyline: repeat the first point at the end");
        }
      else
        {
          auto key = [&](const Vec<3> &v) {
            std::array<long long, 3> k;
            for (int d = 0; d < 3; ++d)
              k[d] = std::llround((v[d] - lower_[d]) / tol);
            return k;
          };
          std::map<std::array<long long, 3>, unsigned> vertex_index;
          std::map<std::pair<unsigned, unsigned>, int> edge_count;
          for (const auto &f : facets)
            {
              std::array<unsigned, 3> idx;
              for (int v = 0; v < 3; ++v)
                idx[v] = vertex_index.emplace(key(f[v]), vertex_index.size())
                           .first->second;
              for (int e = 0; e < 3; ++e)
                {
                  unsigned a = idx[e], b = idx[(e + 1) % 3];
                  if (a > b)
                    std::swap(a, b);
                  ++edge_count[{a, b}];
                }
            }
          std::size_t                   n_bad = 0;
          std::pair<unsigned, unsigned> first_bad{0, 0};
          for (const auto &e : edge_count)
            if (e.second != 2 && n_bad++ == 0)
              first_bad = e.first;
          if (n_bad > 0)
            {
              // Where: the middle of the first such edge, for the user to find.
              std::vector<Vec<dim>> position(vertex_index.size());
              for (const auto &f : facets)
                for (int v = 0; v < 3; ++v)
                  position[vertex_index.at(key(f[v]))] = f[v];
              const Vec<dim> mid =
                0.5 * (position[first_bad.first] + position[first_bad.second]);
              std::ostringstream at;
              at << "(" << mid[0] << ", " << mid[1] << ", " << mid[2] << ") m";
              throw InputError(input_file,
                               parameter,
                               "surface '" + file +
                                 "' is not closed: " + std::to_string(n_bad) +
                                 " edges are not shared by exactly two "
                                 "triangles, the first at " +
                                 at.str(),
                               "a closed (watertight) STL surface");
            }
        }
      build_buckets();
    }

    template <int dim>
    void
    SurfaceMesh<dim>::build_buckets()
    {
      // Cells of about the band, at most ~2e6 of them.
      const Vec<dim> extent = upper_ - lower_;
      cell                  = band_;
      for (;;)
        {
          double total = 1;
          for (int d = 0; d < dim; ++d)
            total *= std::floor((extent[d] + 2 * band_) / cell) + 1;
          if (total < 2e6)
            break;
          cell *= 1.5;
        }
      std::size_t total = 1;
      for (int d = 0; d < dim; ++d)
        {
          n_cells[d] =
            static_cast<int>(std::floor((extent[d] + 2 * band_) / cell)) + 1;
          total *= n_cells[d];
        }
      buckets.assign(total, {});
      for (unsigned f = 0; f < facets.size(); ++f)
        {
          std::array<int, dim> lo, hi;
          for (int d = 0; d < dim; ++d)
            {
              double a = std::numeric_limits<double>::max(), b = -a;
              for (const auto &v : facets[f])
                {
                  a = std::min(a, v[d]);
                  b = std::max(b, v[d]);
                }
              lo[d] = std::clamp(static_cast<int>(std::floor(
                                   (a - band_ - (lower_[d] - band_)) / cell)),
                                 0,
                                 n_cells[d] - 1);
              hi[d] = std::clamp(static_cast<int>(std::floor(
                                   (b + band_ - (lower_[d] - band_)) / cell)),
                                 0,
                                 n_cells[d] - 1);
            }
          if constexpr (dim == 2)
            {
              for (int j = lo[1]; j <= hi[1]; ++j)
                for (int i = lo[0]; i <= hi[0]; ++i)
                  buckets[j * n_cells[0] + i].push_back(f);
            }
          else
            {
              for (int k = lo[2]; k <= hi[2]; ++k)
                for (int j = lo[1]; j <= hi[1]; ++j)
                  for (int i = lo[0]; i <= hi[0]; ++i)
                    buckets[(static_cast<std::size_t>(k) * n_cells[1] + j) *
                              n_cells[0] +
                            i]
                      .push_back(f);
            }
        }
      // Ray buckets over the directions across x (y in 2D, y-z in 3D).
      std::size_t n_ray_total = 1;
      for (int d = 1; d < dim; ++d)
        {
          n_ray[d] = n_cells[d];
          n_ray_total *= n_ray[d];
        }
      ray_buckets.assign(n_ray_total, {});
      for (unsigned f = 0; f < facets.size(); ++f)
        {
          std::array<int, dim> lo{}, hi{};
          for (int d = 1; d < dim; ++d)
            {
              double a = std::numeric_limits<double>::max(), b = -a;
              for (const auto &v : facets[f])
                {
                  a = std::min(a, v[d]);
                  b = std::max(b, v[d]);
                }
              lo[d] = std::clamp(static_cast<int>(std::floor(
                                   (a - (lower_[d] - band_)) / cell)),
                                 0,
                                 n_ray[d] - 1);
              hi[d] = std::clamp(static_cast<int>(std::floor(
                                   (b - (lower_[d] - band_)) / cell)),
                                 0,
                                 n_ray[d] - 1);
            }
          if constexpr (dim == 2)
            {
              for (int j = lo[1]; j <= hi[1]; ++j)
                ray_buckets[j].push_back(f);
            }
          else
            {
              for (int k = lo[2]; k <= hi[2]; ++k)
                for (int j = lo[1]; j <= hi[1]; ++j)
                  ray_buckets[k * n_ray[1] + j].push_back(f);
            }
        }
    }

    template <int dim>
    double
    SurfaceMesh<dim>::unsigned_distance(const Vec<dim> &x,
                                        const double    limit) const
    {
      std::size_t c = 0;
      for (int d = dim - 1; d >= 0; --d)
        {
          const int cd =
            static_cast<int>(std::floor((x[d] - (lower_[d] - band_)) / cell));
          if (cd < 0 || cd >= n_cells[d])
            return limit;
          c = c * n_cells[d] + cd;
        }
      double best = limit * limit;
      for (const unsigned f : buckets[c])
        best = std::min(best, facet_distance2(x, facets[f]));
      return std::sqrt(best);
    }

    template <int dim>
    bool
    SurfaceMesh<dim>::inside(const Vec<dim> &x) const
    {
      for (int d = 0; d < dim; ++d)
        if (x[d] < lower_[d] || x[d] > upper_[d])
          return false;
      std::size_t c = 0;
      for (int d = dim - 1; d >= 1; --d)
        {
          const int cd = std::clamp(static_cast<int>(std::floor(
                                      (x[d] - (lower_[d] - band_)) / cell)),
                                    0,
                                    n_ray[d] - 1);
          c            = c * n_ray[d] + cd;
        }
      unsigned crossings = 0;
      if constexpr (dim == 2)
        {
          for (const unsigned f : ray_buckets[c])
            {
              const Vec<2> &a = facets[f][0], &b = facets[f][1];
              // Half-open in y: a vertex on the ray counts once.
              if ((a[1] <= x[1]) != (b[1] <= x[1]))
                {
                  const double t  = (x[1] - a[1]) / (b[1] - a[1]);
                  const double xc = a[0] + t * (b[0] - a[0]);
                  crossings += xc > x[0];
                }
            }
        }
      else
        {
          // Shift the ray off the mesh's edges by an irrational fraction of
          // its size: facets tile the projection, so a generic ray crosses
          // each sheet exactly once.
          const double size = norm(upper_ - lower_);
          const double y    = x[1] + 1.2345678e-7 * size,
                       z    = x[2] + 2.3456789e-7 * size;
          for (const unsigned f : ray_buckets[c])
            {
              const auto  &t = facets[f];
              const double d = (t[1][1] - t[0][1]) * (t[2][2] - t[0][2]) -
                               (t[2][1] - t[0][1]) * (t[1][2] - t[0][2]);
              if (d == 0.)
                continue;
              const double u = ((y - t[0][1]) * (t[2][2] - t[0][2]) -
                                (t[2][1] - t[0][1]) * (z - t[0][2])) /
                               d;
              const double v = ((t[1][1] - t[0][1]) * (z - t[0][2]) -
                                (y - t[0][1]) * (t[1][2] - t[0][2])) /
                               d;
              if (u < 0. || v < 0. || u + v > 1.)
                continue;
              const double xc =
                t[0][0] + u * (t[1][0] - t[0][0]) + v * (t[2][0] - t[0][0]);
              crossings += xc > x[0];
            }
        }
      return crossings % 2 == 1;
    }

    template <int dim>
    double
    SurfaceMesh<dim>::signed_distance(const Vec<dim> &x) const
    {
      const double limit = band_ + 1e-3 * band_;
      const double u     = unsigned_distance(x, limit);
      return inside(x) ? -u : u;
    }

    template <int dim>
    double
    SurfaceMesh<dim>::enclosed_volume() const
    {
      double v = 0;
      for (const auto &f : facets)
        {
          if constexpr (dim == 2)
            v += 0.5 * (f[0][0] * f[1][1] - f[1][0] * f[0][1]);
          else
            v += dot(f[0], cross(f[1], f[2])) / 6.;
        }
      return std::abs(v);
    }

    template <int dim>
    Vec<dim>
    SurfaceMesh<dim>::aligned_lattice_origin(const double dp) const
    {
      const double tol = 1e-7 * norm(upper_ - lower_);
      Vec<dim>     origin;
      for (int d = 0; d < dim; ++d)
        {
          // Residues (coordinate - lower) mod dp, rounded to the tolerance,
          // with the facet measure that lies on them.
          std::map<long long, double> votes;
          for (const auto &f : facets)
            {
              bool normal_to_d = true;
              for (int v = 1; v < dim; ++v)
                normal_to_d &= std::abs(f[v][d] - f[0][d]) <= tol;
              if (!normal_to_d)
                continue;
              double measure;
              if constexpr (dim == 2)
                measure = norm(f[1] - f[0]);
              else
                measure = 0.5 * norm(cross(f[1] - f[0], f[2] - f[0]));
              double r = std::fmod(f[0][d] - lower_[d], dp);
              if (r < 0.)
                r += dp;
              long long key = std::llround(r / std::max(tol, 1e-300));
              // Residues near dp are residues near 0.
              if (dp - r <= tol)
                key = 0;
              votes[key] += measure;
            }
          double best_key = 0., best = 0.;
          for (const auto &v : votes)
            if (v.second > best * (1. + 1e-12))
              {
                best     = v.second;
                best_key = static_cast<double>(v.first);
              }
          origin[d] = lower_[d] + best_key * std::max(tol, 1e-300);
        }
      return origin;
    }

    template class SurfaceMesh<2>;
    template class SurfaceMesh<3>;
  } // namespace sph
} // namespace sphcast
