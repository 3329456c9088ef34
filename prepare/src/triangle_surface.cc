// A welded triangle surface: checks, orientation, thickness, STL output.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sphcast/prepare/triangle_surface.h>
#include <sstream>
#include <stdexcept>

namespace sphcast
{
  namespace prepare
  {
    namespace
    {
      using V3 = Eigen::Vector3d;

      V3
      v3(const Point3 &p)
      {
        return V3(p[0], p[1], p[2]);
      }

      std::string
      place(const V3 &x)
      {
        std::ostringstream s;
        s << std::setprecision(6) << "(" << x[0] << ", " << x[1] << ", " << x[2]
          << ") m";
        return s.str();
      }

      /**
       * Parameter t of the crossing of the segment p + t (q - p), t in
       * (0, 1), with the triangle (a, b, c) (Moller and Trumbore 1997); -1
       * when they do not cross. A positive @p tolerance keeps the crossing
       * that far inside the triangle's edges (barycentric), a negative one
       * admits the edges.
       */
      double
      segment_crossing(const V3    &p,
                       const V3    &q,
                       const V3    &a,
                       const V3    &b,
                       const V3    &c,
                       const double tolerance)
      {
        const V3     d  = q - p;
        const V3     e1 = b - a, e2 = c - a;
        const V3     h   = d.cross(e2);
        const double det = e1.dot(h);
        if (std::abs(det) <= 1e-14 * d.norm() * e1.norm() * e2.norm())
          return -1.; // parallel (coplanar overlaps are not looked for)
        const V3     s = p - a;
        const double u = s.dot(h) / det;
        const V3     k = s.cross(e1);
        const double v = d.dot(k) / det;
        const double t = e2.dot(k) / det;
        if (u <= tolerance || v <= tolerance || u + v >= 1. - tolerance ||
            t <= 1e-12 || t >= 1. - 1e-12)
          return -1.;
        return t;
      }

      /// A uniform grid of buckets over a box, listing the triangles whose
      /// bounding boxes touch each cell.
      struct Buckets
      {
        V3                                     lower;
        double                                 cell = 1.;
        std::array<int, 3>                     n{{1, 1, 1}};
        std::vector<std::vector<unsigned int>> list;

        std::array<int, 3>
        cell_of(const V3 &x) const
        {
          std::array<int, 3> c;
          for (int d = 0; d < 3; ++d)
            c[d] = std::clamp(static_cast<int>((x[d] - lower[d]) / cell),
                              0,
                              n[d] - 1);
          return c;
        }
        std::size_t
        index(const std::array<int, 3> &c) const
        {
          return (static_cast<std::size_t>(c[2]) * n[1] + c[1]) * n[0] + c[0];
        }
      };

      Buckets
      make_buckets(const std::vector<Point3>                      &vertices,
                   const std::vector<std::array<unsigned int, 3>> &triangles,
                   const std::array<Point3, 2>                    &box)
      {
        Buckets b;
        b.lower       = v3(box[0]);
        const V3 size = v3(box[1]) - b.lower;
        // Cells of about the mean triangle size, at most 100 per direction.
        double mean = 0.;
        for (const auto &t : triangles)
          mean += (v3(vertices[t[1]]) - v3(vertices[t[0]])).norm();
        mean /= std::max<std::size_t>(1, triangles.size());
        b.cell = std::max({mean, size.maxCoeff() / 100., 1e-12});
        for (int d = 0; d < 3; ++d)
          b.n[d] = std::max(1, static_cast<int>(std::ceil(size[d] / b.cell)));
        b.list.resize(static_cast<std::size_t>(b.n[0]) * b.n[1] * b.n[2]);
        for (unsigned int i = 0; i < triangles.size(); ++i)
          {
            V3 lo = v3(vertices[triangles[i][0]]), hi = lo;
            for (int k = 1; k < 3; ++k)
              {
                lo = lo.cwiseMin(v3(vertices[triangles[i][k]]));
                hi = hi.cwiseMax(v3(vertices[triangles[i][k]]));
              }
            const auto c0 = b.cell_of(lo), c1 = b.cell_of(hi);
            for (int z = c0[2]; z <= c1[2]; ++z)
              for (int y = c0[1]; y <= c1[1]; ++y)
                for (int x = c0[0]; x <= c1[0]; ++x)
                  b.list[b.index({x, y, z})].push_back(i);
          }
        return b;
      }
    } // namespace



    TriangleSurface::TriangleSurface(
      const std::vector<std::array<Point3, 3>> &input,
      const double                              weld_tolerance)
    {
      const double tol = std::max(weld_tolerance, 1e-300);
      std::map<std::array<long long, 3>, unsigned int> index;
      for (const auto &t : input)
        {
          std::array<unsigned int, 3> tri;
          for (int k = 0; k < 3; ++k)
            {
              std::array<long long, 3> key;
              for (int d = 0; d < 3; ++d)
                key[d] = std::llround(t[k][d] / tol);
              const auto it = index.emplace(key, vertices.size());
              if (it.second)
                vertices.push_back(t[k]);
              tri[k] = it.first->second;
            }
          triangles.push_back(tri);
        }
    }



