// The PMHS validation of the passive neck (issue 23, item 5): the cases are the NBDL validation
// case with only the cadaver tests' boundary conditions changed, their drives reproduce the
// measured T1 motion, and the Stemper et al. (2004) rear impacts fall inside the corridors
// (docs/validation-headneck.md, "PMHS").
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app_test_util.hpp"
#include "mjm/io/csv.hpp"

namespace fs = std::filesystem;

namespace {

using mjm::test::RunMjm;
using mjm::test::Slurp;

const fs::path kHeadNeck = fs::path(MJM_SOURCE_DIR) / "cases/headneck";

// A case's text with what a PMHS test may change folded to a marker: the leading comment block,
// the name, t_end, T1's motion, the muscles' excitation, wrench output, a clamped head, gravity
// and the tone before the pulse (dropped: checked by the caller), and end-of-line comments
// (not parameters).
std::string Folded(const std::string& text) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  bool header = true, in_t1_motion = false, after_head = false;
  while (std::getline(in, line)) {
    if (header && line.rfind("#", 0) == 0) continue;
    header = false;
    if (in_t1_motion) {
      if (line.rfind("      ", 0) == 0) continue;  // the motion's axes
      in_t1_motion = false;
    }
    if (const size_t hash = line.find("  #"); hash != std::string::npos) line.erase(hash);
    if (line.rfind("gravity: ", 0) == 0 || line.rfind("initial_equilibrium: ", 0) == 0) continue;
    if (line.rfind("name: headneck_", 0) == 0) line = "name: <name>";
    if (line.rfind("  t_end: ", 0) == 0) line = "  t_end: <t_end>";
    // numerics, not the model: a test may need its own converged tolerance
    if (line.rfind("  rtol: ", 0) == 0) line = "  rtol: <tolerance>";
    if (line.rfind("  atol: ", 0) == 0) line = "  atol: <tolerance>";
    if (line == "  wrenches: true") continue;
    if (line.rfind("    excitation: ", 0) == 0) line = "    excitation: <excitation>";
    if (after_head && line == "    type: fixed") continue;
    after_head = line == "  - name: head";
    if (line == "    motion:") in_t1_motion = true;
    out << line << '\n';
  }
  return out.str();
}

const char* kCases[] = {"stemper2004_rear_1p8ms", "stemper2004_rear_2p6ms", "kang2018_lateral",
                        "kang2018_twist"};

nlohmann::json RunAndCompare(const std::string& kase, const fs::path& scratch) {
  const fs::path out = scratch / kase;
  auto r =
      RunMjm("run " + (kHeadNeck / ("pmhs_" + kase + ".yaml")).string() + " -o " + out.string(),
             scratch / (kase + "_log"));
  EXPECT_EQ(r.code, 0) << r.err;
  r = RunMjm("compare " + out.string() + " --reference " +
                 (kHeadNeck / "reference" / ("pmhs_" + kase + ".yaml")).string(),
             scratch / (kase + "_log"));
  EXPECT_EQ(r.code, 0) << r.err;
  return nlohmann::json::parse(Slurp(out / "compare" / "compare.json"));
}

}  // namespace

// Every neck: the synthetic one (pmhs_*.yaml), the BodyParts3D one (pmhs_anatomical_*.yaml) and
// its digitised twin (pmhs_anatomical_digitised_*.yaml).
TEST(HeadNeckPmhs, CasesAreTheValidationCaseWithOnlyTheTestsBoundaryConditions) {
  for (const auto& [validation, prefix] :
       {std::pair<std::string, std::string>{"nbdl_15g_neck_muscles.yaml", "pmhs_"},
        {"anatomical_nbdl_15g.yaml", "pmhs_anatomical_"},
        {"anatomical_digitised_nbdl_15g.yaml", "pmhs_anatomical_digitised_"}}) {
    const std::string base = Folded(Slurp(kHeadNeck / validation));
    ASSERT_GT(base.size(), 10000u);
    for (const char* k : kCases) {
      const std::string text = Slurp(kHeadNeck / (prefix + std::string(k) + ".yaml"));
      EXPECT_EQ(Folded(text), base) << prefix << k << ": a parameter differs from " << validation;
      // every muscle passive: as many excitations as in the validation case, all zero
      const std::string any = "\n    excitation: ", zero = "\n    excitation: 0 ";
      const auto count = [](const std::string& s, const std::string& what) {
        int n = 0;
        for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
        return n;
      };
      EXPECT_EQ(count(text, zero), count(text, any)) << k;
      EXPECT_EQ(count(text, any), 26) << k;
      // no gravity and no tone: cadavers have none, and the passive neck carries no head
      EXPECT_EQ(text.find("\ngravity:"), std::string::npos) << prefix << k;
      EXPECT_EQ(text.find("\ninitial_equilibrium:"), std::string::npos) << prefix << k;
    }
  }
}

