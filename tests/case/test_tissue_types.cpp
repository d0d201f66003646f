// The tissue types' table against what is written about it: every type has a case-format page
// (docs/case-format/tissues/<type>.md) whose key table is the table's field list, row for row,
// and whose example compiles into an element of that type; the reader refuses a key the list
// does not have.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/tissue_types.hpp"
#include "mjm/core/simulator.hpp"
#include "test_util.hpp"

using namespace mjm;

namespace {

std::string PagePath(const TissueType& type) {
  return std::string(MJM_SOURCE_DIR "/docs/case-format/tissues/") + type.name + ".md";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The key table as the page must have it (printed on a mismatch, to paste into the page).
std::string ExpectedTable(const TissueType& type) {
  std::string t = "| key | value | meaning |\n|---|---|---|\n";
  for (const TissueField& f : type.fields)
    t += "| `" + f.key + "` | " + f.value + " | " + f.meaning + " |\n";
  return t;
}

// The rows "| `key` | … |" of a page, as written.
std::string TableOnPage(const std::string& page) {
  std::string t;
  std::istringstream in(page);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| key |", 0) == 0 || line.rfind("|---|", 0) == 0 || line.rfind("| `", 0) == 0)
      t += line + "\n";
  return t;
}

// The page's ```yaml block: one element of tissues[] between the bodies of TwoBodies().
std::string ExampleOnPage(const std::string& page) {
  const size_t a = page.find("```yaml\n");
  if (a == std::string::npos) return "";
  const size_t b = page.find("```", a + 8);
  return page.substr(a + 8, b - a - 8);
}

// A fixed `bone1` and a free `bone2` 50 mm above it; poses: `flexed` (bone2 20 mm higher).
std::string TwoBodies(const std::string& tissue_items) {
  return "settings: {t_end: 0.01 s, integrator: rk4, dt: 0.1 ms}\n"
         "bodies:\n"
         "  - {name: bone1, type: fixed}\n"
         "  - {name: bone2, mass: 0.2 kg, inertia: [1e-4, 1e-4, 1e-4], position: [0, 0, 50 mm]}\n"
         "poses:\n"
         "  flexed: {bone2: {position: [0, 0, 70 mm]}}\n"
         "tissues:\n" +
         tissue_items;
}

}  // namespace

TEST(TissueTypes, EachHasAPageWhoseKeyTableIsItsFieldList) {
  ASSERT_GE(TissueTypes().size(), 8u);  // the eight of this release at least
  for (const TissueType& type : TissueTypes()) {
    const std::string page = ReadText(PagePath(type));
    ASSERT_FALSE(page.empty()) << "no page " << PagePath(type);
    EXPECT_EQ(TableOnPage(page), ExpectedTable(type))
        << PagePath(type) << " does not list the keys of tissue_types.cpp; the table should be:\n"
        << ExpectedTable(type);
    EXPECT_NE(page.find("# `" + type.name + "`"), std::string::npos) << PagePath(type);
  }
}

TEST(TissueTypes, EachPageExampleCompilesIntoThatType) {
  for (const TissueType& type : TissueTypes()) {
    const std::string example = ExampleOnPage(ReadText(PagePath(type)));
    ASSERT_FALSE(example.empty()) << PagePath(type) << " has no ```yaml example";
    const CaseSpec spec = ParseCaseString(TwoBodies(example), "example.yaml", MJM_SOURCE_DIR);
    ASSERT_EQ(spec.tissues.size(), 1u) << type.name;
    EXPECT_EQ(spec.tissues[0].type, type.name);
    const Model m = Compile(spec);
    ASSERT_EQ(m.elements.size(), 1u) << type.name;
  }
}

TEST(TissueTypes, TheReaderRefusesAKeyTheTypeDoesNotList) {
  for (const TissueType& type : TissueTypes()) {
    std::string example = ExampleOnPage(ReadText(PagePath(type)));
    ASSERT_FALSE(example.empty()) << type.name;
    // the example's first line is "  - name: …": a key the list does not have goes after it
    const size_t eol = example.find('\n');
    example.insert(eol + 1, "    stiffnes_x: 1\n");
    try {
      ParseCaseString(TwoBodies(example), "example.yaml", MJM_SOURCE_DIR);
      ADD_FAILURE() << type.name << " accepted an unknown key";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("unknown key 'stiffnes_x'"), std::string::npos)
          << e.what();
    }
  }
}

TEST(TissueTypes, KeysAreNameTypeAndTheFieldsEachOnce) {
  // Keys() is what the reader allows: name, type and the fields, each once
  for (const TissueType& type : TissueTypes()) {
    const std::vector<std::string> keys = type.Keys();
    ASSERT_EQ(keys.size(), type.fields.size() + 2);
    EXPECT_EQ(keys[0], "name");
    EXPECT_EQ(keys[1], "type");
    for (size_t i = 0; i < keys.size(); ++i)
      for (size_t j = i + 1; j < keys.size(); ++j) EXPECT_NE(keys[i], keys[j]) << type.name;
  }
  EXPECT_EQ(FindTissueType("ligament")->name, "ligament");
  EXPECT_EQ(FindTissueType("tendon"), nullptr);
}

namespace {

// bone2's trajectory (position, every sample) of a compiled case.
std::vector<double> Trajectory(const CaseSpec& spec) {
  const Model m = Compile(spec);
  Data d(m);
  mjm::test::Recorder rec([](const Model&, const Data& data) {
    const Vec3 p = data.kin[1].p_WBcm;
    return std::vector<double>{p.x(), p.y(), p.z()};
  });
  const RunResult r = Simulate(m, d, rec, {});
  EXPECT_EQ(r.status, "completed") << r.message;
  std::vector<double> out;
  for (const auto& row : rec.rows) out.insert(out.end(), row.begin(), row.end());
  return out;
}

const char* kLigamentAndPush =
    "  - name: ALL\n"
    "    type: ligament\n"
    "    path: [{body: bone1, point: [10 mm, 0, 0]}, {body: bone2, point: [10 mm, 0, 0]}]\n"
    "    law: {type: blankevoort, stiffness: 2000 N}\n"
    "    reference_strain: 0.02\n"
    "    damping: 5 N*s/m\n"
    "loads:\n"
    "  - {name: push, type: force, body: bone2, direction: [0, 0, 1],\n"
    "     magnitude: {type: sine, amplitude: 3 N, frequency: 50 Hz}}\n";

}  // namespace

// A study edits typed parameters of the parsed spec — a law's stiffness, a tissue's damping, a
// time function's amplitude — instead of YAML text: the run is, bit for bit, the run of the
// edited file.
TEST(TissueTypes, ATypedEditOfTheSpecRunsAsTheEditedFile) {
  std::string text = TwoBodies(kLigamentAndPush);
  text.replace(text.find("t_end: 0.01 s"), 13, "t_end: 50 ms");
  CaseSpec edited = ParseCaseString(text, "example.yaml", MJM_SOURCE_DIR);
  LigamentSpec& lig = edited.tissues.at(0).Params<LigamentSpec>();
  EXPECT_EQ(lig.law.law.kind, ForceLawSpec::Kind::kBlankevoort);
  lig.law.law.stiffness *= 2;                  // 4000 N
  lig.damping = 8;                             // [N·s/m]
  edited.loads.at(0).magnitude.amplitude = 5;  // [N]
  EXPECT_THROW(edited.tissues.at(0).Params<MuscleSpec>(), std::bad_any_cast);

  std::string by_hand = text;
  by_hand.replace(by_hand.find("stiffness: 2000 N"), 17, "stiffness: 4000 N");
  by_hand.replace(by_hand.find("damping: 5 N*s/m"), 16, "damping: 8 N*s/m");
  by_hand.replace(by_hand.find("amplitude: 3 N"), 14, "amplitude: 5 N");
  const std::vector<double> a = Trajectory(edited);
  const std::vector<double> b =
      Trajectory(ParseCaseString(by_hand, "example.yaml", MJM_SOURCE_DIR));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 10u);
  EXPECT_EQ(a, b);
  // and the edit changed the run
  EXPECT_NE(a, Trajectory(ParseCaseString(text, "example.yaml", MJM_SOURCE_DIR)));
}

