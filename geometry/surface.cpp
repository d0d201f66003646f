#include "geometry/surface.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Scale_space_reconstruction_3/Advancing_front_mesher.h>
#include <CGAL/Scale_space_reconstruction_3/Jet_smoother.h>
#include <CGAL/Scale_space_surface_reconstruction_3.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/grid_simplify_point_set.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/jet_smooth_point_set.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/property_map.h>
#include <CGAL/remove_outliers.h>
#include <CGAL/wlop_simplify_and_regularize_point_set.h>

#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

namespace mjm::geometry {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Mesh = CGAL::Surface_mesh<Point>;
using PN = std::pair<Point, Vector>;
using PointMap = CGAL::First_of_pair_property_map<PN>;
using NormalMap = CGAL::Second_of_pair_property_map<PN>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;
using Seq = CGAL::Sequential_tag;

Point P(const Vec3& v) {
  return Point(v.x(), v.y(), v.z());
}
Vec3 V(const Point& p) {
  return Vec3(p.x(), p.y(), p.z());
}

Mesh ToCgal(const TriMesh& m) {
  std::vector<Point> pts;
  pts.reserve(m.vertices.size());
  for (const Vec3& v : m.vertices) pts.push_back(P(v));
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(m.faces.size());
  for (const auto& f : m.faces)
    polys.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  PMP::repair_polygon_soup(pts, polys);
  PMP::orient_polygon_soup(pts, polys);  // duplicates vertices where needed to be manifold
  Mesh out;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, out);
  return out;
}

TriMesh FromCgal(const Mesh& mesh, const std::string& source) {
  TriMesh m;
  m.source = source;
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  for (auto v : mesh.vertices()) {
    index[v.idx()] = static_cast<int>(m.vertices.size());
    m.vertices.push_back(V(mesh.point(v)));
  }
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k < 3) t[k] = index[v.idx()];
      ++k;
    }
    if (k == 3) m.faces.push_back(t);
  }
  return m;
}

double BboxDiagonal(const Mesh& mesh) {
  const CGAL::Bbox_3 b = PMP::bbox(mesh);
  return std::sqrt((b.xmax() - b.xmin()) * (b.xmax() - b.xmin()) +
                   (b.ymax() - b.ymin()) * (b.ymax() - b.ymin()) +
                   (b.zmax() - b.zmin()) * (b.zmax() - b.zmin()));
}

// Largest component, holes filled, outward; returns whether the result is closed.
bool Repair(Mesh& mesh, bool fill_holes, ReconstructReport* rep) {
  const std::size_t removed = PMP::keep_largest_connected_components(mesh, 1);
  mesh.collect_garbage();
  if (rep) rep->components_removed += static_cast<int>(removed);
  if (fill_holes) {
    std::vector<Mesh::Halfedge_index> borders;
    for (auto h : mesh.halfedges())
      if (mesh.is_border(h)) borders.push_back(h);
    std::vector<char> done(mesh.number_of_halfedges(), 0);
    for (auto h : borders) {
      if (done[h.idx()] || !mesh.is_border(h)) continue;
      for (auto hh : CGAL::halfedges_around_face(h, mesh)) done[hh.idx()] = 1;
      std::vector<Mesh::Face_index> nf;
      std::vector<Mesh::Vertex_index> nv;
      auto ok = PMP::triangulate_refine_and_fair_hole(mesh, h, std::back_inserter(nf),
                                                      std::back_inserter(nv));
      if (!std::get<0>(ok)) PMP::triangulate_hole(mesh, h, std::back_inserter(nf));
      if (rep) ++rep->holes_filled;
    }
  }
  const bool closed = CGAL::is_closed(mesh);
  if (closed && !PMP::is_outward_oriented(mesh)) {
    PMP::reverse_face_orientations(mesh);
    if (rep) rep->flipped = true;
  }
  return closed;
}

int CountSelfIntersections(const Mesh& mesh) {
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(faces(mesh), mesh, std::back_inserter(pairs));
  return static_cast<int>(pairs.size());
}

// The handles of a closed connected mesh (a vertebra's canal and transverse foramina), from its
// Euler characteristic V − E + F = 2 − 2 genus
int Genus(const Mesh& mesh) {
  const int chi = static_cast<int>(mesh.number_of_vertices()) -
                  static_cast<int>(mesh.number_of_edges()) +
                  static_cast<int>(mesh.number_of_faces());
  return (2 - chi) / 2;
}

