// The mjm command end to end: exit codes, one-line errors on stderr, outputs that are either
// complete or absent.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mjm/analysis/iso18571.hpp"
#include "mjm/forearm/multibody.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Result Mjm(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("mjm_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = std::string(MJM_EXE) + " " + args + " >" + (dir / "out").string() +
                          " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(dir / "out"), Slurp(dir / "err")};
}

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("mjm_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  return p;
}

fs::path WriteCase(const std::string& name, const std::string& text) {
  const fs::path p = Scratch(name);
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

const std::string kExamples = std::string(MJM_SOURCE_DIR) + "/cases/examples/";

int Lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST(Cli, VersionAndHelp) {
  const Result v = Mjm("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out, "mjm 0.1.0\n");
  const Result h = Mjm("run --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--overwrite"), std::string::npos);
  const Result bad = Mjm("frobnicate");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
}

TEST(Cli, RunsTheExamplesAndWritesCompleteOutputs) {
  for (const char* name :
       {"spring_pendulum", "bushing_block", "elbow_tissues", "disc_bushing", "bone_from_mesh"}) {
    const fs::path out = Scratch(std::string("run_") + name);
    const Result r = Mjm("run -q " + kExamples + name + ".yaml -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const auto j = nlohmann::json::parse(Slurp(out / "summary.json"));
    EXPECT_EQ(j["status"], "completed");
    for (const char* key :
         {"message", "case", "integrator", "steps", "t_end", "wall_s", "warnings", "energy"})
      EXPECT_TRUE(j.contains(key)) << key;
    const std::string bodies = Slurp(out / "bodies.csv");
    EXPECT_EQ(bodies.rfind("t,", 0), 0u);
    EXPECT_FALSE(fs::exists(out / "bodies.csv.partial"));
    // one header + one row per sample
    EXPECT_EQ(Lines(bodies), 1 + j["samples"].get<int>());
    // the same folder again is refused: two runs never mix
    const Result again = Mjm("run -q " + kExamples + name + ".yaml -o " + out.string());
    EXPECT_EQ(again.code, 2);
    EXPECT_EQ(Lines(again.err), 1);
    EXPECT_EQ(Mjm("run -q --overwrite " + kExamples + name + ".yaml -o " + out.string()).code, 0);
  }
}

TEST(Cli, ValidateTheExamples) {
  for (const char* name :
       {"spring_pendulum", "bushing_block", "elbow_tissues", "disc_bushing", "bone_from_mesh"}) {
    const Result r = Mjm(std::string("validate ") + kExamples + name + ".yaml");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(": ok:"), std::string::npos) << r.out;
  }
}

namespace {
const std::string kStiff =
    "settings:\n"
    "  t_end: 2 s\n"
    "  integrator: symplectic_euler\n"
    "  dt: 25 ms\n"
    "bodies:\n"
    "  - {name: ground, type: fixed}\n"
    "  - {name: bob, mass: 1 kg, inertia: [1, 1, 1], position: [1.1, 0, 0]}\n"
    "tissues:\n"
    "  - {name: spring, type: spring_dashpot, body1: ground, body2: bob, stiffness: 10000 N/m, "
    "rest_length: 1 m}\n";
}

TEST(Cli, StabilityGuardRefusesAStepAboveTheCriticalOne) {
  // ω = 100 rad/s → critical step 2/ω = 20 ms for symplectic Euler; 25 ms is refused.
  const fs::path c = WriteCase("stiff.yaml", kStiff);
  const fs::path out = Scratch("stiff_out");
  const Result r = Mjm("run -q " + c.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("stiff.yaml:2:3: settings: dt = 0.025 s exceeds the critical step 0.02 s"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(Cli, DivergenceStopsTheRunKeepsOutputsAndSaysFailed) {
  const fs::path c =
      WriteCase("stiff_warn.yaml", kStiff + std::string("  # run anyway\n")).string();
  std::string text = kStiff;
  text.replace(text.find("  dt: 25 ms\n"), 12, "  dt: 25 ms\n  stability: warn\n");
  std::ofstream(c) << text;
  const fs::path out = Scratch("warn_out");
  const Result r = Mjm("run -q " + c.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["message"].get<std::string>().find("energy grew"), std::string::npos) << j["message"];
  ASSERT_EQ(j["warnings"].size(), 1u);
  // outputs up to the failure are complete CSV rows
  const std::string bodies = Slurp(out / "bodies.csv");
  EXPECT_EQ(Lines(bodies), 1 + j["samples"].get<int>());
  EXPECT_GE(j["samples"].get<int>(), 1);
}

TEST(Cli, BadInputIsOneLineAndExitTwo) {
  const fs::path missing = Scratch("nope.yaml");
  const Result r = Mjm("run " + missing.string() + " -o " + Scratch("o").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, missing.string() + ": cannot open the case file\n");
  EXPECT_FALSE(fs::exists(Scratch("o")));

  const fs::path c = WriteCase("bad.yaml",
                               "settings: {t_end: 1 s, integrator: rk4, dt: 1 ms}\nbodies:\n  - "
                               "{name: a, mass: 0 kg, inertia: [1,1,1]}\n");
  const Result v = Mjm("validate " + c.string());
  EXPECT_EQ(v.code, 2);
  EXPECT_EQ(v.err, c.string() + ":3:21: bodies[0] 'a': mass must be positive, got 0 kg\n");
}

TEST(Cli, LaxityWritesCsvAndPlot) {
  const fs::path out = Scratch("lax");
  const Result r =
      Mjm("laxity " + kExamples +
          "disc_bushing.yaml --body C4 --direction \"0 1 0\" --max \"3.5 N*m\" --steps 7 -o " +
          out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = Slurp(out / "laxity.csv");
  EXPECT_EQ(Lines(csv), 1 + 15);  // header + −3.5 … 3.5 N·m in 0.5 steps
  EXPECT_EQ(csv.rfind("moment_Nm,displacement_mm,rotation_deg", 0), 0u);
  EXPECT_NE(Slurp(out / "laxity.svg").find("<svg"), std::string::npos);
  // a force where a moment is asked for is refused with one line
  const Result bad =
      Mjm("laxity " + kExamples + "disc_bushing.yaml --body C4 --max \"3 N\" -o " + out.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  const Result nobody =
      Mjm("laxity " + kExamples + "disc_bushing.yaml --body C3 --max \"3 N*m\" -o " + out.string());
  EXPECT_EQ(nobody.code, 2);
  EXPECT_EQ(nobody.err, "command line: --body: no body named 'C3'\n");
}

TEST(Cli, StiffnessWritesTheMatrices) {
  const fs::path out = Scratch("stiff.json");
  const Result r = Mjm("stiffness " + kExamples +
                       "elbow_tissues.yaml --body1 humerus --body2 forearm -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out));
  EXPECT_EQ(j["stiffness"].size(), 6u);
  EXPECT_EQ(j["elements"].size(), 4u);
  EXPECT_TRUE(j.contains("centre_of_stiffness"));
  EXPECT_EQ(j["muscle_stiffness"]["muscles"][0], "biceps");
  // the elbow bushing's 200 N/mm dominates the translational diagonal
  EXPECT_NEAR(j["stiffness"][2][2].get<double>(), 2.0e5, 0.05 * 2.0e5);
}

TEST(Cli, MeshSynthReconstructCheckProps) {
  const fs::path cloud = Scratch("sphere.xyz"), mesh = Scratch("sphere.stl");
  ASSERT_EQ(Mjm("mesh synth sphere:0.02 --points 6000 --noise 0.02mm --outliers 1 -o " +
                cloud.string() + " --unit mm")
                .code,
            0);
  // the cloud is in mm: read as metres it is tens of metres across, refused before any work
  const Result metres = Mjm("mesh reconstruct " + cloud.string() + " -q -o " + mesh.string());
  EXPECT_EQ(metres.code, 2);
  EXPECT_EQ(metres.err.rfind(cloud.string() + ": the cloud is ", 0), 0u) << metres.err;
  EXPECT_NE(metres.err.find("m across in the units it was read in: is --unit right?"),
            std::string::npos)
      << metres.err;
  EXPECT_FALSE(fs::exists(mesh));
  // a --fine box that is not one: one line, nothing written
  for (const char* box : {"1,2,3", "0,0,0,1,-1,1 mm"}) {
    const Result bad = Mjm("mesh reconstruct " + cloud.string() + " --unit mm -q --fine \"" + box +
                           "\" -o " + mesh.string());
    EXPECT_EQ(bad.code, 2) << box;
    EXPECT_EQ(bad.err.rfind("command line: --fine: ", 0), 0u) << bad.err;
    EXPECT_EQ(Lines(bad.err), 1) << bad.err;
    EXPECT_FALSE(fs::exists(mesh));
  }
  const Result r =
      Mjm("mesh reconstruct " + cloud.string() + " --unit mm -q --json -o " + mesh.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto q = nlohmann::json::parse(Slurp(mesh.string() + ".json"));
  EXPECT_TRUE(q["closed"].get<bool>());
  EXPECT_TRUE(q["manifold"].get<bool>());
  EXPECT_EQ(q["self_intersecting_pairs"], 0);
  const Result p = Mjm("mesh props " + mesh.string() + " --unit mm --density \"1 g/mm^3\" --json");
  // "g" is standard gravity, not gram: the density is refused with the reason
  EXPECT_EQ(p.code, 2);
  const Result p2 =
      Mjm("mesh props " + mesh.string() + " --unit mm --density \"1000 kg/m^3\" --json");
  ASSERT_EQ(p2.code, 0) << p2.err;
  const auto j = nlohmann::json::parse(p2.out);
  const double V = 4.0 / 3 * 3.14159265358979 * 0.02 * 0.02 * 0.02;
  EXPECT_NEAR(j["volume_m3"].get<double>(), V, 0.01 * V);
  const Result c = Mjm("mesh check " + mesh.string() + " --unit mm --points " + cloud.string());
  EXPECT_EQ(c.code, 0);
  EXPECT_NE(c.out.find("closed, manifold, consistently oriented"), std::string::npos) << c.out;
  // an open mesh: props refuses it with the fix
  const fs::path open = Scratch("open.off");
  std::ofstream(open) << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";
  const Result o = Mjm("mesh props " + open.string() + " --density \"1000 kg/m^3\"");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("the mesh is open"), std::string::npos) << o.err;
  EXPECT_EQ(Lines(o.err), 1);
}

// The digitiser and the IGES reader from the command line: a 20 mm sphere digitised into IGES
// (mm, named in the file), reconstructed without --unit (the file's unit carries over to the
// mesh), its volume against 4/3 π R³; a bad IGES file and an open mesh are one line and exit 2.
TEST(Cli, MeshDigitiseWritesIgesThatReconstructReads) {
  const fs::path sphere = Scratch("ball.stl"), cloud = Scratch("ball.igs"),
                 mesh = Scratch("ball_rec.stl");
  ASSERT_EQ(Mjm("mesh synth sphere:0.02 --mesh --edge 1mm --unit mm -o " + sphere.string()).code,
            0);
  const Result d =
      Mjm("mesh digitise " + sphere.string() + " --unit mm --points 8000 -o " + cloud.string());
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("8000 points (40 outliers)"), std::string::npos) << d.out;
  const Result r = Mjm("mesh reconstruct " + cloud.string() + " -o " + mesh.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("8000 IGES points in MM"), std::string::npos) << r.out;
  const Result p = Mjm("mesh props " + mesh.string() + " --unit mm --density 1000kg/m^3 --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const double V = 4.0 / 3 * M_PI * 0.02 * 0.02 * 0.02;
  EXPECT_NEAR(nlohmann::json::parse(p.out)["volume_m3"].get<double>(), V, 0.01 * V);
  // a cut-short file
  std::string text = Slurp(cloud);
  text.resize(text.size() / 2);
  text.resize(text.rfind('\n') + 1);
  const fs::path cut = Scratch("cut.igs");
  std::ofstream(cut) << text;
  const Result b = Mjm("mesh reconstruct " + cut.string() + " -o " + mesh.string());
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find(cut.string() + ":" + std::to_string(Lines(text)) + ": no Terminate section"),
            std::string::npos)
      << b.err;
  EXPECT_EQ(Lines(b.err), 1) << b.err;
  const fs::path open = Scratch("open.off");
  std::ofstream(open) << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";
  const Result o = Mjm("mesh digitise " + open.string() + " -o " + cloud.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("the mesh is open"), std::string::npos) << o.err;
  EXPECT_EQ(Lines(o.err), 1) << o.err;
}

TEST(Cli, VtkSeriesOfMeshesWithContactPressure) {
  const fs::path out = Scratch("vtk_run");
  const Result r = Mjm("run -q --vtk " + kExamples + "ball_contact.yaml -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "summary.json"));
  const int samples = j["samples"].get<int>();
  const std::string pvd = Slurp(out / "vtk" / "series.pvd");
  int datasets = 0;
  for (size_t p = pvd.find("<DataSet"); p != std::string::npos; p = pvd.find("<DataSet", p + 1))
    ++datasets;
  EXPECT_EQ(datasets, 2 * samples);  // two meshes per sample
  // somewhere during the impact the ball's surface carries pressure
  double pmax = 0;
  for (int k = 0; k < samples; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "ball_%06d.vtp", k);
    const std::string vtp = Slurp(out / "vtk" / name);
    const size_t a = vtp.find("Name=\"pressure\" format=\"ascii\">\n");
    ASSERT_NE(a, std::string::npos);
    std::istringstream in(vtp.substr(a + 33, vtp.find("</DataArray>", a) - a - 33));
    for (double v; in >> v;) pmax = std::max(pmax, v);
  }
  EXPECT_GT(pmax, 1e4);  // [Pa]
  // an occupied folder (with its vtk/) is refused, --overwrite replaces it cleanly
  EXPECT_EQ(Mjm("run -q --vtk " + kExamples + "ball_contact.yaml -o " + out.string()).code, 2);
}

TEST(Cli, RegressPassesOnTheGoldenFilesAndCatchesAChange) {
  const std::string kase = std::string(MJM_SOURCE_DIR) + "/cases/regression/hip_contact.yaml";
  const fs::path golden = Scratch("golden");
  fs::create_directories(golden);
  fs::copy(std::string(MJM_SOURCE_DIR) + "/cases/regression/hip_contact.golden", golden);
  const std::string args = kase + " --golden " + golden.string();
  Result r = Mjm("regress " + args);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok   contacts.csv: 16 columns x 101 rows"), std::string::npos) << r.out;

  // one value of the golden force changed by 1 %: exit 1 naming the column and the time
  const std::string csv = Slurp(golden / "contacts.csv");
  std::istringstream in(csv);
  std::string out, line;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i == 51) {  // t = 0.5 s
      std::vector<std::string> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      cells[3] = std::to_string(std::stod(cells[3]) * 1.01);  // hip.fz
      line.clear();
      for (size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + cells[k];
    }
    out += line + "\n";
  }
  std::ofstream(golden / "contacts.csv") << out;
  r = Mjm("regress " + args);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL contacts.csv: hip.fz differs by"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("at t = 0.5"), std::string::npos) << r.out;
  // the FAIL line and the file's summary name the same row and share of its tolerance
  const size_t a = r.out.find(" there, "), b = r.out.find(" % of it", a);
  ASSERT_NE(b, std::string::npos) << r.out;
  const std::string share = r.out.substr(a + 8, b - a - 8);
  EXPECT_NE(r.out.find("farthest beyond its tolerance: hip.fz at " + share + " % at t = 0.5"),
            std::string::npos)
      << r.out;

  // a bad tolerance file: one line with file:line:col, exit 2
  std::ofstream(golden / "tolerances.yaml") << "columns:\n  - {match: \"*\", abs: -1}\n";
  r = Mjm("regress " + args);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, (golden / "tolerances.yaml").string() + ":2:23: 'abs' must be >= 0\n");

  // --update writes the golden files and default tolerances into a new folder
  const fs::path fresh = Scratch("golden_new");
  r = Mjm("regress " + kase + " --golden " + fresh.string() + " --update");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(fresh / "contacts.csv"));
  EXPECT_TRUE(fs::exists(fresh / "tolerances.yaml"));
  EXPECT_EQ(Mjm("regress " + kase + " --golden " + fresh.string()).code, 0);
  EXPECT_EQ(Mjm("regress " + kase + " --golden " + Scratch("none").string()).code, 2);
}

TEST(Cli, MeshSynthWritesAnExactCup) {
  const fs::path cup = Scratch("cup.stl");
  const Result r = Mjm("mesh synth cup:0.0205,0.026 --mesh --edge 1.5mm -o " + cup.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // the committed cup was made by the same command (scripts/make_synthetic_bones.sh)
  EXPECT_EQ(Slurp(cup), Slurp(std::string(MJM_SOURCE_DIR) + "/cases/geometry/cup_r20.stl"));
  const Result p = Mjm("mesh props " + cup.string() + " --density 1000kg/m^3");
  ASSERT_EQ(p.code, 0);
  // (2/3) π (26³ − 20.5³) mm³ = 18.767 cm³; the inscribed polyhedron a little less
  const double V = std::stod(p.out.substr(p.out.find("volume ") + 7));
  EXPECT_NEAR(V, 18.767, 0.01 * 18.767);
  EXPECT_LT(V, 18.767);
}

// mjm mesh compare: two spheres 0.5 mm apart are 0.5 mm apart both ways (within the chord
// error of 1 mm edges on a 20 mm radius, 6 µm); a bad sample count is refused.
TEST(Cli, MeshCompareMeasuresTwoSpheresHalfAMillimetreApart) {
  const fs::path a = Scratch("sphere20.stl"), b = Scratch("sphere205.stl");
  ASSERT_EQ(Mjm("mesh synth sphere:0.020 --mesh --edge 1mm -o " + a.string()).code, 0);
  ASSERT_EQ(Mjm("mesh synth sphere:0.0205 --mesh --edge 1mm -o " + b.string()).code, 0);
  const Result r = Mjm("mesh compare " + a.string() + " " + b.string() + " --samples 20000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"a_to_b_m", "b_to_a_m"}) {
    EXPECT_NEAR(j[k]["mean"].get<double>(), 0.5e-3, 12e-6) << k;
    EXPECT_EQ(j[k]["count"].get<int>(), 20000) << k;
  }
  EXPECT_TRUE(j["closed"][0].get<bool>() && j["closed"][1].get<bool>());
  const Result text = Mjm("mesh compare " + a.string() + " " + b.string() + " --samples 2000");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("95th percentile"), std::string::npos) << text.out;
  EXPECT_EQ(Mjm("mesh compare " + a.string() + " " + b.string() + " --samples 0").code, 2);
  EXPECT_EQ(Mjm("mesh compare " + a.string() + " nothing.stl").code, 2);
}

TEST(Cli, ForearmSurrogateRunsAndIdentifiesItsOwnStiffnessRatio) {
  const fs::path out = Scratch("forearm_a");
  const std::string kase = std::string(MJM_SOURCE_DIR) + "/cases/forearm/surrogate_seed000.yaml";
  Result r = Mjm("run " + kase + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_LT(j["loop_residual_max_m"].get<double>(), 1e-15);
  // the command reports the library's equilibrium at full pronation (Table 1 springs and
  // geometry, l0 = −17.4 mm as in the case), where sway and gap peak
  const mjm::forearm::Pose pro =
      mjm::forearm::Equilibrium(mjm::forearm::Geometry{}, mjm::forearm::Springs{}, M_PI / 2);
  EXPECT_NEAR(j["maxima"]["theta_deg"].get<double>(), pro.theta * 180 / M_PI, 1e-6);
  EXPECT_NEAR(j["maxima"]["gap_mm"].get<double>(), mjm::forearm::Gap(pro, -17.4e-3, 0) * 1e3, 1e-6);
  EXPECT_NEAR(j["maxima"]["gap_mm"].get<double>(), 0.6, 0.01);  // l0 chosen for Table 1's 0.6
  EXPECT_TRUE(fs::exists(out / "angles.svg") && fs::exists(out / "displacements.svg"));
  // the sweep as "measured" data for a case that starts from 3× the ratio: eq. 25 recovers it
  std::string text = Slurp(kase);
  text.replace(text.find("c_theta: 11.75 N*mm"), 19, "c_theta: 35.25 N*mm");
  text += "  measured: {file: " + (out / "surrogate.csv").string() +
          ", phi_column: phi_deg, theta_column: theta_deg, gap_column: gap_mm, "
          "sigma_theta: 0.1 deg, sigma_gap: 0.02 mm}\n";
  const fs::path kb = WriteCase("forearm_b.yaml", text), outb = Scratch("forearm_b_out");
  r = Mjm("run " + kb.string() + " -o " + outb.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto jb = nlohmann::json::parse(Slurp(outb / "summary.json"));
  EXPECT_NEAR(jb["identification"]["ratio_mm2"].get<double>(), 313.333, 0.01 * 313.333);
  EXPECT_NE(r.out.find("identified c_theta/c_s"), std::string::npos) << r.out;
  // a typo'd key in the surrogate section: one line with its place
  text.replace(text.find("c_s: 0.0375"), 3, "cs:");
  EXPECT_EQ(Mjm("validate " + WriteCase("forearm_c.yaml", text).string()).code, 2);
}

TEST(Cli, ForearmTwoSegmentsPronateFasterThanOneMergedSegment) {
  // the two torque-step cases of cases/forearm: after 50 ms the two-segment forearm has turned
  // about I_merged / I_two times further than the merged one (both start from rest under the
  // same torque history); I_two: the radius about the S–D axis plus the wrist link about D
  double angle[2];
  int i = 0;
  for (const char* name : {"multibody_torque_step", "merged_torque_step"}) {
    const fs::path out = Scratch(name);
    const Result r = Mjm("run " + std::string(MJM_SOURCE_DIR) + "/cases/forearm/" + name +
                         ".yaml -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string csv = Slurp(out / "bodies.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    const std::string col = i == 0 ? "wrist_link.ry" : "forearm.ry";
    int index = 0;
    for (size_t p = 0; p < header.find(col); ++p) index += header[p] == ',';
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    std::stringstream ls(last);
    std::string cell;
    for (int k = 0; k <= index; ++k) std::getline(ls, cell, ',');
    angle[i++] = std::stod(cell);
  }
  const mjm::forearm::Geometry g;
  const auto I = mjm::forearm::PronationAxisInertia(g);
  const double I_two = I.radius + 0.02 * g.r2 * g.r2 / 3;
  // 3 %: the merged joint's axis is 5.3° off the torque's direction, and the two-segment ulna
  // sways a little during the 50 ms
  EXPECT_NEAR(angle[0] / angle[1], I.merged / I_two, 0.03 * I.merged / I_two);
  EXPECT_GT(angle[0], 10.0);  // [deg] a real pronation, not noise
}

TEST(Cli, CompareReportsEveryChannelAndRefusesABadReference) {
  // a synthetic run (bodies.csv: a half sine of 1 m) against a reference CSV of the same half
  // sine 10 % larger, in mm: the peaks and their time, read back from compare.json
  const fs::path run = Scratch("cmp_run");
  fs::create_directories(run);
  std::string b = "t,head.x\n", r = "time_ms,mean,sd\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 1e-3, y = std::sin(M_PI * t / 0.2);
    b += std::to_string(t) + "," + std::to_string(y) + "\n";
    r += std::to_string(i) + "," + std::to_string(1.1 * y * 1e3) + ",50\n";  // mm
  }
  std::ofstream(run / "bodies.csv") << b;
  const fs::path ref = WriteCase("cmp_ref/ref.csv", r);
  const fs::path spec = WriteCase(
      "cmp_ref/spec.yaml",
      "channels:\n"
      "  - {name: hx, file: ref.csv, time_column: time_ms, time_unit: ms, unit: mm, window: [0 "
      "ms, 200 ms], model: {column: head.x}}\n");
  Result res = Mjm("compare " + run.string() + " --reference " + spec.string());
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_EQ(Lines(res.out), 2) << res.out;  // one line per channel, then the outputs
  const auto j = nlohmann::json::parse(Slurp(run / "compare" / "compare.json"));
  EXPECT_NEAR(j["channels"]["hx"]["peak_sim"].get<double>(), 1000, 1e-3);  // [mm]
  EXPECT_NEAR(j["channels"]["hx"]["peak_ref_mean"].get<double>(), 1100, 1e-3);
  EXPECT_NEAR(j["channels"]["hx"]["peak_ref_t_ms"].get<double>(), 100, 1e-9);
  // the ISO/TS 18571 rating of a pure scaling by 1/1.1: no shift; the slope is linear in the
  // signal, its error 1 − 1/1.1 (to the CSVs' six decimals); the rating the weighted sum
  const auto& iso = j["channels"]["hx"]["iso_18571"];
  EXPECT_EQ(iso["phase"].get<double>(), 1.0);
  EXPECT_NEAR(iso["slope_error"].get<double>(), 1 - 1 / 1.1, 1e-3);
  EXPECT_EQ(iso["samples"].get<int>(), 2001);  // 0.1 ms over 200 ms
  EXPECT_NEAR(iso["rating"].get<double>(),
              0.4 * iso["corridor"].get<double>() +
                  0.2 * (iso["phase"].get<double>() + iso["magnitude"].get<double>() +
                         iso["slope"].get<double>()),
              1e-12);
  EXPECT_EQ(iso["grade"].get<std::string>(), mjm::Iso18571Grade(iso["rating"].get<double>()));
  EXPECT_NE(res.out.find("ISO/TS 18571 "), std::string::npos) << res.out;
  EXPECT_TRUE(fs::exists(run / "compare" / "hx.svg"));
  EXPECT_TRUE(fs::exists(run / "compare" / "report.html"));
  // the column name alone is the same expression (the reader diagnose's measured files share)
  std::ofstream(spec) << "channels:\n  - {name: hx, file: ref.csv, time_column: time_ms, "
                         "time_unit: ms, unit: mm, window: [0 ms, 200 ms], model: head.x}\n";
  res = Mjm("compare " + run.string() + " --reference " + spec.string());
  ASSERT_EQ(res.code, 0) << res.err;
  const auto bare = nlohmann::json::parse(Slurp(run / "compare" / "compare.json"));
  EXPECT_EQ(bare["channels"]["hx"]["peak_sim"], j["channels"]["hx"]["peak_sim"]);
  EXPECT_EQ(bare["channels"]["hx"]["nrmse"], j["channels"]["hx"]["nrmse"]);
  // a model column that does not exist: one line, exit 2
  std::ofstream(spec) << "channels:\n  - {name: hx, file: ref.csv, time_column: time_ms, "
                         "time_unit: ms, unit: mm, window: [0 ms, 200 ms], model: {column: "
                         "head.y}}\n";
  res = Mjm("compare " + run.string() + " --reference " + spec.string());
  EXPECT_EQ(res.code, 2);
  EXPECT_EQ(Lines(res.err), 1) << res.err;
  EXPECT_NE(res.err.find("has no column 'head.y'"), std::string::npos) << res.err;
  // a corridor with one bound only
  std::ofstream(spec) << "channels:\n  - {name: hx, file: ref.csv, time_column: time_ms, "
                         "time_unit: ms, lower_column: mean, unit: mm, window: [0 ms, 200 ms], "
                         "model: {column: head.x}}\n";
  res = Mjm("compare " + run.string() + " --reference " + spec.string());
  EXPECT_EQ(res.code, 2);
  EXPECT_EQ(res.err,
            spec.string() + ":2:5: a corridor needs both 'lower_column' and 'upper_column'\n");
  std::ofstream(spec) << "channels:\n  - {name: hx, fil: ref.csv}\n";
  res = Mjm("compare " + run.string() + " --reference " + spec.string());
  // the case reader's key check: the closest allowed key suggested
  EXPECT_EQ(res.err, spec.string() + ":2:16: unknown key 'fil' (did you mean 'file'?)\n");
  // and its unit check: a window is in time units
  std::ofstream(spec) << "channels:\n  - {name: hx, file: ref.csv, time_column: time_ms, "
                         "time_unit: ms, unit: mm, window: [0 ms, 200 mm], model: {column: "
                         "head.x}}\n";
  res = Mjm("compare " + run.string() + " --reference " + spec.string());
  EXPECT_EQ(res.code, 2);
  EXPECT_EQ(res.err, spec.string() +
                         ":2:93: 'window' expects a time (s, ms), but '200 mm' is a length (m, "
                         "mm)\n");
}

namespace {
// mjm run cases/headneck/KASE into OUT, then mjm compare it with the NBDL volunteers; the
// compare command's result (compare.json in OUT/compare).
Result RunAndCompareHeadNeck(const std::string& kase, const fs::path& out) {
  const std::string src = MJM_SOURCE_DIR;
  Result r = Mjm("run " + src + "/cases/headneck/" + kase + " -o " + out.string());
  if (r.code != 0) return r;
  return Mjm("compare " + out.string() + " --reference " + src +
             "/cases/headneck/reference/nbdl_15g.yaml");
}

void ExpectPeaksWithinTwoSd(const nlohmann::json& j, std::initializer_list<const char*> channels) {
  for (const char* ch : channels) {
    const auto& c = j["channels"][ch];
    EXPECT_NEAR(c["peak_sim"].get<double>(), c["peak_ref_mean"].get<double>(),
                2 * c["peak_ref_sd"].get<double>())
        << ch;
  }
}
}  // namespace

TEST(Cli, HeadNeckValidationRunsAndCompares) {
  const fs::path out = Scratch("headneck");
  const Result r = RunAndCompareHeadNeck("nbdl_15g.yaml", out);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* ch : {"head_rotation", "head_x_accel", "head_z_accel", "head_ang_accel",
                         "head_x_disp", "head_z_disp"})
    EXPECT_NE(r.out.find(ch), std::string::npos) << ch;
  // the channels the volunteers' data pins best: the head's x deceleration peak lies within
  // the mean ± 2 SD, and the angular acceleration's too (the rotation does not: see
  // docs/validation-headneck.md)
  ExpectPeaksWithinTwoSd(nlohmann::json::parse(Slurp(out / "compare" / "compare.json")),
                         {"head_x_accel", "head_ang_accel"});
}

TEST(Cli, HeadNeckMuscleVariantStopsTheHeadWithinTheVolunteersCorridor) {
  // The neck muscles (cases/headneck/nbdl_15g_neck_muscles.yaml) are what stops the head near
  // the volunteers' 86°: with them the rotation's peak lies within the mean ± 2 SD and its
  // history follows the mean closely (NRMSE 0.09; the passive case: 0.76), the angular
  // acceleration's peak in value and time, the x deceleration's in value. Not met, and said in
  // docs/validation-headneck.md: the peak times of the rotation (190 against 167 ms) and of the
  // x deceleration (110 against 98 ms).
  const fs::path out = Scratch("headneck_muscles");
  const Result r = RunAndCompareHeadNeck("nbdl_15g_neck_muscles.yaml", out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "compare" / "compare.json"));
  ExpectPeaksWithinTwoSd(j, {"head_rotation", "head_x_accel", "head_ang_accel"});
  const auto& alpha = j["channels"]["head_ang_accel"];
  EXPECT_NEAR(alpha["peak_sim_t_ms"].get<double>(), alpha["peak_ref_t_ms"].get<double>(), 10.0);
  EXPECT_LT(j["channels"]["head_rotation"]["nrmse"].get<double>(), 0.15);
  EXPECT_GT(j["channels"]["head_rotation"]["iso_18571"]["corridor"].get<double>(), 0.8);
}

TEST(Cli, SummaryProfilesTheRunByStage) {
  // The stages are measured apart (the integration is the remainder of the loop's wall time):
  // they must add up to the total, and put the time where the model has its work.
  // The parts are timed on a sample of the evaluations (about 1 in 16 here) and scaled: a slice
  // of time lost to another process inside a timed part counts 16 times, so on a loaded machine
  // (ctest -j2 beside the heavy tests) one run can overcount. The shares are checked on the first
  // of three runs that is not disturbed so; an overcount in all three fails.
  for (const char* kase : {"spring_pendulum", "ball_contact"}) {
    const bool contact = std::string(kase) == "ball_contact";
    for (int attempt = 0; attempt < 3; ++attempt) {
      const fs::path out = Scratch(std::string("profile_") + kase);
      ASSERT_EQ(Mjm("run -q " + kExamples + kase + ".yaml -o " + out.string()).code, 0);
      const auto p = nlohmann::json::parse(Slurp(out / "summary.json"))["profile"];
      ASSERT_TRUE(p.is_object()) << kase;
      double sum = 0;
      for (const char* k : {"contact_detection", "contact_forces", "tissues", "kinematics_dynamics",
                            "integration", "output"}) {
        ASSERT_TRUE(p[k].is_number()) << k;
        EXPECT_GE(p[k].get<double>(), 0) << k;
        sum += p[k].get<double>();
      }
      const double total = p["total"].get<double>();
      EXPECT_GT(total, 0);
      EXPECT_GT(p["evaluations"].get<long>(), 0);
      // the rejected adaptive steps by where their error was largest: the ball, the only free
      // body of the contact case (dopri5); none with the pendulum's fixed rk4 steps
      ASSERT_TRUE(p["rejected_steps"].is_array()) << kase;
      if (contact) {
        ASSERT_EQ(p["rejected_steps"].size(), 1u) << p["rejected_steps"].dump();
        EXPECT_EQ(p["rejected_steps"][0]["what"], "ball");
        EXPECT_GT(p["rejected_steps"][0]["rejected"].get<long>(), 0);
      } else {
        EXPECT_TRUE(p["rejected_steps"].empty());
      }
      if (!contact) {
        EXPECT_EQ(p["contact_detection"].get<double>(), 0);
        EXPECT_EQ(p["contact_forces"].get<double>(), 0);
      }
      // the remainder is clamped at zero, so a sum above the total means the parts were
      // overcounted; the ball's contact detection (FCL + penetration search) is the largest
      // part of its evaluations, ten times its contact forces or more (measured: 0.068-0.096 s
      // against 0.0035 s). Not a share of the total: with temporal coherence the detection is
      // about half the run, and the integration's remainder swings with the load (39-63 %
      // measured on a loaded machine), so a share would test the machine, not the profile
      const double det = p["contact_detection"].get<double>();
      const bool largest = det > 10 * p["contact_forces"].get<double>() &&
                           det > 10 * p["kinematics_dynamics"].get<double>() &&
                           det > 10 * p["tissues"].get<double>();
      const bool shares_ok = sum <= 1.05 * total && (!contact || largest);
      if (shares_ok || attempt == 2) {
        EXPECT_LE(sum, 1.05 * total) << kase;
        if (contact) {
          EXPECT_TRUE(largest) << p.dump();
        }
        break;
      }
      fs::remove_all(out);
    }
  }
}
