// Steps per second for a chain of N free bodies joined by N spring-dashpots (the first tied to
// ground), RK4 and symplectic Euler. Cost per step should grow linearly with N: compare the
// reported ns per element per step across N.
#include <benchmark/benchmark.h>

#include "chain_model.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/core/integrator.hpp"

using namespace mjm;
using mjm::bench::Chain;

namespace {

template <IntegratorKind kInteg>
void BM_Chain(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Model m = Chain(n, kInteg);
  Data d(m);
  InitializeState(m, d);
  const double h = 1e-5;
  for (auto _ : state) {
    if constexpr (kInteg == IntegratorKind::kRk4)
      StepRk4(m, d, h);
    else
      StepSymplecticEuler(m, d, h);
    benchmark::DoNotOptimize(d.x.data());
  }
  state.SetItemsProcessed(state.iterations());  // steps
  // seconds per (element · step), shown with an SI prefix (n = ns)
  state.counters["s_per_element_step"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * n,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_Chain<IntegratorKind::kSymplecticEuler>)
    ->RangeMultiplier(10)
    ->Range(10, 10000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Chain<IntegratorKind::kRk4>)
    ->RangeMultiplier(10)
    ->Range(10, 10000)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