// A thin plate (a vertebra's lamina, 1–2 mm) reconstructed from a noisy cloud can have its two
// sides' triangles cross, and bridges across narrow gaps add handles. CGAL's experimental local
// repair (PMP remove_self_intersections: smoothing, else removing and refilling the patch
// around each crossing) fixes them in place. With the genus preserved it left half of a digitised
// C7's crossings; without, none, moving the surface by < 1 mm there (0.035 mm mean against
// the source bone) — so the genus may change, and the report says how.
void RepairSelfIntersections(Mesh& mesh, ReconstructReport& rep) {
  rep.self_intersections_found = rep.self_intersections_left = CountSelfIntersections(mesh);
  rep.genus_before_repair = rep.genus = Genus(mesh);
  // a refilled patch can close off a sliver as a component of its own (two triangles on the
  // same three vertices, back to back, crossing each other: 1 of 47 pairs on a C7), removed;
  // a round that leaves crossings is followed by another, up to three
  for (int round = 0; round < 3 && rep.self_intersections_left > 0; ++round) {
    PMP::experimental::remove_self_intersections(mesh, PMP::parameters::preserve_genus(false));
    rep.components_removed += static_cast<int>(PMP::keep_largest_connected_components(mesh, 1));
    mesh.collect_garbage();
    rep.self_intersections_left = CountSelfIntersections(mesh);
  }
  rep.genus = Genus(mesh);
}

void Decimate(Mesh& mesh, int max_triangles) {
  if (max_triangles > 0 && static_cast<int>(mesh.number_of_faces()) > max_triangles) {
    // a closed triangle mesh has 3/2 edges per face
    SMS::Count_stop_predicate<Mesh> stop(static_cast<std::size_t>(1.5 * max_triangles));
    SMS::edge_collapse(mesh, stop);
    mesh.collect_garbage();
  }
}

void RemeshAndDecimate(Mesh& mesh, double edge, int iterations, int max_triangles) {
  if (edge <= 0) edge = 0.02 * BboxDiagonal(mesh);
  if (iterations > 0)
    PMP::isotropic_remeshing(faces(mesh), edge, mesh,
                             CGAL::parameters::number_of_iterations(iterations));
  mesh.collect_garbage();
  Decimate(mesh, max_triangles);
}

