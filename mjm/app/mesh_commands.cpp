// mjm mesh …: bone surfaces from the command line.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "geometry/digitise.hpp"
#include "geometry/mass_properties.hpp"
#include "geometry/surface.hpp"
#include "geometry/synthetic.hpp"
#include "mjm/app/cli_util.hpp"
#include "mjm/app/commands.hpp"
#include "mjm/case/units.hpp"
#include "mjm/core/format.hpp"
#include "mjm/core/input_error.hpp"
#include "mjm/io/writers.hpp"

namespace mjm {

namespace {

double Unit(const std::string& text) {
  std::string err;
  auto u = ParseUnit(text, err);
  if (!u) throw InputError("command line", {}, "--unit", err);
  if (u->dimension != dim::kLength)
    throw InputError("command line", {}, "--unit", "'" + text + "' is not a length unit");
  return u->value;
}

// A bone is between a millimetre and two metres (as the compiler checks a case's geometry):
// anything else is a unit mistake, said before any work is done.
void CheckBoneSize(const std::vector<Vec3>& pts, const std::string& file, const std::string& what) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double size = pts.empty() ? 0.0 : (hi - lo).maxCoeff();
  if (size > 2.0 || size < 1e-3)
    throw InputError(file, {}, "",
                     what + " is " + FormatNumber(size, 4) +
                         " m across in the units it was read in: is --unit right? (mm: --unit mm)");
}

nlohmann::json QualityJson(const geometry::QualityReport& q) {
  const auto& t = q.topology;
  nlohmann::json j = {{"vertices", t.vertices},
                      {"triangles", t.faces},
                      {"edges", t.edges},
                      {"components", t.components},
                      {"closed", t.closed()},
                      {"manifold", t.nonmanifold_edges == 0},
                      {"consistently_oriented", t.oriented()},
                      {"boundary_edges", t.boundary_edges},
                      {"nonmanifold_edges", t.nonmanifold_edges},
                      {"inconsistent_edges", t.inconsistent_edges},
                      {"degenerate_faces", t.degenerate_faces},
                      {"self_intersecting_pairs", q.self_intersections},
                      {"min_angle_deg", q.min_angle_deg},
                      {"mean_angle_deg", q.mean_angle_deg},
                      {"mean_edge_m", q.mean_edge},
                      {"bbox_min_m", {q.bbox_min.x(), q.bbox_min.y(), q.bbox_min.z()}},
                      {"bbox_max_m", {q.bbox_max.x(), q.bbox_max.y(), q.bbox_max.z()}}};
  if (q.to_points.count > 0)
    j["distance_from_points_m"] = {{"count", q.to_points.count},
                                   {"mean", q.to_points.mean},
                                   {"p95", q.to_points.p95},
                                   {"max", q.to_points.max}};
  return j;
}

// --fine "x0,y0,z0,x1,y1,z1 [unit]": a box's corners {lo, hi} [m]
std::pair<Vec3, Vec3> FineBox(const std::string& text) {
  const std::vector<double> c =
      cli::Numbers("--fine", text, 6, dim::kLength, "six numbers (x0,y0,z0,x1,y1,z1)");
  const Vec3 lo(c[0], c[1], c[2]), hi(c[3], c[4], c[5]);
  if (!(hi.array() > lo.array()).all())
    throw InputError("command line", {}, "--fine", "the box needs x1 > x0, y1 > y0 and z1 > z0");
  return {lo, hi};
}

void PrintQuality(const geometry::QualityReport& q) {
  const auto& t = q.topology;
  std::printf(
      "  %d triangles, %d vertices, %d component(s); %s, %s, %s; %d self-intersecting pairs\n",
      t.faces, t.vertices, t.components, t.closed() ? "closed" : "OPEN",
      t.nonmanifold_edges ? "NON-MANIFOLD" : "manifold",
      t.oriented() ? "consistently oriented" : "INCONSISTENTLY ORIENTED", q.self_intersections);
  std::printf(
      "  angles: min %.3g deg, mean %.3g deg; mean edge %.4g mm; size %.4g x %.4g x %.4g mm\n",
      q.min_angle_deg, q.mean_angle_deg, q.mean_edge * 1e3, (q.bbox_max - q.bbox_min).x() * 1e3,
      (q.bbox_max - q.bbox_min).y() * 1e3, (q.bbox_max - q.bbox_min).z() * 1e3);
  if (q.to_points.count > 0)
    std::printf(
        "  distance from %d input points to the surface: mean %.4g mm, 95th percentile %.4g mm, "
        "max %.4g mm\n",
        q.to_points.count, q.to_points.mean * 1e3, q.to_points.p95 * 1e3, q.to_points.max * 1e3);
}

}  // namespace

