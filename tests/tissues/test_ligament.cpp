// Ligaments: slack gives zero force and zero damping force; tension only; slack length from a
// reference force; failure at d_fail reported with its time; a closed elastic cycle returns
// its energy; dissipated power never negative.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"
#include "tissues/ligament.hpp"

using namespace mjm;
using namespace mjm::test;

namespace {

// Ground–bob ligament along x; the bob starts at x0 with velocity v0.
Model LigamentModel(double x0, double v0, ForceLawPtr law, LawVariable var, double L0, double c,
                    std::optional<double> fail = std::nullopt,
                    PastFailure past = PastFailure::kReleases) {
  Model m;
  m.bodies.push_back(FixedBody("ground"));
  m.bodies.push_back(FreeBody("bob", 0.2, Vec3(1e-4, 1e-4, 1e-4), Vec3(x0, 0, 0)));
  m.bodies[1].v_WBo0 = Vec3(v0, 0, 0);
  TissuePath path(m, {{0, Vec3::Zero()}, {1, Vec3::Zero()}}, {});
  m.elements.push_back(
      std::make_unique<Ligament>("lig", std::move(path), law, var, L0, c, fail, past));
  m.Finalize();
  return m;
}

}  // namespace

TEST(Ligament, SlackCarriesNoForceAndNoDamping) {
  // 2 mm short of its slack length and moving fast: nothing at all
  const Model m =
      LigamentModel(0.098, 5.0, MakeBlankevoortLaw(3000, 0.03), LawVariable::kStrain, 0.1, 50.0);
  Data d(m);
  InitializeState(m, d);
  EXPECT_EQ(d.element_out[4], 0.0);  // force
  EXPECT_EQ(d.element_out[6], 0.0);  // damping force
  EXPECT_EQ(d.wrench[1].f_W[kDamping].norm(), 0.0);
  EXPECT_EQ(d.element_energy[0].potential, 0.0);
}

TEST(Ligament, StretchedStrainLawAndDampingAndNeverPushes) {
  const double L0 = 0.1, k = 3000, el = 0.03, c = 50.0;
  // stretched 5 % and lengthening at 0.1 m/s
  Model m = LigamentModel(0.105, 0.1, MakeBlankevoortLaw(k, el), LawVariable::kStrain, L0, c);
  Data d(m);
  InitializeState(m, d);
  const double f_el = k * 0.05 * 0.05 / (4 * el);  // toe region (ε < 2 ε_l)
  EXPECT_NEAR(d.element_out[5], f_el, 1e-9);
  EXPECT_NEAR(d.element_out[4], f_el + c * 0.1, 1e-9);
  EXPECT_NEAR(d.wrench[1].f_W[kTissue].x(), -f_el, 1e-9);  // pulls the bob back
  // shortening fast: the damper would push; the ligament clamps at zero tension instead
  Model m2 = LigamentModel(0.105, -2.0, MakeBlankevoortLaw(k, el), LawVariable::kStrain, L0, c);
  Data d2(m2);
  InitializeState(m2, d2);
  EXPECT_EQ(d2.element_out[4], 0.0);
  EXPECT_GE(d2.element_energy[0].dissipation, 0.0);
}

TEST(Ligament, SlackLengthFromAReferenceForce) {
  auto law = MakeBlankevoortLaw(3000, 0.03);
  const double L_ref = 0.1, F_ref = 20.0;
  const double L0 = SlackLengthForReferenceForce(*law, LawVariable::kStrain, L_ref, F_ref);
  EXPECT_NEAR(law->Force((L_ref - L0) / L0), F_ref, 1e-9);
  EXPECT_THROW(
      SlackLengthForReferenceForce(*MakeLinearTensionLaw(1.0), LawVariable::kDeflection, 0.1, 1e3),
      std::invalid_argument);
}

