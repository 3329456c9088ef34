// The cavity and the mould around it, built and meshed with gmsh's
// OpenCASCADE kernel.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <gmsh.h>
#include <limits>
#include <set>
#include <sphcast/common/input_error.h>
#include <sphcast/prepare/mould_builder.h>
#include <sphcast/sph/geometry/surface_mesh.h>
#include <sstream>
#include <stdexcept>

namespace sphcast
{
  namespace prepare
  {
    namespace occ = gmsh::model::occ;

    namespace
    {
      /// gmsh is a process-wide singleton: one model at a time, finalised
      /// on every way out.
      class GmshContext
      {
      public:
        GmshContext()
        {
          gmsh::initialize();
          gmsh::option::setNumber("General.Terminal", 0);
          gmsh::option::setNumber("General.Verbosity", 1);
          gmsh::model::add("sphcast_prepare");
        }
        ~GmshContext()
        {
          gmsh::finalize();
        }
        GmshContext(const GmshContext &) = delete;
        GmshContext &
        operator=(const GmshContext &) = delete;
      };

      std::string
      lowercase_extension(const std::string &file)
      {
        std::string ext = std::filesystem::path(file).extension().string();
        for (auto &c : ext)
          c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return ext;
      }

      /// An STL, checked, as triangles in the case's frame [m].
      TriangleSurface
      read_checked_stl(const std::string &file,
                       const double       scale,
                       const Point3      &shift,
                       const std::string &input_file,
                       const std::string &parameter)
      {
        // SurfaceMesh reads ASCII and binary STL and refuses open ones.
        const sph::SurfaceMesh<3>          mesh(file,
                                       scale,
                                       sph::Vec<3>{shift[0],
                                                            shift[1],
                                                            shift[2]},
                                       // distances are not asked for
                                       1e-3,
                                       input_file,
                                       parameter);
        std::vector<std::array<Point3, 3>> triangles(mesh.n_facets());
        for (std::size_t i = 0; i < mesh.n_facets(); ++i)
          for (int k = 0; k < 3; ++k)
            for (int d = 0; d < 3; ++d)
              triangles[i][k][d] = mesh.facet(i)[k][d];
        double size = 0.;
        for (int d = 0; d < 3; ++d)
          size = std::max(size, mesh.upper()[d] - mesh.lower()[d]);
        TriangleSurface   surface(triangles, 1e-9 * size);
        const std::string defect = surface.check();
        if (!defect.empty())
          throw InputError(input_file,
                           parameter,
                           "'" + file + "': " + defect,
                           "a closed, outward-oriented STL surface that does "
                           "not intersect itself");
        return surface;
      }

      /// An OpenCASCADE solid bounded by the triangles of @p surface (one
      /// planar face per triangle, sewn into a shell).
      int
      add_solid(const TriangleSurface &surface)
      {
        std::vector<int> points(surface.n_vertices());
        for (std::size_t i = 0; i < surface.n_vertices(); ++i)
          points[i] = occ::addPoint(surface.vertex(i)[0],
                                    surface.vertex(i)[1],
                                    surface.vertex(i)[2]);
        std::map<std::pair<unsigned int, unsigned int>, int> lines;
        std::vector<int>                                     faces;
        for (std::size_t t = 0; t < surface.n_triangles(); ++t)
          {
            const auto      &tri = surface.triangle(t);
            std::vector<int> loop;
            for (int k = 0; k < 3; ++k)
              {
                const unsigned int a = tri[k], b = tri[(k + 1) % 3];
                const auto         key = std::minmax(a, b);
                auto               it  = lines.find(key);
                if (it == lines.end())
                  it = lines
                         .emplace(key,
                                  occ::addLine(points[key.first],
                                               points[key.second]))
                         .first;
                loop.push_back(a < b ? it->second : -it->second);
              }
            faces.push_back(occ::addPlaneSurface({occ::addCurveLoop(loop)}));
          }
        return occ::addVolume({occ::addSurfaceLoop(faces, -1, true)});
      }

