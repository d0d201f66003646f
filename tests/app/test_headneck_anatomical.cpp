// The anatomical neck (issue 23, parts 1 and 2; cases/headneck/anatomical_nbdl_15g.yaml, made by
// scripts/make_headneck_anatomical_case.py from the BodyParts3D bones): its mass properties are
// the meshes' as the compiler places them, its neutral pose leaves every facet open, and in the
// rear impact the facets take the extension (docs/validation-headneck.md, "Anatomical neck").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app_test_util.hpp"
#include "geometry/mass_properties.hpp"
#include "geometry/mesh_io.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/data_path.hpp"
#include "mjm/studies/calibrate.hpp"
#include "recorded_run.hpp"

namespace fs = std::filesystem;

namespace {

using mjm::test::RunMjm;
using mjm::test::Slurp;

const fs::path kHeadNeck = fs::path(MJM_SOURCE_DIR) / "cases/headneck";
const char* kLevels[] = {"C0C1", "C1C2", "C2C3", "C3C4", "C4C5", "C5C6", "C6C7", "C7T1"};

double Column(const mjm::CsvTable& t, const std::string& name, size_t row) {
  const std::vector<double>* c = t.Find(name);
  EXPECT_NE(c, nullptr) << name;
  return c ? c->at(row) : 0.0;
}

// A measured number, printed and recorded in the test's XML (docs/validation-headneck.md).
void Measured(const std::string& what, double value) {
  std::printf("[measured] %s = %.4g\n", what.c_str(), value);
  ::testing::Test::RecordProperty(what, std::to_string(value));
}

// C5 on C6 held, cut out of the anatomical neck as mjm calibrate cuts it (the disc bushing, the
// C5-C6 ligaments and both facets), its disc curves named by absolute path.
YAML::Node C5OnC6Segment() {
  const YAML::Node root = YAML::LoadFile((kHeadNeck / "anatomical_nbdl_15g.yaml").string());
  mjm::studies::calibrate::Segment seg;
  seg.fixed = "C6";
  seg.loaded = "C5";
  YAML::Node c = mjm::studies::calibrate::SegmentCase(root, seg, "test");
  for (YAML::Node t : c["tissues"])
    for (const char* axis : {"rx", "ry", "rz"})  // the calibrated tables, from the case's folder
      if (t["axes"] && t["axes"][axis]["file"])
        t["axes"][axis]["file"] = (kHeadNeck / t["axes"][axis]["file"].as<std::string>()).string();
  return c;
}

}  // namespace

