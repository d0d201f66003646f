// `static:` analyses through `mjm run`: quasi-static sweeps (mjm/app/static_command.cpp) checked
// against Hooke's law, contact regions against what they enclose, and the radio-ulnar contact
// variant of seed 000's forearm (cases/forearm/contact_seed000.yaml) against the classical
// spherical–spherical model, which its contacts reduce to.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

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

// mjm run on a case file, its outputs in `out`, its log beside them (out_log).
mjm::test::CliResult RunCase(const fs::path& kase, const fs::path& out,
                             const std::string& flags = "") {
  return RunMjm("run " + kase.string() + " -o " + out.string() + flags, out.string() + "_log");
}

// mjm run on text written to root/name/case.yaml, its outputs in root/name_out.
mjm::test::CliResult RunText(const fs::path& root, const std::string& name,
                             const std::string& text) {
  return RunCase(Write(root / name, text), root / (name + "_out"));
}

// A table the run wrote into `out` (bodies.csv, contacts.csv, tissues.csv).
mjm::CsvTable Table(const fs::path& out, const std::string& file) {
  return mjm::ReadCsv((out / file).string(), file);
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

// Both radio-ulnar joints carry load at row k of contacts.csv: more than 5 N over more than 10
// elements each.
void ExpectBothJointsLoaded(const mjm::CsvTable& c, size_t k, const std::string& at) {
  for (const std::string joint : {"pruj", "druj"}) {
    EXPECT_GT(Column(c, joint + ".f")[k], 5.0) << joint << " at " << at;
    EXPECT_GT(Column(c, joint + ".elements")[k], 10) << joint << " at " << at;
  }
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
  const auto r = RunCase(kase, root / "out");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable b = Table(root / "out", "bodies.csv");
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
  const auto r = RunCase(in, root / "in/out");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable c = Table(root / "in/out", "contacts.csv");
  for (size_t k = 0; k < 3; ++k) {
    // on the base: the load, to the residual floor of mesh contact (an element appearing on
    // the coarser surface switches the pair from one surface's estimate to both sides' mean:
    // a jump of ~2 % at this patch size, which no pose removes; the step criterion ends there)
    EXPECT_NEAR(Column(c, "c.fz")[k], -(10 + 5.0 * k), 0.03 * (10 + 5.0 * k));
    EXPECT_GT(Column(c, "c.elements")[k], 10);
  }
  const fs::path out =
      Write(root / "out", text("{min: [20 mm, -10 mm, 30 mm], max: [30 mm, 10 mm, 50 mm]}"));
  const auto r2 = RunCase(out, root / "out/out");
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
  const auto r = RunCase(kase, root / "out");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable b = Table(root / "out", "bodies.csv");
  const mjm::CsvTable c = Table(root / "out", "contacts.csv");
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
    ExpectBothJointsLoaded(c, k, "phi* " + std::to_string(phi_star) + " deg");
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

namespace {

// helical_axes.csv by column (it holds nan where no axis is defined, which ReadCsv refuses as
// measured data)
std::map<std::string, std::vector<double>> ReadAxes(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> t;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    size_t i = 0;
    for (std::string c; std::getline(ls, c, ',') && i < names.size(); ++i)
      t[names[i]].push_back(std::strtod(c.c_str(), nullptr));
  }
  return t;
}

// helical_axes.csv end to end: a free body held by a stiff bushing to a handle that a prescribed
// motion turns about its own y axis, through a point off the origin: the body's finite helical
// axis is that line (direction, distance from its points 0, no slide), cumulative and per step,
// its sense kept through 180°.
TEST(StaticSweep, HelicalAxisOfABodyTurnedAboutAKnownLine) {
  const fs::path root = ScratchRoot("static_helical");
  const fs::path kase = Write(root / "in", R"(mjm: 1
settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}
static:
  steps: 4
  helical_axes:
    - name: turn
      body: block
      reference: {from: [20 mm, -10 mm, 5 mm], to: [20 mm, 90 mm, 5 mm]}
bodies:
  - {name: handle, type: prescribed, position: [20 mm, -10 mm, 5 mm],
     motion: {ry: {position: {type: ramp, start: 0 s, end: 1 s, from: 0 deg, to: 240 deg}}}}
  - {name: block, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3], position: [50 mm, 0, 0]}
tissues:
  - name: hold
    type: bushing
    body1: handle
    frame1: {position: [30 mm, 10 mm, -5 mm]}
    body2: block
    stiffness: ["1e5 N/m", "1e5 N/m", "1e5 N/m", "100 N*m/rad", "100 N*m/rad", "100 N*m/rad"]
)");
  const auto r = RunCase(kase, root / "out");
  ASSERT_EQ(r.code, 0) << r.err;
  auto h = ReadAxes(root / "out/helical_axes.csv");
  ASSERT_EQ(h["t"].size(), 5u);
  EXPECT_TRUE(std::isnan(h["turn.nx"][0]));  // no rotation yet: no axis
  for (size_t k = 1; k < 5; ++k) {
    EXPECT_NEAR(h["turn.angle"][k], 60 * k * kDeg, 1e-9);  // past 180° it goes on: 240° last
    EXPECT_NEAR(h["turn.step_angle"][k], 60 * kDeg, 1e-9);
    EXPECT_NEAR(h["turn.ny"][k], 1.0, 1e-9);
    for (const char* c : {"turn.slide", "turn.axis_angle", "turn.d_from", "turn.d_to",
                          "turn.step_axis_angle", "turn.step_d_from", "turn.step_d_to"})
      EXPECT_NEAR(h[c][k], 0.0, 1e-9) << c << " at " << k;
    EXPECT_NEAR(h["turn.px"][k], 0.020, 1e-9);  // the line's point nearest the origin
    EXPECT_NEAR(h["turn.py"][k], 0.0, 1e-9);
    EXPECT_NEAR(h["turn.pz"][k], 0.005, 1e-9);
  }
  // a body the case does not have: one line, exit 2, nothing written
  std::string text = Slurp(kase);
  text.replace(text.find("body: block"), 11, "body: blok");
  const auto rb = RunText(root, "bad", text);
  EXPECT_EQ(rb.code, 2);
  EXPECT_NE(rb.err.find("case.yaml:7:13: static.helical_axes[0]: no body 'blok'"),
            std::string::npos)
      << rb.err;
  EXPECT_FALSE(fs::exists(root / "bad_out/bodies.csv"));
  fs::remove_all(root);
}