int CmdMesh(const MeshOptions& o) {
  return cli::Guard("", [&]() -> int {
    const double unit = o.unit.empty() ? 1.0 : Unit(o.unit);
    const bool show = !o.quiet && isatty(STDERR_FILENO);
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&](const std::string& stage) {
      if (!show) return;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\r  [%6.1f s] %-30s", s, stage.c_str());
      std::fflush(stderr);
    };
    if (o.action == "synth" && o.exact_mesh) {
      const double edge = o.edge.empty() ? 1e-3 : cli::Quantity("--edge", o.edge, dim::kLength);
      const TriMesh m = geometry::SyntheticMesh(o.input, edge);
      geometry::WriteMesh(m, o.output, unit);
      std::printf("%s: %zu vertices, %zu triangles\n", o.output.c_str(), m.vertices.size(),
                  m.faces.size());
      return kExitOk;
    }
    if (o.action == "synth") {
      geometry::NoiseSpec noise;
      noise.sigma = o.noise.empty() ? 0.0 : cli::Quantity("--noise", o.noise, dim::kLength);
      noise.outlier_fraction = o.outliers_percent / 100.0;
      noise.seed = o.seed;
      const geometry::PointCloud pc = geometry::SyntheticCloud(o.input, o.points, noise);
      std::string text = "# synthetic " + o.input + ", " + std::to_string(pc.points.size()) +
                         " points, noise sigma " + std::to_string(noise.sigma) + " m, seed " +
                         std::to_string(o.seed) + "; x y z in " + (o.unit.empty() ? "m" : o.unit) +
                         "\n";
      char buf[96];
      for (const Vec3& p : pc.points) {
        const Vec3 q = p / unit;
        std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", q.x(), q.y(), q.z());
        text += buf;
      }
      WriteFileAtomic(o.output, text);
      std::printf("%s: %zu points\n", o.output.c_str(), pc.points.size());
      return kExitOk;
    }
    if (o.action == "digitise") {
      geometry::DigitiseOptions d;
      d.points = o.points;
      d.noise = o.noise.empty() ? 0.05e-3 : cli::Quantity("--noise", o.noise, dim::kLength);
      d.outlier_percent = o.digitise_outliers_percent;
      d.outlier_distance = cli::Quantity("--outlier-distance", o.outlier_distance, dim::kLength);
      d.stylus_radius = cli::Quantity("--stylus", o.stylus, dim::kLength);
      if (!o.missed_patch.empty())
        d.missed_patch = cli::Quantity("--missed-patch", o.missed_patch, dim::kLength);
      d.seed = o.seed;
      if (!(d.points > 0) || d.noise < 0 || d.outlier_percent < 0 || d.outlier_percent > 100 ||
          d.stylus_radius < 0 || d.missed_patch < 0)
        throw InputError("command line", {}, "mjm mesh digitise",
                         "--points must be positive; --noise, --stylus, --missed-patch not "
                         "negative; --outliers a percentage");
      geometry::DigitiseReport rep;
      const TriMesh bone = geometry::ReadMesh(o.input, unit);
      CheckBoneSize(bone.vertices, o.input, "the mesh");
      const geometry::PointCloud pc = geometry::Digitise(bone, d, &rep);
      char header[320];
      std::snprintf(header, sizeof header,
                    "mjm mesh digitise %s: %d points, noise %.3g mm, %d outliers, stylus radius "
                    "%.3g mm, seed %u; x y z in %s",
                    std::filesystem::path(o.input).filename().string().c_str(), rep.kept,
                    d.noise * 1e3, rep.outliers, d.stylus_radius * 1e3, o.seed,
                    o.unit.empty() ? "m" : o.unit.c_str());
      const std::string attribution = geometry::SourceAttribution(o.input);
      const std::string full_header =
          header + (attribution.empty() ? "" : "; geometry: " + attribution);
      geometry::WritePointCloud(pc, o.output, unit, o.unit.empty() ? "m" : o.unit, full_header);
      if (!attribution.empty()) std::printf("geometry: %s\n", attribution.c_str());
      std::printf("%s: %d points (%d outliers); the stylus did not reach %.2f %% of the surface",
                  o.output.c_str(), rep.kept, rep.outliers, 100 * rep.unreachable_area_share);
      if (d.missed_patch > 0)
        std::printf("; missed patch of radius %.3g mm at (%.4g, %.4g, %.4g) mm, %d samples",
                    d.missed_patch * 1e3, rep.patch_centre.x() * 1e3, rep.patch_centre.y() * 1e3,
                    rep.patch_centre.z() * 1e3, rep.in_patch);
      std::printf("\n");
      return kExitOk;
    }
    if (o.action == "reconstruct") {
      const geometry::PointCloud pc = geometry::ReadPointCloud(o.input, unit);
      if (!pc.note.empty() && !o.quiet) std::printf("%s: %s\n", o.input.c_str(), pc.note.c_str());
      CheckBoneSize(pc.points, o.input, "the cloud");
      // a cloud that names its unit (IGES) gives the output's unit unless --unit says otherwise
      const double out_unit = o.unit.empty() && pc.file_unit > 0 ? pc.file_unit : unit;
      geometry::ReconstructOptions ro;
      ro.method = geometry::ParseMethod(o.method);
      ro.outlier_percent = o.outliers_percent;
      if (!o.grid.empty()) ro.grid_cell = cli::Quantity("--grid", o.grid, dim::kLength);
      ro.wlop_percent = o.wlop_percent;
      ro.smooth = !o.no_smooth;
      if (!o.edge.empty()) ro.edge_length = cli::Quantity("--edge", o.edge, dim::kLength);
      ro.adaptive = !o.uniform;
      std::vector<std::pair<Vec3, Vec3>> boxes;
      for (const std::string& text : o.fine) boxes.push_back(FineBox(text));
      if (!boxes.empty()) ro.fine = [boxes](const Vec3& p) { return geometry::InAnyBox(boxes, p); };
      ro.max_triangles = o.max_triangles;
      ro.progress = progress;
      geometry::ReconstructReport rep;
      const TriMesh m = geometry::Reconstruct(pc, ro, &rep);
      if (show) std::fprintf(stderr, "\n");
      geometry::WriteMesh(m, o.output, out_unit);
      const geometry::QualityReport q = geometry::CheckQuality(m, &pc.points);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf(
          "%s: %s reconstruction of %d points (%d used), %d holes filled, %d stray components "
          "removed, %.2f s\n",
          o.output.c_str(), rep.method.c_str(), rep.input_points, rep.used_points, rep.holes_filled,
          rep.components_removed, wall);
      if (rep.adaptive)
        std::printf(
            "  remeshed at %.3g to %.3g mm, following the cloud's curvature (the default: 1.5 "
            "spacings where curved, chords within %.2g mm of the arcs, half the cloud's noise; "
            "its mean point spacing %.3g mm)\n",
            rep.edge * 1e3, rep.edge_max * 1e3, rep.sagitta * 1e3, rep.spacing * 1e3);
      else
        std::printf("  remeshed at %.3g mm (%s; the cloud's mean point spacing %.3g mm)\n",
                    rep.edge * 1e3,
                    !o.edge.empty() ? "--edge"
                    : o.uniform     ? "--uniform, 1.5 spacings"
                                    : "1.5 spacings: without smoothing the noise is not known",
                    rep.spacing * 1e3);
      if (rep.self_intersections_found > 0)
        std::printf(
            "  %d self-intersecting face pairs after remeshing repaired%s; genus %d -> %d\n",
            rep.self_intersections_found - rep.self_intersections_left,
            rep.self_intersections_left > 0
                ? (", " + std::to_string(rep.self_intersections_left) + " left").c_str()
                : "",
            rep.genus_before_repair, rep.genus);
      PrintQuality(q);
      if (o.json) {
        nlohmann::json j = QualityJson(q);
        j["method"] = rep.method;
        j["self_intersections_repaired"] =
            rep.self_intersections_found - rep.self_intersections_left;
        j["genus_before_repair"] = rep.genus_before_repair;
        j["genus"] = rep.genus;
        j["input_points"] = rep.input_points;
        j["used_points"] = rep.used_points;
        j["spacing_m"] = rep.spacing;
        j["edge_m"] = rep.edge;
        j["edge_max_m"] = rep.edge_max;
        j["adaptive"] = rep.adaptive;
        j["noise_m"] = rep.noise;
        j["sagitta_m"] = rep.sagitta;
        j["wall_s"] = wall;
        WriteFileAtomic(o.output + ".json", j.dump(2) + "\n");
      }
      return kExitOk;
    }
    if (o.action == "compare") return MeshCompare(o, unit);
    const TriMesh m = geometry::ReadMesh(o.input, unit);
    if (o.action == "remesh") {
      geometry::RemeshOptions ro;
      if (!o.edge.empty()) ro.edge_length = cli::Quantity("--edge", o.edge, dim::kLength);
      ro.max_triangles = o.max_triangles;
      const TriMesh r = geometry::Remesh(m, ro);
      geometry::WriteMesh(r, o.output, unit);
      std::printf("%s: remeshed\n", o.output.c_str());
      PrintQuality(geometry::CheckQuality(r));
      return kExitOk;
    }
    if (o.action == "check") {
      std::vector<Vec3> pts;
      if (!o.points_file.empty()) pts = geometry::ReadPointCloud(o.points_file, unit).points;
      const geometry::QualityReport q = geometry::CheckQuality(m, pts.empty() ? nullptr : &pts);
      if (o.json) {
        std::printf("%s\n", QualityJson(q).dump(2).c_str());
      } else {
        std::printf("%s:\n", o.input.c_str());
        PrintQuality(q);
      }
      return kExitOk;
    }
    if (o.action == "props") {
      if (o.density.empty())
        throw InputError("command line", {}, "--density", "required (e.g. \"1140 kg/m^3\")");
      const double rho = cli::Quantity("--density", o.density, dim::kDensity);
      geometry::MassProperties p;
      try {
        p = geometry::ComputeMassProperties(m, rho);
      } catch (const std::invalid_argument& e) {
        throw InputError(o.input, {}, "", e.what());
      }
      if (o.json) {
        nlohmann::json j = {
            {"volume_m3", p.volume},
            {"mass_kg", p.mass},
            {"com_m", {p.com.x(), p.com.y(), p.com.z()}},
            {"inertia_about_com_kg_m2",
             {{p.inertia(0, 0), p.inertia(0, 1), p.inertia(0, 2)},
              {p.inertia(1, 0), p.inertia(1, 1), p.inertia(1, 2)},
              {p.inertia(2, 0), p.inertia(2, 1), p.inertia(2, 2)}}},
            {"principal_moments_kg_m2", {p.principal.x(), p.principal.y(), p.principal.z()}},
            {"principal_axes_columns",
             {{p.axes(0, 0), p.axes(0, 1), p.axes(0, 2)},
              {p.axes(1, 0), p.axes(1, 1), p.axes(1, 2)},
              {p.axes(2, 0), p.axes(2, 1), p.axes(2, 2)}}},
            {"faces_reversed", p.reoriented}};
        std::printf("%s\n", j.dump(2).c_str());
      } else {
        std::printf("%s: density %.6g kg/m^3%s\n", o.input.c_str(), rho,
                    p.reoriented ? " (faces were inward: read reversed)" : "");
        std::printf("  volume %.6g cm^3, mass %.6g kg\n", p.volume * 1e6, p.mass);
        std::printf("  centre of mass %.6g %.6g %.6g mm\n", p.com.x() * 1e3, p.com.y() * 1e3,
                    p.com.z() * 1e3);
        std::printf("  inertia about the COM [kg m^2]:\n");
        for (int i = 0; i < 3; ++i)
          std::printf("    %14.6g %14.6g %14.6g\n", p.inertia(i, 0), p.inertia(i, 1),
                      p.inertia(i, 2));
        std::printf("  principal moments %.6g %.6g %.6g kg m^2\n", p.principal.x(), p.principal.y(),
                    p.principal.z());
      }
      return kExitOk;
    }
    throw InputError("command line", {}, "mesh", "unknown action '" + o.action + "'");
  });
}

}  // namespace mjm