// Each vertebra's centre of mass and inertia are its bone as a uniform solid (the mesh the case
// places in the body frame, integrated here by geometry/mass_properties, not by the script that
// wrote the numbers) scaled to the OpenSim neck model's segment mass; the head's are Beier et
// al.'s mean radii of gyration (68.9, 71.8, 58.5 mm) at its 4.2 kg.
// The case compiled without its initial equilibrium (the tone's solve, irrelevant here: 60 s
// under the sanitizers).
TEST(HeadNeckAnatomical, MassPropertiesAreTheBonesScaledToTheCitedMasses) {
  YAML::Node root = YAML::LoadFile((kHeadNeck / "anatomical_nbdl_15g.yaml").string());
  root.remove("initial_equilibrium");
  const mjm::Model m = mjm::Compile(
      mjm::ParseCaseString(YAML::Dump(root), "anatomical_nbdl_15g.yaml", kHeadNeck.string()));
  const std::map<std::string, double> opensim = {{"C1", 0.418}, {"C2", 0.526}, {"C3", 0.376},
                                                 {"C4", 0.379}, {"C5", 0.384}, {"C6", 0.454},
                                                 {"C7", 0.523}};
  for (const auto& [name, mass] : opensim) {
    const mjm::Body& b = m.bodies[m.FindBody(name)];
    ASSERT_TRUE(b.mesh) << name;
    EXPECT_DOUBLE_EQ(b.mass, mass) << name;
    const mjm::geometry::MassProperties p = mjm::geometry::ComputeMassProperties(*b.mesh, 1.0);
    // 1 um: the case's numbers are rounded to 0.1 um
    EXPECT_LT((b.p_BoBcm_B - p.com).norm(), 1e-6) << name;
    const mjm::Mat3 I = p.inertia * (mass / p.mass);
    EXPECT_LT((b.I_Bcm_B - I).norm(), 1e-4 * I.norm()) << name;  // the case's 5 digits
  }
  const mjm::Body& head = m.bodies[m.FindBody("head")];
  EXPECT_DOUBLE_EQ(head.mass, 4.2);
  const double k[3] = {68.9e-3, 71.8e-3, 58.5e-3};
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(head.I_Bcm_B(i, i), 4.2 * k[i] * k[i], 5e-5 * 4.2 * k[i] * k[i]) << i;  // 5 digits
  // The head frame's origin, its centre of gravity, at the midpoint of the nasion-inion line
  // (Vital & Senegas 1986) on the bones as the case places them: the inion the occipital's most
  // posterior vertex within 2.5 mm of its mid-plane, the nasion the midpoint of the two nasal
  // bones' highest vertices, read here and placed as the occipital is. (Until session 33 the
  // script moved the head apart from C1 and then added the move again: 2 mm off.)
  ASSERT_TRUE(head.mesh);
  const std::vector<mjm::Vec3>& occ = head.mesh->vertices;  // [m] body frame
  double y_lo = 1e9, y_hi = -1e9;
  for (const mjm::Vec3& v : occ) y_lo = std::min(y_lo, v.y()), y_hi = std::max(y_hi, v.y());
  mjm::Vec3 inion(1e9, 0, 0);
  for (const mjm::Vec3& v : occ)
    if (std::abs(v.y() - (y_lo + y_hi) / 2) < 2.5e-3 && v.x() < inion.x()) inion = v;
  const YAML::Node g = root["bodies"][8]["geometry"];
  ASSERT_EQ(root["bodies"][8]["name"].as<std::string>(), "head");
  const std::vector<double> q = g["orientation"]["quaternion"].as<std::vector<double>>();
  const mjm::Mat3 R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  mjm::Vec3 t;
  for (int i = 0; i < 3; ++i) t[i] = 1e-3 * std::stod(g["position"][i].as<std::string>());  // mm
  const mjm::TriMesh raw = mjm::geometry::ReadMesh(
      (fs::path(mjm::SharedData().path) / "bones/bodyparts3d_neck/skull/FMA52735.stl").string(),
      1e-3);
  EXPECT_LT((R * raw.vertices[0] + t - occ[0]).norm(), 1e-9);  // the occipital placed so
  mjm::Vec3 nasion = mjm::Vec3::Zero();
  for (const char* bone : {"FMA53647", "FMA53648"}) {  // the right and left nasal bones
    const mjm::TriMesh nasal =
        mjm::geometry::ReadMesh((fs::path(mjm::SharedData().path) / "bones/bodyparts3d_neck/skull" /
                                 (std::string(bone) + ".stl"))
                                    .string(),
                                1e-3);
    mjm::Vec3 top = nasal.vertices[0];
    for (const mjm::Vec3& v : nasal.vertices)
      if (v.z() > top.z()) top = v;
    nasion += 0.5 * (R * top + t);
  }
  // 0.1 um: the case's positions are rounded to 0.1 um
  EXPECT_LT((0.5 * (nasion + inion)).norm(), 1e-6) << (0.5 * (nasion + inion)).transpose();
  // the facet contacts: two per level (C1-C2 also the dens against the atlas' anterior arch)
  int contacts = 0;
  for (const mjm::Model::ElementRun& run : m.element_runs)
    if (run.contact) contacts += run.end - run.begin;
  EXPECT_EQ(contacts, 17);
}

// Rear impact at 1.8 m/s (Stemper et al. 2004) on the anatomical neck: nothing touches at the
// neutral pose (the bones were moved apart where the data set's assembly is closer than the two
// cartilage layers), and at the head's peak extension (125 ms) the facets of C4-C5 to C7-T1 all
// carry load, with an extension moment about their joint centre, and the head-T1 angle is inside
// the PMHS corridor (measured: 100 %, 44.2 deg at 126 ms against the 37.6 deg mid-line).
TEST(HeadNeckAnatomical, FacetsOpenAtTheNeutralPoseCarryTheRearImpactsExtension) {
  const fs::path scratch = mjm::test::ScratchRoot("headneck_anatomical");
  const fs::path out = scratch / "stemper";
  auto r = RunMjm("run " + (kHeadNeck / "pmhs_anatomical_stemper2004_rear_1p8ms.yaml").string() +
                      " -o " + out.string(),
                  scratch / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const mjm::CsvTable c = mjm::ReadCsv((out / "contacts.csv").string(), "contacts.csv");
  const std::vector<double>& t = *c.Find("t");
  size_t peak = 0;
  while (peak + 1 < t.size() && t[peak] < 0.125 - 1e-9) ++peak;
  for (const char* level : kLevels)
    for (const char* side : {"left", "right"})
      EXPECT_EQ(Column(c, std::string(level) + "_" + side + ".f", 0), 0.0) << level << side;
  for (const char* level : {"C4C5", "C5C6", "C6C7", "C7T1"}) {
    double f = 0, my = 0;
    for (const char* side : {"left", "right"}) {
      f += Column(c, std::string(level) + "_" + side + ".f", peak);
      my += Column(c, std::string(level) + "_" + side + ".my", peak);
    }
    EXPECT_GT(f, 20.0) << level;   // [N]
    EXPECT_LT(my, -0.2) << level;  // [N m] extension (rotations about y positive in flexion)
  }
  r = RunMjm("compare " + out.string() + " --reference " +
                 (kHeadNeck / "reference/pmhs_stemper2004_rear_1p8ms.yaml").string(),
             scratch / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "compare" / "compare.json"));
  EXPECT_GE(j["channels"]["head_t1_angle"]["in_corridor"].get<double>(), 0.95);
}