    std::string
    TriangleSurface::check() const
    {
      if (triangles.empty())
        return "the surface has no triangles";
      const auto   box  = bounding_box();
      const double size = (v3(box[1]) - v3(box[0])).norm();
      // Degenerate triangles: welded corners or no area.
      for (const auto &t : triangles)
        {
          const V3 a = v3(vertices[t[0]]), b = v3(vertices[t[1]]),
                   c = v3(vertices[t[2]]);
          if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
              (b - a).cross(c - a).norm() <= 1e-12 * size * size)
            return "the triangle at " + place((a + b + c) / 3.) +
                   " has no area";
        }
      // Closed and consistently oriented: every directed edge once, and its
      // reverse once.
      std::map<std::pair<unsigned int, unsigned int>, int> directed;
      for (const auto &t : triangles)
        for (int k = 0; k < 3; ++k)
          ++directed[{t[k], t[(k + 1) % 3]}];
      for (const auto &e : directed)
        {
          const auto reverse = directed.find({e.first.second, e.first.first});
          const int  n_back  = reverse == directed.end() ? 0 : reverse->second;
          const V3   mid =
            0.5 * (v3(vertices[e.first.first]) + v3(vertices[e.first.second]));
          if (e.second + n_back == 1)
            return "the surface is open: the edge at " + place(mid) +
                   " lies on one triangle only";
          if (e.second + n_back > 2)
            return "the surface is not a manifold: the edge at " + place(mid) +
                   " lies on " + std::to_string(e.second + n_back) +
                   " triangles";
          if (e.second != 1)
            return "the triangles are not consistently oriented: the two "
                   "triangles at the edge at " +
                   place(mid) + " run it the same way";
        }
      if (!(enclosed_volume() > 0.))
        return "the triangles face inward (the enclosed volume is "
               "negative): flip their orientation";
      // Crossing triangles: an edge of one through the inside of another
      // that shares no vertex with it.
      const Buckets buckets = make_buckets(vertices, triangles, box);
      const double  tol     = 1e-9;
      for (const auto &cell : buckets.list)
        for (std::size_t i = 0; i < cell.size(); ++i)
          for (std::size_t j = i + 1; j < cell.size(); ++j)
            {
              const auto &a = triangles[cell[i]], &b = triangles[cell[j]];
              bool        shared = false;
              for (const unsigned int u : a)
                for (const unsigned int w : b)
                  shared = shared || u == w;
              if (shared)
                continue;
              for (int pass = 0; pass < 2; ++pass)
                {
                  const auto &s = pass == 0 ? a : b, &r = pass == 0 ? b : a;
                  for (int k = 0; k < 3; ++k)
                    {
                      const V3     p = v3(vertices[s[k]]);
                      const V3     q = v3(vertices[s[(k + 1) % 3]]);
                      const double t = segment_crossing(p,
                                                        q,
                                                        v3(vertices[r[0]]),
                                                        v3(vertices[r[1]]),
                                                        v3(vertices[r[2]]),
                                                        tol);
                      if (t > 0.)
                        return "the surface intersects itself at " +
                               place(p + t * (q - p));
                    }
                }
            }
      return "";
    }



    void
    TriangleSurface::orient()
    {
      // Neighbours across each undirected edge.
      std::map<std::pair<unsigned int, unsigned int>, std::vector<unsigned int>>
        on_edge;
      for (unsigned int i = 0; i < triangles.size(); ++i)
        for (int k = 0; k < 3; ++k)
          on_edge[std::minmax(triangles[i][k], triangles[i][(k + 1) % 3])]
            .push_back(i);
      auto runs = [&](const unsigned int t, unsigned int a, unsigned int b) {
        for (int k = 0; k < 3; ++k)
          if (triangles[t][k] == a && triangles[t][(k + 1) % 3] == b)
            return true;
        return false;
      };
      std::vector<char>         done(triangles.size(), 0);
      std::vector<unsigned int> stack;
      for (unsigned int seed = 0; seed < triangles.size(); ++seed)
        {
          if (done[seed])
            continue;
          done[seed] = 1;
          stack.push_back(seed);
          while (!stack.empty())
            {
              const unsigned int t = stack.back();
              stack.pop_back();
              for (int k = 0; k < 3; ++k)
                {
                  const unsigned int a = triangles[t][k],
                                     b = triangles[t][(k + 1) % 3];
                  for (const unsigned int n : on_edge[std::minmax(a, b)])
                    if (n != t && !done[n])
                      {
                        // The neighbour must run the shared edge b -> a.
                        if (runs(n, a, b))
                          std::swap(triangles[n][1], triangles[n][2]);
                        done[n] = 1;
                        stack.push_back(n);
                      }
                }
            }
        }
      if (enclosed_volume() < 0.)
        for (auto &t : triangles)
          std::swap(t[1], t[2]);
    }



