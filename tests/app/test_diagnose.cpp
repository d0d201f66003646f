// mjm diagnose (issue 8) on data in which an effect is hidden: "measured" channels come from a
// true case that has the effect, plus Gaussian noise of a known level; the workflow gets the
// baseline case without it and must name the effect, recover its parameters and bring the
// residual to the noise level — or add nothing when there is nothing to find.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "app_test_util.hpp"
#include "mjm/forearm/surrogate.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/studies/diagnose.hpp"

namespace fs = std::filesystem;

namespace {

using mjm::test::Slurp;

fs::path Dir(const std::string& name) {
  const fs::path d = mjm::test::ScratchRoot("diagnose") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int Mjm(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(MJM_EXE) + " " + args + " >" + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

struct Noisy {
  std::string name, column;
  double sd;  // [SI]
};

// Runs the true case, adds noise to the chosen bodies.csv columns and writes measured.csv and
// the mapping measured.yaml into dir; the sd is given to the workflow only if give_sd.
// The abscissa of the measured channels when it is a driving variable: a bodies.csv column
// written noise-free, divided by factor, and declared in the given unit.
struct Abscissa {
  std::string column, model, unit;
  double factor = 1;
};

// bodies.csv of a run: its column names and its rows.
struct BodiesCsv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  size_t Column(const std::string& name) const {
    return std::find(names.begin(), names.end(), name) - names.begin();
  }
};

// Runs the case text as dir/NAME.yaml into dir/NAME/ and reads its bodies.csv.
BodiesCsv RunBodies(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / (name + ".yaml")) << text;
  BodiesCsv csv;
  EXPECT_EQ(Mjm("run -q " + (dir / (name + ".yaml")).string() + " -o " + (dir / name).string(),
                dir / (name + ".log")),
            0)
      << Slurp(dir / (name + ".log"));
  std::istringstream in(Slurp(dir / name / "bodies.csv"));
  std::string line;
  std::getline(in, line);
  {
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) csv.names.push_back(c);
  }
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    csv.rows.push_back(std::move(v));
  }
  return csv;
}

void MakeMeasured(const fs::path& dir, const std::string& truth, const std::vector<Noisy>& ch,
                  bool give_sd, unsigned seed, const Abscissa* abscissa = nullptr) {
  const BodiesCsv run = RunBodies(dir, "truth", truth);
  ASSERT_FALSE(run.rows.empty());
  std::vector<size_t> idx;
  for (const auto& c : ch) idx.push_back(run.Column(c.column));
  const size_t ia = abscissa ? run.Column(abscissa->model) : 0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::ofstream out(dir / "measured.csv");
  out.precision(12);
  out << (abscissa ? abscissa->column : "t");
  for (const auto& c : ch) out << "," << c.name;
  out << "\n";
  for (const std::vector<double>& v : run.rows) {
    out << (abscissa ? v[ia] / abscissa->factor : v[0]);
    for (size_t k = 0; k < ch.size(); ++k) out << "," << v[idx[k]] + ch[k].sd * gauss(rng);
    out << "\n";
  }
  std::ofstream m(dir / "measured.yaml");
  m << "channels:\n";
  for (const auto& c : ch) {
    m << "  - {name: " << c.name << ", file: measured.csv, value_column: " << c.name
      << ", model: " << c.column;
    // bodies.csv's angles are in degrees; the workflow reads every channel in SI
    const std::string tail = c.column.substr(c.column.size() - 3);
    const bool angle = tail == ".rx" || tail == ".ry" || tail == ".rz";
    if (angle) m << ", unit: deg";
    if (give_sd) m << ", sd: \"" << c.sd << (angle ? " deg\"" : "\"");
    if (abscissa)
      m << ",\n     abscissa: {column: " << abscissa->column << ", unit: " << abscissa->unit
        << ", model: " << abscissa->model << "}";
    m << "}\n";
  }
}

nlohmann::json Diagnose(const fs::path& dir, const std::string& base,
                        const std::string& extra = "") {
  std::ofstream(dir / "base.yaml") << base;
  const int code =
      Mjm("diagnose " + (dir / "base.yaml").string() + " --measured " +
              (dir / "measured.yaml").string() + " -o " + (dir / "out").string() + " " + extra,
          dir / "diagnose.log");
  EXPECT_EQ(code, 0) << Slurp(dir / "diagnose.log");
  return nlohmann::json::parse(Slurp(dir / "out" / "diagnosis.json"));
}