// The digitised twin (issue 23 item 1): every bone of anatomical_digitised_nbdl_15g.yaml goes
// through the surface pipeline as the case compiles (seed 002's digitiser simulated on the
// source surface, reconstructed by CGAL at the source meshes' mean edge), each vertebra's centre
// of mass and inertia are its reconstruction's at the cited mass (geometry.mass, tested on a box
// in CaseParser.BodyMassPropertiesFromItsMeshAtAGivenMass), and nothing else differs from
// anatomical_nbdl_15g.yaml. Against the second method, the same rear impact on
// the source bones: nothing touches at the neutral pose, every channel inside its corridor as
// there, and the peaks the same within 1.5 deg (head-T1), 1 deg (segments), 3 mm (retraction).
// Measured with fresh stores: 0.28-0.46 deg, at most 0.41 deg, 0.9-1.2 mm (docs/
// validation-headneck.md); the bounds are 2.5-3 x that because a fresh store reconstructs anew and
// two processes reconstruct the same cloud differently (CGAL follows the heap's layout: 0.16 deg
// on the head-T1 peak between two such reconstructions, measured).
TEST(HeadNeckAnatomical, DigitisedBonesGiveTheRearImpactOfTheSourceBones) {
  // one parameter set: the twin is the case with the digitiser's two keys on each bone and the
  // vertebrae's mass properties from their geometry, where the case gives the source meshes'
  const auto strip = [](const std::string& text, int* dropped) {
    std::istringstream in(text);
    std::string line, out;
    const auto starts = [&line](const char* s) { return line.rfind(s, 0) == 0; };
    while (std::getline(in, line)) {
      if (starts("#") || starts("name: ")) continue;
      const bool vertebra_mass = (starts("    mass: ") || starts("    inertia: ")) &&
                                 line.find("OpenSim neck model") != std::string::npos;
      const bool vertebra_mp =
          vertebra_mass ||
          (starts("    inertia: ") && line.find("uniform solid") != std::string::npos) ||
          starts("    com: ");
      if (starts("      digitise: ") || starts("      edge: ") || starts("      mass: ") ||
          vertebra_mp) {
        ++*dropped;
        continue;
      }
      out += line + "\n";
    }
    return out;
  };
  int source = 0, twin = 0;
  EXPECT_EQ(strip(Slurp(kHeadNeck / "anatomical_digitised_nbdl_15g.yaml"), &twin),
            strip(Slurp(kHeadNeck / "anatomical_nbdl_15g.yaml"), &source));
  EXPECT_EQ(source, 21);  // seven vertebrae's mass, com and inertia
  EXPECT_EQ(twin, 25);    // nine bones' digitise and edge, seven vertebrae's geometry.mass

  const fs::path scratch = mjm::test::ScratchRoot("headneck_digitised");
  std::map<std::string, nlohmann::json> channels;
  for (const char* twin : {"pmhs_anatomical_stemper2004_rear_1p8ms",
                           "pmhs_anatomical_digitised_stemper2004_rear_1p8ms"}) {
    const fs::path out = scratch / twin;
    auto r = RunMjm(
        "run " + (kHeadNeck / (std::string(twin) + ".yaml")).string() + " -o " + out.string(),
        scratch / "log");
    ASSERT_EQ(r.code, 0) << r.err;
    const mjm::CsvTable c = mjm::ReadCsv((out / "contacts.csv").string(), "contacts.csv");
    for (const char* level : kLevels)
      for (const char* side : {"left", "right"})
        EXPECT_EQ(Column(c, std::string(level) + "_" + side + ".f", 0), 0.0)
            << twin << " " << level << side;
    r = RunMjm("compare " + out.string() + " --reference " +
                   (kHeadNeck / "reference/pmhs_stemper2004_rear_1p8ms.yaml").string(),
               scratch / "log");
    ASSERT_EQ(r.code, 0) << r.err;
    channels[twin] = nlohmann::json::parse(Slurp(out / "compare" / "compare.json"))["channels"];
  }
  const nlohmann::json& src = channels["pmhs_anatomical_stemper2004_rear_1p8ms"];
  const nlohmann::json& dig = channels["pmhs_anatomical_digitised_stemper2004_rear_1p8ms"];
  ASSERT_EQ(dig.size(), 7u);
  for (const auto& [name, c] : dig.items()) {
    EXPECT_GE(c["in_corridor"].get<double>(), 0.95) << name;
    const double bound = name == "head_t1_angle" ? 1.5 : name == "head_t1_retraction" ? 3e-3 : 1.0;
    const double d = c["peak_sim"].get<double>() - src[name]["peak_sim"].get<double>();
    EXPECT_LT(std::abs(d), bound) << name;
    Measured(name + " peak, digitised - source", d);
  }
}