// The anatomical forearm (cases/forearm/anatomical_seed000.yaml): the real radius and ulna,
// digitised and reconstructed when the case compiles, swept from the assembled (supinated) pose
// to 180 deg of pronation and back. Every equilibrium is found with both radio-ulnar joints
// carrying load; the radius turns about the classical axis (radial head centre H to ulnar fovea
// F, found on the meshes) within what the oval radial head's glide allows; an elastic model
// without friction comes back the way it went.
TEST(ForearmAnatomical, SweepsWithBothJointsLoadedAboutTheClassicalAxis) {
  const fs::path root = ScratchRoot("forearm_anatomical");
  const std::string kase = std::string(MJM_SOURCE_DIR) + "/cases/forearm/anatomical_seed000.yaml";
  const auto r = RunCase(kase, root / "out");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable b = Table(root / "out", "bodies.csv");
  const mjm::CsvTable c = Table(root / "out", "contacts.csv");
  auto h = ReadAxes(root / "out/helical_axes.csv");
  const size_t n = Column(b, "t").size();
  ASSERT_EQ(n, 37u);  // every step converged (a step without equilibrium ends the run)
  double axis = 0, at_H = 0, sway = 0;
  for (size_t k = 0; k < n; ++k) {
    ExpectBothJointsLoaded(c, k, "step " + std::to_string(k));
    if (k > 0) {
      axis = std::max(axis, h["radius.step_axis_angle"][k] / kDeg);
      at_H = std::max(at_H, h["radius.step_d_from"][k]);
    }
    // the ulna's sway about z from its first (supinated) equilibrium, as seed 000 counts it
    const Eigen::Matrix3d R_U = Orientation(b, "ulna", k).toRotationMatrix();
    const Eigen::Matrix3d R_U0 = Orientation(b, "ulna", 0).toRotationMatrix();
    sway = std::max(
        sway,
        std::abs(std::atan2(R_U(1, 0), R_U(0, 0)) - std::atan2(R_U0(1, 0), R_U0(0, 0))) / kDeg);
    // back the way it went: the equilibrium at the same handle angle. Within the solver's stop
    // (Newton steps below 1 um and 0.05 deg, over the faceted contacts' force floor): 0.1 mm,
    // 0.2 deg (0.04 mm, 0.12 deg seen)
    const size_t j = n - 1 - k;
    for (const char* q : {"radius.x", "radius.y", "radius.z", "ulna.x", "ulna.y", "ulna.z"})
      EXPECT_NEAR(Column(b, q)[k], Column(b, q)[j], 1e-4) << q << " at step " << k;
    EXPECT_LT(Orientation(b, "radius", k).angularDistance(Orientation(b, "radius", j)) / kDeg, 0.2);
  }
  // the classical axis: 1.05 deg and 1.25 mm at the head seen (the oval head glides 0.65 mm)
  EXPECT_LT(axis, 1.5);
  EXPECT_LT(at_H, 2e-3);
  EXPECT_LT(sway, 4.0);  // 2.38 deg seen (README): less than seed 000's 7.6 deg (Table 1)
  std::printf("[measured] radius' step axis off the classical axis <= %.3g deg, <= %.3g mm at H\n",
              axis, at_H * 1e3);
  std::printf("[measured] ulna sway, largest = %.4g deg\n", sway);
  fs::remove_all(root);
}