// The cloud's sizing field: an edge length at every (smoothed) cloud point, from its largest
// principal curvature |κ|max (a degree-2 jet fitted to its k nearest neighbours, Cazals &
// Pouget 2005, CGAL Monge_via_jet_fitting). An edge L spanning an arc of radius R = 1/κ lies
// h = R − √(R² − L²/4) ≈ L²/(8R) off it (the sagitta), so the edge that keeps h ≤ ε is
//   L(κ) = √(8 ε / κ),  clamped to [L_min, L_max]
// (L_min: the finest the cloud resolves; L_max: the coarsest allowed). Then graded,
// L_i ≤ L_j + g |p_i − p_j| over neighbours, so that the size changes by at most g per unit
// length and a curved patch keeps a fine margin.
class SizingField {
 public:
  SizingField(const std::vector<PN>& pts, int k, double L_min, double L_max, double eps,
              double grading, const std::function<bool(const Vec3&)>& fine)
      : points_(pts.size()), pmap_(points_.data()) {
    for (std::size_t i = 0; i < pts.size(); ++i) points_[i] = pts[i].first;
    tree_ = std::make_unique<Tree>(boost::counting_iterator<std::size_t>(0),
                                   boost::counting_iterator<std::size_t>(points_.size()),
                                   Tree::Splitter(), Traits(pmap_));
    tree_->build();
    const std::size_t n = points_.size();
    L_.assign(n, L_max);
    std::vector<std::vector<std::size_t>> nb(n);
    // each point on its own (the tree is only read): the points split over the cores, the
    // result the same for any split
    auto fit_range = [&](std::size_t begin, std::size_t end) {
      CGAL::Monge_via_jet_fitting<K> fit;
      std::vector<Point> local;
      for (std::size_t i = begin; i < end; ++i) {
        Knn search(*tree_, points_[i], static_cast<unsigned>(k), 0, true, Distance(pmap_));
        local.clear();
        for (const auto& r : search) {
          local.push_back(points_[r.first]);
          if (r.first != i) nb[i].push_back(r.first);
        }
        const auto form = fit(local.begin(), local.end(), 2, 2);
        const double kappa = std::max(std::abs(form.principal_curvatures(0)),
                                      std::abs(form.principal_curvatures(1)));
        if (kappa > 0) L_[i] = std::clamp(std::sqrt(8 * eps / kappa), L_min, L_max);
        if (fine && fine(V(points_[i]))) L_[i] = L_min;
      }
    };
    const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t)
      pool.emplace_back(fit_range, n * t / threads, n * (t + 1) / threads);
    fit_range(0, n / threads);
    for (std::thread& t : pool) t.join();
    for (bool changed = true; changed;) {  // Gauss–Seidel sweeps of the grading bound
      changed = false;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j : nb[i]) {
          const double bound =
              L_[j] + grading * std::sqrt(CGAL::squared_distance(points_[i], points_[j]));
          if (bound < L_[i] - 1e-12 * L_min) L_[i] = bound, changed = true;
        }
    }
  }
  // the size at the cloud point nearest to p [m]
  double At(const Point& p) const {
    Knn search(*tree_, p, 1, 0, true, Distance(pmap_));
    return L_[search.begin()->first];
  }

 private:
  using PointPmap = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<std::size_t, PointPmap, CGAL::Search_traits_3<K>>;
  using Knn = CGAL::Orthogonal_k_neighbor_search<Traits>;
  using Tree = Knn::Tree;
  using Distance = Knn::Distance;
  std::vector<Point> points_;
  PointPmap pmap_;
  std::unique_ptr<Tree> tree_;
  std::vector<double> L_;
};

// The faces marked in, made a range CGAL's remeshing can take as patches: faces with fewer
// than two marked edge neighbours dropped (spikes), then every face around a vertex where the
// range's border would pass more than once (two patches meeting at a point) dropped, until no
// such vertex is left. Dropping keeps those faces at the finer level: never coarser than asked.
std::vector<Mesh::Face_index> RegularRange(const Mesh& mesh, std::vector<char>& in) {
  for (bool changed = true; changed;) {
    changed = false;
    for (auto f : mesh.faces()) {
      if (!in[f.idx()]) continue;
      int marked = 0;
      for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        const auto g = mesh.face(mesh.opposite(h));
        marked += g != Mesh::null_face() && in[g.idx()];
      }
      if (marked < 2) in[f.idx()] = 0, changed = true;
    }
    for (auto v : mesh.vertices()) {
      int switches = 0;
      for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
        const auto a = mesh.face(h), b = mesh.face(mesh.opposite(h));
        const bool ia = a != Mesh::null_face() && in[a.idx()],
                   ib = b != Mesh::null_face() && in[b.idx()];
        switches += ia != ib;
      }
      if (switches <= 2) continue;
      for (auto f : CGAL::faces_around_target(mesh.halfedge(v), mesh))
        if (f != Mesh::null_face() && in[f.idx()]) in[f.idx()] = 0, changed = true;
    }
  }
  std::vector<Mesh::Face_index> range;
  for (auto f : mesh.faces())
    if (in[f.idx()]) range.push_back(f);
  return range;
}

