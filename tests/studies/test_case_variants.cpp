// Studies on shared surfaces: the variants of a case run with one SurfaceCache read each bone
// mesh and build each contact surface once, and give, bit for bit, what each variant gives
// when it reads and builds its own (the reference: no cache). The cache's key tells meshes
// apart by everything that makes them.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_value.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/case/tissue_types.hpp"
#include "mjm/core/dynamics.hpp"
#include "mjm/studies/case_variants.hpp"
#include "mjm/studies/cyclic.hpp"
#include "test_util.hpp"

using namespace mjm;

namespace {

const std::string kHip = std::string(MJM_SOURCE_DIR) + "/cases/regression/hip_contact.yaml";

// Every element output at every sample of a variant of the hip case with the cartilage's
// Young's modulus E [MPa].
std::vector<std::vector<double>> HipVariant(double E_MPa, SurfaceCache* surfaces,
                                            std::string* status) {
  const YAML::Node root = YAML::Clone(YAML::LoadFile(kHip));
  EXPECT_EQ(studies::SetPath(root, "settings.t_end", "0.3 s"), "");
  EXPECT_EQ(studies::SetPath(root, "contacts.hip.youngs_modulus", studies::WithUnit(E_MPa, "MPa")),
            "");
  std::unique_ptr<test::Recorder> rec;
  const studies::YamlRun run = studies::RunVariant(
      root, kHip, std::filesystem::path(kHip).parent_path().string(),
      [&](const Model&) -> SampleSink& {
        rec = std::make_unique<test::Recorder>(
            [](const Model&, const Data& d) { return d.element_out; });
        return *rec;
      },
      nullptr, surfaces);
  *status = run.status == "completed" ? run.status : run.status + ": " + run.message;
  return rec ? rec->rows : std::vector<std::vector<double>>{};
}

}  // namespace

TEST(CaseVariants, HipContactSweepReadsAndBuildsItsSurfacesOnce) {
  SurfaceCache surfaces;
  std::vector<std::vector<std::vector<double>>> shared;
  for (double E : {6.0, 8.0, 10.0}) {
    std::string status;
    shared.push_back(HipVariant(E, &surfaces, &status));
    ASSERT_EQ(status, "completed");
  }
  EXPECT_EQ(surfaces.meshes_loaded(), 2);   // femoral head, acetabulum
  EXPECT_EQ(surfaces.surfaces_built(), 2);  // their contact trees
  for (size_t i = 0; i < shared.size(); ++i) {
    std::string status;
    const auto own = HipVariant(6.0 + 2.0 * i, nullptr, &status);
    ASSERT_EQ(status, "completed");
    EXPECT_EQ(shared[i], own) << "variant " << i;  // exact
  }
  // the variants differ: a stiffer cartilage carries the same drive with a larger force
  ASSERT_GT(shared[0].size(), 10u);
  EXPECT_LT(shared[0][20][3], shared[2][20][3]);  // |F| at 0.2 s
}

