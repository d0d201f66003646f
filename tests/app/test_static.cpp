// `static:` analyses through `mjm run`: quasi-static sweeps (mjm/app/static_command.cpp) checked
// against Hooke's law, contact regions against what they enclose, and the radio-ulnar contact
// variant of seed 000's forearm (cases/forearm/contact_seed000.yaml) against the classical
// spherical–spherical model, which its contacts reduce to.
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>

#include "app/app_test_util.hpp"
#include "mjm/io/csv.hpp"

namespace fs = std::filesystem;
using mjm::test::RunMjm;
using mjm::test::ScratchRoot;
using mjm::test::Slurp;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

fs::path Write(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / "case.yaml") << text;
  return dir / "case.yaml";
}

const std::vector<double>& Column(const mjm::CsvTable& t, const std::string& name) {
  const std::vector<double>* c = t.Find(name);
  if (!c) throw std::runtime_error(t.label + " has no column " + name);
  return *c;
}

Eigen::Quaterniond Orientation(const mjm::CsvTable& b, const std::string& body, size_t row) {
  return Eigen::Quaterniond(Column(b, body + ".qw")[row], Column(b, body + ".qx")[row],
                            Column(b, body + ".qy")[row], Column(b, body + ".qz")[row]);
}

// A block on a spring and a wheel on a torsion spring, loaded by ramps: x = F/k, θ = τ/k_θ at
// every step, whatever the step before.
TEST(StaticSweep, SpringsUnderRampLoadsFollowHooke) {
  const fs::path root = ScratchRoot("static_hooke");
  const fs::path kase = Write(root,
                              "settings: {t_end: 2 s, integrator: rk4, dt: 1 ms}\n"
                              "static: {steps: 4, force_tol: 1e-9 N, torque_tol: 1e-11 N*m,\n"
                              "         abscissa: {label: load, from: 0, to: 1}}\n"
                              "bodies:\n"
                              "  - {name: ground, type: fixed}\n"
                              "  - {name: block, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3]}\n"
                              "tissues:\n"
                              "  - {name: spring, type: bushing, body1: ground, body2: block,\n"
                              "     frame1: {position: [0, 0, 0]},\n"
                              "     stiffness: [2000, 4000, 8000, 10, 20, 40]}\n"
                              "loads:\n"
                              "  - {name: push, type: force, body: block, direction: [1, 0, 0],\n"
                              "     magnitude: {type: ramp, start: 0 s, end: 2 s, to: 6 N}}\n"
                              "  - {name: twist, type: torque, body: block, direction: [0, 0, 1],\n"
                              "     magnitude: {type: ramp, start: 0 s, end: 2 s, to: 0.2 N*m}}\n");
  const auto r = RunMjm("run " + kase.string() + " -o " + (root / "out").string(), root / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable b = mjm::ReadCsv((root / "out/bodies.csv").string(), "bodies.csv");
  ASSERT_EQ(Column(b, "t").size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    const double f = 0.25 * k;  // share of the final loads
    EXPECT_NEAR(Column(b, "block.x")[k], 6 * f / 2000, 1e-12);
    EXPECT_NEAR(Column(b, "block.y")[k], 0, 1e-12);
    const Eigen::AngleAxisd aa(Orientation(b, "block", k));
    EXPECT_NEAR(aa.angle(), 0.2 * f / 40, 1e-9);
  }
  const auto j = nlohmann::json::parse(Slurp(root / "out/summary.json"));
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["steps"].size(), 5u);
  EXPECT_DOUBLE_EQ(j["steps"][2]["abscissa"].get<double>(), 0.5);
  EXPECT_TRUE(fs::exists(root / "out/static.svg"));
  fs::remove_all(root);
}