// the final value of an added effect's parameter (refitted with the effects added after it)
double Param(const nlohmann::json& added, const std::string& name) {
  for (const auto& p : added["final_parameters"])
    if (p["name"] == name) return p["value"].get<double>();
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

double Sigma(const nlohmann::json& added, const std::string& name) {
  for (const auto& p : added["parameters"])
    if (p["name"] == name) return p["sigma"].get<double>();
  return 0;
}

const std::string kPendulum =
    Slurp(std::string(MJM_SOURCE_DIR) + "/cases/examples/spring_pendulum.yaml");
const std::string kDamping = "damping: 0.8 N*s/m";

// A 0.5 kg block pulled by a smooth periodic force through ligament 'lig' (its law and slack
// given by law_lines) beside a soft guide spring.
std::string LigamentBlock(const std::string& law_lines) {
  return "mjm: 1\n"
         "name: ligament_block\n"
         "settings: {t_end: 1 s, integrator: rk4, dt: 0.1 ms}\n"
         "output: {dt: 2 ms}\n"
         "bodies:\n"
         "  - {name: ground, type: fixed}\n"
         "  - {name: block, mass: 0.5 kg, inertia: [1e-4, 1e-4, 1e-4], position: \"0 0 -50 mm\"}\n"
         "tissues:\n"
         "  - name: lig\n"
         "    type: ligament\n"
         "    path: [{body: ground, point: [0, 0, 0]}, {body: block, point: [0, 0, 0]}]\n" +
         law_lines +
         "  - {name: guide, type: spring_dashpot, body1: ground, point1: [0, 0, 0], body2: block,\n"
         "     point2: [0, 0, 0], stiffness: 50 N/m, damping: 20 N*s/m}\n"
         "loads:\n"
         "  - {name: pull, type: force, body: block, direction: [0, 0, -1],\n"
         "     magnitude: {type: sine, amplitude: 20 N, frequency: 2 Hz, phase: -90 deg, offset: "
         "20 N}}\n";
}

// the last iteration says the residual is within the noise, and each channel is within 2 SD at
// least 90 % of the time after
void ExpectGapClosed(const nlohmann::json& j) {
  EXPECT_EQ(j["iterations"].back()["verdict"],
            "no significant disagreement: the residual is within the noise");
  for (const auto& g : j["gap"]) {
    EXPECT_GE(g["after"]["within_2sd"].get<double>(), 0.9) << g["channel"];
    EXPECT_LT(g["after"]["nrmse"].get<double>(), g["before"]["nrmse"].get<double>() / 5)
        << g["channel"];
  }
}

TEST(Diagnose, HiddenDampingIsNamedAndFitted) {
  // truth: the example pendulum (0.8 N s/m); baseline: the same without damping; the noise level
  // is not given and must be estimated from the data
  const fs::path dir = Dir("damping");
  MakeMeasured(dir, kPendulum, {{"z", "bob.z", 1e-3}, {"x", "bob.x", 1e-3}}, false, 1);
  const auto j = Diagnose(dir, Replace(kPendulum, kDamping, "damping: 0 N*s/m"));
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  const auto& a = j["added"][0];
  EXPECT_EQ(a["id"], "damping:spring_dashpot");
  const double c = Param(a, "damping");
  EXPECT_NEAR(c, 0.8, 0.02);                     // 2.5 %
  EXPECT_NEAR(c, 0.8, 5 * Sigma(a, "damping"));  // and consistent with its own uncertainty
  ExpectGapClosed(j);
  // the noise was estimated, within 20 % of the truth
  for (const auto& l : j["iterations"][0]["located"]) {
    EXPECT_TRUE(l["noise_estimated"].get<bool>());
    EXPECT_NEAR(l["noise"].get<double>(), 1e-3, 2e-4);
  }
  // the diagnosed case is written beside the case, runs, and carries the fitted value
  const fs::path diagnosed = dir / "base.diagnosed.yaml";
  ASSERT_TRUE(fs::exists(diagnosed));
  char value[40];  // as written: the shortest exact form
  std::snprintf(value, sizeof value, "%.15g", c);
  if (std::strtod(value, nullptr) != c) std::snprintf(value, sizeof value, "%.17g", c);
  EXPECT_NE(Slurp(diagnosed).find(std::string("damping: ") + value + " N*s/m"), std::string::npos);
  EXPECT_EQ(
      Mjm("run -q " + diagnosed.string() + " -o " + (dir / "rerun").string(), dir / "rerun.log"),
      0);
  EXPECT_TRUE(fs::exists(dir / "out" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "out" / "z.svg"));
}

TEST(Diagnose, NegativeControlAddsNothing) {
  const fs::path dir = Dir("control");
  MakeMeasured(dir, kPendulum, {{"z", "bob.z", 1e-3}, {"x", "bob.x", 1e-3}}, true, 2);
  const auto j = Diagnose(dir, kPendulum);
  EXPECT_TRUE(j["added"].empty()) << j.dump(1);
  ASSERT_EQ(j["iterations"].size(), 1u);
  EXPECT_EQ(j["iterations"][0]["verdict"],
            "no significant disagreement: the residual is within the noise");
  EXPECT_FALSE(fs::exists(dir / "base.diagnosed.yaml"));
}

TEST(Diagnose, APeriodicDisagreementIsLocatedWithItsPeriod) {
  // the measured z carries, besides noise, a 0.25 s oscillation of 10 noise levels that no model
  // has (a vibrating sensor mount, say): the residual's structure must say periodic, 0.25 s
  const fs::path dir = Dir("periodic");
  MakeMeasured(dir, kPendulum, {{"z", "bob.z", 1e-3}}, true, 4);
  const std::string csv = Slurp(dir / "measured.csv");
  std::istringstream in(csv);
  std::ostringstream out;
  out.precision(12);
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) {
    const size_t comma = line.find(',');
    const double t = std::stod(line.substr(0, comma)), z = std::stod(line.substr(comma + 1));
    out << t << "," << z + 10e-3 * std::sin(2 * M_PI * t / 0.25) << "\n";
  }
  std::ofstream(dir / "measured.csv") << out.str();
  const auto j = Diagnose(dir, kPendulum, "--max-effects 1");
  const auto& st = j["iterations"][0]["located"][0]["structure"];
  EXPECT_TRUE(st["periodic"].get<bool>()) << st.dump();
  EXPECT_NEAR(st["period"].get<double>(), 0.25, 0.0125) << st.dump();  // 5 %
  // --max-effects 0 locates the disagreement and fits nothing: its "final" location is the one
  // the first iteration made before any candidate (the same case and data)
  const auto j0 = Diagnose(dir, kPendulum, "--max-effects 0 --overwrite");
  EXPECT_TRUE(j0["iterations"].empty());
  EXPECT_TRUE(j0["final"]["significant"].get<bool>());
  EXPECT_EQ(j0["final"]["rms_over_noise"], j["iterations"][0]["rms_over_noise"]);
  EXPECT_EQ(j0["final"]["located"], j["iterations"][0]["located"]);
  // report.md: the gap table's rows are consecutive (an image line between them ends a table)
  const std::string report = Slurp(dir / "out" / "report.md");
  const size_t table = report.find("| z |"), image = report.find("![z](z.svg)");
  ASSERT_NE(table, std::string::npos) << report;
  EXPECT_LT(table, image) << report;
  EXPECT_NE(report.find("## Where it ends"), std::string::npos) << report;
  // and the negative control's residual (noise only) is not periodic
  const fs::path d2 = Dir("aperiodic");
  MakeMeasured(d2, kPendulum, {{"z", "bob.z", 1e-3}}, true, 4);
  const auto j2 = Diagnose(d2, kPendulum);
  EXPECT_FALSE(j2["iterations"][0]["located"][0]["structure"]["periodic"].get<bool>());
}

TEST(Diagnose, HiddenToeRegionOfALigamentIsFound) {
  // a block pulled by a smooth periodic force through a ligament: the truth has Blankevoort's
  // toe region (transition strain 0.04), the baseline the same stiffness linear from slack
  const std::string base = LigamentBlock(
      "    law: {type: linear, stiffness: 2000 N, variable: strain}\n"
      "    reference_strain: 0\n");
  const fs::path dir = Dir("toe");
  MakeMeasured(dir,
               Replace(base, "{type: linear, stiffness: 2000 N, variable: strain}",
                       "{type: blankevoort, stiffness: 2000 N, transition_strain: 0.04}"),
               {{"z", "block.z", 0.05e-3}}, true, 3);
  const auto j = Diagnose(dir, base);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "toe_region:lig");
  EXPECT_NEAR(Param(j["added"][0], "transition_strain"), 0.04, 0.001);
  ExpectGapClosed(j);
}

TEST(Diagnose, HiddenSlackLengthErrorOfALigamentIsFound) {
  // the same block on a ligament whose slack length the case gives: the truth's ligament is
  // 1.5 mm slacker (51.5 against 50 mm) than the baseline's
  const std::string base = LigamentBlock(
      "    law: {type: linear, stiffness: 40 N/mm}\n"
      "    slack_length: 50 mm\n");
  const fs::path dir = Dir("slack_length");
  MakeMeasured(dir, Replace(base, "slack_length: 50 mm", "slack_length: 51.5 mm"),
               {{"z", "block.z", 0.05e-3}}, true, 3);
  const auto j = Diagnose(dir, base);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "slack:lig");
  EXPECT_NEAR(Param(j["added"][0], "slack_length_offset"), 1.5e-3, 0.02e-3);  // 1.3 %
  ExpectGapClosed(j);
}

// (This one and the articular-contact one below are left out of the sanitizer build, 99 s and
// 146 s there: optimised_only_test_app in tests/CMakeLists.txt.)
// Seed 000's story: the forearm's ulna sways (rz) and slides (y) at the elbow; the baseline holds
// the humero-ulnar joint rigid in both. Forward selection names both axes (the slide first, then
// the sway with the slide refitted); a stiffness fitted to its compliant end means "free". The
// 50 ms transient grows with time, so the window is cut into 10 blocks (fit on the even,
// validate on the odd) instead of halves.
TEST(Diagnose, HiddenSwayAndAxialSlideOfTheUlnaAreBothNamed) {
  const std::string truth =
      Slurp(std::string(MJM_SOURCE_DIR) + "/cases/forearm/multibody_torque_step.yaml");
  const std::string base =
      Replace(truth,
              "stiffness: [\"1e6 N/m\", \"37.5 N/m\", \"1e6 N/m\", \"1000 N*m/rad\", \"1000 "
              "N*m/rad\", \"0.01175 N*m/rad\"]",
              "stiffness: [\"1e6 N/m\", \"1e6 N/m\", \"1e6 N/m\", \"1000 N*m/rad\", \"1000 "
              "N*m/rad\", \"1000 N*m/rad\"]");
  const fs::path dir = Dir("forearm");
  MakeMeasured(
      dir, truth,
      {{"sway", "ulna.rz", 0.5e-3}, {"slide", "ulna.y", 0.5e-6}, {"pronation", "radius.ry", 0.02}},
      true, 7);
  std::ofstream(dir / "measured.yaml", std::ios::app) << "split_blocks: 10\n";
  const auto j = Diagnose(dir, base);
  ASSERT_GE(j["added"].size(), 2u) << j.dump(1);
  std::set<std::string> ids = {j["added"][0]["id"], j["added"][1]["id"]};
  EXPECT_EQ(ids, (std::set<std::string>{"dof:humero_ulnar.y", "dof:humero_ulnar.rz"})) << j.dump(1);
  // the stiffnesses: both far on the compliant side of the rigid baseline (10^6 N/m, 10^3
  // N*m/rad) — their values are not identifiable from a 50 ms torque step: seed 000's c_s and
  // c_theta act on a time scale of a second (sqrt(c_s / m_ulna) = 6 rad/s), so inertia and the
  // loop's kinematics set the sway and slide, and a softer joint fits as well
  for (const auto& a : j["added"]) {
    const double v = Param(a, "log10_stiffness");
    if (a["id"] == "dof:humero_ulnar.y") {
      EXPECT_LT(v, 3.0);  // truth log10 37.5 = 1.57
    } else if (a["id"] == "dof:humero_ulnar.rz") {
      EXPECT_LT(v, -1.0);  // truth log10 0.01175 = -1.93
    }
  }
  EXPECT_LT(j["added"].back()["rms_over_noise_after"].get<double>(), 1.2);
  ExpectGapClosed(j);
}