TEST(SurfaceCache, AMeshIsKnownByEverythingThatMakesIt) {
  SurfaceCache cache;
  int loads = 0;
  auto load = [&] {
    ++loads;
    TriMesh m;
    m.vertices = {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0.01, 0), Vec3(0, 0, 0.01)};
    m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    return m;
  };
  GeometrySpec g;
  g.path = MJM_SOURCE_DIR "/cases/geometry/ball_r20.stl";  // (a literal: GCC 12 warns on the +)
  const auto first = cache.Mesh(g, load);
  EXPECT_EQ(cache.Mesh(g, load), first);  // the same pointer
  EXPECT_EQ(loads, 1);
  GeometrySpec moved = g;
  moved.position.z() = 1e-3;
  GeometrySpec scaled = g;
  scaled.scale.x() = 1.1;
  GeometrySpec in_mm = g;
  in_mm.unit = 1e-3;
  GeometrySpec turned = g;
  turned.orientation = Quat(Eigen::AngleAxisd(0.1, Vec3::UnitZ()));
  GeometrySpec cloud = g;
  cloud.points = true;
  for (const GeometrySpec* other : {&moved, &scaled, &in_mm, &turned, &cloud})
    EXPECT_NE(cache.Mesh(*other, load), first);
  EXPECT_EQ(loads, 6);
  EXPECT_EQ(cache.meshes_loaded(), 6);
  // a load that throws leaves nothing behind
  GeometrySpec bad = g;
  bad.edge = 1e-3;
  EXPECT_THROW(cache.Mesh(bad, []() -> TriMesh { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_EQ(cache.meshes_loaded(), 6);
  EXPECT_EQ(cache.Mesh(bad, load)->vertices.size(), 4u);
  // contact surfaces: one per mesh of the cache
  EXPECT_EQ(cache.Contact(first), cache.Contact(first));
  EXPECT_EQ(cache.surfaces_built(), 1);
}

// ---- Typed variants (mjm/case/spec_value.hpp): a value set in a copy of the parsed spec makes
// the model that the same text set in the case's tree and parsed again makes ----

namespace {

// Every scalar under node n, as dotted paths below prefix (list items by index).
void ScalarPaths(const YAML::Node& n, const std::string& prefix, std::vector<std::string>& out) {
  if (n.IsScalar()) {
    out.push_back(prefix);
  } else if (n.IsMap()) {
    for (const auto& kv : n) ScalarPaths(kv.second, prefix + "." + kv.first.Scalar(), out);
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) ScalarPaths(n[i], prefix + "." + std::to_string(i), out);
  }
}

// The model's derivative and every element output at its initial state.
std::vector<double> InitialEvaluation(const Model& m) {
  Data d(m);
  Evaluate(m, d, 0.0, d.x, d.xdot);
  std::vector<double> v(d.xdot.data(), d.xdot.data() + d.xdot.size());
  v.insert(v.end(), d.element_out.begin(), d.element_out.end());
  return v;
}

// What the case with one value set makes: the initial evaluation, or the refusal's message
// after its place (the two routes place it differently).
std::string Outcome(const CaseSpec& cs, SurfaceCache& surfaces, std::vector<double>& eval) {
  try {
    eval = InitialEvaluation(Compile(cs, &surfaces));
    return "made";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    return what.substr(what.rfind(": ") + 2);
  }
}

// Every value of every element kind and key the cases give (the first of each kind, key and
// case, numbers scaled by 1.25), set both ways: the same model, bit for bit. The typed table
// (the tissue types' `value`, contacts, bodies' mass, gravity) is kept honest by the reader.
// In two shards, the forearm's cases (their bones digitised and reconstructed) and the others,
// so that neither takes 120 s under the sanitizers (one test took 123 s there in session 20);
// the kinds the table must type are checked over both shards' kinds together, each shard
// checking those its own cases give.
void TypedValuesOfTheCases(bool forearm, int& typed, int& cases, std::set<std::string>& kinds) {
  std::vector<std::filesystem::path> files;
  if (!forearm) files.push_back(MJM_TEST_DATA "/every_typed_value.yaml");
  // The PMHS cases (cases/headneck/pmhs_*.yaml) are left out: their tissues, bodies and
  // contacts are the validation case's line by line (HeadNeckPmhs.CasesAreTheValidationCase…),
  // so their values are checked there, and the four would take this test past 120 s under the
  // sanitizers (169 s measured with them, session 17). So is the anatomical neck
  // (anatomical_nbdl_15g.yaml: 40 -> 61 s optimised with it, past 120 s sanitized): its kinds and
  // keys are the validation case's (tissues) and the anatomical forearm's (contacts, geometry),
  // both checked here, and its digitised twin (anatomical_digitised_nbdl_15g.yaml: the same case
  // with the forearm's digitise and edge keys, HeadNeckAnatomical.DigitisedBones…). So are the
  // anatomical forearm's two variants
  // (anatomical_seed000_*.yaml, written by the same script: its keys less a ligament or with a
  // joint for the bushing), whose bones are made again for every geometry value: the sanitized
  // test took 101 s without geometry.fine and 124 s with it on a loaded machine (session 19).
  for (const auto& f : std::filesystem::recursive_directory_iterator(MJM_SOURCE_DIR "/cases")) {
    const std::string name = f.path().filename().string();
    const bool in_forearm = f.path().parent_path().filename() == "forearm";
    if (f.path().extension() == ".yaml" && name.rfind("pmhs_", 0) != 0 &&
        name.rfind("anatomical_nbdl", 0) != 0 && name.rfind("anatomical_digitised_", 0) != 0 &&
        name.rfind("anatomical_seed000_", 0) != 0 && in_forearm == forearm)
      files.push_back(f.path());
  }
  SurfaceCache surfaces;  // one for all the cases (its keys are exact): each bone is made once
  for (const std::filesystem::path& f : files) {
    const std::string file = f.string(), dir = f.parent_path().string();
    YAML::Node root;
    CaseSpec base;
    try {
      root = YAML::LoadFile(file);
      base = ParseCaseFile(file);
    } catch (const std::exception&) {
      continue;  // a sweep, measured or calibration file, not a case
    }
    if (base.surrogate.present) continue;
    ++cases;
    const studies::BaseCase variants(root, dir);
    std::set<std::string> seen;
    for (const char* section : {"tissues", "bodies", "contacts", "gravity", "settings", "output"}) {
      const YAML::Node list = root[section];
      if (!list) continue;
      std::vector<std::string> paths;
      if (!list.IsSequence() || std::string(section) == "gravity") {
        ScalarPaths(list, section, paths);
      } else {
        for (const YAML::Node& e : list)
          if (e["name"]) ScalarPaths(e, std::string(section) + "." + e["name"].Scalar(), paths);
      }
      for (const std::string& path : paths) {
        const YAML::Node node = studies::FindPath(root, path);
        std::string text = node.Scalar();
        char* end_of_number = nullptr;
        const double x = std::strtod(text.c_str(), &end_of_number);
        if (end_of_number == text.c_str() || !std::isfinite(x))
          continue;  // a name, a file, a choice
        const std::string end(end_of_number), value = studies::ExactNumber(1.25 * x) + end;
        if (!variants.Typed({{path, value}})) continue;
        // one of each element type and key per case
        std::vector<std::string> tok = SplitPath(path);
        std::string kind = section;  // a tissue by its type; gravity, settings by their keys
        if (!list.IsSequence() || kind == "gravity") kind = path;
        if (kind == "tissues")
          for (const YAML::Node& e : list)
            if (e["name"] && e["name"].Scalar() == tok[1]) kind = e["type"].Scalar();
        for (size_t i = 2; i < tok.size(); ++i) kind += "." + tok[i];
        if (!seen.insert(kind).second) continue;
        kinds.insert(kind);
        ++typed;
        // the value scaled up, and negated (the reader's sign rules): refused while read on
        // both routes, refused by the compiler with the same words, or the same model
        for (const std::string& text : {value, studies::ExactNumber(-1.25 * x) + end}) {
          std::vector<double> ea, eb;
          std::string oa = "refused while read", ob = oa;
          CaseSpec a = base;  // typed: the base's spec with the value set in it
          const SpecValue v = FindSpecValue(a, path);
          ASSERT_TRUE(v) << path;
          try {
            SetSpecValue(v, text, file, Mark{}, path);
            oa = Outcome(a, surfaces, ea);
          } catch (const InputError&) {
          }
          YAML::Node tree = YAML::Clone(root);  // the value set in the text, parsed again
          ASSERT_EQ(studies::SetPath(tree, path, text), "");
          YAML::Emitter emit;
          emit << tree;
          try {
            ob = Outcome(ParseCaseString(emit.c_str(), file, dir), surfaces, eb);
          } catch (const InputError&) {
          }
          EXPECT_EQ(oa, ob) << file << ": " << path << " = " << text;
          EXPECT_EQ(ea, eb) << file << ": " << path << " = " << text;  // exact
        }
      }
    }
  }
}

// Every key of every tissue type that the table types (tests/data/every_typed_value.yaml
// gives them all), and the cases' contacts, masses and gravity.
std::vector<std::string> ExpectedKinds() {
  std::vector<std::string> expected = {"bodies.mass",
                                       "settings.t_end",
                                       "settings.dt",
                                       "settings.rtol",
                                       "output.dt",
                                       "bodies.position.2",
                                       "bodies.com.0",
                                       "bodies.velocity.0",
                                       "bodies.angular_velocity.2",
                                       "contacts.youngs_modulus",
                                       "contacts.thickness",
                                       "contacts.friction",
                                       "gravity.2",
                                       "ligament.law.coefficients.2",
                                       "ligament.reference_force",
                                       "ligament.reference_strain",
                                       "ligament.slack_length",
                                       "ligament.law.transition_strain",
                                       "nonlinear_bushing.axes.x.stiffness",
                                       "nonlinear_bushing.axes.rx.coefficients.1",
                                       "nonlinear_bushing.axes.ry.points.2.0",
                                       "nonlinear_bushing.axes.ry.points.2.1"};
  for (const char* type : {"bushing", "nonlinear_bushing"})
    for (const char* key : {"stiffness", "coupling", "damping"})
      for (int i = 0; i < 6; ++i)
        if (std::string(type) != "bushing" || std::string(key) != "coupling")
          if (std::string(type) != "nonlinear_bushing" || std::string(key) != "stiffness")
            expected.push_back(std::string(type) + "." + key + "." + std::to_string(i));
  for (const char* type :
       {"spring_dashpot", "ligament", "joint_limit", "joint_friction", "muscle", "joint"}) {
    const TissueType* t = FindTissueType(type);
    EXPECT_TRUE(t) << type;
    if (!t) continue;
    for (const TissueField& f : t->fields)
      if (f.value.find("length") != std::string::npos || f.value.find("(") != std::string::npos ||
          f.value.rfind("number", 0) == 0 || f.value == "angle")
        if (f.key.rfind("point", 0) != 0) expected.push_back(std::string(type) + "." + f.key);
  }
  return expected;
}

void PrintKinds(int typed, const std::set<std::string>& kinds) {
  std::string all;
  for (const auto& k : kinds) all += " " + k;
  std::printf("typed values tried (%d): %s\n", typed, all.c_str());
}

}  // namespace

// The cases outside cases/forearm and the test file with every tissue type: every kind the
// table must type is among theirs.
TEST(BaseCase, EveryTypedValueOfTheCasesMakesTheModelItsTreeMakes) {
  int typed = 0, cases = 0;
  std::set<std::string> kinds;  // "ligament.law.stiffness", …
  TypedValuesOfTheCases(false, typed, cases, kinds);
  EXPECT_GE(cases, 10);
  for (const std::string& k : ExpectedKinds())
    EXPECT_TRUE(kinds.count(k)) << k << " was not among the typed values tried";
  EXPECT_GE(typed, 100);
  PrintKinds(typed, kinds);
}

// The forearm's cases (their bones digitised and reconstructed, made once for all of them).
TEST(BaseCase, EveryTypedValueOfTheForearmCasesMakesTheModelItsTreeMakes) {
  int typed = 0, cases = 0;
  std::set<std::string> kinds;
  TypedValuesOfTheCases(true, typed, cases, kinds);
  EXPECT_GE(cases, 5);
  EXPECT_GE(typed, 30);
  PrintKinds(typed, kinds);
}

// A sweep variant of the hip contact case on the typed route runs as on the tree route, sample
// for sample; a key the base does not give, or one the spec does not hold typed, takes the tree.
TEST(BaseCase, AHipContactVariantRunsAsItsTreeDoes) {
  const YAML::Node root = YAML::LoadFile(kHip);
  const std::string dir = std::filesystem::path(kHip).parent_path().string();
  const studies::BaseCase base(root, dir);
  const std::vector<studies::ValueEdit> edits = {{"contacts.hip.youngs_modulus", "7.5 MPa"},
                                                 {"contacts.hip.friction", "0.02"}};
  ASSERT_TRUE(base.Typed(edits));
  EXPECT_TRUE(base.Typed({{"settings.t_end", "0.3 s"}}));
  EXPECT_FALSE(base.Typed({{"settings.integrator", "rk4"}}));         // not a number
  EXPECT_FALSE(base.Typed({{"contacts.hip.poisson_ratio", "0.4"}}));  // not in the case
  auto run = [&](bool typed) {
    std::unique_ptr<test::Recorder> rec;
    auto sink = [&](const Model&) -> SampleSink& {
      rec = std::make_unique<test::Recorder>(
          [](const Model&, const Data& d) { return d.element_out; });
      return *rec;
    };
    studies::YamlRun r;
    if (typed) {
      r = base.Run(edits, kHip, sink);
    } else {
      YAML::Node tree;
      EXPECT_EQ(base.Tree(edits, tree), "");
      r = studies::RunVariant(tree, kHip, dir, sink);
    }
    EXPECT_EQ(r.status, "completed") << r.message;
    return rec ? rec->rows : std::vector<std::vector<double>>{};
  };
  const auto typed = run(true), tree = run(false);
  ASSERT_GT(typed.size(), 10u);
  EXPECT_EQ(typed, tree);  // exact
  // a refused value is refused on either route with the reader's words
  const studies::YamlRun bad = base.Run({{"contacts.hip.youngs_modulus", "-1 MPa"}}, kHip,
                                        [](const Model&) -> SampleSink& { std::abort(); });
  EXPECT_EQ(bad.status, "refused");
  EXPECT_NE(bad.message.find("'contacts.hip.youngs_modulus' must be positive, got '-1 MPa'"),
            std::string::npos)
      << bad.message;
  EXPECT_NE(bad.message.find("hip_contact.yaml:"), std::string::npos) << bad.message;
}

// The cyclic protocol's tuning runs its bursts set in the parsed spec (Runner::VariantSpec): the
// same run, sample for sample, as the tree it writes for the tuned case (Runner::Variant).
TEST(CyclicRunner, BurstsSetInTheSpecRunAsTheirTree) {
  using namespace studies::cyclic;
  const std::string file = MJM_SOURCE_DIR "/cases/forearm/cyclic_seed003.yaml";
  const std::string dir = std::filesystem::path(file).parent_path().string();
  const CaseSpec spec = ParseCaseFile(file);
  const Model model = Compile(spec);
  const YAML::Node root = LoadSpecFile(file, "the file");
  const Protocol P = ReadProtocol(SpecReader(file), root["cyclic"], spec);
  SurfaceCache surfaces;
  const Runner runner(root, P, file, dir, model, model.FindBody(P.body1), model.FindBody(P.body2),
                      &surfaces);
  const Position& q = P.positions.at(0);
  const auto levels = runner.Levels(q, 0.7);
  const std::vector<double> sw = {0.06, 0.14};
  const double t_end = 0.2;
  auto record = [](std::unique_ptr<test::Recorder>& rec) {
    return [&rec](const Model&) -> SampleSink& {
      rec = std::make_unique<test::Recorder>(
          [](const Model&, const Data& d) { return d.element_out; });
      return *rec;
    };
  };
  std::unique_ptr<test::Recorder> a, b;
  const studies::YamlRun ra = studies::RunSpec(runner.VariantSpec(levels, sw, q.first, t_end, "v"),
                                               record(a), nullptr, &surfaces);
  const studies::YamlRun rb = studies::RunVariant(runner.Variant(levels, sw, q.first, t_end, "v"),
                                                  file, dir, record(b), nullptr, &surfaces);
  ASSERT_EQ(ra.status, "completed") << ra.message;
  ASSERT_EQ(rb.status, "completed") << rb.message;
  ASSERT_GT(a->rows.size(), 100u);
  EXPECT_EQ(a->rows, b->rows);  // exact
  // the bursts act: the excited group's forces differ between the movements
  EXPECT_NE(a->rows[50], a->rows[150]);
}