      int
      add_shape(const Shape &s)
      {
        switch (s.kind)
          {
            case Shape::Kind::box:
              return occ::addBox(s.a[0],
                                 s.a[1],
                                 s.a[2],
                                 s.b[0] - s.a[0],
                                 s.b[1] - s.a[1],
                                 s.b[2] - s.a[2]);
            case Shape::Kind::cylinder:
              return occ::addCylinder(
                s.a[0], s.a[1], s.a[2], s.b[0], s.b[1], s.b[2], s.r0);
            case Shape::Kind::cone:
              return occ::addCone(
                s.a[0], s.a[1], s.a[2], s.b[0], s.b[1], s.b[2], s.r0, s.r1);
          }
        return -1;
      }

      std::string
      coordinate(const int axis, const double value)
      {
        std::ostringstream s;
        s << "xyz"[axis] << " = " << value << " m";
        return s.str();
      }

      /// Volumes among @p pieces.
      std::set<int>
      volumes(const gmsh::vectorpair &pieces)
      {
        std::set<int> v;
        for (const auto &p : pieces)
          if (p.first == 3)
            v.insert(p.second);
        return v;
      }

      std::set<int>
      boundary_surfaces(const std::set<int> &vols, const bool combined)
      {
        gmsh::vectorpair in, out;
        for (const int v : vols)
          in.emplace_back(3, v);
        if (in.empty())
          return {};
        gmsh::model::getBoundary(in, out, combined, false, false);
        std::set<int> s;
        for (const auto &o : out)
          s.insert(std::abs(o.second));
        return s;
      }

      /// The triangles of the mesh on @p surfaces (quadrilaterals split
      /// along a diagonal) [m].
      std::vector<std::array<Point3, 3>>
      mesh_triangles(const std::set<int> &surfaces)
      {
        std::vector<std::size_t> tags;
        std::vector<double>      coords, parametric;
        gmsh::model::mesh::getNodes(
          tags, coords, parametric, -1, -1, true, false);
        std::map<std::size_t, Point3> node;
        for (std::size_t i = 0; i < tags.size(); ++i)
          node[tags[i]] = {coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]};
        std::vector<std::array<Point3, 3>> triangles;
        for (const int s : surfaces)
          {
            std::vector<int>                      types;
            std::vector<std::vector<std::size_t>> elements, nodes;
            gmsh::model::mesh::getElements(types, elements, nodes, 2, s);
            for (std::size_t k = 0; k < types.size(); ++k)
              {
                const std::size_t n = types[k] == 2 ? 3 : types[k] == 3 ? 4 : 0;
                if (n == 0)
                  throw std::runtime_error(
                    "gmsh made a surface element of type " +
                    std::to_string(types[k]));
                for (std::size_t e = 0; e < elements[k].size(); ++e)
                  {
                    const std::size_t *v = &nodes[k][n * e];
                    triangles.push_back({node[v[0]], node[v[1]], node[v[2]]});
                    if (n == 4)
                      triangles.push_back({node[v[0]], node[v[2]], node[v[3]]});
                  }
              }
          }
        return triangles;
      }

      /// The surface's extent along @p axis is within @p tol of @p value.
      bool
      lies_in_plane(const int    surface,
                    const int    axis,
                    const double value,
                    const double tol)
      {
        double lo[3], hi[3];
        gmsh::model::getBoundingBox(
          2, surface, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
        // OpenCASCADE pads bounding boxes by its tolerances (1e-7 m).
        return std::abs(lo[axis] - value) <= tol &&
               std::abs(hi[axis] - value) <= tol;
      }
    } // namespace



    MouldBuilder::MouldBuilder(const PrepareSettings &s)
      : settings(s)
    {}