// A static run's pressure maps (--vtk): the shared radius and ulna as they lie in BodyParts3D,
// 0.9-1.6 mm apart at the radio-ulnar joints, each carrying a 1 mm cartilage layer outside the
// bone (`surfaces: bone`): the layers meet, the ulna held by a stiff bushing takes their load, and
// every file of the series carries the bones' attribution (CC BY-SA) and their pressure.
TEST(StaticSweep, PressureMapsOfBoneSurfacesCarryTheirAttribution) {
  const fs::path root = ScratchRoot("static_vtk");
  const fs::path kase = Write(root / "in", R"(mjm: 1
settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}
static: {steps: 1, force_tol: 0.01 N, torque_tol: 1e-3 N*m}
bodies:
  - {name: radius, type: fixed,
     geometry: {mesh: shared:bones/bodyparts3d_forearm_right/FMA23464.stl, unit: mm}}
  - {name: ulna, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3],
     geometry: {mesh: shared:bones/bodyparts3d_forearm_right/FMA23467.stl, unit: mm}}
tissues:
  - {name: hold, type: bushing, body1: radius, body2: ulna, frame1: {position: [0, 0, 0]},
     stiffness: ["1e7 N/m", "1e7 N/m", "1e7 N/m", "1e4 N*m/rad", "1e4 N*m/rad", "1e4 N*m/rad"]}
contacts:
  - {name: radioulnar, body1: ulna, body2: radius, law: elastic_foundation,
     youngs_modulus: 5 MPa, surfaces: bone, thickness1: 1 mm, thickness2: 1 mm}
)");
  const auto r = RunCase(kase, root / "out", " --vtk");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable c = Table(root / "out", "contacts.csv");
  EXPECT_GT(Column(c, "radioulnar.f")[1], 0.1);
  EXPECT_GE(Column(c, "radioulnar.elements")[1], 1);  // the closest of the coarse bones' vertices
  for (const char* f : {"radius_000000.vtp", "ulna_000001.vtp"}) {
    const std::string vtp = Slurp(root / "out/vtk" / f);
    EXPECT_NE(vtp.find("<!-- geometry: BodyParts3D, Copyright"), std::string::npos) << f;
    EXPECT_NE(vtp.find("Name=\"pressure\""), std::string::npos) << f;
  }
  EXPECT_NE(Slurp(root / "out/vtk/series.pvd").find("ulna_000001.vtp"), std::string::npos);
  fs::remove_all(root);
}

}  // namespace