// A bar on a hinge-like bushing (soft about z) swung ±40° by a sine torque.
const std::string kHinge = R"(mjm: 1
name: hinge
settings: {t_end: 2 s, integrator: dopri5, dt: 0.1 ms, rtol: 1e-8, atol: 1e-10}
output: {dt: 5 ms}
bodies:
  - {name: ground, type: fixed}
  - {name: bar, mass: 1 kg, inertia: [3e-3, 3e-3, 5e-3]}
tissues:
  - name: hinge
    type: bushing
    body1: ground
    body2: bar
    stiffness: ["1e5 N/m", "1e5 N/m", "1e5 N/m", "100 N*m/rad", "100 N*m/rad", "0.5 N*m/rad"]
    damping: ["10 N*s/m", "10 N*s/m", "10 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "0.01 N*m*s/rad"]
loads:
  - {name: twist, type: torque, body: bar, direction: [0, 0, 1],
     magnitude: {type: sine, amplitude: 0.4 N*m, frequency: 1 Hz}}
)";

TEST(Diagnose, HiddenJointLimitIsNamedWithItsAngle) {
  // a bar on a hinge-like bushing (soft about z) swung ±40° by a sine torque; the truth's joint
  // meets a passive limit (1 N·m at ±20°, rate 20/rad), the baseline's does not
  const std::string& base = kHinge;
  const std::string limit =
      R"(  - {name: stop, type: joint_limit, body1: ground, body2: bar, axis: [0, 0, 1],
     lower: -20 deg, upper: 20 deg, k_lower: 1 N*m, rate_lower: 20, k_upper: 1 N*m,
     rate_upper: 20}
loads:)";
  const fs::path dir = Dir("limit");
  MakeMeasured(dir, Replace(base, "loads:", limit), {{"angle", "bar.rz", 0.2}}, true, 9);
  const auto j = Diagnose(dir, base);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "limit:hinge.rz");
  EXPECT_NEAR(Param(j["added"][0], "limit"), 20 * M_PI / 180, 1 * M_PI / 180);  // 1°
  EXPECT_NEAR(Param(j["added"][0], "log10_rate"), std::log10(20.0), 0.1);       // 26 %
  // the two parameters' correlation matrix is reported: symmetric, unit diagonal
  const auto& corr = j["added"][0]["correlation"];
  ASSERT_EQ(corr.size(), 2u);
  EXPECT_NEAR(corr[0][0].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(corr[0][1].get<double>(), corr[1][0].get<double>(), 1e-12);
  EXPECT_LT(std::abs(corr[0][1].get<double>()), 0.99);
  ExpectGapClosed(j);
}

// The hinge of the joint-limit scenario, swung by the same sine torque; the truth's joint has dry
// friction (0.03 N·m), the baseline's none. Viscous damping of the bushing, a joint limit, a
// mass error and gravity are the other candidates. The truth is regularised as the candidate
// is, at 5 % of the joint's peak rate in the baseline, computed here from the baseline's
// bodies.csv (0.56 rad/s): with the truth at 0.1 rad/s the candidate's fit left 18 % of
// the samples outside 2 SD.
TEST(Diagnose, HiddenJointFrictionIsNamedWithItsTorque) {
  const std::string& base = kHinge;
  const fs::path dir = Dir("friction");
  const BodiesCsv baseline = RunBodies(dir, "baseline", base);
  const size_t wz = baseline.Column("bar.wz");  // about z (world; the ground does not move)
  ASSERT_LT(wz, baseline.names.size());
  ASSERT_FALSE(baseline.rows.empty());
  double peak = 0;
  for (const std::vector<double>& v : baseline.rows) peak = std::max(peak, std::abs(v[wz]));
  char slip[32];
  std::snprintf(slip, sizeof slip, "%.2g rad/s", 0.05 * peak);
  const std::string friction =
      R"(  - {name: rub, type: joint_friction, body1: ground, body2: bar, axis: [0, 0, 1],
     torque: 0.03 N*m, slip_rate: )" +
      std::string(slip) + R"(}
loads:)";
  MakeMeasured(dir, Replace(base, "loads:", friction), {{"angle", "bar.rz", 0.2}}, true, 13);
  const auto j = Diagnose(dir, base);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "friction:hinge.rz");
  for (const auto& c : j["candidates"]) {
    if (c["id"] != "friction:hinge.rz") continue;
    EXPECT_NE(c["meaning"].get<std::string>().find(std::string("slip rate of ") + slip),
              std::string::npos)
        << c["meaning"];
  }
  EXPECT_NEAR(Param(j["added"][0], "log10_torque"), std::log10(0.03), 0.02);  // 5 %
  ExpectGapClosed(j);
}

// The hinge of the joint-limit scenario; the truth's bushing damps 4 times as much as the
// baseline's (all six coefficients: about z 0.04 N·m·s/rad, a damping ratio 0.4 on its
// 0.5 N·m/rad and 5e-3 kg·m² instead of 0.1). Its joint limit, friction, a mass error and
// gravity are the other candidates. The bushing's one factor is named and fitted to the truth's 4;
// the comparison channel leaves the translations' coefficients unobserved, so only the factor on
// all six can be asked.
TEST(Diagnose, HiddenBushingDampingIsNamedWithItsFactor) {
  const std::string& base = kHinge;
  const std::string truth = Replace(
      base,
      R"(damping: ["10 N*s/m", "10 N*s/m", "10 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "0.01 N*m*s/rad"])",
      R"(damping: ["40 N*s/m", "40 N*s/m", "40 N*s/m", "0.2 N*m*s/rad", "0.2 N*m*s/rad", "0.04 N*m*s/rad"])");
  ASSERT_NE(truth, base);
  const fs::path dir = Dir("bushing_damping");
  MakeMeasured(dir, truth, {{"angle", "bar.rz", 0.2}}, true, 17);
  const auto j = Diagnose(dir, base);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "damping:bushing");
  EXPECT_NEAR(Param(j["added"][0], "factor"), 4.0, 0.2);  // 5 %, as the friction test (3.9991 seen)
  std::printf("[measured] bushing damping factor = %.5g (truth 4)\n",
              Param(j["added"][0], "factor"));
  // the diagnosed case carries the scaled coefficients: z's 0.01 N·m·s/rad times the factor
  const std::string diagnosed = Slurp(dir / "base.diagnosed.yaml");
  const size_t z = diagnosed.find("damping: [");
  ASSERT_NE(z, std::string::npos) << diagnosed;
  const std::string line = diagnosed.substr(z, diagnosed.find('\n', z) - z);
  const size_t last = line.rfind(", ") + 2;
  const std::string rz = line.substr(last);
  EXPECT_NEAR(std::strtod(rz.c_str() + (rz[0] == '"' ? 1 : 0), nullptr),
              0.01 * Param(j["added"][0], "factor"), 1e-12)
      << line;
  ExpectGapClosed(j);
}