    PreparedMould
    MouldBuilder::build(
      const std::string                                &msh_file,
      const std::string                                &stl_file,
      const std::function<void(const PreparedMould &)> &accept) const
    {
      const PrepareSettings &s    = settings;
      const std::string     &file = s.input_file;
      PreparedMould          result;
      GmshContext            gmsh_context;

      // 1. The part.
      gmsh::vectorpair  part;
      const std::string ext = lowercase_extension(s.part_file);
      if (ext == ".stl")
        {
          const TriangleSurface surface = read_checked_stl(
            s.part_file, s.part_scale, s.part_translation, file, "Part/File");
          result.part_volume = surface.enclosed_volume();
          result.part_area   = surface.area();
          result.part_box    = surface.bounding_box();
          part.emplace_back(3, add_solid(surface));
        }
      else if (ext == ".step" || ext == ".stp" || ext == ".brep")
        {
          try
            {
              occ::importShapes(s.part_file, part, true);
            }
          catch (...)
            {
              part.clear();
            }
          part.erase(std::remove_if(part.begin(),
                                    part.end(),
                                    [](const auto &p) { return p.first != 3; }),
                     part.end());
          if (part.empty())
            throw InputError(file,
                             "Part/File",
                             "'" + s.part_file + "' holds no solid",
                             "a STEP file with a closed solid");
          occ::dilate(
            part, 0., 0., 0., s.part_scale, s.part_scale, s.part_scale);
          occ::translate(part,
                         s.part_translation[0],
                         s.part_translation[1],
                         s.part_translation[2]);
          occ::synchronize();
          for (int d = 0; d < 3; ++d)
            {
              result.part_box[0][d] = std::numeric_limits<double>::max();
              result.part_box[1][d] = -std::numeric_limits<double>::max();
            }
          for (const auto &p : part)
            {
              double m, lo[3], hi[3];
              occ::getMass(3, p.second, m);
              result.part_volume += m;
              gmsh::vectorpair faces;
              gmsh::model::getBoundary({p}, faces, false, false, false);
              for (const auto &f : faces)
                {
                  occ::getMass(2, std::abs(f.second), m);
                  result.part_area += m;
                }
              occ::getBoundingBox(
                3, p.second, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
              // OpenCASCADE pads the box by its tolerances (1e-7 m), and
              // this box sets the mould block: where a vertex lies within
              // the padding of a side, that side is the vertex's
              // coordinate (a flat face there); a curved extreme keeps it.
              gmsh::vectorpair corners;
              gmsh::model::getBoundary({p}, corners, false, false, true);
              std::array<double, 3> vlo, vhi;
              vlo.fill(std::numeric_limits<double>::max());
              vhi.fill(-std::numeric_limits<double>::max());
              for (const auto &c : corners)
                if (c.first == 0)
                  {
                    std::vector<double> xyz;
                    gmsh::model::getValue(0, c.second, {}, xyz);
                    for (int d = 0; d < 3; ++d)
                      {
                        vlo[d] = std::min(vlo[d], xyz[d]);
                        vhi[d] = std::max(vhi[d], xyz[d]);
                      }
                  }
              for (int d = 0; d < 3; ++d)
                {
                  if (std::abs(lo[d] - vlo[d]) < 1e-6)
                    lo[d] = vlo[d];
                  if (std::abs(hi[d] - vhi[d]) < 1e-6)
                    hi[d] = vhi[d];
                }
              for (int d = 0; d < 3; ++d)
                {
                  result.part_box[0][d] =
                    std::min(result.part_box[0][d], lo[d]);
                  result.part_box[1][d] =
                    std::max(result.part_box[1][d], hi[d]);
                }
            }
        }
      else
        throw InputError(file,
                         "Part/File",
                         "'" + s.part_file + "' is neither STL nor STEP",
                         ".stl, .step, .stp");

      // 2. The gating, fused with the part into one cavity. The cavity's
      // box is the union of the exact extents (OpenCASCADE's are padded).
      std::array<Point3, 2> box  = result.part_box;
      auto                  grow = [&](const std::array<Point3, 2> &b) {
        for (int d = 0; d < 3; ++d)
          {
            box[0][d] = std::min(box[0][d], b[0][d]);
            box[1][d] = std::max(box[1][d], b[1][d]);
          }
      };
      gmsh::vectorpair         tools;
      std::vector<std::string> tool_origin;
      for (const auto &role : s.gating)
        for (const auto &shape : role.second)
          {
            tools.emplace_back(3, add_shape(shape));
            tool_origin.push_back(shape.origin);
            std::array<Point3, 2> b;
            for (int d = 0; d < 3; ++d)
              {
                const auto e = shape.extent(d);
                b[0][d]      = e[0];
                b[1][d]      = e[1];
              }
            grow(b);
            result.gating_volume[role.first] += shape.volume();
          }
      if (!s.gating_file.empty())
        {
          const TriangleSurface g = read_checked_stl(s.gating_file,
                                                     s.part_scale,
                                                     s.part_translation,
                                                     file,
                                                     "Gating/Gating file");
          tools.emplace_back(3, add_solid(g));
          tool_origin.emplace_back("Gating/Gating file");
          grow(g.bounding_box());
          result.gating_volume["Gating file"] += g.enclosed_volume();
        }
      std::set<int> cavity_solids;
      if (tools.empty() && part.size() == 1)
        cavity_solids.insert(part[0].second);
      else
        {
          // Fragment first (its map says which piece came from which
          // shape; fuse's does not), join the pieces that share a face,
          // and refuse a shape whose pieces do not join the part's.
          gmsh::vectorpair              pieces;
          std::vector<gmsh::vectorpair> map;
          occ::fragment(part, tools, pieces, map);
          occ::synchronize();
          const std::set<int>    piece_volumes = volumes(pieces);
          const std::vector<int> all(piece_volumes.begin(),
                                     piece_volumes.end());
          std::map<int, int>     root;
          for (const int v : all)
            root[v] = v;
          std::function<int(int)> find = [&](const int v) {
            return root[v] == v ? v : root[v] = find(root[v]);
          };
          std::map<int, int> face_owner;
          for (const int v : all)
            for (const int f : boundary_surfaces({v}, false))
              {
                const auto it = face_owner.emplace(f, v);
                if (!it.second)
                  root[find(v)] = find(it.first->second);
              }
          std::set<int> part_roots;
          for (std::size_t i = 0; i < part.size(); ++i)
            for (const int v : volumes(map[i]))
              part_roots.insert(find(v));
          for (std::size_t i = 0; i < tool_origin.size(); ++i)
            {
              bool joined = false;
              for (const int v : volumes(map[part.size() + i]))
                joined = joined || part_roots.count(find(v)) > 0;
              if (!joined)
                throw InputError(file,
                                 tool_origin[i],
                                 "this gating shape does not touch the part "
                                 "nor the gating joined to it",
                                 "a shape that overlaps the cavity or shares "
                                 "a face with it");
            }
          std::set<int> roots;
          for (const int v : all)
            roots.insert(find(v));
          if (roots.size() > 1)
            throw InputError(file,
                             "Part/File",
                             "the part is " + std::to_string(roots.size()) +
                               " separate solids",
                             "one connected part");
          gmsh::vectorpair first{{3, all[0]}}, rest, fused;
          for (std::size_t i = 1; i < all.size(); ++i)
            rest.emplace_back(3, all[i]);
          if (rest.empty())
            fused = first;
          else
            occ::fuse(first, rest, fused, map);
          cavity_solids = volumes(fused);
          if (cavity_solids.size() != 1)
            throw std::runtime_error("OpenCASCADE fused the joined cavity "
                                     "into " +
                                     std::to_string(cavity_solids.size()) +
                                     " solids");
        }
      result.cavity_box = box;

      // 3. The mould block: the box grown by the margin, flush with the
      // cavity on the inlet side.
      const int             ia    = s.inlet_axis;
      const double          plane = s.inlet_sign > 0 ? box[1][ia] : box[0][ia];
      std::array<Point3, 2> block;
      for (int d = 0; d < 3; ++d)
        {
          block[0][d] = box[0][d] - s.margin;
          block[1][d] = box[1][d] + s.margin;
        }
      (s.inlet_sign > 0 ? block[1] : block[0])[ia] = plane;
      // A die split by the parting plane: two blocks sharing its face.
      gmsh::vectorpair         objects;
      std::vector<std::string> object_group;
      const std::string        mould_group =
        s.kind == MouldKind::sand ? "sand" : "die";
      auto add_block = [&](const std::array<Point3, 2> &b) {
        return occ::addBox(b[0][0],
                           b[0][1],
                           b[0][2],
                           b[1][0] - b[0][0],
                           b[1][1] - b[0][1],
                           b[1][2] - b[0][2]);
      };
      if (s.parting_axis >= 0)
        {
          const int pa = s.parting_axis;
          if (!(s.parting_value > box[0][pa] && s.parting_value < box[1][pa]))
            {
              std::ostringstream span;
              span << "the cavity spans "
                   << "xyz"[pa] << " = " << box[0][pa] << " ... " << box[1][pa]
                   << " m";
              throw InputError(file,
                               "Mould/Parting plane",
                               "the plane " + coordinate(pa, s.parting_value) +
                                 " passes through nothing: " + span.str(),
                               "a plane through the cavity");
            }
          auto lower = block, upper = block;
          lower[1][pa] = s.parting_value;
          upper[0][pa] = s.parting_value;
          objects.emplace_back(3, add_block(lower));
          object_group.emplace_back("moving_half");
          objects.emplace_back(3, add_block(upper));
          object_group.emplace_back("fixed_half");
        }
      else
        {
          objects.emplace_back(3, add_block(block));
          object_group.push_back(mould_group);
        }
      gmsh::vectorpair frag_tools;
      for (const int v : cavity_solids)
        frag_tools.emplace_back(3, v);
      const std::size_t n_cavity = frag_tools.size();
      for (const auto &c : s.chills)
        frag_tools.emplace_back(3, add_shape(c));
      for (const auto &c : s.channels)
        frag_tools.emplace_back(3, add_shape(c));
      gmsh::vectorpair              pieces;
      std::vector<gmsh::vectorpair> map;
      occ::fragment(objects, frag_tools, pieces, map);
      occ::synchronize();

      // Which piece is what: the cavity wins over everything, a channel
      // over the mould and the chills.
      std::set<int> in_block, cavity;
      for (std::size_t o = 0; o < objects.size(); ++o)
        for (const int v : volumes(map[o]))
          in_block.insert(v);
      for (std::size_t i = 0; i < n_cavity; ++i)
        for (const int v : volumes(map[objects.size() + i]))
          cavity.insert(v);
      std::vector<std::set<int>> chill_pieces, channel_pieces;
      std::set<int>              channel;
      for (std::size_t i = 0; i < s.channels.size(); ++i)
        {
          const auto &m = map[objects.size() + n_cavity + s.chills.size() + i];
          channel_pieces.push_back(volumes(m));
          for (const int v : channel_pieces.back())
            {
              if (cavity.count(v))
                throw InputError(file,
                                 s.channels[i].origin,
                                 "the cooling channel cuts the cavity",
                                 "a channel clear of the cavity");
              channel.insert(v);
            }
        }
      const std::set<int> cavity_pieces_faces =
        boundary_surfaces(cavity, false);
      std::set<int> chill;
      for (std::size_t i = 0; i < s.chills.size(); ++i)
        {
          std::set<int> own;
          for (const int v : volumes(map[objects.size() + n_cavity + i]))
            {
              if (cavity.count(v))
                continue;
              if (channel.count(v))
                throw InputError(file,
                                 s.chills[i].origin,
                                 "the chill overlaps a cooling channel",
                                 "a chill clear of the channels");
              if (!in_block.count(v))
                throw InputError(file,
                                 s.chills[i].origin,
                                 "the chill reaches outside the mould block",
                                 "a chill inside the mould (margin " +
                                   std::to_string(s.margin) + " m)");
              own.insert(v);
            }
          const auto own_faces = boundary_surfaces(own, false);
          bool       touches   = false;
          for (const int f : own_faces)
            touches = touches || cavity_pieces_faces.count(f) > 0;
          if (!touches)
            throw InputError(file,
                             s.chills[i].origin,
                             "the chill does not touch the cavity",
                             "a chill that shares a face with the cavity");
          chill.insert(own.begin(), own.end());
        }
      // Mould groups.
      std::map<std::string, std::set<int>> groups;
      for (std::size_t o = 0; o < objects.size(); ++o)
        for (const int v : volumes(map[o]))
          if (!cavity.count(v) && !channel.count(v) && !chill.count(v))
            groups[object_group[o]].insert(v);
      if (!chill.empty())
        groups["chill"] = chill;

      // Faces: the cavity wall and its inlet, the channel walls, the rest
      // of the mould's outside.
      const std::set<int> cavity_faces = boundary_surfaces(cavity, true);
      const double        tol          = 1e-6 * s.margin + 1e-6;
      std::set<int>       inlet;
      for (const int f : cavity_faces)
        if (lies_in_plane(f, ia, plane, tol))
          inlet.insert(f);
      if (inlet.empty())
        throw InputError(file,
                         "Mould/Inlet side",
                         "no face of the cavity lies in the inlet plane " +
                           coordinate(ia, plane) +
                           " (the cavity's extreme on that side is an edge "
                           "or a point)",
                         "a pouring cup, sprue or gate that ends in a flat "
                         "face on the inlet side");
      std::set<int> mould_volumes;
      for (const auto &g : groups)
        mould_volumes.insert(g.second.begin(), g.second.end());
      const std::set<int> channel_faces = boundary_surfaces(channel, true);
      std::set<int>       wall, channel_wall, outer;
      for (const int f : boundary_surfaces(mould_volumes, true))
        if (cavity_faces.count(f))
          wall.insert(f);
        else if (channel_faces.count(f))
          channel_wall.insert(f);
        else
          outer.insert(f);
      for (const int f : inlet)
        wall.erase(f);

      // Remove what is not mould: the cavity (its faces stay, as the mould's
      // hole) and the channels, and the pieces of channels outside the block.
      gmsh::vectorpair hole;
      for (const int v : cavity)
        hole.emplace_back(3, v);
      for (const int v : channel)
        hole.emplace_back(3, v);
      occ::remove(hole, false);
      occ::synchronize();

      for (const auto &g : groups)
        {
          double v = 0.;
          for (const int t : g.second)
            {
              double m;
              occ::getMass(3, t, m);
              v += m;
            }
          result.group_volume[g.first] = v;
        }

      // 4. The cavity's thinnest wall, from a first surface mesh, sets the
      // cell size at the cavity.
      double extent = 0.;
      for (int d = 0; d < 3; ++d)
        extent = std::max(extent, box[1][d] - box[0][d]);
      std::set<int> cavity_and_inlet = wall;
      cavity_and_inlet.insert(inlet.begin(), inlet.end());
      {
        gmsh::option::setNumber("Mesh.MeshSizeMax", extent / 30.);
        gmsh::model::mesh::generate(2);
        TriangleSurface first(mesh_triangles(cavity_and_inlet), 1e-9 * extent);
        first.orient();
        result.thinnest_wall = first.thickness(0.05);
        gmsh::model::mesh::clear();
      }
      result.cavity_cell_size = s.cavity_cell_size > 0. ?
                                  s.cavity_cell_size :
                                  std::min(result.thinnest_wall, s.margin / 3.);
      result.cell_size        = s.cell_size > 0. ? s.cell_size : s.margin;
      // gmsh sizes the tetrahedra; each is split into hexahedra of about
      // half its edge.
      std::vector<double> wall_tags;
      for (const int f : cavity_and_inlet)
        wall_tags.push_back(f);
      const int distance = gmsh::model::mesh::field::add("Distance");
      gmsh::model::mesh::field::setNumbers(distance, "FacesList", wall_tags);
      const int threshold = gmsh::model::mesh::field::add("Threshold");
      gmsh::model::mesh::field::setNumber(threshold, "IField", distance);
      gmsh::model::mesh::field::setNumber(threshold,
                                          "LcMin",
                                          2. * result.cavity_cell_size);
      gmsh::model::mesh::field::setNumber(threshold,
                                          "LcMax",
                                          2. * result.cell_size);
      gmsh::model::mesh::field::setNumber(threshold, "DistMin", 0.);
      gmsh::model::mesh::field::setNumber(threshold, "DistMax", s.margin);
      gmsh::model::mesh::field::setAsBackgroundMesh(threshold);
      gmsh::option::setNumber("Mesh.MeshSizeMax", 2. * result.cell_size);
      gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
      gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
      // Curved walls (sprues, risers, cups) get 12 faces around a circle:
      // the SPH cavity is this mesh's faces, and a coarse polygon would
      // narrow a 12 mm sprue.
      gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 12);
      // Split the tetrahedra into hexahedra with the new nodes on straight
      // edges (on curved faces they would be snapped to the surface and
      // could invert a cell).
      gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 2);
      gmsh::option::setNumber("Mesh.SecondOrderLinear", 1);
      gmsh::model::mesh::generate(3);