    double
    TriangleSurface::enclosed_volume() const
    {
      double v = 0.;
      for (const auto &t : triangles)
        v +=
          v3(vertices[t[0]]).dot(v3(vertices[t[1]]).cross(v3(vertices[t[2]])));
      return v / 6.;
    }



    double
    TriangleSurface::area() const
    {
      double a = 0.;
      for (const auto &t : triangles)
        a += 0.5 * (v3(vertices[t[1]]) - v3(vertices[t[0]]))
                     .cross(v3(vertices[t[2]]) - v3(vertices[t[0]]))
                     .norm();
      return a;
    }



    std::array<Point3, 2>
    TriangleSurface::bounding_box() const
    {
      std::array<Point3, 2> box;
      for (int d = 0; d < 3; ++d)
        {
          box[0][d] = std::numeric_limits<double>::max();
          box[1][d] = -std::numeric_limits<double>::max();
        }
      for (const auto &v : vertices)
        for (int d = 0; d < 3; ++d)
          {
            box[0][d] = std::min(box[0][d], v[d]);
            box[1][d] = std::max(box[1][d], v[d]);
          }
      return box;
    }



    double
    TriangleSurface::thickness(const double area_fraction) const
    {
      const auto    box     = bounding_box();
      const Buckets buckets = make_buckets(vertices, triangles, box);
      const double  reach   = (v3(box[1]) - v3(box[0])).norm();
      std::vector<std::pair<double, double>> samples; // thickness, area
      std::vector<unsigned int>              stamp(triangles.size(), 0);
      for (unsigned int i = 0; i < triangles.size(); ++i)
        {
          const V3 a          = v3(vertices[triangles[i][0]]),
                   b          = v3(vertices[triangles[i][1]]),
                   c          = v3(vertices[triangles[i][2]]);
          const V3     n      = (b - a).cross(c - a);
          const double area_i = 0.5 * n.norm();
          const V3     inward = -n.normalized();
          const V3     origin = (a + b + c) / 3.;
          const V3     far    = origin + reach * inward;
          double       best   = std::numeric_limits<double>::max();
          // March the ray cell by cell (half-cell steps) until the nearest
          // hit found lies behind the cells still to come.
          const int n_steps =
            static_cast<int>(std::ceil(2. * reach / buckets.cell)) + 1;
          std::size_t last = std::numeric_limits<std::size_t>::max();
          for (int s = 0; s <= n_steps; ++s)
            {
              const double along = s * 0.5 * buckets.cell;
              if (along > best + 2. * buckets.cell || along > reach)
                break;
              const std::size_t cell =
                buckets.index(buckets.cell_of(origin + along * inward));
              if (cell == last)
                continue;
              last = cell;
              for (const unsigned int j : buckets.list[cell])
                {
                  if (j == i || stamp[j] == i + 1)
                    continue;
                  stamp[j]       = i + 1;
                  const auto  &t = triangles[j];
                  const double h = segment_crossing(origin,
                                                    far,
                                                    v3(vertices[t[0]]),
                                                    v3(vertices[t[1]]),
                                                    v3(vertices[t[2]]),
                                                    // a ray through an
                                                    // edge still hits
                                                    -1e-9);
                  if (h > 0.)
                    best = std::min(best, h * reach);
                }
            }
          if (best < std::numeric_limits<double>::max())
            samples.emplace_back(best, area_i);
        }
      if (samples.empty())
        return 0.;
      std::sort(samples.begin(), samples.end());
      double total = 0.;
      for (const auto &s : samples)
        total += s.second;
      double below = 0.;
      for (const auto &s : samples)
        {
          below += s.second;
          if (below >= area_fraction * total)
            return s.first;
        }
      return samples.back().first;
    }



    void
    TriangleSurface::write_stl(const std::string &file,
                               const std::string &solid_name) const
    {
      std::ofstream out(file);
      if (!out)
        throw std::runtime_error("cannot write '" + file + "'");
      out << std::setprecision(10) << "solid " << solid_name << '\n';
      for (const auto &t : triangles)
        {
          const V3 a = v3(vertices[t[0]]), b = v3(vertices[t[1]]),
                   c = v3(vertices[t[2]]);
          const V3 n = (b - a).cross(c - a).normalized();
          out << "  facet normal " << n[0] << ' ' << n[1] << ' ' << n[2]
              << "\n    outer loop\n";
          for (const V3 &p : {a, b, c})
            out << "      vertex " << p[0] << ' ' << p[1] << ' ' << p[2]
                << '\n';
          out << "    endloop\n  endfacet\n";
        }
      out << "endsolid " << solid_name << '\n';
      if (!out)
        throw std::runtime_error("cannot write '" + file + "'");
    }
  } // namespace prepare
} // namespace sphcast