// A 20 mm ball (mesh) hangs on a soft spring above a fixed 40 mm ball (mesh) and drops 1 mm
// onto it: in the truth the two surfaces meet (penalty contact, 3·10⁹ Pa/m), in the baseline the
// ball passes through and sinks to where the spring holds it. Spring damping, rest length and
// mass are the other candidates (a shorter rest length also holds the ball up, but not at a
// surface).
TEST(Diagnose, HiddenArticularContactIsNamedWithItsStiffness) {
  const std::string geo = std::string(MJM_SOURCE_DIR) + "/cases/geometry/";
  const std::string base = R"(mjm: 1
name: ball_on_spring
gravity: [0, 0, "-9.80665 m/s^2"]
settings: {t_end: 0.15 s, integrator: dopri5, dt: 0.1 ms, rtol: 1e-6, atol: 1e-9, dt_max: 1 ms}
output: {dt: 1 ms}
bodies:
  - {name: base, type: fixed, geometry: {mesh: )" +
                           geo + R"(ball_r40.stl}}
  - {name: ball, position: "0 0 61 mm", geometry: {mesh: )" +
                           geo + R"(ball_r20.stl, density: 1850 kg/m^3}}
  - {name: anchor, type: fixed, position: "0 0 161 mm"}
tissues:
  - {name: spring, type: spring_dashpot, body1: anchor, point1: [0, 0, 0], body2: ball,
     point2: [0, 0, 0], stiffness: 20 N/m, damping: 0.2 N*s/m, rest_length: 100 mm}
)";
  const std::string contact = R"(contacts:
  - {name: cartilage, body1: ball, body2: base, law: penalty, stiffness: 3e9 N/m^3}
)";
  const fs::path dir = Dir("contact");
  MakeMeasured(dir, base + contact, {{"height", "ball.z", 2e-5}}, true, 17);
  const auto j = Diagnose(dir, base);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "contact:base-ball");
  EXPECT_NEAR(Param(j["added"][0], "log10_stiffness"), std::log10(3e9), 0.02);  // 5 %
  ExpectGapClosed(j);
}

// Two bars in series on hinges (soft about z), the outer one twisted by a torque rising over 3 s.
const std::string kTwoBars = R"(mjm: 1
name: two_bars
settings: {t_end: 3 s, integrator: dopri5, dt: 0.1 ms, rtol: 1e-8, atol: 1e-10}
output: {dt: 10 ms}
bodies:
  - {name: ground, type: fixed}
  - {name: inner, mass: 1 kg, inertia: [3e-3, 3e-3, 5e-3]}
  - {name: outer, mass: 1 kg, inertia: [3e-3, 3e-3, 5e-3]}
tissues:
  - name: hinge1
    type: bushing
    body1: ground
    body2: inner
    stiffness: ["1e5 N/m", "1e5 N/m", "1e5 N/m", "100 N*m/rad", "100 N*m/rad", "2 N*m/rad"]
    damping: ["10 N*s/m", "10 N*s/m", "10 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "0.02 N*m*s/rad"]
  - name: hinge2
    type: bushing
    body1: inner
    body2: outer
    stiffness: ["1e5 N/m", "1e5 N/m", "1e5 N/m", "100 N*m/rad", "100 N*m/rad", "2 N*m/rad"]
    damping: ["10 N*s/m", "10 N*s/m", "10 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "0.02 N*m*s/rad"]
loads:
  - {name: twist, type: torque, body: outer, direction: [0, 0, 1],
     magnitude: {type: smooth_step, start: 0 s, end: 3 s, to: 1.5 N*m}}
)";

// A driving variable as the abscissa: two bars in series on hinges (soft about z), the outer one
// twisted by a slowly rising torque; measured, the inner bar's angle against the outer bar's (in
// degrees, the way seed 000 gives the ulna's sway against the pronation angle). The truth's
// outer hinge meets a passive limit at ±15°, so beyond it the inner bar takes the rotation; and
// the truth was twisted twice as slowly as the model, so a comparison at equal times would be
// meaningless while one at equal outer-bar angles is not.
TEST(Diagnose, ADrivingVariableAsTheAbscissaLocatesAndNamesTheHiddenLimit) {
  const std::string& base = kTwoBars;
  std::string truth = Replace(base, "t_end: 3 s", "t_end: 6 s");
  truth = Replace(truth, "end: 3 s", "end: 6 s");
  truth = Replace(
      truth,
      "loads:", R"(  - {name: stop, type: joint_limit, body1: inner, body2: outer, axis: [0, 0, 1],
     lower: -15 deg, upper: 15 deg, k_lower: 1 N*m, rate_lower: 20, k_upper: 1 N*m,
     rate_upper: 20}
loads:)");
  const fs::path dir = Dir("abscissa");
  const Abscissa phi{"outer_angle", "outer.rz", "deg", 1.0};  // bodies.csv has degrees
  MakeMeasured(dir, truth, {{"inner_angle", "inner.rz", 0.3}}, true, 21, &phi);
  const auto j = Diagnose(dir, base);
  const auto& located = j["iterations"][0]["located"][0];
  EXPECT_EQ(located["abscissa"], "outer.rz");
  ASSERT_FALSE(located["windows"].empty());
  // where the limit bites: quasi-statically (k₁ = k₂ = 2 N·m/rad) the truth's inner bar turns
  // L(θ₂)/4 more than the baseline's at equal outer angle θ = 2θ₂ + L/2, L = e^{−20(15° − θ₂)};
  // L/4 reaches 3 noise levels (0.9°) at θ = 15.9°, and a window needs 5 samples beyond it
  const double from = located["windows"][0]["from"].get<double>() * 180 / M_PI;
  EXPECT_GT(from, 15.9);
  EXPECT_LT(from, 20.0);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "limit:hinge2.rz");
  EXPECT_NEAR(Param(j["added"][0], "limit"), 15 * M_PI / 180, 1 * M_PI / 180);  // 1°
  ExpectGapClosed(j);
  EXPECT_NE(Slurp(dir / "out" / "inner_angle.svg").find("outer.rz [deg]"), std::string::npos);
}

// Both hinges of the two bars meet the same passive limit (±15°, 1 N·m there, rate 20/rad),
// twisted in 3 s; measured: both bars' angles. Offered each hinge's limit and the group
// "limit:hinge1+hinge2.rz" (one limit and rate at both), the group is named: a limit at one
// hinge leaves the other's over-rotation, and the group has no more parameters than either.
TEST(Diagnose, AGroupedCandidateSharesItsParametersAcrossJointsAndIsNamedWhenAllMeetIt) {
  const std::string& base = kTwoBars;
  const std::string stops =
      R"(  - {name: stop1, type: joint_limit, body1: ground, body2: inner, axis: [0, 0, 1],
     lower: -15 deg, upper: 15 deg, k_lower: 1 N*m, rate_lower: 20, k_upper: 1 N*m,
     rate_upper: 20}
  - {name: stop2, type: joint_limit, body1: inner, body2: outer, axis: [0, 0, 1],
     lower: -15 deg, upper: 15 deg, k_lower: 1 N*m, rate_lower: 20, k_upper: 1 N*m,
     rate_upper: 20}
loads:)";
  const fs::path dir = Dir("grouped");
  MakeMeasured(dir, Replace(base, "loads:", stops),
               {{"inner_angle", "inner.rz", 0.3}, {"outer_angle", "outer.rz", 0.3}}, true, 5);
  const auto j = Diagnose(dir, base, "--effects limit,limit:hinge1+hinge2.rz");
  std::set<std::string> offered;
  for (const auto& c : j["candidates"]) offered.insert(c["id"].get<std::string>());
  EXPECT_EQ(offered, (std::set<std::string>{"limit:hinge1.rz", "limit:hinge2.rz",
                                            "limit:hinge1+hinge2.rz"}));
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "limit:hinge1+hinge2.rz");
  EXPECT_NEAR(Param(j["added"][0], "limit"), 15 * M_PI / 180, 1 * M_PI / 180);  // 1°
  EXPECT_NEAR(Param(j["added"][0], "log10_rate"), std::log10(20.0), 0.1);
  ExpectGapClosed(j);
  // the diagnosed case has both stops, with the one fitted limit
  const std::string diagnosed = Slurp(dir / "base.diagnosed.yaml");
  EXPECT_NE(diagnosed.find("limit_hinge1_rz"), std::string::npos);
  EXPECT_NE(diagnosed.find("limit_hinge2_rz"), std::string::npos);
  // a member the case does not have: one line, no diagnosis
  std::ofstream(dir / "base.yaml") << base;
  const int code = Mjm("diagnose " + (dir / "base.yaml").string() + " --measured " +
                           (dir / "measured.yaml").string() + " -o " + (dir / "bad").string() +
                           " --effects limit:hinge1+hinge3.rz",
                       dir / "bad.log");
  EXPECT_EQ(code, 2);
  EXPECT_NE(Slurp(dir / "bad.log").find("'limit:hinge3.rz' is not a candidate here"),
            std::string::npos)
      << Slurp(dir / "bad.log");
}