namespace {

// A run that starts from the static equilibrium (initial_equilibrium:) stays there: a block hung
// from a bushing under gravity, integrated for 0.5 s, moves less than 1e-9 m (the solver's
// tolerance over the spring) where the same case started as given swings through twice the
// static deflection m g / k = 9.81 mm. summary.json reports the equilibrium's residual.
TEST(StaticStart, ARunFromTheEquilibriumStaysAtRest) {
  const fs::path root = ScratchRoot("static_start");
  const std::string text = R"(mjm: 1
settings: {t_end: 0.5 s, integrator: rk4, dt: 0.1 ms}
output: {dt: 5 ms}
gravity: [0, 0, -9.81]
initial_equilibrium: {force_tol: 1e-7 N}
bodies:
  - {name: ceiling, type: fixed}
  - {name: block, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3], position: [0, 0, -0.1]}
tissues:
  - {name: hold, type: bushing, body1: ceiling, body2: block, frame1: {position: [0, 0, -0.1]},
     stiffness: [1e6, 1e6, 1000, 1e3, 1e3, 1e3]}
)";
  auto z_range = [&](const std::string& name, const std::string& yaml) {
    const fs::path kase = Write(root / name, yaml);
    const auto r = RunCase(kase, root / name / "out");
    EXPECT_EQ(r.code, 0) << r.err;
    const mjm::CsvTable b = Table(root / name / "out", "bodies.csv");
    const std::vector<double>& z = Column(b, "block.z");
    return std::pair{*std::min_element(z.begin(), z.end()), *std::max_element(z.begin(), z.end())};
  };
  const auto [lo, hi] = z_range("eq", text);
  EXPECT_NEAR(lo, -0.1 - 9.81 / 1000, 1e-9);
  EXPECT_LT(hi - lo, 1e-9);
  const nlohmann::json s = nlohmann::json::parse(Slurp(root / "eq/out/summary.json"));
  EXPECT_LT(s.at("initial_equilibrium").at("residual_force").get<double>(), 1e-7);
  EXPECT_NEAR(s.at("initial_equilibrium").at("moved").get<double>(), 9.81e-3, 1e-9);
  std::string given = text;
  given.erase(given.find("initial_equilibrium"),
              std::string("initial_equilibrium: {force_tol: 1e-7 N}\n").size());
  const auto [lo2, hi2] = z_range("given", given);
  EXPECT_NEAR(hi2 - lo2, 2 * 9.81e-3, 0.2e-3);  // undamped: from -0.1 down to -0.1 - 2 m g / k
  fs::remove_all(root);
}

// A start at a kink: a block held sideways and in rotation by a bushing that is free along z, and
// hung from a tension-only cord (1000 N/m, 0.1 m long) exactly at its
// slack length at the pose given. The forward-difference Jacobian there takes the slack side's
// slope along z (the step up shortens the cord): zero, so no Newton or Levenberg-Marquardt step
// lowers the residual; the central one takes half the taut side's and the equilibrium follows,
// m g / k = 9.81 mm below (the solve fails without the retry: measured).
TEST(StaticStart, AnEquilibriumFromACordExactlyAtItsSlackLengthIsFound) {
  const fs::path root = ScratchRoot("static_kink");
  const fs::path kase = Write(root / "case", R"(mjm: 1
settings: {t_end: 1 ms, integrator: rk4, dt: 0.1 ms}
gravity: [0, 0, -9.81]
initial_equilibrium: {force_tol: 1e-7 N}
bodies:
  - {name: ceiling, type: fixed}
  - {name: block, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3], position: [0, 0, -0.1]}
tissues:
  - {name: guide, type: bushing, body1: ceiling, body2: block, frame1: {position: [0, 0, -0.1]},
     stiffness: [1e6, 1e6, 0, 1e3, 1e3, 1e3]}
  - {name: cord, type: ligament, path: [{body: ceiling, point: [0, 0, 0]}, {body: block, point: [0, 0, 0]}],
     law: {type: linear, stiffness: 1000 N/m}, slack_length: 0.1 m}
)");
  const auto r = RunCase(kase, root / "out");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(Slurp(root / "out/summary.json"));
  EXPECT_LT(s.at("initial_equilibrium").at("residual_force").get<double>(), 1e-7);
  EXPECT_NEAR(s.at("initial_equilibrium").at("moved").get<double>(), 9.81e-3, 1e-9);
  fs::remove_all(root);
}