// Remeshing that follows a sizing field with CGAL 5.5's uniform isotropic remeshing (its
// adaptive sizing came with 6.0): the whole surface at the finest size first, then, level by
// level (each √2 coarser), the faces whose size reaches that level as one face range. The
// range's border edges are protected (neither split nor collapsed: CGAL 5.5 fails an assertion
// collapsing along a patch border), so each level meets the finer one along the finer edges;
// flips and relaxation over the seams afterwards keep the triangles there well shaped.
// Returns the coarsest level used [m].
double AdaptiveRemesh(Mesh& mesh, const SizingField& size, double L_min, double L_max,
                      int iterations) {
  PMP::isotropic_remeshing(faces(mesh), L_min, mesh,
                           CGAL::parameters::number_of_iterations(iterations));
  mesh.collect_garbage();
  // the faces whose size reaches a level, as a range, grown by `rings` rings of faces
  auto faces_from = [&](double level, int rings) {
    std::vector<char> in(mesh.number_of_faces(), 0);
    for (auto f : mesh.faces()) {
      const auto h = mesh.halfedge(f);
      const Point c = CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                     mesh.point(mesh.target(mesh.next(h))));
      in[f.idx()] = size.At(c) >= level;
    }
    for (int r = 0; r < rings; ++r) {
      std::vector<char> grown = in;
      for (auto v : mesh.vertices()) {
        bool any = false;
        for (auto f : CGAL::faces_around_target(mesh.halfedge(v), mesh)) any |= in[f.idx()] != 0;
        if (any)
          for (auto f : CGAL::faces_around_target(mesh.halfedge(v), mesh)) grown[f.idx()] = 1;
      }
      in.swap(grown);
    }
    return RegularRange(mesh, in);
  };
  double used = L_min;
  for (double level = L_min * std::sqrt(2.0); level <= L_max * (1 + 1e-9);
       level *= std::sqrt(2.0)) {
    const std::vector<Mesh::Face_index> range = faces_from(level, 0);
    // a level that would coarsen under 2 % of the faces is not worth its pass (they stay finer)
    if (range.size() < mesh.number_of_faces() / 50) break;
    PMP::isotropic_remeshing(
        range, level, mesh,
        CGAL::parameters::number_of_iterations(std::min(iterations, 2)).protect_constraints(true));
    mesh.collect_garbage();
    used = level;
  }
  // the seams' triangles: flips and tangential relaxation, no size change, over the coarsened
  // faces and two rings of the finest around them; deeper inside, the finest faces stay as the
  // first pass made them
  if (used > L_min) {
    PMP::isotropic_remeshing(faces_from(L_min * std::sqrt(2.0), 2), 0.0, mesh,
                             CGAL::parameters::number_of_iterations(2));
    mesh.collect_garbage();
  }
  return used;
}

Mesh SoupToMesh(const std::vector<Point>& pts, std::vector<std::vector<std::size_t>> polys) {
  std::vector<Point> p = pts;
  PMP::repair_polygon_soup(p, polys);
  PMP::orient_polygon_soup(p, polys);
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(p, polys, mesh);
  return mesh;
}

Mesh AdvancingFront(const std::vector<PN>& pts) {
  std::vector<Point> p;
  p.reserve(pts.size());
  for (const auto& pn : pts) p.push_back(pn.first);
  std::vector<std::array<std::size_t, 3>> facets;
  CGAL::advancing_front_surface_reconstruction(p.begin(), p.end(), std::back_inserter(facets));
  std::vector<std::vector<std::size_t>> polys;
  for (const auto& f : facets) polys.push_back({f[0], f[1], f[2]});
  return SoupToMesh(p, std::move(polys));
}

Mesh ScaleSpace(const std::vector<PN>& pts) {
  std::vector<Point> p;
  for (const auto& pn : pts) p.push_back(pn.first);
  CGAL::Scale_space_surface_reconstruction_3<K> rec(p.begin(), p.end());
  rec.increase_scale(4, CGAL::Scale_space_reconstruction_3::Jet_smoother<K>());
  rec.reconstruct_surface(CGAL::Scale_space_reconstruction_3::Advancing_front_mesher<K>());
  std::vector<std::vector<std::size_t>> polys;
  for (auto it = rec.facets_begin(); it != rec.facets_end(); ++it)
    polys.push_back({(*it)[0], (*it)[1], (*it)[2]});
  // facets index the input points; keep them (the smoothed copy was used only for meshing)
  return SoupToMesh(p, std::move(polys));
}

Mesh Poisson(std::vector<PN>& pts, bool have_normals, int k) {
  if (!have_normals) {
    CGAL::jet_estimate_normals<Seq>(
        pts, k, CGAL::parameters::point_map(PointMap()).normal_map(NormalMap()));
    auto unoriented = CGAL::mst_orient_normals(
        pts, k, CGAL::parameters::point_map(PointMap()).normal_map(NormalMap()));
    pts.erase(unoriented, pts.end());
  }
  const double spacing =
      CGAL::compute_average_spacing<Seq>(pts, 6, CGAL::parameters::point_map(PointMap()));
  Mesh mesh;
  if (!CGAL::poisson_surface_reconstruction_delaunay(pts.begin(), pts.end(), PointMap(),
                                                     NormalMap(), mesh, spacing))
    throw std::runtime_error("Poisson reconstruction failed (normals may be inconsistent)");
  return mesh;
}

}  // namespace