TEST(Diagnose, TheBaselinesOwnParametersAreRefittedWithTheCandidates) {
  // truth: the example pendulum; baseline: without damping AND with its spring 4 % too stiff.
  // With the spring's stiffness declared free (`refit:`), the damping is still the one effect
  // named and fitted, and the stiffness comes back to the truth's.
  const std::string truth = kPendulum;  // spring 0.2 N/mm = 200 N/m
  const double k = 200;
  const std::string base = Replace(Replace(truth, kDamping, "damping: 0 N*s/m"),
                                   "stiffness: 0.2 N/mm", "stiffness: 208 N/m");
  const fs::path dir = Dir("refit");
  MakeMeasured(dir, truth, {{"z", "bob.z", 1e-3}, {"x", "bob.x", 1e-3}}, true, 3);
  std::ofstream(dir / "measured.yaml", std::ios::app)
      << "refit:\n  - {path: tissues.spring.stiffness, unit: N/m, min: " << 0.8 * k
      << ", max: " << 1.2 * k << ", initial: " << 1.04 * k << "}\n";
  const auto j = Diagnose(dir, base);
  ASSERT_TRUE(j.contains("refit")) << j.dump(1);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "damping:spring_dashpot");
  EXPECT_NEAR(Param(j["added"][0], "damping"), 0.8, 0.02);
  EXPECT_NEAR(j["refit"]["final_parameters"][0]["value"].get<double>(), k, 0.002 * k);  // 0.2 %
  ExpectGapClosed(j);
}

TEST(Diagnose, TwoHiddenEffectsAreBothFound) {
  // damping and a heavier bob (1.3 kg) hidden together; the larger disagreement comes first
  const fs::path dir = Dir("two");
  MakeMeasured(dir, Replace(kPendulum, "mass: 1 kg", "mass: 1.3 kg"),
               {{"z", "bob.z", 1e-3}, {"x", "bob.x", 1e-3}}, true, 4);
  const auto j = Diagnose(dir, Replace(kPendulum, kDamping, "damping: 0 N*s/m"));
  ASSERT_EQ(j["added"].size(), 2u) << j.dump(1);
  std::map<std::string, nlohmann::json> found;
  for (const auto& a : j["added"]) found[a["id"].get<std::string>()] = a;
  ASSERT_TRUE(found.count("damping:spring_dashpot") && found.count("mass:bob")) << j.dump(1);
  EXPECT_NEAR(Param(found["mass:bob"], "mass"), 1.3, 0.03);
  EXPECT_NEAR(Param(found["damping:spring_dashpot"], "damping"), 0.8, 0.04);
  // each addition shrinks the residual
  EXPECT_LT(j["added"][0]["rms_over_noise_after"].get<double>(),
            j["added"][0]["rms_over_noise_before"].get<double>());
  EXPECT_LT(j["added"][1]["rms_over_noise_after"].get<double>(),
            j["added"][1]["rms_over_noise_before"].get<double>());
  ExpectGapClosed(j);
}

TEST(Diagnose, HeldOutHalfUnmasksADecoy) {
  // A block hanging on a spring starts at the baseline's equilibrium; in truth the spring is
  // 4 mm shorter, so the block settles 4 mm higher for the whole run. A user-supplied decoy, a
  // constant force that stops at 0.5 s, fits the first half exactly as well (F = k ΔL) but not
  // the held-out second half: the held-out score must pick the rest length.
  const std::string base = R"(mjm: 1
name: hanging_block
gravity: [0, 0, -9.81 m/s^2]
settings: {t_end: 1 s, integrator: rk4, dt: 0.2 ms}
output: {dt: 2 ms}
bodies:
  - {name: ground, type: fixed}
  - {name: block, mass: 1 kg, inertia: [1e-3, 1e-3, 1e-3], position: "0 0 -0.10981 m"}
tissues:
  - {name: spring, type: spring_dashpot, body1: ground, point1: [0, 0, 0], body2: block,
     point2: [0, 0, 0], stiffness: 1000 N/m, damping: 10 N*s/m, rest_length: 100 mm}
loads:
  - {name: decoy, type: force, body: block, direction: [0, 0, 1],
     magnitude: {type: smooth_step, start: 0.5 s, end: 0.52 s, from: 0 N, to: 0 N}}
)";
  // the user's effect in the measured file (`effects:`) or in the case (`diagnose_effects:`)
  const std::string effect =
      "  - name: early_push\n    meaning: an upward push that lasts until 0.5 s\n"
      "    parameters: [{path: loads.decoy.magnitude.from, unit: N, min: -10, max: 10, "
      "initial: 0.5}]\n";
  for (const bool in_case : {false, true}) {
    SCOPED_TRACE(in_case ? "effect in the case" : "effect in the measured file");
    const fs::path dir = Dir(in_case ? "decoy_case" : "decoy");
    MakeMeasured(dir, Replace(base, "rest_length: 100 mm", "rest_length: 96 mm"),
                 {{"z", "block.z", 0.1e-3}}, true, 5);
    if (!in_case) std::ofstream(dir / "measured.yaml", std::ios::app) << "effects:\n" << effect;
    const auto j = Diagnose(dir, in_case ? base + "diagnose_effects:\n" + effect : base);
    ASSERT_GE(j["added"].size(), 1u) << j.dump(1);
    EXPECT_EQ(j["added"][0]["id"], "slack:spring");
    EXPECT_NEAR(Param(j["added"][0], "rest_length"), 0.096, 0.0002);
    // the decoy fitted the first half as well (AICc) but lost on the held-out half
    bool decoy_seen = false;
    for (const auto& c : j["iterations"][0]["candidates"])
      if (c["id"] == "user:early_push") {
        decoy_seen = true;
        EXPECT_LT(c["delta_aicc"].get<double>(), -10);
        EXPECT_GT(c["heldout_rms_over_noise"].get<double>(), 5);
      }
    EXPECT_TRUE(decoy_seen);
  }
}

TEST(Diagnose, HiddenLigamentDampingInTheHeadNeckModel) {
  // The NBDL 15 g case with every ligament damped (200 N s/m, Kelvin-Voigt) is the truth; the
  // baseline is the purely elastic case. When all 31 candidates were fitted (session 10), the
  // damping's held-out residual was 1.03 noise levels; the closest rivals were dry friction in
  // flexion at C5C6 (2.74) and the mass of the head (2.85), the rest 2.9-3.9. The simulations
  // are the cost, so three are in play: the true effect and its two closest rivals. With the
  // friction's slip rate at 5 % of the joint's peak rate (0.46 rad/s here; 0.1 rad/s made its
  // ODE stiff and its fit took 180 s of one core) the three fits take 34 s of CPU, 22 s on two
  // cores (session 14). Tried and not kept: a shorter window (at 150 or 200 ms the damping is
  // not yet distinguishable) and a looser integrator tolerance (rtol 1e-5: slower, the stiff
  // damped runs rejecting steps). (Left out of the sanitizer build, 141 s there, where the
  // pendulum scenarios exercise the same code: optimised_only_test_app in tests/CMakeLists.txt.)
  const std::string hn = std::string(MJM_SOURCE_DIR) + "/cases/headneck/";
  const fs::path dir = Dir("headneck");
  fs::copy(hn + "calibrated", dir / "calibrated", fs::copy_options::recursive);
  std::string base = Slurp(hn + "nbdl_15g.yaml"), truth = base;
  int damped = 0;  // after each ligament's slack_length line
  for (size_t at = 0; (at = truth.find("    slack_length: ", at)) != std::string::npos; ++damped) {
    at = truth.find('\n', at) + 1;
    truth.insert(at, "    damping: 200 N*s/m\n");
  }
  ASSERT_EQ(damped, 48);  // 8 levels × 6 ligament groups
  MakeMeasured(dir, truth, {{"hx", "head.x", 1e-3}, {"hz", "head.z", 1e-3}}, true, 6);
  const auto j =
      Diagnose(dir, base, "--max-effects 1 --effects damping:ligament,mass:head,friction:C5C6.ry");
  ASSERT_EQ(j["candidates"].size(), 3u);
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "damping:ligament");
  EXPECT_NEAR(Param(j["added"][0], "damping"), 200, 20);  // 10 %
  EXPECT_LT(j["added"][0]["rms_over_noise_after"].get<double>(), 1.2);
  // the rivals predict the held-out half far worse. The head's mass improves the fit enough
  // to be accepted (a runner-up); the friction improves AICc by 9.5 since the Mattucci
  // ligaments hold their maximum force past the curve (session 17; 10 is the bar), so it is
  // rejected: either way its held-out residual is above 2 (3.08 and 2.92 measured).
  const auto& runners = j["added"][0]["runners_up"];
  ASSERT_GE(runners.size(), 1u) << j.dump(1);
  EXPECT_EQ(runners[0]["id"], "mass:head");
  int rivals = 0;
  for (const auto& c : j["iterations"][0]["candidates"]) {
    if (c["id"] == "damping:ligament") continue;
    EXPECT_GT(c["heldout_rms_over_noise"].get<double>(), 2.0) << c["id"];
    ++rivals;
  }
  EXPECT_EQ(rivals, 2);
}