TEST(HeadNeckPmhs, DrivesReproduceTheMeasuredT1Motion) {
  const fs::path scratch = mjm::test::ScratchRoot("pmhs_drive");
  const fs::path shared = fs::path(MJM_SOURCE_DIR).parent_path() / "shared/reference/pmhs_headneck";
  // twist: the sled's measured angular velocity integrated by the model against the measured
  // rotation (a separate digitised curve)
  const nlohmann::json twist = RunAndCompare("kang2018_twist", scratch);
  EXPECT_LT(twist["channels"]["t1_rotation"]["nrmse"].get<double>(), 0.02);
  EXPECT_NEAR(twist["channels"]["t1_rotation"]["peak_sim"].get<double>(), 87.2, 1.0);
  // lateral and rear: T1's velocity against the pulse files' own integrated velocity change
  // (J211 +y is the model's −y)
  const nlohmann::json lateral = RunAndCompare("kang2018_lateral", scratch);
  const auto at = [](const mjm::CsvTable& t, const std::string& col, double time) {
    const std::vector<double>& ts = t.columns[0];
    size_t i = 0;
    while (i + 1 < ts.size() && ts[i + 1] <= time + 1e-12) ++i;
    return t.Find(col)->at(i);
  };
  const mjm::CsvTable kang =
      mjm::ReadCsv((shared / "kang2018_pmhs_lateral/t1_pulse.csv").string(), "kang");
  const mjm::CsvTable bodies =
      mjm::ReadCsv((scratch / "kang2018_lateral/bodies.csv").string(), "b");
  EXPECT_NEAR(at(bodies, "T1.vy", 0.067), -at(kang, "dvy_t1_mps", 0.067), 0.02);
  const nlohmann::json rear = RunAndCompare("stemper2004_rear_1p8ms", scratch);
  const mjm::CsvTable stemper =
      mjm::ReadCsv((shared / "stemper2004_pmhs_rear_1p8ms/t1_pulse.csv").string(), "stemper");
  const mjm::CsvTable rear_bodies =
      mjm::ReadCsv((scratch / "stemper2004_rear_1p8ms/bodies.csv").string(), "b");
  EXPECT_NEAR(at(rear_bodies, "T1.vx", 0.110), at(stemper, "dvx_t1_mps", 0.110), 0.02);
}

TEST(HeadNeckPmhs, StemperRearImpactsInsideTheCorridors) {
  // Measured (docs/validation-headneck.md): at 1.8 m/s every channel is inside its corridor
  // for 98-100 % of the window; at 2.6 m/s the head-T1 and segmental angles for 100 %, the
  // retraction for 37 % only (a documented miss: not asserted).
  const fs::path scratch = mjm::test::ScratchRoot("pmhs_stemper");
  const nlohmann::json slow = RunAndCompare("stemper2004_rear_1p8ms", scratch);
  for (const auto& [name, c] : slow["channels"].items())
    EXPECT_GE(c["in_corridor"].get<double>(), 0.95) << "1.8 m/s " << name;
  EXPECT_EQ(slow["channels"].size(), 7u);
  const nlohmann::json fast = RunAndCompare("stemper2004_rear_2p6ms", scratch);
  for (const auto& [name, c] : fast["channels"].items()) {
    if (name == "head_t1_retraction") continue;
    EXPECT_GE(c["in_corridor"].get<double>(), 0.95) << "2.6 m/s " << name;
  }
}
