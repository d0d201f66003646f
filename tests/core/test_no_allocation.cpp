// "No heap allocation inside a step": global operator new is counted while each integrator
// steps a model with every element type, a prescribed body and loads.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "contact/mesh_contact.hpp"
#include "geometry/synthetic.hpp"
#include "mjm/core/integrator.hpp"
#include "test_util.hpp"
#include "tissues/linear_bushing.hpp"
#include "tissues/spring_dashpot.hpp"

// malloc itself is interposed (glibc allows replacing it): this catches Eigen's dynamic
// allocations, which bypass operator new, as well as every operator new.
namespace {
std::atomic<long> g_allocations{0};
}
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

using namespace mjm;
using namespace mjm::test;

namespace {

Model Mixed() {
  Model m;
  Body base = FixedBody("base");
  base.kind = BodyKind::kPrescribed;
  base.motion[0] = {PrescribedKind::kAcceleration,
                    std::make_shared<HalfSinePulse>(-100.0, 0.0, 0.1)};
  base.motion[4] = {PrescribedKind::kPosition,
                    MakeTable({0, 0.1, 0.2}, {0, 0.1, 0.05}, Interpolation::kCubic, "t")};
  m.bodies.push_back(base);
  m.bodies.push_back(FreeBody("a", 1.0, Vec3(1e-3, 2e-3, 3e-3), Vec3(0, 0, 0.1)));
  m.bodies.push_back(FreeBody("b", 0.5, Vec3(1e-3, 1e-3, 1e-3), Vec3(0, 0, 0.2)));
  m.elements.push_back(std::make_unique<SpringDashpot>("s", m, 0, Vec3(0.01, 0, 0), 1, Vec3::Zero(),
                                                       1e3, 1.0, 0.09));
  Mat6 k = Mat6::Identity() * 1e3, c = Mat6::Identity();
  m.elements.push_back(std::make_unique<LinearBushing>(
      "j", m, 1, Vec3(0, 0, 0.05), Quat::Identity(), 2, Vec3(0, 0, -0.05), Quat::Identity(), k, c));
  Load L;
  L.body = 2;
  L.magnitude = std::make_shared<Sine>(1.0, 3.0, 0.0, 0.0);
  m.loads.push_back(L);
  m.gravity = Vec3(0, 0, -9.81);
  m.settings.dt_max = 1e-3;
  m.Finalize();
  return m;
}

}  // namespace

TEST(NoAllocation, EveryIntegratorStepIsAllocationFree) {
  const Model m = Mixed();
  Data d(m);
  InitializeState(m, d);
  const long before = g_allocations.load();
  for (int i = 0; i < 20; ++i) {
    StepSymplecticEuler(m, d, 1e-4);
    StepRk4(m, d, 1e-4);
    StepDormandPrinceFixed(m, d, 1e-4);
    double h = 1e-4, err = 1e-4;
    ASSERT_GT(StepDormandPrinceAdaptive(m, d, h, 1e-3, err), 0);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // the counter does see allocations
  const long probe = g_allocations.load();
  Eigen::VectorXd tmp = 2.0 * d.x;
  EXPECT_GT(g_allocations.load(), probe);
  EXPECT_EQ(tmp.size(), d.x.size());
  EXPECT_TRUE(d.x.allFinite());
}

TEST(NoAllocation, ContactStepIsAllocationFreeOnceItsBuffersHaveGrown) {
  // A sphere pressed into a plate: FCL broad and narrow phase, penetration search, forces. The
  // first evaluations grow the contact buffers (FCL's contact list, the patch); after that a
  // step with the same patch size must not allocate.
  Model m;
  Body ball = FreeBody("ball", 0.1, Vec3(1e-5, 1e-5, 1e-5), Vec3(0, 0, 0.02 - 5e-4));
  ball.mesh = std::make_shared<const TriMesh>(geometry::Icosphere(4, 0.02));
  Body plate = FixedBody("plate");
  plate.mesh = std::make_shared<const TriMesh>(geometry::GridPlate(41, 1.5e-3, 0.01));
  m.bodies.push_back(ball);
  m.bodies.push_back(plate);
  contact::ContactLaw law;
  law.kind = contact::ContactLaw::Kind::kElasticFoundation;
  law.youngs_modulus = 10e6;
  law.poisson = 0.45;
  law.thickness = 2e-3;
  m.elements.push_back(std::make_unique<contact::MeshContact>("c", m, 0, 1, law));
  m.Finalize();
  Data d(m);
  InitializeState(m, d);
  for (int i = 0; i < 5; ++i) StepRk4(m, d, 1e-6);  // warm-up: buffers reach their size
  ASSERT_GT(d.element_out[2], 0.0);                 // in contact
  const long before = g_allocations.load();
  for (int i = 0; i < 20; ++i) StepRk4(m, d, 1e-6);
  EXPECT_EQ(g_allocations.load() - before, 0);
}