// Seed 000's story in the seed's own terms: the surrogate mechanism with Table 1's springs is the
// truth, measured as the sway and the gap along the pronation sweep (the driving variable as the
// abscissa, 37 points each, noise 0.2° and 0.02 mm); the baseline holds the sway rigid. The sway
// at the humero-ulnar joint is named and its spring recovered (only c_ϑ/c_s shapes the path, so
// with c_s kept the fit is c_ϑ itself).
TEST(Diagnose, HiddenSwayOfTheSurrogateForearmIsRecoveredAlongTheSweep) {
  const fs::path dir = Dir("surrogate");
  const std::string src = std::string(MJM_SOURCE_DIR) + "/cases/forearm/";
  fs::copy_file(src + "surrogate_seed000.yaml", dir / "truth.yaml");
  ASSERT_EQ(Mjm("run -q " + (dir / "truth.yaml").string() + " -o " + (dir / "truth").string(),
                dir / "truth.log"),
            0)
      << Slurp(dir / "truth.log");
  std::istringstream in(Slurp(dir / "truth" / "surrogate.csv"));
  std::string line;
  std::getline(in, line);  // phi_star_deg,phi_deg,s_mm,theta_deg,psi1_deg,psi2_deg,gap_mm,...
  std::mt19937_64 rng(31);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::ofstream out(dir / "sweep.csv");
  out.precision(12);
  out << "phi_deg,theta_deg,gap_mm\n";
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    out << v[1] << "," << v[3] + 0.2 * gauss(rng) << "," << v[6] + 0.02 * gauss(rng) << "\n";
  }
  out.close();
  std::ofstream(dir / "measured.yaml")
      << "channels:\n"
         "  - {name: sway, file: sweep.csv, abscissa: {column: phi_deg, unit: deg, model: phi},\n"
         "     value_column: theta_deg, unit: deg, sd: 0.2 deg, model: theta}\n"
         "  - {name: gap, file: sweep.csv, abscissa: {column: phi_deg, unit: deg, model: phi},\n"
         "     value_column: gap_mm, unit: mm, sd: 0.02 mm, model: gap}\n";
  const auto j = Diagnose(dir, Slurp(src + "diagnose/surrogate_rigid_sway.yaml"));
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "dof:humero_ulnar.sway");
  const double c_theta = std::pow(10.0, Param(j["added"][0], "log10_stiffness"));
  EXPECT_NEAR(c_theta, 11.75e-3, 0.02 * 11.75e-3);  // 2 %
  ExpectGapClosed(j);
}

