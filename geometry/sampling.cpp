#include "geometry/sampling.hpp"

#include <algorithm>
#include <stdexcept>

namespace mjm::geometry {

SurfaceSampler::SurfaceSampler(const TriMesh& mesh) : mesh_(mesh) {
  const size_t nf = mesh.faces.size();
  cumulative_.resize(nf);
  normal_.resize(nf);
  double volume6 = 0;
  for (size_t f = 0; f < nf; ++f) {
    const Vec3& a = mesh.vertices[mesh.faces[f][0]];
    const Vec3& b = mesh.vertices[mesh.faces[f][1]];
    const Vec3& c = mesh.vertices[mesh.faces[f][2]];
    const Vec3 n = (b - a).cross(c - a);
    area_ += 0.5 * n.norm();
    cumulative_[f] = area_;
    normal_[f] = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
    volume6 += a.dot(b.cross(c));
  }
  if (!(area_ > 0))
    throw std::runtime_error((mesh.source.empty() ? std::string("mesh") : mesh.source) +
                             ": the mesh has no area");
  outward_ = volume6 < 0 ? -1.0 : 1.0;
  volume_ = std::abs(volume6) / 6;
}

SurfaceSampler::Sample SurfaceSampler::Draw(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double r = U(rng) * area_;
  const size_t nf = cumulative_.size();
  const size_t f = std::min<size_t>(
      std::lower_bound(cumulative_.begin(), cumulative_.end(), r) - cumulative_.begin(), nf - 1);
  const double s = std::sqrt(U(rng)), t = U(rng);
  const Vec3& a = mesh_.vertices[mesh_.faces[f][0]];
  const Vec3& b = mesh_.vertices[mesh_.faces[f][1]];
  const Vec3& c = mesh_.vertices[mesh_.faces[f][2]];
  return {(1 - s) * a + s * (1 - t) * b + s * t * c, outward_ * normal_[f]};
}

DistanceStats Summarise(std::vector<double> d) {
  DistanceStats s;
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  double sum = 0;
  for (double x : d) sum += x;
  s.count = static_cast<int>(d.size());
  s.mean = sum / static_cast<double>(d.size());
  s.p95 = d[static_cast<size_t>(0.95 * static_cast<double>(d.size() - 1))];
  s.max = d.back();
  return s;
}

SurfaceComparison CompareSurfaces(const TriMesh& a, const TriMesh& b, int samples,
                                  std::uint64_t seed) {
  if (!(samples > 0)) throw std::invalid_argument("the number of samples must be positive");
  SurfaceComparison out;
  std::mt19937_64 rng(seed);
  auto one_way = [&](const TriMesh& from, const TriMesh& to, double& area, double& volume) {
    const SurfaceSampler sampler(from);
    area = sampler.area();
    volume = sampler.volume();
    std::vector<Vec3> pts;
    pts.reserve(samples);
    for (int i = 0; i < samples; ++i) pts.push_back(sampler.Draw(rng).p);
    return Summarise(DistancesToSurface(to, pts));
  };
  out.a_to_b = one_way(a, b, out.area_a, out.volume_a);
  out.b_to_a = one_way(b, a, out.area_b, out.volume_b);
  out.closed_a = CheckTopology(a).closed();
  out.closed_b = CheckTopology(b).closed();
  return out;
}

}  // namespace mjm::geometry