// One motion segment cut out of the anatomical neck as mjm calibrate cuts it (C5 on C6 held,
// the disc bushing, the C5-C6 ligaments and both facets), loaded by a pure moment of 2 N m
// about the lateral axis in quasi-static steps: the facets engage in extension and stay open in
// flexion, and in extension they carry part of the moment (the rest the disc and ligaments).
TEST(HeadNeckAnatomical, OneSegmentsFacetsEngageInExtensionNotInFlexion) {
  const fs::path scratch = mjm::test::ScratchRoot("headneck_segment");
  for (const double moment : {2.0, -2.0}) {  // [N m] flexion, extension
    YAML::Node c = C5OnC6Segment();
    YAML::Node load;
    load["name"] = "moment";
    load["type"] = "torque";
    load["body"] = "C5";
    load["direction"] = YAML::Load("[0, 1, 0]");
    load["magnitude"] = YAML::Load(
        "{type: ramp, start: 0 s, end: 1 s, from: 0 N*m, to: " + std::to_string(moment) + " N*m}");
    c["loads"].push_back(load);
    c["settings"]["t_end"] = "1 s";
    c["static"] = YAML::Load(
        "{steps: 4, force_tol: 0.01 N, torque_tol: 1e-4 N*m, translation_tol: 0.1 um, "
        "rotation_tol: 0.01 deg}");
    const fs::path kase = scratch / (moment > 0 ? "flexion.yaml" : "extension.yaml");
    std::ofstream(kase) << YAML::Dump(c) << "\n";
    const fs::path out = scratch / kase.stem();
    const auto r = RunMjm("run " + kase.string() + " -o " + out.string() + " --data-dir " +
                              (fs::path(MJM_SOURCE_DIR).parent_path() / "shared").string(),
                          scratch / "log");
    ASSERT_EQ(r.code, 0) << r.err;
    const mjm::CsvTable ct = mjm::ReadCsv((out / "contacts.csv").string(), "contacts.csv");
    const mjm::CsvTable tt = mjm::ReadCsv((out / "tissues.csv").string(), "tissues.csv");
    const size_t last = ct.Find("t")->size() - 1;
    ASSERT_EQ(last, 4u);  // every step converged
    double f = 0, my = 0;
    for (const char* side : {"left", "right"}) {
      f += Column(ct, std::string("C5C6_") + side + ".f", last);
      my += Column(ct, std::string("C5C6_") + side + ".my", last);
    }
    if (moment > 0) {
      EXPECT_EQ(f, 0.0) << "the facets open in flexion";
    } else {
      EXPECT_GT(f, 5.0);  // [N]
      // the facets' moment about the joint centre resists the extension, and is a part of it
      EXPECT_LT(my, 0.0);
      EXPECT_LT(std::abs(my), 2.0);
      EXPECT_GT(std::abs(Column(tt, "C5C6.my", last)), 0.1);
      Measured("C5-C6 facet force at 2 N m of extension [N]", f);
      Measured("C5-C6 facets' moment at 2 N m of extension [N m]", my);
    }
  }
}