// Seed 000's real data: its Table 1 gives two numbers, the largest sway of the ulna (7.6°) and
// the largest humero-ulnar gap (0.6 mm). Against the surrogate forearm with the sway held rigid
// (the ulna only slides), the workflow names the sway at the humero-ulnar joint and fits its
// spring, with Table 1's axial spring kept, to Table 1's own 11.75 N mm (the seed fitted it to
// its Fig. 12 curves). The gap model's l0 (-17.4 mm) was chosen in the case so that Table 1's
// springs give 0.6 mm, so the gap channel agrees with Table 1 by construction; the sway channel
// is the independent part (it alone would ask for a softer spring: held out, the gap is then
// missed by ~5 noise levels).
TEST(Diagnose, SeedZeroTableOneMaximaNameTheSwayAndItsStiffness) {
  const fs::path dir = Dir("seed000");
  const std::string src = std::string(MJM_SOURCE_DIR) + "/cases/forearm/diagnose/";
  for (const char* f : {"surrogate_rigid_sway.yaml", "table1_maxima.yaml", "table1_maxima.csv"})
    fs::copy_file(src + f, dir / f);
  const int code = Mjm("diagnose " + (dir / "surrogate_rigid_sway.yaml").string() + " --measured " +
                           (dir / "table1_maxima.yaml").string() + " -o " + (dir / "out").string(),
                       dir / "diagnose.log");
  ASSERT_EQ(code, 0) << Slurp(dir / "diagnose.log");
  const auto j = nlohmann::json::parse(Slurp(dir / "out" / "diagnosis.json"));
  ASSERT_EQ(j["added"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["added"][0]["id"], "dof:humero_ulnar.sway");
  const double c_theta = std::pow(10.0, Param(j["added"][0], "log10_stiffness"));  // [N m/rad]
  EXPECT_NEAR(c_theta, 11.75e-3, 0.02 * 11.75e-3);  // Table 1, within 2 %
  EXPECT_EQ(j["iterations"].back()["verdict"],
            "no significant disagreement: the residual is within the noise");
  // held out, each maximum is predicted from the c_ϑ that fits the other exactly; the same by
  // bisection on the closed-form equilibrium at φ = 90° (l₀ = −17.4 mm, σ 0.5° and 0.05 mm)
  using namespace mjm::forearm;
  const Geometry g;
  auto at_pronation = [&](double c_th) {
    Springs k;
    k.c_theta = c_th;
    return Equilibrium(g, k, M_PI / 2);
  };
  auto solve = [&](auto f) {  // c_ϑ in log space where f changes sign
    double lo = std::log(1e-5), hi = std::log(1e-1);
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f(std::exp(mid)) > 0 ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
  };
  const double th_max = 7.6 * M_PI / 180, gap_max = 0.6e-3, l0 = -17.4e-3;
  const Pose by_sway =
      at_pronation(solve([&](double c) { return std::abs(at_pronation(c).theta) - th_max; }));
  const Pose by_gap =
      at_pronation(solve([&](double c) { return Gap(at_pronation(c), l0, 0) - gap_max; }));
  const double r_gap = (Gap(by_sway, l0, 0) - gap_max) / 0.05e-3;
  const double r_sway = (std::abs(by_gap.theta) - th_max) / (0.5 * M_PI / 180);
  const double held = j["iterations"][0]["candidates"][0]["heldout_rms_over_noise"];
  EXPECT_NEAR(held, std::sqrt(0.5 * (r_gap * r_gap + r_sway * r_sway)), 0.02 * held);
  EXPECT_NE(Slurp(dir / "surrogate_rigid_sway.diagnosed.yaml").find("c_theta"), std::string::npos);
}

// Two free bodies spinning about y at constant rates (isotropic inertia, no loads: the closed
// form is theta = theta0 + omega t) and drifting along x. The measured channels, written from
// that closed form with noise, are the wheel's rotation through 1.5 turns (past the Cardan
// angles' 90 deg), twice its rotation relative to the hub from its start, and their x gap from
// its start (also as a corridor of bounds +-0.1 mm about a noisy mid-line): read through
// `model: {column, minus, twist, zero_start, scale}` they agree within the noise; read as the
// Cardan angle (wheel.ry) the first does not.
TEST(Diagnose, ChannelsReadRotationsPastNinetyDegreesAndRelativeMotion) {
  const std::string spin =
      "mjm: 1\n"
      "name: spin\n"
      "settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}\n"
      "output: {dt: 10 ms}\n"
      "bodies:\n"
      "  - {name: wheel, mass: 1 kg, inertia: [0.01, 0.01, 0.01], velocity: [1, 0, 0],\n"
      "     angular_velocity: [0, 9.42477796076938, 0]}\n"
      "  - {name: hub, mass: 1 kg, inertia: [0.01, 0.01, 0.01], position: \"0.5 0 0 m\",\n"
      "     orientation: {axis: [0, 1, 0], angle: 30 deg}, velocity: [0.2, 0, 0],\n"
      "     angular_velocity: [0, 1, 0]}\n";
  const double w_wheel = 3 * M_PI, w_hub = 1, sd_deg = 0.1, sd_gap = 1e-4;
  const fs::path dir = Dir("twist");
  {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::ofstream out(dir / "measured.csv");
    out.precision(12);
    out << "t,wheel_deg,relative_deg,gap_m,gap_lower_m,gap_upper_m,sum_m\n";
    for (int i = 0; i <= 100; ++i) {
      const double t = 0.01 * i, mid = 0.8 * t + sd_gap * gauss(rng);
      out << t << "," << w_wheel * t * 180 / M_PI + sd_deg * gauss(rng) << ","
          << 2 * (w_wheel - w_hub) * t * 180 / M_PI + sd_deg * gauss(rng) << ","
          << 0.8 * t + sd_gap * gauss(rng) << "," << mid - sd_gap << "," << mid + sd_gap << ","
          << 0.5 + 1.2 * t + sd_gap * gauss(rng) << "\n";  // wheel x t plus hub x 0.5 + 0.2 t
    }
  }
  const std::string channels =
      "  - {name: relative, file: measured.csv, value_column: relative_deg, unit: deg, sd: "
      "0.1 deg,\n"
      "     model: {column: wheel, minus: hub, twist: y, zero_start: true, scale: 2}}\n"
      "  - {name: gap, file: measured.csv, value_column: gap_m, sd: 0.1 mm,\n"
      "     model: {column: wheel.x, minus: hub.x, zero_start: true}}\n"
      // a corridor's bounds: its mid-line the value, its half-width the sd
      "  - {name: gap_corridor, file: measured.csv, lower_column: gap_lower_m,\n"
      "     upper_column: gap_upper_m, model: {column: wheel.x, minus: hub.x, zero_start: true}}\n"
      // columns added (the twist test's torsion moment: tissue + damping + contact)
      "  - {name: sum, file: measured.csv, value_column: sum_m, sd: 0.1 mm,\n"
      "     model: {column: wheel.x, plus: [hub.x]}}\n";
  std::ofstream(dir / "measured.yaml")
      << "channels:\n"
         "  - {name: wheel, file: measured.csv, value_column: wheel_deg, unit: deg, sd: 0.1 "
         "deg,\n"
         "     model: {column: wheel, twist: y}}\n" +
             channels;
  const auto j = Diagnose(dir, spin);
  EXPECT_TRUE(j["added"].empty()) << j.dump(1);
  ASSERT_EQ(j["iterations"].size(), 1u);
  EXPECT_EQ(j["iterations"][0]["verdict"],
            "no significant disagreement: the residual is within the noise");
  for (const auto& l : j["iterations"][0]["located"])
    EXPECT_LT(l["rms_over_noise"].get<double>(), 1.3) << l["channel"];  // noise alone: ~1
  // the Cardan angle turns back at 90 deg: the same data read through it disagree
  std::ofstream(dir / "measured.yaml")
      << "channels:\n"
         "  - {name: wheel, file: measured.csv, value_column: wheel_deg, unit: deg, sd: 0.1 "
         "deg,\n"
         "     model: wheel.ry}\n" +
             channels;
  const auto k = Diagnose(dir, spin, "--effects gravity --overwrite");
  ASSERT_FALSE(k["iterations"].empty());
  EXPECT_GT(k["iterations"][0]["located"][0]["rms_over_noise"].get<double>(), 100);
  // the progress lines on stderr: the baseline, the one candidate's fit as it ends, the verdict
  const std::string log = Slurp(dir / "diagnose.log");
  EXPECT_NE(log.find("diagnose: baseline: residual "), std::string::npos) << log;
  // the candidate, its fitted value, its held-out error
  const size_t fitted = log.find("diagnose: iteration 1, 1/1: gravity ");
  EXPECT_NE(fitted, std::string::npos) << log;
  EXPECT_NE(log.find(": held-out ", fitted), std::string::npos) << log;
  Diagnose(dir, spin, "--effects gravity --overwrite -q");
  EXPECT_EQ(Slurp(dir / "diagnose.log").find("diagnose: "), std::string::npos);
}

// The shipped measured files of the head-neck tests (cases/headneck/reference/*_diagnose*.yaml)
// are their `mjm compare` references read as `mjm diagnose` data: each channel, by name, reads
// the same file and the same model expression as the reference's, and its samples are the file's
// values in SI - a corridor's mid-line with its half-width (plus the margin) as the SD, recomputed
// here from the CSV.
TEST(Diagnose, ShippedMeasuredFilesAreTheirCompareReferences) {
  const fs::path ref = fs::path(MJM_SOURCE_DIR) / "cases/headneck/reference";
  const std::pair<const char*, const char*> files[] = {
      {"nbdl_15g_diagnose_kinematics.yaml", "nbdl_15g.yaml"},
      {"pmhs_stemper2004_rear_1p8ms_diagnose.yaml", "pmhs_stemper2004_rear_1p8ms.yaml"},
      {"pmhs_stemper2004_rear_2p6ms_diagnose.yaml", "pmhs_stemper2004_rear_2p6ms.yaml"},
      {"pmhs_kang2018_lateral_diagnose.yaml", "pmhs_kang2018_lateral.yaml"}};
  auto flow = [](const YAML::Node& n) {  // a model expression as one comparable string
    YAML::Emitter e;
    e << YAML::Flow << n;
    return std::string(e.c_str());
  };
  for (const auto& [diag_file, compare_file] : files) {
    SCOPED_TRACE(diag_file);
    const mjm::diagnose::Measured m = mjm::diagnose::ReadMeasured((ref / diag_file).string());
    const YAML::Node d = YAML::LoadFile((ref / diag_file).string())["channels"];
    const YAML::Node c = YAML::LoadFile((ref / compare_file).string())["channels"];
    ASSERT_EQ(m.channels.size(), d.size());
    for (size_t i = 0; i < d.size(); ++i) {
      const std::string name = d[i]["name"].as<std::string>();
      SCOPED_TRACE(name);
      YAML::Node twin;
      for (const YAML::Node& x : c)
        if (x["name"].as<std::string>() == name) twin = x;
      ASSERT_TRUE(twin) << "no channel " << name << " in " << compare_file;
      EXPECT_EQ(d[i]["file"].as<std::string>(), twin["file"].as<std::string>());
      // a bare column is the compare's {column: C}
      YAML::Node model = d[i]["model"];
      if (model.IsScalar()) {
        YAML::Node wrapped;
        wrapped["column"] = model.as<std::string>();
        model = wrapped;
      }
      EXPECT_EQ(flow(model), flow(twin["model"]));
      const bool bounds = static_cast<bool>(d[i]["lower_column"]);
      if (bounds) {
        EXPECT_EQ(d[i]["lower_column"].as<std::string>(), twin["lower_column"].as<std::string>());
        EXPECT_EQ(d[i]["upper_column"].as<std::string>(), twin["upper_column"].as<std::string>());
      }
      // the samples from the CSV: unit factor 1 for m, pi/180 for deg, 9.80665 for g, 1e-3 mm
      const std::string unit = d[i]["unit"].as<std::string>();
      const double f = unit == "deg" ? M_PI / 180 : unit == "g" ? 9.80665 : unit == "mm" ? 1e-3 : 1;
      const std::string file = twin["file"].as<std::string>();
      const mjm::CsvTable csv =
          mjm::ReadCsv(std::string(MJM_SOURCE_DIR) + "/../shared/" + file.substr(7), file);
      const mjm::diagnose::Channel& ch = m.channels[i];
      const std::vector<double>& t = *csv.Find(d[i]["time_column"].as<std::string>());
      const double tf = d[i]["time_unit"].as<std::string>() == "ms" ? 1e-3 : 1;
      ASSERT_GT(ch.t.size(), 100u);
      double peak = 0;
      std::vector<double> mid, half;
      for (size_t k = 0; k < t.size(); ++k) {
        const double lo = bounds ? (*csv.Find(d[i]["lower_column"].as<std::string>()))[k] : 0;
        const double hi = bounds ? (*csv.Find(d[i]["upper_column"].as<std::string>()))[k] : 0;
        mid.push_back(bounds ? 0.5 * (lo + hi) : (*csv.Find("mean"))[k]);
        half.push_back(bounds ? 0.5 * (hi - lo) : (*csv.Find("sd"))[k]);
        if (t[k] * tf >= ch.t.front() - 1e-12 && t[k] * tf <= ch.t.back() + 1e-12)
          peak = std::max(peak, std::abs(mid.back() * f));
      }
      const double margin = d[i]["corridor_margin"] ? 0.10 : 0;  // the files' "10 %"
      if (d[i]["corridor_margin"]) {
        EXPECT_EQ(d[i]["corridor_margin"].as<std::string>(), "10 %");
      }
      size_t checked = 0;
      for (size_t k = 0; k < t.size(); ++k) {
        const size_t at =
            std::lower_bound(ch.t.begin(), ch.t.end(), t[k] * tf - 1e-12) - ch.t.begin();
        if (at == ch.t.size() || std::abs(ch.t[at] - t[k] * tf) > 1e-12) continue;
        EXPECT_NEAR(ch.y[at], mid[k] * f, 1e-12 * (1 + peak));
        EXPECT_NEAR(ch.sd[at], half[k] * f + margin * peak, 1e-12 * (1 + peak));
        ++checked;
      }
      EXPECT_EQ(checked, ch.t.size());
    }
  }
  // the twist: one specimen, so the raw record's calculated moment (monotonic in time, unlike the
  // digitised curve the comparison reads) with an SD of 10 % of its peak over 0-0.2 s, through
  // the comparison's model expression
  SCOPED_TRACE("pmhs_kang2018_twist_diagnose.yaml");
  const mjm::diagnose::Measured m =
      mjm::diagnose::ReadMeasured((ref / "pmhs_kang2018_twist_diagnose.yaml").string());
  const YAML::Node d = YAML::LoadFile((ref / "pmhs_kang2018_twist_diagnose.yaml").string());
  const YAML::Node c = YAML::LoadFile((ref / "pmhs_kang2018_twist.yaml").string())["channels"];
  ASSERT_EQ(m.channels.size(), 1u);
  EXPECT_EQ(flow(d["channels"][0]["model"]), flow(c[1]["model"]));
  EXPECT_EQ(c[1]["name"].as<std::string>(), "torsion_moment");
  const mjm::CsvTable csv =
      mjm::ReadCsv(std::string(MJM_SOURCE_DIR) +
                       "/../shared/reference/pmhs_headneck/kang2018_pmhs_twist/"
                       "twist_test_time_history.csv",
                   "twist");
  const std::vector<double>&t = *csv.Find("t_s"), &mz = *csv.Find("calculated_mz_Nm");
  double peak = 0;
  for (size_t k = 0; k < t.size(); ++k)
    if (t[k] >= 0 && t[k] <= 0.2) peak = std::max(peak, std::abs(mz[k]));
  const mjm::diagnose::Channel& ch = m.channels[0];
  EXPECT_NEAR(ch.sd.front(), 0.1 * peak, 0.005);  // written to 3 digits
  size_t checked = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 1e-3 - 1e-12 || t[k] > 0.199 + 1e-12) continue;
    ASSERT_LT(checked, ch.t.size());
    EXPECT_NEAR(ch.t[checked], t[k], 1e-15);
    EXPECT_EQ(ch.y[checked], mz[k]);
    ++checked;
  }
  EXPECT_EQ(checked, ch.t.size());
}