      // Physical groups: deal.II takes the tags as material and boundary ids.
      int tag = 1;
      for (const auto &g : groups)
        {
          const int id = tag++;
          gmsh::model::addPhysicalGroup(
            3, std::vector<int>(g.second.begin(), g.second.end()), id);
          gmsh::model::setPhysicalName(3, id, g.first);
          result.materials.emplace_back(g.first,
                                        g.first == "chill" ? s.chill_material :
                                                             s.mould_material);
          std::vector<int>                      types;
          std::vector<std::vector<std::size_t>> elements, nodes;
          for (const int v : g.second)
            {
              gmsh::model::mesh::getElements(types, elements, nodes, 3, v);
              for (std::size_t k = 0; k < types.size(); ++k)
                {
                  if (types[k] != 5)
                    throw std::runtime_error(
                      "gmsh left a volume element of type " +
                      std::to_string(types[k]) + " (not a hexahedron)");
                  result.n_cells += elements[k].size();
                }
            }
        }
      const std::vector<std::pair<std::string, std::set<int>>> faces = {
        {"cavity", wall},
        {"inlet", inlet},
        {"outer", outer},
        {"cooling_channel", channel_wall}};
      tag = 11;
      for (const auto &f : faces)
        {
          const int id = tag++;
          if (f.second.empty())
            continue;
          gmsh::model::addPhysicalGroup(
            2, std::vector<int>(f.second.begin(), f.second.end()), id);
          gmsh::model::setPhysicalName(2, id, f.first);
          result.boundaries.push_back(f.first);
        }
      {
        std::vector<std::size_t> node_tags;
        std::vector<double>      coords, parametric;
        gmsh::model::mesh::getNodes(
          node_tags, coords, parametric, -1, -1, true, false);
        result.n_nodes = node_tags.size();
      }