ReconstructionMethod ParseMethod(const std::string& n) {
  if (n == "auto") return ReconstructionMethod::kAuto;
  if (n == "advancing_front") return ReconstructionMethod::kAdvancingFront;
  if (n == "scale_space") return ReconstructionMethod::kScaleSpace;
  if (n == "poisson") return ReconstructionMethod::kPoisson;
  throw std::invalid_argument("unknown reconstruction method '" + n +
                              "' (auto, advancing_front, scale_space, poisson)");
}

const char* MethodName(ReconstructionMethod m) {
  switch (m) {
    case ReconstructionMethod::kAuto:
      return "auto";
    case ReconstructionMethod::kAdvancingFront:
      return "advancing_front";
    case ReconstructionMethod::kScaleSpace:
      return "scale_space";
    case ReconstructionMethod::kPoisson:
      return "poisson";
  }
  return "?";
}

TriMesh Reconstruct(const PointCloud& cloud, const ReconstructOptions& o,
                    ReconstructReport* rep_out) {
  ReconstructReport rep;
  rep.input_points = static_cast<int>(cloud.points.size());
  const int k = std::max(6, o.neighbours);
  if (static_cast<int>(cloud.points.size()) < std::max(4 * k, 50))
    throw std::runtime_error(cloud.source + ": " + std::to_string(cloud.points.size()) +
                             " points are too few to reconstruct a surface (need at least " +
                             std::to_string(std::max(4 * k, 50)) + ")");
  auto stage = [&](const char* s) {
    if (o.progress) o.progress(s);
  };
  std::vector<PN> pts;
  pts.reserve(cloud.points.size());
  const bool have_normals = cloud.normals.size() == cloud.points.size();
  for (size_t i = 0; i < cloud.points.size(); ++i)
    pts.push_back({P(cloud.points[i]),
                   have_normals
                       ? Vector(cloud.normals[i].x(), cloud.normals[i].y(), cloud.normals[i].z())
                       : Vector(0, 0, 0)});
  if (o.outlier_percent > 0) {
    stage("removing outliers");
    auto first = CGAL::remove_outliers<Seq>(pts, k,
                                            CGAL::parameters::point_map(PointMap())
                                                .threshold_percent(o.outlier_percent)
                                                .threshold_distance(0.0));
    pts.erase(first, pts.end());
  }
  if (o.grid_cell > 0) {
    stage("grid simplification");
    pts.erase(
        CGAL::grid_simplify_point_set(pts, o.grid_cell, CGAL::parameters::point_map(PointMap())),
        pts.end());
  }
  bool normals_valid = have_normals;
  if (o.wlop_percent > 0) {
    stage("WLOP simplification");
    std::vector<Point> in, out;
    for (const auto& pn : pts) in.push_back(pn.first);
    CGAL::wlop_simplify_and_regularize_point_set<Seq>(
        in, std::back_inserter(out), CGAL::parameters::select_percentage(o.wlop_percent));
    pts.clear();
    for (const auto& p : out) pts.push_back({p, Vector(0, 0, 0)});
    normals_valid = false;
  }
  if (o.smooth) {
    stage("jet smoothing");
    std::vector<Point> raw;
    raw.reserve(pts.size());
    for (const auto& pn : pts) raw.push_back(pn.first);
    CGAL::jet_smooth_point_set<Seq>(pts, k, CGAL::parameters::point_map(PointMap()));
    for (std::size_t i = 0; i < pts.size(); ++i)
      rep.noise += std::sqrt(CGAL::squared_distance(raw[i], pts[i].first)) / pts.size();
  }
  rep.used_points = static_cast<int>(pts.size());
  // the cloud resolves nothing finer than its spacing: the default edge is a multiple of it
  rep.spacing = CGAL::compute_average_spacing<Seq>(pts, 6, CGAL::parameters::point_map(PointMap()));
  rep.edge = o.edge_length > 0 ? o.edge_length : kEdgePerSpacing * rep.spacing;
  Mesh mesh;
  ReconstructionMethod method =
      o.method == ReconstructionMethod::kAuto ? ReconstructionMethod::kAdvancingFront : o.method;
  for (int attempt = 0; attempt < 2; ++attempt) {
    stage(MethodName(method));
    switch (method) {
      case ReconstructionMethod::kScaleSpace:
        mesh = ScaleSpace(pts);
        break;
      case ReconstructionMethod::kPoisson: {
        std::vector<PN> copy = pts;
        mesh = Poisson(copy, normals_valid, k);
        break;
      }
      default:
        mesh = AdvancingFront(pts);
    }
    stage("repairing");
    if (mesh.number_of_faces() > 0 && Repair(mesh, true, &rep)) break;
    if (o.method != ReconstructionMethod::kAuto || method == ReconstructionMethod::kPoisson)
      throw std::runtime_error(
          cloud.source + ": " + MethodName(method) +
          " reconstruction did not give a closed surface; try --method poisson");
    method = ReconstructionMethod::kPoisson;  // auto: fall back to Poisson
  }
  rep.method = MethodName(method);
  stage("remeshing");
  rep.sagitta = kSagittaPerNoise * rep.noise;
  rep.adaptive = o.adaptive && o.edge_length <= 0 && rep.sagitta > 0;
  rep.edge_max = rep.edge;
  if (rep.adaptive) {
    const SizingField size(pts, k, rep.edge, kMaxEdgePerSpacing * rep.spacing, rep.sagitta,
                           kSizeGrading, o.fine);
    rep.edge_max = AdaptiveRemesh(mesh, size, rep.edge, kMaxEdgePerSpacing * rep.spacing,
                                  std::max(1, o.remesh_iterations));
    Decimate(mesh, o.max_triangles);
  } else {
    RemeshAndDecimate(mesh, rep.edge, o.remesh_iterations, o.max_triangles);
  }
  Repair(mesh, true, nullptr);
  RepairSelfIntersections(mesh, rep);
  if (rep_out) *rep_out = rep;
  return FromCgal(mesh, cloud.source);
}