// A 20 mm ball pressed onto a 40 mm one: with the contact's region around the touching point
// the equilibrium carries the load through the contact; with the region elsewhere there is no
// contact, hence no equilibrium, and the run says so (exit 3) without writing that row.
TEST(StaticSweep, ContactRegionKeepsOnlyTheElementsInsideIt) {
  const fs::path root = ScratchRoot("static_region");
  const std::string geometry = std::string(MJM_SOURCE_DIR) + "/cases/geometry/";
  auto text = [&](const std::string& region) {
    return "settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}\n"
           "static: {steps: 2, force_tol: 1e-6 N, torque_tol: 1e-8 N*m,\n"
           "         translation_tol: 1e-8 m, rotation_tol: 1e-8}\n"
           "bodies:\n"
           "  - {name: base, type: fixed, geometry: {mesh: " +
           geometry +
           "ball_r40.stl}}\n"
           "  - name: ball\n"
           "    mass: 0.1 kg\n"
           "    inertia: [1e-5, 1e-5, 1e-5]\n"
           "    geometry: {mesh: " +
           geometry +
           "ball_r20.stl}\n"
           "    position: [0, 0, 59.5 mm]\n"
           "tissues:\n"  // holds the ball laterally and in rotation
           "  - {name: guide, type: bushing, body1: base, body2: ball,\n"
           "     frame1: {position: [0, 0, 59.5 mm]}, stiffness: [1e4, 1e4, 0, 10, 10, 10]}\n"
           "loads:\n"
           "  - {name: press, type: force, body: ball, direction: [0, 0, -1],\n"
           "     magnitude: {type: ramp, start: 0 s, end: 1 s, from: 10 N, to: 20 N}}\n"
           "contacts:\n"
           "  - {name: c, body1: base, body2: ball, law: penalty, stiffness: 2e9,\n"
           "     region: " +
           region + "}\n";
  };
  const fs::path in =
      Write(root / "in", text("{min: [-10 mm, -10 mm, 30 mm], max: [10 mm, 10 mm, 50 mm]}"));
  const auto r = RunMjm("run " + in.string() + " -o " + (root / "in/out").string(), root / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable c = mjm::ReadCsv((root / "in/out/contacts.csv").string(), "contacts.csv");
  for (size_t k = 0; k < 3; ++k) {
    // on the base: the load, to the residual floor of mesh contact (an element appearing on
    // the coarser surface switches the pair from one surface's estimate to both sides' mean:
    // a jump of ~2 % at this patch size, which no pose removes; the step criterion ends there)
    EXPECT_NEAR(Column(c, "c.fz")[k], -(10 + 5.0 * k), 0.03 * (10 + 5.0 * k));
    EXPECT_GT(Column(c, "c.elements")[k], 10);
  }
  const fs::path out =
      Write(root / "out", text("{min: [20 mm, -10 mm, 30 mm], max: [30 mm, 10 mm, 50 mm]}"));
  const auto r2 =
      RunMjm("run " + out.string() + " -o " + (root / "out/out").string(), root / "log2");
  EXPECT_EQ(r2.code, 3) << r2.err;
  EXPECT_NE(r2.err.find("no equilibrium at step 0"), std::string::npos) << r2.err;
  fs::remove_all(root);
}

// The shipped contact variant: the radial head in the radial notch and the ulnar head in the
// sigmoid notch, each held by its ligaments, make the radius turn about the line from the
// capitulum centre S to the ulnar head D, so the classical spherical–spherical model (a fixed
// ulna, R_WR = Rot(n_SD, φ* + 90°)) is the oracle: the radius' orientation within 0.5° of it
// along the whole sweep (the contacts' penetrations, ~0.3 mm, shift the joint centres off the
// ideal axis: 0.06° per 0.3 mm over the 269 mm forearm, for each joint and each side of the
// turn; 0.28° seen at neutral), the wrist tilted by its 2 atan(r₄/r₁) = 10.6° at pronation, and the
// ulna left nearly unswayed (< 0.3°, against the surrogate's 7.1°: the sway of seed 000's
// mechanism comes from its H–R₂ link, which these surfaces do not have).
TEST(ForearmContact, RadiusTurnsAboutTheClassicalAxisWithBothJointsLoaded) {
  const fs::path root = ScratchRoot("forearm_contact");
  const std::string kase = std::string(MJM_SOURCE_DIR) + "/cases/forearm/contact_seed000.yaml";
  const auto r = RunMjm("run " + kase + " -o " + (root / "out").string(), root / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable b = mjm::ReadCsv((root / "out/bodies.csv").string(), "bodies.csv");
  const mjm::CsvTable c = mjm::ReadCsv((root / "out/contacts.csv").string(), "contacts.csv");
  const size_t n = Column(b, "t").size();
  ASSERT_EQ(n, 37u);
  const Eigen::Vector3d S(-0.025, 0, 0), D(0, -0.269, 0), axis = (S - D).normalized();
  double worst = 0, sway = 0;
  for (size_t k = 0; k < n; ++k) {
    const double phi_star = -90 + 180 * Column(b, "t")[k];
    const Eigen::Quaterniond classical(Eigen::AngleAxisd((phi_star + 90) * kDeg, axis));
    worst = std::max(worst, Orientation(b, "radius", k).angularDistance(classical) / kDeg);
    const Eigen::Matrix3d R_U = Orientation(b, "ulna", k).toRotationMatrix();
    sway = std::max(sway, std::abs(std::atan2(R_U(1, 0), R_U(0, 0))) / kDeg);
    for (const char* joint : {"pruj", "druj"}) {
      EXPECT_GT(Column(c, std::string(joint) + ".f")[k], 5.0) << joint << " at " << phi_star;
      EXPECT_GT(Column(c, std::string(joint) + ".elements")[k], 10) << joint << " at " << phi_star;
    }
  }
  EXPECT_LT(worst, 0.5);
  EXPECT_LT(sway, 0.3);
  // docs/validation-contact.md quotes these lines
  std::printf("[measured] radius off the classical axis, worst = %.4g deg\n", worst);
  std::printf("[measured] ulna sway, largest = %.4g deg\n", sway);
  // the wrist line (the radius' long axis y) at pronation against the ulna's
  const Eigen::Vector3d y_R = Orientation(b, "radius", n - 1) * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(std::acos(y_R.y()) / kDeg, 2 * std::atan(25.0 / 269) / kDeg, 0.2);
  std::printf("[measured] wrist-line angle at pronation = %.4g deg (closed form %.4g deg)\n",
              std::acos(y_R.y()) / kDeg, 2 * std::atan(25.0 / 269) / kDeg);
  fs::remove_all(root);
}

}  // namespace
