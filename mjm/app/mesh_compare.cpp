// mjm mesh compare A B: the distances between two surfaces, both ways, and their areas and
// volumes (a reconstruction's accuracy against its source; geometry/sampling.hpp).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "geometry/sampling.hpp"
#include "mjm/app/commands.hpp"
#include "mjm/core/input_error.hpp"

namespace mjm {

int MeshCompare(const MeshOptions& o, double unit) {
  const TriMesh a = geometry::ReadMesh(o.input, unit), b = geometry::ReadMesh(o.reference, unit);
  if (!(o.samples > 0)) throw InputError("command line", {}, "--samples", "must be positive");
  const geometry::SurfaceComparison c = geometry::CompareSurfaces(a, b, o.samples, o.seed);
  auto stats = [](const geometry::DistanceStats& s) {
    return nlohmann::json{{"mean", s.mean}, {"p95", s.p95}, {"max", s.max}, {"count", s.count}};
  };
  if (o.json) {
    const nlohmann::json j = {{"a", o.input},
                              {"b", o.reference},
                              {"seed", o.seed},
                              {"a_to_b_m", stats(c.a_to_b)},
                              {"b_to_a_m", stats(c.b_to_a)},
                              {"area_m2", {c.area_a, c.area_b}},
                              {"volume_m3", {c.volume_a, c.volume_b}},
                              {"closed", {c.closed_a, c.closed_b}}};
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%s against %s (%d points drawn on each, seed %u):\n", o.input.c_str(),
              o.reference.c_str(), o.samples, o.seed);
  for (const auto& [from, to, s] : {std::tuple{&o.input, &o.reference, &c.a_to_b},
                                    std::tuple{&o.reference, &o.input, &c.b_to_a}})
    std::printf("  %s -> %s: mean %.4g mm, 95th percentile %.4g mm, max %.4g mm\n", from->c_str(),
                to->c_str(), s->mean * 1e3, s->p95 * 1e3, s->max * 1e3);
  std::printf("  area %.6g / %.6g cm^2; volume %.6g / %.6g cm^3 (%+.3g %%); %s / %s\n",
              c.area_a * 1e4, c.area_b * 1e4, c.volume_a * 1e6, c.volume_b * 1e6,
              100 * (c.volume_a / c.volume_b - 1), c.closed_a ? "closed" : "OPEN",
              c.closed_b ? "closed" : "OPEN");
  return kExitOk;
}

}  // namespace mjm