// A posture held by tone: a block of 1.5 kg hung from a muscle (F_max 200 N, l_opt 0.1 m, rigid
// tendon of no slack, no parallel element) excited at a constant 0.1 under gravity. At rest
// F_max a f_L(l̃) = m g, f_L = exp(−(l̃ − 1)²/0.45): on the ascending limb (the stable one)
// l̃ = 1 − √(−0.45 ln(m g / (F_max a))) = 0.628…, the block at z = −0.1 l̃. Started from
// l̃ = 0.55 (shorter), the run begins at that equilibrium with its stretch reflex (k_l 2, k_v
// 50 ms) silent: the reflex's unstretched length is the equilibrium's, not the pose given's
// (from which the muscle is 7.8 mm stretched, 0.16 of excitation), and the block stays there.
TEST(StaticStart, ATonicMuscleHoldsTheWeightAndItsReflexStartsSilent) {
  const fs::path root = ScratchRoot("static_tone");
  const fs::path kase = Write(root / "tone", R"(mjm: 1
settings: {t_end: 0.3 s, integrator: dopri5, dt: 0.1 ms, rtol: 1e-9, atol: 1e-12}
output: {dt: 5 ms}
gravity: [0, 0, -9.81]
initial_equilibrium: {force_tol: 1e-9 N}
bodies:
  - {name: ceiling, type: fixed}
  - {name: block, mass: 1.5 kg, inertia: [1e-3, 1e-3, 1e-3], position: [0, 0, -0.055]}
tissues:
  - {name: guide, type: bushing, body1: ceiling, body2: block, frame1: {position: [0, 0, -0.055]},
     stiffness: [1e4, 1e4, 0, 10, 10, 10]}
  - {name: m, type: muscle, body1: ceiling, point1: [0, 0, 0], body2: block, point2: [0, 0, 0],
     max_force: 200 N, optimal_length: 0.1 m, initial_activation: 0.1, excitation: 0.1,
     reflex: {length_gain: 2, velocity_gain: 50 ms, delay: 20 ms}}
)");
  const auto r = RunCase(kase, root / "out");
  ASSERT_EQ(r.code, 0) << r.err;
  const double l_eq = 1 - std::sqrt(-0.45 * std::log(1.5 * 9.81 / (200 * 0.1)));
  const mjm::CsvTable b = Table(root / "out", "bodies.csv");
  for (double z : Column(b, "block.z")) EXPECT_NEAR(z, -0.1 * l_eq, 1e-9);
  const mjm::CsvTable t = Table(root / "out", "tissues.csv");
  for (double v : Column(t, "m.reflex")) EXPECT_LT(std::abs(v), 1e-9);
  for (double v : Column(t, "m.force")) EXPECT_NEAR(v, 1.5 * 9.81, 1e-6);
  const nlohmann::json s = nlohmann::json::parse(Slurp(root / "out/summary.json"));
  EXPECT_NEAR(s.at("initial_equilibrium").at("moved").get<double>(), 0.1 * l_eq - 0.055, 1e-9);
  fs::remove_all(root);
}

// A tone solved for (initial_equilibrium.tone): a 1 kg block hung from two muscles at ±45°
// (F_max 100 N on the left, 200 N on the right, at their optimal lengths, so F = F_max a), its
// rotation held by a torsional guide. Horizontal balance makes both forces equal and vertical
// 2 F cos 45° = m g: F = m g/√2 = 6.937 N, a_left = F/100, a_right = F/200 — the one solution,
// whatever the least-activation tie-breaker. The run starts there and stays.
TEST(StaticStart, ASolvedToneHoldsTheBlockWithTheHandComputedActivations) {
  const fs::path root = ScratchRoot("static_tone_solved");
  const std::string text = R"(mjm: 1
settings: {t_end: 0.2 s, integrator: dopri5, dt: 0.1 ms, rtol: 1e-9, atol: 1e-12}
output: {dt: 5 ms}
gravity: [0, 0, -9.81]
initial_equilibrium: {force_tol: 1e-9 N, tone: {muscles: all}}
bodies:
  - {name: ceiling, type: fixed}
  - {name: block, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3], position: [0, 0, -0.1]}