// Real facets keep a resumed run bit-identical, and a run on two threads: C5 on C6 held (the
// segment as above), pushed into extension by a 3 N m step of moment and left to ring in dopri5's
// adaptive steps, with the contact's coherence lists kept across samples. The closest points of the
// BodyParts3D facets often lie on edges and at vertices, where the face the search reaches them
// from depends on where it starts; a run resumed from a checkpoint (its contact detecting in full)
// must still give every later sample as the run that never stopped (contact/mesh_query.hpp).
TEST(HeadNeckAnatomical, ARunResumedWithTheFacetsInContactIsBitIdentical) {
  const fs::path scratch = mjm::test::ScratchRoot("headneck_resume");
  YAML::Node c = C5OnC6Segment();
  c["loads"].push_back(YAML::Load(
      "{name: moment, type: torque, body: C5, direction: [0, 1, 0], magnitude: {type: ramp, "
      "start: 0 s, end: 2 ms, from: 0 N*m, to: -3 N*m}}"));
  c["settings"]["t_end"] = "40 ms";
  c["output"]["dt"] = "1 ms";
  const fs::path kase = scratch / "extension_step.yaml";
  std::ofstream(kase) << YAML::Dump(c) << "\n";
  const mjm::Model model = mjm::Compile(mjm::ParseCaseFile(kase.string()));
  const mjm::test::RecordedRun full = mjm::test::SimulateRecorded(model, 0.01, nullptr);
  ASSERT_EQ(full.result.status, "completed") << full.result.message;
  ASSERT_EQ(full.checkpoints.size(), 3u);  // 10, 20, 30 ms
  // the facets are pressed, and most evaluations reuse the lists
  double facet_force_max = 0;  // [N], the contact pairs' |F| (outputs fx, fy, fz, f, …)
  for (const std::vector<double>& out : full.out)
    for (size_t e = 0; e < model.elements.size(); ++e)
      if (model.elements[e]->kind() == mjm::ElementKind::kContact)
        facet_force_max = std::max(facet_force_max, out[model.element_output_offset[e] + 3]);
  EXPECT_GT(facet_force_max, 5.0);  // [N]
  Measured("largest facet force [N]", facet_force_max);
  const mjm::StageTimes& p = full.result.profile;
  EXPECT_LT(p.full_detections * 20, p.contact_evaluations);
  Measured("full detections of the facets' evaluations",
           static_cast<double>(p.full_detections) / p.contact_evaluations);
  for (const mjm::SimulatorState& from : full.checkpoints) {
    const mjm::test::RecordedRun rest = mjm::test::SimulateRecorded(model, 0.01, &from);
    const size_t offset = static_cast<size_t>(from.sample_index) + 1;
    ASSERT_EQ(rest.x.size() + offset, full.x.size());
    for (size_t i = 0; i < rest.x.size(); ++i)
      ASSERT_EQ(std::memcmp(rest.x[i].data(), full.x[i + offset].data(),
                            sizeof(double) * rest.x[i].size()),
                0)
          << "resumed at " << from.t << " s: sample " << i + offset;
    EXPECT_EQ(rest.result.steps, full.result.steps);
  }
  // the two pairs' detections on two threads (mjm run --threads 2): the same samples
  const mjm::test::RecordedRun two = mjm::test::SimulateRecorded(model, 0.01, nullptr, 2);
  ASSERT_EQ(two.x.size(), full.x.size());
  for (size_t i = 0; i < two.x.size(); ++i)
    ASSERT_EQ(std::memcmp(two.x[i].data(), full.x[i].data(), sizeof(double) * two.x[i].size()), 0)
        << "two threads: sample " << i;
  EXPECT_EQ(two.result.profile.full_detections, p.full_detections);
}

// The head's weight carried before the pulse (issue 23 item 3, issue 24 item 2): the committed
// anatomical case is under gravity with its tone solved together with the pose
// (initial_equilibrium.tone.pose: solved). Checked here, not by the solver's own report: the
// model evaluated at the state the compile starts from has no net force or torque on any free
// body, the pose is within a few millimetres and degrees of the given one (measured 2.36 mm,
// 3.1°), and the tone is a tone (measured mean 0.075). At the pose given the same tone solve
// finds nothing to do (the muscles can only add to the column's compression there: every
// activation zero, docs/validation-headneck.md), which this case's residual at the pose given,
// the head's weight, records.
namespace {
// The largest net force [N] and torque [N m] on a free body of m at the state its compile starts
// from, by an evaluation of the test's own.
void LargestNetWrench(const mjm::Model& m, double& f_max, double& t_max) {
  mjm::Data d(m);
  mjm::InitializeState(m, d);
  mjm::Evaluate(m, d, 0.0, d.x, d.xdot);
  f_max = t_max = 0;
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    if (m.bodies[i].kind != mjm::BodyKind::kFree) continue;
    mjm::Vec3 F, T;
    mjm::NetWrench(m, d, static_cast<int>(i), F, T);
    f_max = std::max(f_max, F.norm());
    t_max = std::max(t_max, T.norm());
  }
}
}  // namespace