TEST(Ligament, FailsPastTheFailureDeflectionAndReportsIt) {
  // Mattucci ALL: d_fail = 4.12 mm. Pulled at 0.5 m/s by its own inertia from 3 mm.
  auto law = MakeMattucciLaw(MattucciCervical("ALL"));
  Model m = LigamentModel(0.013, 2.0, law, LawVariable::kDeflection, 0.010, 0.0, 4.12e-3);
  m.settings.integrator = IntegratorKind::kRk4;
  m.settings.dt = 1e-6;
  m.settings.t_end = 3e-3;
  m.settings.output_dt = 1e-5;
  Data d(m);
  double last_force = -1;
  Recorder rec([&](const Model&, const Data& data) {
    last_force = data.element_out[4];
    return std::vector<double>{data.element_out[3], data.element_out[8]};
  });
  const RunResult r = Simulate(m, d, rec, {});
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].element, "lig");
  EXPECT_NE(r.events[0].what.find("failed"), std::string::npos);
  // the event time is when the deflection first exceeded 4.12 mm (within a step)
  double t_cross = -1;
  for (size_t i = 0; i < rec.t.size(); ++i)
    if (rec.rows[i][0] > 4.12e-3) {
      t_cross = rec.t[i];
      break;
    }
  EXPECT_LE(r.events[0].t, t_cross + 1e-9);
  EXPECT_GT(r.events[0].t, t_cross - 1e-5 - 1e-9);
  EXPECT_EQ(last_force, 0.0);
  EXPECT_EQ(rec.rows.back()[1], 1.0);
}

TEST(Ligament, HoldingPastTheFailureDeflectionKeepsItsForceAndReportsTheCrossing) {
  // The same pull with failure: false (PastFailure::kHolds): the ligament keeps the law's
  // force past d_fail = 4.12 mm — Mattucci's curve held at its maximum, F(d_fail) — and the
  // crossing is reported once, at the time the deflection first exceeds d_fail.
  auto law = MakeMattucciLaw(MattucciCervical("ALL"));
  Model m = LigamentModel(0.013, 2.0, law, LawVariable::kDeflection, 0.010, 0.0, 4.12e-3,
                          PastFailure::kHolds);
  m.settings.integrator = IntegratorKind::kRk4;
  m.settings.dt = 1e-6;
  m.settings.t_end = 3e-3;
  m.settings.output_dt = 1e-5;
  Data d(m);
  Recorder rec([&](const Model&, const Data& data) {
    return std::vector<double>{data.element_out[3], data.element_out[4], data.element_out[8]};
  });
  const RunResult r = Simulate(m, d, rec, {});
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].element, "lig");
  EXPECT_EQ(r.events[0].what.rfind("past failure: ", 0), 0u) << r.events[0].what;
  double t_cross = -1;
  size_t i_cross = 0;
  for (size_t i = 0; i < rec.t.size(); ++i)
    if (rec.rows[i][0] > 4.12e-3) {
      t_cross = rec.t[i], i_cross = i;
      break;
    }
  ASSERT_GT(t_cross, 0);
  EXPECT_LE(r.events[0].t, t_cross + 1e-9);
  EXPECT_GT(r.events[0].t, t_cross - 1e-5 - 1e-9);
  // past the crossing the force is the law's, never released, and the channel stays 0
  bool beyond = false;
  for (size_t i = i_cross; i < rec.t.size(); ++i) {
    if (rec.rows[i][0] <= 4.12e-3) continue;
    beyond = true;
    EXPECT_NEAR(rec.rows[i][1], law->Force(rec.rows[i][0]), 1e-9);
    EXPECT_GT(rec.rows[i][1], 0.5 * law->Force(4.12e-3));
    EXPECT_EQ(rec.rows[i][2], 0.0);
  }
  EXPECT_TRUE(beyond);
}

TEST(Ligament, ElasticCycleReturnsItsEnergy) {
  // undamped bob bouncing on a ligament: the ligament stores and returns the energy
  Model m = LigamentModel(0.1, 1.0, MakeBlankevoortLaw(3000, 0.03), LawVariable::kStrain, 0.1, 0.0);
  m.settings.integrator = IntegratorKind::kDormandPrince;
  m.settings.rtol = 1e-11;
  m.settings.atol = 1e-13;
  m.settings.t_end = 0.5;
  m.settings.output_dt = 1e-3;
  Data d(m);
  double vmax = 0, vmin = 0;
  Recorder rec([&](const Model&, const Data& data) {
    vmax = std::max(vmax, data.kin[1].v_WBcm.x());
    vmin = std::min(vmin, data.kin[1].v_WBcm.x());
    return std::vector<double>{};
  });
  const RunResult r = Simulate(m, d, rec, {});
  EXPECT_LT(r.energy.max_drift, 1e-9);
  // comes back with the speed it went out with (to the integrator's rtol 1e-11 over the bounces)
  EXPECT_NEAR(vmin, -1.0, 1e-7);
  EXPECT_NEAR(vmax, 1.0, 1e-7);
}
