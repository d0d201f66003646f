// Point cloud → closed remeshed surface: a 30 000-point noisy digitiser-like cloud of the
// synthetic ulna (0.05 mm noise, 1 % outliers) through the default pipeline (outlier removal,
// jet smoothing, advancing front, repair, isotropic remeshing at 1.5 mm). Peak memory: run
// under /usr/bin/time -v (see README).
#include <benchmark/benchmark.h>

#include "geometry/surface.hpp"
#include "geometry/synthetic.hpp"

using namespace mjm::geometry;

static void BM_ReconstructUlna30k(benchmark::State& state) {
  NoiseSpec noise;
  noise.sigma = 5e-5;
  noise.outlier_fraction = 0.01;
  const PointCloud cloud = SyntheticCloud("ulna", static_cast<int>(state.range(0)), noise);
  ReconstructOptions o;
  o.edge_length = 1.5e-3;
  size_t faces = 0;
  for (auto _ : state) {
    const mjm::TriMesh m = Reconstruct(cloud, o);
    faces = m.faces.size();
    benchmark::DoNotOptimize(faces);
  }
  state.counters["points"] = static_cast<double>(cloud.points.size());
  state.counters["triangles"] = static_cast<double>(faces);
}
BENCHMARK(BM_ReconstructUlna30k)->Arg(30000)->Unit(benchmark::kSecond)->Iterations(3);

BENCHMARK_MAIN();