TEST(HeadNeckAnatomical, UnderGravityAToneSolvedWithThePoseCarriesTheHead) {
  const mjm::Model m =
      mjm::Compile(mjm::ParseCaseFile((kHeadNeck / "anatomical_nbdl_15g.yaml").string()));
  EXPECT_EQ(m.gravity, mjm::Vec3(0, 0, -9.81));
  const auto& e = m.initial_equilibrium;
  ASSERT_TRUE(e.solved);
  EXPECT_TRUE(e.tone_pose_solved);
  double f_max = 0, t_max = 0;
  LargestNetWrench(m, f_max, t_max);
  Measured("residual force [N]", f_max);
  Measured("residual torque [N m]", t_max);
  Measured("moved [mm]", 1e3 * e.moved);
  Measured("turned [deg]", e.turned * 180 / M_PI);
  // Checked here by an evaluation of its own. The case's solve stops where a Newton step moves
  // no bone by 0.1 um and 0.001 deg: the facets touch under the head's weight, and a C6-C7
  // vertex within 10 nm of touching makes the residual's slopes change from one 10 nm step to
  // the next (measured, session 33: 6.2e-5 N and 9.4e-7 N·m left, 1.5e-6 of the head's weight,
  // after 4 iterations; without the step criterion the solve crept to 4e-7 N and 1.2e-7 N·m in
  // 100 and the compile refused). Session 27's case stopped at a floor of 0.061 N until the
  // contact elements' normal became the distance's gradient (session 28: 4.5e-9 N).
  EXPECT_LT(f_max, 1e-4);
  EXPECT_LT(t_max, 1e-5);
  EXPECT_NEAR(e.tone_force_before, 4.2 * 9.81, 0.05);  // the head's weight, unbalanced at first
  EXPECT_LT(e.moved, 5e-3);
  EXPECT_LT(e.turned, 5 * M_PI / 180);
  double mean = 0;
  for (const auto& [name, a] : e.tone) mean += a / e.tone.size();
  Measured("mean activation", mean);
  EXPECT_EQ(e.tone.size(), 26u);
  EXPECT_GT(mean, 0.01);
  EXPECT_LT(mean, 0.2);
}

// The same solve with a what-if the case does not have: flexion stops at C5-C6 ... C7-T1
// (joint_limit, 3.5 N m at 6.8 deg, 27.5 per rad: 0.13 N m each at the pose given). At the pose
// given the forward-difference Jacobian missed the residual's change along the step by 40 %
// (likely kinks: tendons at their slack lengths): with it the solve stalled at once (0
// iterations, 41.2 N left, the compile refused: measured, session 31); after such a stall the
// solve retries with central differences. Checked by the test's own evaluation, to the solve's
// tolerances.
TEST(HeadNeckAnatomical, AToneSolvedWithThePoseAlsoHoldsTheNeckWithAddedFlexionStops) {
  YAML::Node root = YAML::LoadFile((kHeadNeck / "anatomical_nbdl_15g.yaml").string());
  YAML::Node tissues = root["tissues"];
  const std::vector<std::string> levels = {"C5C6", "C6C7", "C7T1"};
  std::vector<YAML::Node> stops;
  for (YAML::Node t : tissues)
    for (const std::string& level : levels)
      if (t["name"].as<std::string>() == level) {
        YAML::Node stop;
        stop["name"] = level + "_stop";
        stop["type"] = "joint_limit";
        stop["body1"] = t["body1"];
        stop["frame1"] = YAML::Clone(t["frame1"]);
        stop["body2"] = t["body2"];
        stop["axis"] = YAML::Load("[0, 1, 0]");
        stop["lower"] = "-60 deg";
        stop["upper"] = "6.8 deg";
        stop["k_lower"] = "0.001 N*m";
        stop["rate_lower"] = 1;
        stop["k_upper"] = "3.5 N*m";
        stop["rate_upper"] = 27.5;
        stops.push_back(stop);
      }
  ASSERT_EQ(stops.size(), 3u);
  for (const YAML::Node& stop : stops) tissues.push_back(stop);
  for (YAML::Node t : tissues)  // the calibrated tables, from the case's folder
    for (const char* axis : {"rx", "ry", "rz"})
      if (t["axes"] && t["axes"][axis]["file"])
        t["axes"][axis]["file"] = (kHeadNeck / t["axes"][axis]["file"].as<std::string>()).string();
  const mjm::Model m = mjm::Compile(
      mjm::ParseCaseString(YAML::Dump(root), "anatomical_with_stops.yaml", kHeadNeck.string()));
  const auto& e = m.initial_equilibrium;
  ASSERT_TRUE(e.solved);
  EXPECT_GT(e.tone_iterations, 0);
  double f_max = 0, t_max = 0;
  LargestNetWrench(m, f_max, t_max);
  Measured("with stops: residual force [N]", f_max);
  Measured("with stops: tone iterations", e.tone_iterations);
  Measured("with stops: moved [mm]", 1e3 * e.moved);
  EXPECT_LT(f_max, 1e-6);
  EXPECT_LT(t_max, 1e-8);
  EXPECT_LT(e.moved, 5e-3);  // the equilibrium nearest the pose given, as without the stops
  EXPECT_LT(e.turned, 5 * M_PI / 180);
}