TEST(Diagnose, BadMeasuredFilesAreOneLineWithThePlace) {
  const fs::path dir = Dir("bad");
  std::ofstream(dir / "m.csv") << "t,z\n0,1\n1,2\n";
  {
    std::ofstream m12(dir / "m12.csv");
    m12 << "t,z\n";
    for (int i = 0; i < 12; ++i) m12 << 0.01 * i << "," << -0.1 << "\n";
  }
  const struct {
    std::string text, expect;
  } cases[] = {
      {"channels:\n  - {name: z, file: m.csv, value_column: zz, model: bob.z}\n",
       "has no column 'zz'"},
      {"channels:\n  - {name: z, file: m.csv, value_column: z, model: bob.z}\n",
       "fewer than 10 samples"},
      {"channels:\n  - {name: z, file: nofile.csv, value_column: z, model: bob.z}\n", "nofile"},
      {"channels:\n  - {name: z, file: m.csv, value_column: z, model: bob.z, sd: 1 mm}\n",
       "needs at least two channels"},
      {"channels:\n  - {name: z, file: m.csv, value_column: z, model: bob.z,\n"
       "     abscissa: {column: t, model: bob.x}, time_unit: s}\n",
       "not both"},
      {"chanels: []\n", "expected 'channels:'"},
      {"channels:\n  - {name: z, file: m12.csv, value_column: z, sd: 1 mm,\n"
       "     model: {column: bob, twist: w}}\n",
       "bad.yaml:3:34: 'twist' is x, y or z"},
      {"channels:\n  - {name: z, file: m12.csv, value_column: z, sd: 1 mm,\n"
       "     model: {column: bob, minus: nobody, twist: y}}\n",
       "bad.yaml:3:13: no output channel 'nobody.qw'"},
      {"channels:\n  - {name: z, file: m12.csv, value_column: z, sd: 1 mm,\n"
       "     model: {column: bob.z, offset: 1}}\n",
       "offset"},
      {"channels:\n  - {name: z, file: m12.csv, value_column: z, sd: 1 mm,\n"
       "     model: {column: bob, twist: y, plus: [bob.x]}}\n",
       "bad.yaml:3:43: 'plus' adds columns; it does not go with 'twist'"},
      {"channels:\n  - {name: z, file: m12.csv, value_column: z, sd: 1 mm,\n"
       "     model: {column: bob.z, plus: bob.x}}\n",
       "bad.yaml:3:35: 'plus' is a list of model columns"},
      {"channels:\n  - {name: z, file: m12.csv, value_column: z, sd: 1 mm,\n"
       "     model: {column: bob.z, zero_start: maybe}}\n",
       "'zero_start' must be true or false"},
      {"channels:\n  - {name: z, file: m12.csv, lower_column: z, sd: 1 mm, model: bob.z}\n",
       "bad.yaml:2:5: a corridor needs both 'lower_column' and 'upper_column'"},
      {"channels:\n  - {name: z, file: m12.csv, lower_column: z, upper_column: z, value_column: "
       "z,\n     model: bob.z}\n",
       "not 'value_column', 'sd' or 'sd_column' too"},
      {"channels:\n  - {name: z, file: m12.csv, lower_column: z, upper_column: z, model: bob.z}\n",
       "the corridor has no width at 0 "},
      // a column the case does not output: at the line of the measured file that names it
      {"channels:\n  - {name: z, file: m12.csv, value_column: z, sd: 1 mm,\n"
       "     model: bob.nope}\n",
       "bad.yaml:3:13: no output channel 'bob.nope'"},
  };
  std::ofstream(dir / "base.yaml") << kPendulum;
  for (const auto& c : cases) {
    std::ofstream(dir / "bad.yaml") << c.text;
    const int code = Mjm("diagnose " + (dir / "base.yaml").string() + " --measured " +
                             (dir / "bad.yaml").string() + " -o " + (dir / "out").string(),
                         dir / "log");
    const std::string err = Slurp(dir / "log");
    EXPECT_EQ(code, 2) << c.expect;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("bad.yaml"), std::string::npos) << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << err;
  }
}

}  // namespace
