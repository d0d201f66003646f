// Steps per second for a chain of N free bodies joined by N spring-dashpots (the first tied to
// ground), RK4 and symplectic Euler. Cost per step should grow linearly with N: compare the
// reported ns per element per step across N.
#include <benchmark/benchmark.h>

#include "mjm/core/dynamics.hpp"
#include "mjm/core/integrator.hpp"
#include "tissues/spring_dashpot.hpp"

using namespace mjm;

namespace {

Model Chain(int n, IntegratorKind integ) {
  Model m;
  Body g;
  g.name = "ground";
  g.kind = BodyKind::kFixed;
  m.bodies.push_back(g);
  for (int i = 0; i < n; ++i) {
    Body b;
    b.name = "b" + std::to_string(i);
    b.mass = 0.1;  // [kg]
    b.I_Bcm_B = Vec3(1e-4, 1e-4, 1e-4).asDiagonal();
    b.I_Bcm_B_inv = b.I_Bcm_B.inverse();
    b.I_min = 1e-4;
    b.p_WBo0 = Vec3(0.1 * (i + 1), 0, 0);
    b.w_WB0 = Vec3(0, 0.1, 0.2);
    m.bodies.push_back(b);
  }
  for (int i = 0; i < n; ++i) {
    // attachments 10 mm off the centre of mass so rotation couples in
    m.elements.push_back(std::make_unique<SpringDashpot>("s" + std::to_string(i), m, i,
                                                         Vec3(0.005, 0.01, 0), i + 1,
                                                         Vec3(-0.005, 0.01, 0), 1e3, 0.5, 0.095));
  }
  m.gravity = Vec3(0, 0, -9.81);
  m.settings.integrator = integ;
  m.Finalize();
  return m;
}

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