tissues:
  - {name: guide, type: bushing, body1: ceiling, body2: block, frame1: {position: [0, 0, -0.1]},
     stiffness: [0, 0, 0, 10, 10, 10]}
  - {name: left, type: muscle, body1: ceiling, point1: [-0.1, 0, 0], body2: block,
     point2: [0, 0, 0], max_force: 100 N, optimal_length: initial, min_activation: 0}
  - {name: right, type: muscle, body1: ceiling, point1: [0.1, 0, 0], body2: block,
     point2: [0, 0, 0], max_force: 200 N, optimal_length: initial, min_activation: 0}
)";
  const fs::path kase = Write(root / "v", text);
  const auto r = RunCase(kase, root / "out");
  ASSERT_EQ(r.code, 0) << r.err;
  const double F = 9.81 / std::sqrt(2.0);
  const nlohmann::json s = nlohmann::json::parse(Slurp(root / "out/summary.json"));
  const auto& tone = s.at("initial_equilibrium").at("tone");
  EXPECT_NEAR(tone.at("activations").at("left").get<double>(), F / 100, 1e-9);
  EXPECT_NEAR(tone.at("activations").at("right").get<double>(), F / 200, 1e-9);
  EXPECT_NEAR(tone.at("force_without_tone").get<double>(), 9.81, 1e-9);
  EXPECT_LT(tone.at("force_with_tone").get<double>(), 1e-6);
  const mjm::CsvTable b = Table(root / "out", "bodies.csv");
  for (double z : Column(b, "block.z")) EXPECT_NEAR(z, -0.1, 1e-9);
  const mjm::CsvTable t = Table(root / "out", "tissues.csv");
  for (double f : Column(t, "left.force")) EXPECT_NEAR(f, F, 1e-6);
  // a muscle the case lacks, one line
  std::string bad = text;
  bad.replace(bad.find("muscles: all"), 12, "muscles: [left, rigth]");
  const auto rb = RunText(root, "bad", bad);
  EXPECT_EQ(rb.code, 2);
  EXPECT_NE(rb.err.find(":5:48: initial_equilibrium.tone: no muscle 'rigth' in tissues"),
            std::string::npos)
      << rb.err;
  // no equilibrium: one muscle pulling sideways cannot carry the weight, and the line says what
  // the tone left of the residual it started from (all of it: the weight)
  const std::string sideways = R"(mjm: 1
settings: {t_end: 0.2 s, integrator: dopri5, dt: 0.1 ms}
gravity: [0, 0, -9.81]
initial_equilibrium: {tone: {muscles: all}}
bodies:
  - {name: wall, type: fixed}
  - {name: block, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3]}
tissues:
  - {name: guide, type: bushing, body1: wall, body2: block, stiffness: [0, 0, 0, 10, 10, 10]}
  - {name: m, type: muscle, body1: wall, point1: [-0.1, 0, 0], body2: block, point2: [0, 0, 0],
     max_force: 100 N, optimal_length: initial, min_activation: 0}
)";
  const auto rs = RunText(root, "sideways", sideways);
  EXPECT_EQ(rs.code, 2);
  EXPECT_NE(rs.err.find(":4:22: initial_equilibrium: no static equilibrium at t = 0"),
            std::string::npos)
      << rs.err;
  EXPECT_NE(rs.err.find("; the tone left 9.81 N of 9.81 N\n"), std::string::npos) << rs.err;
  fs::remove_all(root);
}