      // 5. The cavity surface for the SPH walls.
      result.cavity =
        TriangleSurface(mesh_triangles(cavity_and_inlet), 1e-9 * extent);
      result.cavity.orient();
      const std::string defect = result.cavity.check();
      if (!defect.empty())
        throw std::runtime_error("the cavity surface of the mould mesh is not "
                                 "valid: " +
                                 defect);
      result.cavity_volume = result.cavity.enclosed_volume();
      result.inlet = TriangleSurface(mesh_triangles(inlet), 1e-9 * extent);
      const TriangleSurface &inlet_surface = result.inlet;
      result.inlet_area                    = inlet_surface.area();
      result.cavity_wall_area = result.cavity.area() - result.inlet_area;
      Point3 centre{};
      for (std::size_t t = 0; t < inlet_surface.n_triangles(); ++t)
        {
          const auto &tri = inlet_surface.triangle(t);
          const auto &a   = inlet_surface.vertex(tri[0]),
                     &b   = inlet_surface.vertex(tri[1]),
                     &c   = inlet_surface.vertex(tri[2]);
          // Area of the triangle: half the norm of (b - a) x (c - a).
          double n2 = 0.;
          for (int d = 0; d < 3; ++d)
            {
              const int    e = (d + 1) % 3, f = (d + 2) % 3;
              const double n =
                (b[e] - a[e]) * (c[f] - a[f]) - (b[f] - a[f]) * (c[e] - a[e]);
              n2 += n * n;
            }
          const double area = 0.5 * std::sqrt(n2);
          for (int d = 0; d < 3; ++d)
            centre[d] += area * (a[d] + b[d] + c[d]) / 3.;
        }
      for (int d = 0; d < 3; ++d)
        centre[d] /= result.inlet_area;
      centre[ia]          = plane;
      result.inlet_centre = centre;

      // Write only now that every check has passed.
      accept(result);
      for (const auto &f : {msh_file, stl_file})
        if (!std::filesystem::path(f).parent_path().empty())
          std::filesystem::create_directories(
            std::filesystem::path(f).parent_path());
      gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
      gmsh::option::setNumber("Mesh.Binary", 0);
      gmsh::option::setNumber("Mesh.SaveAll", 0);
      gmsh::write(msh_file);
      result.cavity.write_stl(stl_file, "cavity");
      return result;
    }
  } // namespace prepare
} // namespace sphcast
