// mjm against MuJoCo (libmujoco-dev 2.2.2) on the same chain of N free bodies joined by
// point-to-point spring-dampers: MuJoCo free joints and spatial tendons with stiffness and
// damping (rest length set to the chain's), the same masses, inertias, step and integrator
// family (semi-implicit Euler, RK4), N = 9, 100, 1000, contacts and constraints disabled.
//
//   bench_mujoco --check     run both for 0.02 s and compare the trajectories (exit 1 beyond
//                            the tolerance); ctest runs this
//   bench_mujoco             the timings (Google Benchmark); bench/ratios.py turns its JSON
//                            output into the steps-per-second ratios of the README
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "chain_model.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/core/integrator.hpp"

using namespace mjm;

namespace {

constexpr double kStep = 1e-5;  // [s], both engines

// The chain of chain_model.hpp in MJCF.
std::string ChainXml(int n, bool rk4, const bench::ChainParameters& c) {
  std::ostringstream x;
  x.precision(17);
  auto v3 = [&](const Vec3& v) {
    std::ostringstream s;
    s.precision(17);
    s << v.x() << " " << v.y() << " " << v.z();
    return s.str();
  };
  x << "<mujoco model=\"chain\">\n<option timestep=\"" << kStep << "\" gravity=\"" << v3(c.gravity)
    << "\" integrator=\"" << (rk4 ? "RK4" : "Euler") << "\">\n"
    << "<flag contact=\"disable\" constraint=\"disable\"/>\n</option>\n<worldbody>\n"
    << "<site name=\"ground_out\" pos=\"" << v3(c.p_out) << "\"/>\n";
  for (int i = 0; i < n; ++i)
    x << "<body name=\"b" << i << "\" pos=\"" << c.spacing * (i + 1) << " 0 0\">"
      << "<freejoint/><inertial pos=\"0 0 0\" mass=\"" << c.mass << "\" diaginertia=\"" << c.inertia
      << " " << c.inertia << " " << c.inertia << "\"/>"
      << "<site name=\"b" << i << "_in\" pos=\"" << v3(c.p_in) << "\"/>"
      << "<site name=\"b" << i << "_out\" pos=\"" << v3(c.p_out) << "\"/></body>\n";
  x << "</worldbody>\n<tendon>\n";
  for (int i = 0; i < n; ++i)
    x << "<spatial stiffness=\"" << c.stiffness << "\" damping=\"" << c.damping << "\">"
      << "<site site=\"" << (i == 0 ? std::string("ground") : "b" + std::to_string(i - 1))
      << "_out\"/><site site=\"b" << i << "_in\"/></spatial>\n";
  x << "</tendon>\n</mujoco>\n";
  return x.str();
}

struct MujocoChain {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  MujocoChain(int n, bool rk4, const bench::ChainParameters& c = {}) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("mjm_chain_" + std::to_string(::getpid()) + ".xml"))
                                 .string();
    std::ofstream(path) << ChainXml(n, rk4, c);
    char err[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    std::filesystem::remove(path);
    if (!m) throw std::runtime_error(std::string("MuJoCo: ") + err);
    // MuJoCo takes the rest length from the pose; the chain's is given
    for (int i = 0; i < m->ntendon; ++i) m->tendon_lengthspring[i] = c.rest_length;
    d = mj_makeData(m);
    for (int i = 0; i < n; ++i)  // free joint: angular velocity in the body frame (= world at t0)
      for (int k = 0; k < 3; ++k) d->qvel[6 * i + 3 + k] = c.w0[k];
  }
  ~MujocoChain() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  Vec3 Position(int i) const { return Vec3(d->xpos + 3 * (i + 1)); }  // body 0 is the world
};

struct MjmChain {
  Model m;
  Data d;
  MjmChain(int n, bool rk4)
      : m(bench::Chain(n, rk4 ? IntegratorKind::kRk4 : IntegratorKind::kSymplecticEuler)), d(m) {
    InitializeState(m, d);
  }
  void Step() {
    if (m.settings.integrator == IntegratorKind::kRk4)
      StepRk4(m, d, kStep);
    else
      StepSymplecticEuler(m, d, kStep);
  }
  Vec3 Position(int i) {
    Evaluate(m, d, d.t, d.x, d.xdot);
    return d.kin[i + 1].p_WBcm;
  }
};

// Largest distance between the two engines' centres of mass over 0.02 s, and the largest
// displacement of any body from its start (the scale the difference is judged against). [m]
std::pair<double, double> Deviation(int n, bool rk4) {
  MujocoChain mj(n, rk4);
  MjmChain us(n, rk4);
  mj_forward(mj.m, mj.d);
  std::vector<Vec3> start;
  for (int i = 0; i < n; ++i) start.push_back(us.Position(i));
  double dev = 0, scale = 0;
  for (int s = 1; s <= 2000; ++s) {
    mj_step(mj.m, mj.d);
    us.Step();
    if (s % 100) continue;
    mj_forward(mj.m, mj.d);  // xpos at the new state
    for (int i = 0; i < n; ++i) {
      const Vec3 p = us.Position(i);
      dev = std::max(dev, (p - mj.Position(i)).norm());
      scale = std::max(scale, (p - start[i]).norm());
    }
  }
  return {dev, scale};
}

int Check() {
  // Same ODE, same integrator family: the trajectories agree to the truncation error of the
  // small differences in how each engine advances the quaternion; 1e-6 of the motion is far
  // below any physical difference (a wrong stiffness, mass or attachment shows at 1e-2).
  constexpr double kTolerance = 1e-6;
  int bad = 0;
  for (const bool rk4 : {false, true})
    for (const int n : {9, 100, 1000}) {
      const auto [dev, scale] = Deviation(n, rk4);
      const bool ok = dev <= kTolerance * scale;
      std::printf("%-5s N = %4d: max |p_mjm - p_mujoco| = %.3g m over 0.02 s, motion %.3g m: %s\n",
                  rk4 ? "rk4" : "euler", n, dev, scale, ok ? "ok" : "FAIL");
      bad += !ok;
    }
  return bad ? 1 : 0;
}

template <bool kRk4>
void BM_MuJoCo(benchmark::State& state) {
  MujocoChain c(static_cast<int>(state.range(0)), kRk4);
  for (auto _ : state) mj_step(c.m, c.d);
  state.SetItemsProcessed(state.iterations());  // steps
}

template <bool kRk4>
void BM_Mjm(benchmark::State& state) {
  MjmChain c(static_cast<int>(state.range(0)), kRk4);
  for (auto _ : state) {
    c.Step();
    benchmark::DoNotOptimize(c.d.x.data());
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_MuJoCo<false>)->Name("euler/mujoco")->Arg(9)->Arg(100)->Arg(1000);
BENCHMARK(BM_Mjm<false>)->Name("euler/mjm")->Arg(9)->Arg(100)->Arg(1000);
BENCHMARK(BM_MuJoCo<true>)->Name("rk4/mujoco")->Arg(9)->Arg(100)->Arg(1000);
BENCHMARK(BM_Mjm<true>)->Name("rk4/mjm")->Arg(9)->Arg(100)->Arg(1000);

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--check") == 0) return Check();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
