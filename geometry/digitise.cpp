#include "geometry/digitise.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>

#include "geometry/iges.hpp"
#include "geometry/mass_properties.hpp"
#include "geometry/sampling.hpp"
#include "geometry/surface.hpp"

namespace mjm::geometry {

namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

}  // namespace

PointCloud Digitise(const TriMesh& mesh, const DigitiseOptions& o, DigitiseReport* report) {
  const std::string& where = mesh.source.empty() ? std::string("mesh") : mesh.source;
  if (mesh.faces.empty()) Fail(where, "the mesh has no triangles");
  const Topology topo = CheckTopology(mesh);
  if (!topo.closed())
    Fail(where, "the mesh is open (" + std::to_string(topo.boundary_edges) +
                    " border edges): a stylus digitises a solid's surface; close it first "
                    "(mjm mesh remesh fills holes)");
  if (!(o.points > 0)) Fail(where, "the number of points must be positive");
  const SurfaceSampler sampler(mesh);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  using Sample = SurfaceSampler::Sample;
  auto sample = [&]() { return sampler.Draw(rng); };
  DigitiseReport rep;
  if (o.missed_patch > 0) rep.patch_centre = sample().p;

  std::vector<Sample> kept;
  kept.reserve(o.points);
  const long long max_samples = 50LL * o.points;
  long long drawn = 0;
  while (static_cast<int>(kept.size()) < o.points) {
    if (drawn >= max_samples)
      Fail(where, "the stylus (radius " + std::to_string(o.stylus_radius * 1e3) +
                      " mm) reaches too little of the surface for " + std::to_string(o.points) +
                      " points (" + std::to_string(kept.size()) + " in " + std::to_string(drawn) +
                      " samples)");
    // a batch of candidates, the stylus test for all of them in one distance query
    const int want = o.points - static_cast<int>(kept.size());
    std::vector<Sample> batch;
    while (static_cast<int>(batch.size()) < std::max(64, want + want / 4) && drawn < max_samples) {
      const Sample c = sample();
      ++drawn;
      if (o.missed_patch > 0 && (c.p - rep.patch_centre).norm() < o.missed_patch) {
        ++rep.in_patch;
        continue;
      }
      batch.push_back(c);
    }
    std::vector<double> clearance(batch.size(), o.stylus_radius);
    if (o.stylus_radius > 0) {
      std::vector<Vec3> centres;
      centres.reserve(batch.size());
      for (const Sample& c : batch) centres.push_back(c.p + o.stylus_radius * c.n);
      clearance = DistancesToSurface(mesh, centres);
    }
    for (size_t i = 0; i < batch.size() && static_cast<int>(kept.size()) < o.points; ++i) {
      if (clearance[i] < 0.98 * o.stylus_radius)
        ++rep.unreachable;
      else
        kept.push_back(batch[i]);
    }
  }
  // outliers: a seeded choice of the kept points, lifted along their normal
  std::vector<size_t> order(kept.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  rep.outliers = static_cast<int>(std::lround(kept.size() * o.outlier_percent / 100));
  for (int k = 0; k < rep.outliers; ++k) {
    Sample& s = kept[order[k]];
    s.p += s.n * (0.2 + 0.8 * U(rng)) * o.outlier_distance;
  }
  std::normal_distribution<double> G(0.0, 1.0);
  PointCloud pc;
  pc.source = "digitised " + where;
  pc.points.reserve(kept.size());
  for (const Sample& s : kept) {
    const double dx = G(rng), dy = G(rng), dz = G(rng);
    pc.points.push_back(s.p + o.noise * Vec3(dx, dy, dz));
  }
  rep.kept = static_cast<int>(kept.size());
  rep.unreachable_area_share =
      static_cast<double>(rep.unreachable) / static_cast<double>(rep.unreachable + rep.kept);
  if (report) *report = rep;
  return pc;
}

void WritePointCloud(const PointCloud& cloud, const std::string& path, double unit,
                     const std::string& unit_name, const std::string& header) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "igs" || ext == "iges") {
    std::string iges_unit = unit_name;
    for (char& c : iges_unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const double m = IgesUnitMetres(iges_unit);
    if (!(m > 0) || std::abs(m - unit) > 1e-12 * unit)
      throw std::invalid_argument("IGES files name their unit, and '" + unit_name +
                                  "' is not one of mm, m, cm, um, in, ft, mil");
    WriteIgesPoints(cloud.points, path, iges_unit, header);
    return;
  }
  if (ext != "xyz" && ext != "ply")
    throw std::invalid_argument("unknown point-cloud format '." + ext +
                                "' (write .xyz, .ply or .igs)");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write the file");
  char line[96];
  if (ext == "ply") {
    out << "ply\nformat ascii 1.0\ncomment " << header << "\nelement vertex " << cloud.points.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  } else {
    out << "# " << header << "\n";
  }
  for (const Vec3& p : cloud.points) {
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p.x() / unit, p.y() / unit, p.z() / unit);
    out << line;
  }
  if (!out) throw std::runtime_error(path + ": cannot write the file");
}

}  // namespace mjm::geometry
