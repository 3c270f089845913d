// The only file that includes CGAL (exact kernel, Nef polyhedra): its
// templates stay out of every other translation unit.
#include "canny_planner/geometry/convex_decomposition.h"

#include <string>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_3/SNC_indexed_items.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_decomposition_3.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/convex_hull.h"

namespace canny::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Nef = CGAL::Nef_polyhedron_3<Kernel, CGAL::SNC_indexed_items>;
using ExactPolyhedron = CGAL::Polyhedron_3<Kernel>;

Mesh toMesh(const Polyhedron& body) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(body.vertices.size());
  for (const auto& p : body.vertices) v.push_back(mesh.add_vertex(Point(p.x(), p.y(), p.z())));
  for (size_t f = 0; f < body.faces.size(); ++f) {
    std::vector<Mesh::Vertex_index> loop;
    for (int i : body.faces[f].vertices) loop.push_back(v.at(static_cast<size_t>(i)));
    if (mesh.add_face(loop) == Mesh::null_face())
      throw Error("convex decomposition of '" + body.name + "': face " + std::to_string(f) +
                  " does not fit the surface (not manifold or inconsistently oriented)");
  }
  // Merged coplanar faces may be non-convex polygons: triangulated in their plane.
  if (!CGAL::Polygon_mesh_processing::triangulate_faces(mesh))
    throw Error("convex decomposition of '" + body.name + "': a face could not be triangulated");
  if (!CGAL::is_closed(mesh))
    throw Error("convex decomposition of '" + body.name + "': the faces do not bound a solid (surface not closed)");
  return mesh;
}

} // namespace

std::vector<Polyhedron> convexDecomposition(const Polyhedron& body) {
  if (body.convex) return {body};
  Mesh mesh = toMesh(body);
  Nef nef(mesh);
  if (!nef.is_simple())
    throw Error("convex decomposition of '" + body.name + "': the surface is not a simple solid");
  CGAL::convex_decomposition_3(nef);
  std::vector<Polyhedron> parts;
  // The first volume is the unbounded outside; marked volumes are the solid's parts.
  auto vol = nef.volumes_begin();
  for (++vol; vol != nef.volumes_end(); ++vol) {
    if (!vol->mark()) continue;
    ExactPolyhedron part;
    nef.convert_inner_shell_to_polyhedron(vol->shells_begin(), part);
    std::vector<Eigen::Vector3d> pts;
    for (auto p = part.points_begin(); p != part.points_end(); ++p)
      pts.emplace_back(CGAL::to_double(p->x()), CGAL::to_double(p->y()), CGAL::to_double(p->z()));
    Polyhedron piece = convexHull(pts, body.name + "/part" + std::to_string(parts.size()), body.conservative);
    parts.push_back(std::move(piece));
  }
  if (parts.empty()) throw Error("convex decomposition of '" + body.name + "': no solid part found");
  return parts;
}

} // namespace canny::geometry