// The tone solved with the pose (initial_equilibrium.tone.pose: solved), for a weight the
// tissues must first deform to carry: a 2 kg column on a bushing at its base (axial 10 N/mm,
// flexion 5 N·m/rad, the rest stiff), its centre of mass 20 mm in front of and 100 mm above
// the pivot, between a posterior and an anterior muscle (F_max 100 N, at their optimal length
// 0.1 m as given, 30 mm behind and in front). At the pose given the bushing carries nothing, the
// residual is the weight, and the muscles can only add to it: `pose: given` solves no tone and
// the column leans until the bushing balances the weight's moment, k θ = W (x_c cos θ + z_c sin θ)
// (θ = 0.129 rad by hand). With `pose: solved` (the equilibrium nearest the pose given, the
// states free) the posterior muscle holds the pose:
// F · 30 mm = W x_c, the column compressed by (W + F)/k_z, so that a = F / (F_max f_L(l̃)),
// l̃ = 1 − (W + F)/(k_z · 0.1 m), f_L = exp(−(l̃ − 1)²/0.45); the anterior muscle stays off.
TEST(StaticStart, AToneSolvedWithThePoseHoldsAColumnThatMustCompressFirst) {
  const fs::path root = ScratchRoot("static_tone_pose");
  const std::string text = R"(mjm: 1
settings: {t_end: 0.05 s, integrator: dopri5, dt: 0.1 ms, rtol: 1e-9, atol: 1e-12}
output: {dt: 5 ms}
gravity: [0, 0, -9.81]
initial_equilibrium: {force_tol: 1e-9 N, torque_tol: 1e-10 N*m, tone: {muscles: all, pose: solved}}
bodies:
  - {name: base, type: fixed}
  - {name: column, mass: 2 kg, inertia: [1e-3, 1e-3, 1e-3], position: [0.02, 0, 0.1]}
tissues:
  - {name: pivot, type: bushing, body1: base, body2: column, frame1: {position: [0, 0, 0]},
     stiffness: [1e6, 1e6, 1e4, 1e3, 5, 1e3]}
  - {name: posterior, type: muscle, body1: base, point1: [-0.03, 0, 0], body2: column,
     point2: [-0.05, 0, 0], max_force: 100 N, optimal_length: initial, min_activation: 0}
  - {name: anterior, type: muscle, body1: base, point1: [0.03, 0, 0], body2: column,
     point2: [0.01, 0, 0], max_force: 100 N, optimal_length: initial, min_activation: 0}
)";
  const double W = 2 * 9.81, x_c = 0.02, z_c = 0.1, k_z = 1e4, k_theta = 5;
  auto run = [&](const std::string& name, const std::string& yaml) {
    const fs::path kase = Write(root / name, yaml);
    const auto r = RunCase(kase, root / name / "out");
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(Slurp(root / name / "out/summary.json"));
  };
  // solved with the pose: the hand computation by fixed point (f_L moves a by 1e-4)
  double F = W * x_c / 0.03, a = 0;
  for (int i = 0; i < 20; ++i) {
    const double l = 1 - (W + F) / (k_z * 0.1);
    a = F / (100 * std::exp(-(l - 1) * (l - 1) / 0.45));
  }
  const nlohmann::json s = run("solved", text);
  const auto& e = s.at("initial_equilibrium");
  EXPECT_EQ(e.at("tone").at("pose").get<std::string>(), "solved");
  // the pose held: the least weighted move among the equilibria turns the column by a few
  // 1e-5 rad (measured 3.1e-5), against 0.129 rad without the tone (below)
  const double turned = e.at("turned").get<double>();
  EXPECT_LT(turned, 1e-4);
  // the posterior muscle's activation is the hand value up to what that turn changes: the
  // bushing's k θ, the weight's and the muscle's lever arms (each ∝ θ), relative to W x_c
  const double share = (k_theta + W * z_c + F * 0.05) * turned / (W * x_c);
  EXPECT_NEAR(e.at("tone").at("activations").at("posterior").get<double>(), a, a * share + 1e-9);
  EXPECT_LT(e.at("tone").at("activations").at("anterior").get<double>(), 1e-9);
  EXPECT_NEAR(e.at("moved").get<double>(), (W + F) / k_z, (W + F) / k_z * (share + 1e-3));
  EXPECT_LT(e.at("residual_force").get<double>(), 1e-9);
  EXPECT_NEAR(e.at("tone").at("force_without_tone").get<double>(), W, 1e-9);
  EXPECT_LT(e.at("tone").at("force_with_tone").get<double>(), 1e-9);
  // the run starts there and stays (the tone constant, nothing else acting)
  const mjm::CsvTable b = Table(root / "solved/out", "bodies.csv");
  const std::vector<double>& z = Column(b, "column.z");
  for (double v : z) EXPECT_NEAR(v, z.front(), 1e-9);
  // at the pose given: no tone, and the column leans to the bushing's balance
  std::string given = text;
  given.replace(given.find("pose: solved"), 12, "pose: given");
  const nlohmann::json sg = run("given", given);
  double theta = 0.1;  // k θ = W (x_c cos θ + z_c sin θ), by Newton
  for (int i = 0; i < 50; ++i)
    theta -= (k_theta * theta - W * (x_c * std::cos(theta) + z_c * std::sin(theta))) /
             (k_theta - W * (-x_c * std::sin(theta) + z_c * std::cos(theta)));
  const auto& eg = sg.at("initial_equilibrium");
  EXPECT_EQ(eg.at("tone").at("pose").get<std::string>(), "given");
  EXPECT_LT(eg.at("tone").at("activations").at("posterior").get<double>(), 1e-9);
  // measured 1e-12 from the hand value: the solver's torque tolerance over k_θ (2e-11 rad) and
  // the stiff axes' compliance (W / 1e6 N/m of slip at the pivot) bound it
  EXPECT_NEAR(eg.at("turned").get<double>(), theta, 1e-8);
  // a bad value, one line
  std::string bad = text;
  bad.replace(bad.find("pose: solved"), 12, "pose: held  ");
  const auto rb = RunText(root, "bad", bad);
  EXPECT_EQ(rb.code, 2);
  EXPECT_NE(rb.err.find("initial_equilibrium.tone: 'pose' is given"), std::string::npos) << rb.err;
  fs::remove_all(root);
}

}  // namespace
