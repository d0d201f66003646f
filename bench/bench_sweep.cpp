// mjm sweep: speed-up with worker threads on the head-neck Monte Carlo
// (cases/headneck/sweep_head_mass.yaml, 8 variants of the NBDL validation run), and the
// overhead per variant (YAML clone and emit, parse, compile, stability check, thread hand-off)
// on a sweep of 64 variants that each simulate a single 1 ms output interval; and what a
// variant of a contact case costs with its meshes and contact surfaces shared by the study
// (SurfaceCache, arg 1) against reading and building them anew (arg 0): the hip contact
// regression case, one 10 ms step per variant.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "mjm/studies/sweep_file.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/studies/case_variants.hpp"

namespace {

const std::string kSource = MJM_SOURCE_DIR;

void BM_SweepThreads(benchmark::State& state) {
  const auto spec = mjm::sweep::ReadSpec(kSource + "/cases/headneck/sweep_head_mass.yaml");
  const auto variants = mjm::sweep::Variants(spec);
  std::vector<int> all(variants.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  for (auto _ : state)
    benchmark::DoNotOptimize(mjm::sweep::Run(spec, variants, all, static_cast<int>(state.range(0))));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(all.size()));  // variants
}
BENCHMARK(BM_SweepThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SweepOverheadPerVariant(benchmark::State& state) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("mjm_bench_sweep_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  {
    std::ofstream f(file);
    f << "base: " << kSource << "/cases/examples/spring_pendulum.yaml\n"
      << "parameters:\n  - {name: t_end, path: settings.t_end, unit: s, values: [";
    for (int i = 0; i < 64; ++i) f << (i ? ", " : "") << 0.01;
    f << "]}\n  - {name: k, path: tissues.spring.stiffness, unit: N/mm, values: [0.2]}\n"
      << "outputs: [{name: f, channel: spring.force, stat: max}]\n";
  }
  const auto spec = mjm::sweep::ReadSpec(file);
  std::filesystem::remove(file);
  const auto variants = mjm::sweep::Variants(spec);
  std::vector<int> all(variants.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  for (auto _ : state) benchmark::DoNotOptimize(mjm::sweep::Run(spec, variants, all, 1));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(all.size()));
}
BENCHMARK(BM_SweepOverheadPerVariant)->Unit(benchmark::kMillisecond);

void BM_HipContactVariant(benchmark::State& state) {
  const std::string hip = kSource + "/cases/regression/hip_contact.yaml";
  const YAML::Node root = YAML::LoadFile(hip);
  mjm::studies::SetPath(root, "settings.t_end", "10 ms");
  mjm::SurfaceCache surfaces;
  mjm::SurfaceCache* shared = state.range(0) ? &surfaces : nullptr;
  struct Null final : mjm::SampleSink {
    void Sample(const mjm::Model&, const mjm::Data&) override {}
  } sink;
  for (auto _ : state) {
    const auto run = mjm::studies::RunVariant(
        root, hip, kSource + "/cases/regression",
        [&](const mjm::Model&) -> mjm::SampleSink& { return sink; }, nullptr, shared);
    if (run.status != "completed") state.SkipWithError(run.message.c_str());
  }
  state.SetItemsProcessed(state.iterations());  // variants
}
BENCHMARK(BM_HipContactVariant)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