TriMesh Remesh(const TriMesh& m, const RemeshOptions& o, ReconstructReport* rep) {
  Mesh mesh = ToCgal(m);
  Repair(mesh, o.fill_holes, rep);
  RemeshAndDecimate(mesh, o.edge_length, o.iterations, o.max_triangles);
  Repair(mesh, o.fill_holes, nullptr);
  return FromCgal(mesh, m.source);
}

std::vector<double> DistancesToSurface(const TriMesh& m, const std::vector<Vec3>& points) {
  std::vector<double> d;
  if (m.faces.empty())
    return std::vector<double>(points.size(), std::numeric_limits<double>::infinity());
  const Mesh mesh = ToCgal(m);
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  Tree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  d.reserve(points.size());
  for (const Vec3& p : points) d.push_back(std::sqrt(tree.squared_distance(P(p))));
  return d;
}

QualityReport CheckQuality(const TriMesh& m, const std::vector<Vec3>* points) {
  QualityReport q;
  q.topology = CheckTopology(m);
  double mn, mean;
  FaceAngles(m, mn, mean);
  q.min_angle_deg = mn * 180 / 3.14159265358979323846;
  q.mean_angle_deg = mean * 180 / 3.14159265358979323846;
  double el = 0;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) el += (m.vertices[f[(k + 1) % 3]] - m.vertices[f[k]]).norm();
  q.mean_edge = m.faces.empty() ? 0 : el / (3.0 * m.faces.size());
  if (!m.vertices.empty()) {
    q.bbox_min = q.bbox_max = m.vertices[0];
    for (const Vec3& v : m.vertices)
      q.bbox_min = q.bbox_min.cwiseMin(v), q.bbox_max = q.bbox_max.cwiseMax(v);
  }
  if (m.faces.empty()) return q;
  Mesh mesh = ToCgal(m);
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(faces(mesh), mesh, std::back_inserter(pairs));
  q.self_intersection_checked = true;
  q.self_intersections = static_cast<int>(pairs.size());
  if (points && !points->empty()) {
    q.to_points = Summarise(DistancesToSurface(m, *points));
  }
  return q;
}

}  // namespace mjm::geometry