namespace {

// The committed calibration of the anatomical neck's discs, checked as it is (mjm calibrate
// --check --only LEVEL... on calibration_anatomical.yaml: the segment's disc bushing with its
// ligaments and facets, each level's equilibrium by Newton's method) against Panjabi et al.
// (2001) per level to ±1 N·m and Nightingale et al. (2007) beyond. Returns calibration.json.
nlohmann::json CheckLevels(const std::string& name, const std::vector<std::string>& levels) {
  const fs::path dir = mjm::test::ScratchRoot("headneck_calibration_" + name);
  std::string only;
  for (const std::string& l : levels) only += " --only " + l;
  const auto r = RunMjm("calibrate " + (kHeadNeck / "calibration_anatomical.yaml").string() +
                            " --check -o " + (dir / "out").string() + only,
                        dir / "log");
  EXPECT_NE(r.code, 2) << r.err;
  std::printf("%s", r.out.c_str());
  return nlohmann::json::parse(Slurp(dir / "out" / "calibration.json"));
}

// The largest error [deg] at a joint's target points with |M| ≥ 0.05 N·m on one side (+1
// flexion, −1 extension), from the segment curve calibration.json reports; a target point
// within a load step (0.1 N·m) of a level neither solver settled is left out (its rotation is
// not an equilibrium's).
double SideError(const nlohmann::json& j, int side) {
  const auto M = j["segment_moment_Nm"].get<std::vector<double>>();
  const auto th = j["segment_rotation_deg"].get<std::vector<double>>();
  const auto tm = j["target_moment_Nm"].get<std::vector<double>>();
  const auto tt = j["target_rotation_deg"].get<std::vector<double>>();
  const auto unsettled = j["unconverged_moment_Nm"].get<std::vector<double>>();
  double e = 0;
  for (size_t k = 0; k < tm.size(); ++k) {
    if (side * tm[k] < 0.05) continue;
    if (std::any_of(unsettled.begin(), unsettled.end(),
                    [&](double m) { return std::abs(m - tm[k]) < 0.1; }))
      continue;
    size_t i = 1;
    while (i + 1 < M.size() && tm[k] > M[i]) ++i;
    const double at = th[i - 1] + (th[i] - th[i - 1]) * (tm[k] - M[i - 1]) / (M[i] - M[i - 1]);
    e = std::max(e, std::abs(at - tt[k]));
  }
  return e;
}

// Each level's error on each side within its bound [deg]; the measured errors are printed.
// The sides: flexion and extension about ry; about rx and rz the positive and negative sides
// of one averaged curve (lateral bending, axial rotation).
struct LevelBound {
  std::string level;
  double flexion, extension;  // [deg] the positive and negative side's bound
  int unsettled;              // load levels neither solver settles (measured)
  std::string axis = "ry";
};
void ExpectLevels(const std::string& name, const std::vector<LevelBound>& bounds) {
  std::vector<std::string> levels;
  for (const LevelBound& b : bounds) levels.push_back(b.level + ":" + b.axis);
  const nlohmann::json j = CheckLevels(name, levels);
  ASSERT_EQ(j["joints"].size(), bounds.size());
  for (const auto& jj : j["joints"]) {
    const std::string level = jj["tissue"], axis = jj["axis"];
    const auto b = std::find_if(bounds.begin(), bounds.end(), [&](const LevelBound& lb) {
      return lb.level == level && lb.axis == axis;
    });
    ASSERT_NE(b, bounds.end()) << level << " " << axis;
    const double flexion = SideError(jj, +1), extension = SideError(jj, -1);
    const bool sagittal = axis == "ry";
    const std::string what = level + " " + (sagittal ? "" : axis + " ");
    Measured(what + (sagittal ? "flexion" : "positive side") + " error [deg]", flexion);
    Measured(what + (sagittal ? "extension" : "negative side") + " error [deg]", extension);
    EXPECT_LE(flexion, b->flexion) << level << " " << axis;
    EXPECT_LE(extension, b->extension) << level << " " << axis;
    EXPECT_LE(jj["unconverged_levels"].get<int>(), b->unsettled) << level << " " << axis;
  }
}

}  // namespace

// C0-C1 … C3-C4 within the calibration's 0.25° of their targets on both sides, with their
// facets in the loop (measured 0.00-0.02°, C1-C2's extension at the edge of its 8.7° neutral
// zone too: 0.259° before session 27). Since the discs' lateral and axial laws are Panjabi's,
// with their neutral zones, neither solver settles some of the load levels in flexion-extension
// (measured: C0-C1 3, C1-C2 3; C3-C4 4 too until the contact normal became the distance's
// gradient, session 28): the off-axis directions are as soft as the data, and the unsettled
// rotations are left out as below. Three tests (measured: 1.7, 26 and 2.0 s; 20, 48 and 25 s in
// session 27).
TEST(HeadNeckAnatomical, CalibratedC0C1FollowsItsTargetWithTheFacets) {
  ExpectLevels("c0c1", {{"C0C1", 0.25, 0.25, 3}});
}
TEST(HeadNeckAnatomical, CalibratedC1C2FollowsItsTargetWithTheFacets) {
  ExpectLevels("c1c2", {{"C1C2", 0.25, 0.25, 3}});
}
TEST(HeadNeckAnatomical, CalibratedC2C3AndC3C4FollowTheirTargetsWithTheFacets) {
  ExpectLevels("c2c4", {{"C2C3", 0.25, 0.25, 0}, {"C3C4", 0.25, 0.25, 0}});
}