// The energy balance of every type, from its page's example: bone2 thrown (velocity and spin)
// under gravity, adaptive Dormand–Prince at tight tolerances; kinetic + potential + dissipated
// − work in (gravity, and the muscle's active work) stays constant. A new type is covered
// without an edit here.
TEST(TissueTypes, EveryTypeKeepsTheEnergyBalanceInItsExample) {
  for (const TissueType& type : TissueTypes()) {
    std::string text = TwoBodies(ExampleOnPage(ReadText(PagePath(type))));
    text.replace(text.find("settings: {t_end: 0.01 s, integrator: rk4, dt: 0.1 ms}"), 54,
                 "gravity: [0, 0, -9.81 m/s^2]\n"
                 "settings: {t_end: 0.1 s, integrator: dopri5, dt: 0.1 ms, rtol: 1e-10, "
                 "atol: 1e-12, dt_max: 1 ms}");
    text.replace(text.find("position: [0, 0, 50 mm]}"), 24,
                 "position: [0, 0, 50 mm], velocity: [0.1, -0.05, 0.2], "
                 "angular_velocity: [1, 2, -0.5]}");
    const Model m = Compile(ParseCaseString(text, "example.yaml", MJM_SOURCE_DIR));
    Data d(m);
    mjm::test::Recorder rec([](const Model&, const Data&) { return std::vector<double>{}; });
    const RunResult r = Simulate(m, d, rec, {});
    EXPECT_EQ(r.status, "completed") << type.name << ": " << r.message;
    EXPECT_GT(r.energy.scale, 0) << type.name;
    EXPECT_LT(r.energy.max_drift, 1e-7 * r.energy.scale)
        << type.name << ": drift " << r.energy.max_drift << " J of " << r.energy.scale << " J";
    EXPECT_GE(r.energy.dissipated, 0) << type.name;
  }
}
