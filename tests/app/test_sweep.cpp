// mjm sweep (issue 9): grid and Latin hypercube variants, a table that does not depend on the
// thread count, shards that gather into the unsharded table, each row equal to a run of the
// variant's case written by hand, and one-line errors for bad sweep files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app_test_util.hpp"
#include "mjm/studies/sweep_file.hpp"
#include "mjm/case/spec_reader.hpp"

namespace fs = std::filesystem;

namespace {

using mjm::test::Slurp;
using Result = mjm::test::CliResult;

fs::path Dir() {
  return mjm::test::ScratchRoot("sweep");
}

Result Mjm(const std::string& args) {
  return mjm::test::RunMjm(args, Dir());
}

const std::string kExamples = std::string(MJM_SOURCE_DIR) + "/cases/examples/";
const std::string kSweep = kExamples + "sweep_pendulum.yaml";

std::vector<std::vector<std::string>> Rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(Sweep, TableIsTheSameForAnyThreadCountAndShardsGatherIntoIt) {
  const fs::path one = Dir() / "t1", two = Dir() / "t2", s0 = Dir() / "s0", s1 = Dir() / "s1",
                 s2 = Dir() / "s2", g = Dir() / "g";
  for (const auto& p : {one, two, s0, s1, s2, g}) fs::remove_all(p);
  ASSERT_EQ(Mjm("sweep " + kSweep + " -o " + one.string() + " --threads 1").code, 0);
  ASSERT_EQ(Mjm("sweep " + kSweep + " -o " + two.string() + " --threads 2").code, 0);
  const std::string table = Slurp(one / "table.csv");
  EXPECT_EQ(table, Slurp(two / "table.csv"));
  const auto rows = Rows(table);
  ASSERT_EQ(rows.size(), 10u);  // header + 3 x 3 grid
  EXPECT_EQ(rows[0], (std::vector<std::string>{"variant", "stiffness", "mass", "status",
                                               "peak_force", "t_lowest", "final_z"}));
  EXPECT_EQ(rows[6][1], "0.2");  // the last parameter varies fastest
  EXPECT_EQ(rows[6][2], "2");

  // three shards, gathered in any order, give the same table
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(Mjm("sweep " + kSweep + " -o " + (Dir() / ("s" + std::to_string(i))).string() +
                  " --shard " + std::to_string(i) + "/3")
                  .code,
              0);
  ASSERT_EQ(Mjm("sweep gather " + s2.string() + " " + s0.string() + " " + s1.string() + " -o " +
                g.string())
                .code,
            0);
  EXPECT_EQ(Slurp(g / "table.csv"), table);
  // a missing shard or one given twice is refused
  const Result missing =
      Mjm("sweep gather " + s0.string() + " " + s1.string() + " -o " + (Dir() / "g2").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("variant 2 of 9 is in none"), std::string::npos) << missing.err;
  EXPECT_EQ(Mjm("sweep gather " + s0.string() + " " + s0.string() + " " + s1.string() + " -o " +
                (Dir() / "g3").string())
                .code,
            2);
  // an occupied folder is refused
  EXPECT_EQ(Mjm("sweep " + kSweep + " -o " + one.string()).code, 2);
}

TEST(Sweep, ARowEqualsARunOfTheVariantWrittenByHand) {
  // variant 5: stiffness 0.2 N/mm, mass 2 kg, written into a copy of the base case by hand
  std::string text = Slurp(kExamples + "spring_pendulum.yaml");
  const std::string k_old = "stiffness: 0.2 N/mm", m_old = "mass: 1 kg";
  ASSERT_NE(text.find(k_old), std::string::npos);
  ASSERT_NE(text.find(m_old), std::string::npos);
  text.replace(text.find(m_old), m_old.size(), "mass: 2 kg");
  const fs::path kase = Dir() / "variant5.yaml", out = Dir() / "variant5", sw = Dir() / "v5";
  fs::remove_all(out);
  fs::remove_all(sw);
  fs::create_directories(Dir());
  std::ofstream(kase) << text;
  ASSERT_EQ(Mjm("run -q " + kase.string() + " -o " + out.string()).code, 0);
  ASSERT_EQ(Mjm("sweep " + kSweep + " -o " + sw.string()).code, 0);
  const auto row = Rows(Slurp(sw / "table.csv"))[6];
  ASSERT_EQ(row[0], "5");
  const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  // the table prints %.10g; the summary has the full double
  char peak[32];
  std::snprintf(peak, sizeof peak, "%.10g",
                summary["channels"]["spring.force"]["max"].get<double>());
  EXPECT_EQ(row[4], peak);
  EXPECT_EQ(std::stod(row[5]), summary["channels"]["bob.z"]["t_min"].get<double>());
  // final: the last row of bodies.csv, column bob.z
  const auto bodies = Rows(Slurp(out / "bodies.csv"));
  const auto col = std::find(bodies[0].begin(), bodies[0].end(), "bob.z") - bodies[0].begin();
  EXPECT_EQ(row[6], bodies.back()[col]);
}

TEST(Sweep, LatinHypercubePutsOneSamplePerStratumAndFollowsItsSeed) {
  const fs::path f = Dir() / "lhs.yaml";
  fs::create_directories(Dir());
  auto write = [&](int seed) {
    std::ofstream(f) << "base: " << kExamples << "spring_pendulum.yaml\n"
                     << "sampling: {method: latin_hypercube, samples: 16, seed: " << seed << "}\n"
                     << "parameters:\n"
                     << "  - {name: k, path: tissues.spring.stiffness, unit: N/m, min: 100, "
                        "max: 300}\n"
                     << "  - {name: c, path: tissues.spring.damping, unit: N*s/m, min: 0.1, "
                        "max: 10, scale: log}\n"
                     << "outputs: [{name: f, channel: spring.force, stat: max}]\n";
  };
  write(7);
  const mjm::sweep::Spec spec = mjm::sweep::ReadSpec(f.string());
  const auto v = mjm::sweep::Variants(spec);
  ASSERT_EQ(v.size(), 16u);
  for (int p = 0; p < 2; ++p) {
    std::vector<int> strata;
    for (const auto& row : v) {
      const double u = p == 0 ? (row[0] - 100) / 200
                              : (std::log(row[1]) - std::log(0.1)) / (std::log(10) - std::log(0.1));
      ASSERT_GE(u, 0);
      ASSERT_LT(u, 1);
      strata.push_back(static_cast<int>(u * 16));
    }
    std::sort(strata.begin(), strata.end());
    for (int i = 0; i < 16; ++i) EXPECT_EQ(strata[i], i) << "parameter " << p;
  }
  EXPECT_EQ(mjm::sweep::Variants(mjm::sweep::ReadSpec(f.string())), v);  // same seed, same set
  write(8);
  EXPECT_NE(mjm::sweep::Variants(mjm::sweep::ReadSpec(f.string())), v);
}

TEST(Sweep, BadSweepFilesAreOneLineWithThePlace) {
  fs::create_directories(Dir());
  const std::string head = "base: " + kExamples + "spring_pendulum.yaml\n";
  const struct {
    std::string text, expect;
  } cases[] = {
      {head + "parameters: [{name: k, path: tissues.spring.stiffness, values: [1]}]\n"
              "outputs: [{name: f, channel: spring.force, stat: max}]\nthreads: 2\n",
       ":4:1: unknown key 'threads'"},
      {head + "parameters: [{name: k, path: tissues.sprung.stiffness, values: [1]}]\n"
              "outputs: [{name: f, channel: spring.force, stat: max}]\n",
       "nothing at 'sprung'"},
      {head + "parameters: [{name: k, path: tissues.spring.stiffness, values: [1 N/m]}]\n"
              "outputs: [{name: f, channel: spring.force, stat: max}]\n",
       "must be a finite number"},
      {head + "parameters: [{name: k, path: tissues.spring.stiffness, values: [1]}]\n"
              "outputs: [{name: f, channel: spring.forse, stat: max}]\n",
       "no output channel 'spring.forse'"},
      {head + "parameters: [{name: k, path: tissues.spring.stiffness, values: [1]}]\n"
              "outputs: [{name: f, channel: spring.force, stat: median}]\n",
       "'stat' is min, max"},
  };
  for (const auto& c : cases) {
    const fs::path f = Dir() / "bad.yaml";
    std::ofstream(f) << c.text;
    const Result r = Mjm("sweep " + f.string() + " -o " + (Dir() / "bad_out").string());
    EXPECT_EQ(r.code, 2) << c.expect;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(f.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(Dir() / "bad_out" / "table.csv"));
  }
}

}  // namespace