// C4-C5 … C7-T1. At C4-C5 … C6-C7 the facets (and ligaments) alone carry more than Panjabi's
// whole segment in extension: the bushing law sits at its slope floor and the segment stays
// short of the target, by 1.54°, 0.54° and 0.71° (measured, session 34, the facets' layers
// Blankevoort's nonlinear foundation, stiffer than the linear one at every depth: 1.37°, 0.42°
// and 0.53° in session 28 with the linear layers); C5-C6 is also too stiff at the edge of its
// flexion neutral zone (0.77° at 0.34 N m). The bounds (the measured misses and about 10 %) keep them from growing unnoticed;
// C7-T1 and the other sides are within 0.25°. The unsettled load levels are counted as
// measured: neither solver settles C5-C6 at its largest extension moment (three there and five
// at C6-C7 until session 28); an unsettled rotation is not an equilibrium, and SideError leaves
// out the target points next to it. Three tests (measured: 10, 4.9 and 3.0 s; 24, 36 and 21 s
// in session 27's CI).
TEST(HeadNeckAnatomical, CalibratedC4C5AndC5C6MissExtensionByTheirFacets) {
  ExpectLevels("c4c6", {{"C4C5", 0.25, 1.70, 0}, {"C5C6", 0.85, 0.60, 1}});
}
TEST(HeadNeckAnatomical, CalibratedC6C7MissesExtensionByItsFacets) {
  ExpectLevels("c6c7", {{"C6C7", 0.25, 0.78, 0}});
}
TEST(HeadNeckAnatomical, CalibratedC7T1FollowsItsTargetWithTheFacets) {
  ExpectLevels("c7t1", {{"C7T1", 0.25, 0.25, 0}});
}

// Lateral bending (rx) and axial rotation (rz), calibrated against Panjabi et al. (2001) per
// level to ±1 N·m, left and right averaged (scripts/panjabi2001_lateral_axial.py), each disc
// carrying at least half the target (min_share 0.5; Moroney et al. 1988). Where the facets and
// capsular fibres alone carry more than the other half the segment is stiffer than Panjabi's
// (measured, the larger side, session 34 with the nonlinear layers: rx C0-C1 1.93°, C2-C3
// 0.90°, C3-C4 1.27°, C4-C5 1.97°, C5-C6 1.42°, C6-C7 0.65°, C7-T1 0.57°; rz C4-C5 1.02°; with
// the linear layers 0.00-0.04° less), and C1-C2's axial rotation reaches 17.6°
// at 1 N·m of its 27.4° (13.4° short: its capsules and the dens hold it). The bounds are the
// measured misses and about 10 %, so that none grows unnoticed; the other sides within the
// calibration's 0.25°. Two tests (measured, session 28: 8.6 and 29 s).
TEST(HeadNeckAnatomical, CalibratedLateralBendingFollowsPanjabiWhereTheFacetsAllow) {
  ExpectLevels("lateral", {{"C7T1", 0.62, 0.25, 0, "rx"},
                           {"C6C7", 0.69, 0.39, 0, "rx"},
                           {"C5C6", 0.25, 1.55, 0, "rx"},
                           {"C4C5", 1.70, 2.13, 0, "rx"},
                           {"C3C4", 1.37, 1.20, 0, "rx"},
                           {"C2C3", 0.25, 0.99, 0, "rx"},
                           {"C1C2", 0.25, 0.25, 0, "rx"},
                           {"C0C1", 2.10, 0.82, 0, "rx"}});
}
TEST(HeadNeckAnatomical, CalibratedAxialRotationFollowsPanjabiButAtC1C2AndC4C5) {
  ExpectLevels("axial", {{"C7T1", 0.25, 0.25, 0, "rz"},
                         {"C6C7", 0.25, 0.25, 0, "rz"},
                         {"C5C6", 0.25, 0.25, 0, "rz"},
                         {"C4C5", 1.07, 0.25, 0, "rz"},
                         {"C3C4", 0.25, 0.25, 0, "rz"},
                         {"C2C3", 0.25, 0.25, 0, "rz"},
                         {"C1C2", 14.8, 14.0, 0, "rz"},
                         {"C0C1", 0.25, 0.25, 0, "rz"}});
}
