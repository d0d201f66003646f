// Checkpoints (issue 10): a run resumed from a checkpoint gives the same samples, bit for bit,
// as one that never stopped — in process for every integrator, and end to end by killing
// `mjm run` mid-way with SIGKILL or SIGTERM and resuming it with --resume.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app_test_util.hpp"
#include "mjm/case/case_spec.hpp"
#include "mjm/core/simulator.hpp"
#include "recorded_run.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace mjm {
namespace {

using test::Slurp;

fs::path Scratch(const std::string& name) {
  const fs::path p = test::ScratchRoot("ckpt") / name;
  fs::remove_all(p);
  return p;
}

// A block pulled away from the ground by a ramp force through a Mattucci ALL ligament that
// fails part-way (a discrete state and an event), with a damped spring behind it.
std::string FailureCase(const std::string& integrator, const std::string& failure = "true") {
  return R"(mjm: 1
name: ligament_failure
settings: {t_end: 0.3 s, integrator: )" +
         integrator + R"(, dt: 0.02 ms}
output: {dt: 1 ms}
bodies:
  - {name: ground, type: fixed}
  - {name: block, mass: 0.2 kg, inertia: [1e-5, 1e-5, 1e-5], position: "0 0 20 mm"}
tissues:
  - name: all
    type: ligament
    path: [{body: ground, point: [0, 0, 0]}, {body: block, point: [0, 0, 0]}]
    law: {type: mattucci, ligament: ALL, failure: )" +
         failure + R"(}
    reference_strain: 0
  - {name: spring, type: spring_dashpot, body1: ground, point1: [0, 0, 0], body2: block,
     point2: [0, 0, 0], stiffness: 5 N/mm, damping: 4 N*s/m}
loads:
  - {name: pull, type: force, body: block, direction: [0, 0, 1],
     magnitude: {type: ramp, start: 0 s, end: 0.3 s, from: 0 N, to: 600 N}}
)";
}

TEST(Checkpoint, ResumedRunIsBitIdenticalForEveryIntegrator) {
  for (const std::string integrator : {"symplectic_euler", "rk4", "dopri5"}) {
    SCOPED_TRACE(integrator);
    const fs::path file = Scratch("failure_" + integrator + ".yaml");
    std::ofstream(file) << FailureCase(integrator);
    const Model model = Compile(ParseCaseFile(file.string()));
    const test::RecordedRun full = test::SimulateRecorded(model, 0.05, nullptr);
    ASSERT_EQ(full.result.status, "completed") << full.result.message;
    // the ligament must fail mid-run, or the discrete state goes untested
    ASSERT_EQ(full.result.events.size(), 1u);
    const double t_fail = full.result.events[0].t;
    ASSERT_GT(t_fail, 0.06);
    ASSERT_LT(t_fail, 0.29);
    // checkpoints at the first sample reaching each multiple of 0.05 s
    ASSERT_EQ(full.checkpoints.size(), 5u);  // 0.05 … 0.25 (t_end ends the run, no checkpoint)
    for (size_t i = 0; i < full.checkpoints.size(); ++i)
      EXPECT_NEAR(full.checkpoints[i].t, 0.05 * (i + 1), 1e-12);

    // resume from one before the failure and one after it
    for (size_t c : {size_t{0}, full.checkpoints.size() - 1}) {
      const SimulatorState& from = full.checkpoints[c];
      const test::RecordedRun rest = test::SimulateRecorded(model, 0.05, &from);
      const size_t offset = static_cast<size_t>(from.sample_index) + 1;
      ASSERT_EQ(rest.t.size() + offset, full.t.size());
      for (size_t i = 0; i < rest.t.size(); ++i) {
        ASSERT_EQ(rest.t[i], full.t[i + offset]);
        ASSERT_EQ(std::memcmp(rest.x[i].data(), full.x[i + offset].data(),
                              sizeof(double) * rest.x[i].size()),
                  0)
            << "sample " << i + offset;
      }
      EXPECT_EQ(rest.result.steps, full.result.steps);
      EXPECT_EQ(rest.result.samples, full.result.samples);
      EXPECT_EQ(rest.result.energy.max_drift, full.result.energy.max_drift);
      EXPECT_EQ(rest.result.dt_min_taken, full.result.dt_min_taken);
      ASSERT_EQ(rest.result.events.size(), 1u);
      EXPECT_EQ(rest.result.events[0].t, t_fail);
      // the later checkpoints are the same too
      ASSERT_EQ(rest.checkpoints.size(), full.checkpoints.size() - c - 1);
    }
  }
}

TEST(Checkpoint, AMattucciLigamentWithoutFailureHoldsItsForceAndReportsTheCrossing) {
  // The same case with failure: false: the event still names the crossing of d_fail (4.12 mm)
  // at the same time as with failure (the motion is the same up to it), and the ligament still
  // carries its law's maximum at the end — the run is not read as intact tissue, and the model
  // does not lose the ligament.
  const fs::path with = Scratch("fails.yaml"), without = Scratch("holds.yaml");
  std::ofstream(with) << FailureCase("rk4");
  std::ofstream(without) << FailureCase("rk4", "false");
  const test::RecordedRun a =
      test::SimulateRecorded(Compile(ParseCaseFile(with.string())), 0.05, nullptr);
  const Model holds = Compile(ParseCaseFile(without.string()));
  const test::RecordedRun b = test::SimulateRecorded(holds, 0.05, nullptr);
  ASSERT_EQ(a.result.events.size(), 1u);
  ASSERT_EQ(b.result.events.size(), 1u);
  EXPECT_EQ(b.result.events[0].element, "all");
  EXPECT_EQ(b.result.events[0].what.rfind("past failure: ", 0), 0u) << b.result.events[0].what;
  EXPECT_EQ(b.result.events[0].t, a.result.events[0].t);
  // the block ends beyond d_fail, pulled by 600 N: the ligament (element 0: deflection,
  // force = out[3], out[4]) holds the curve's maximum, as without failure it never would drop
  const MattucciParams all = MattucciCervical("ALL");
  const ForceLawPtr law = MakeMattucciLaw(all);
  ASSERT_GT(b.out.back()[3], all.d_fail * 1e-3);
  EXPECT_NEAR(b.out.back()[4], law->Force(all.d_fail * 1e-3), 1e-6);
  EXPECT_EQ(a.out.back()[4], 0.0);
}

// `mjm run` as a child process; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string exe = MJM_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> a = args;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(MJM_EXE, argv.data());
    ::_exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int MjmRun(const std::vector<std::string>& args) {
  return Wait(Spawn(args));
}

// Waits until OUT/checkpoint.json exists (the run is then mid-way), then sends sig.
// Returns false if the run ended first.
bool KillAfterFirstCheckpoint(pid_t pid, const fs::path& out, int sig) {
  for (int i = 0; i < 60000; ++i) {
    if (fs::exists(out / "checkpoint.json")) {
      ::kill(pid, sig);
      return true;
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  return false;
}

const std::string kBallContact = std::string(MJM_SOURCE_DIR) + "/cases/examples/ball_contact.yaml";

// The uninterrupted run of the ball-contact case, made once for the two kill tests (each run
// takes about 25 s in the -O0 build of the Debug step).
const fs::path& ReferenceRun() {
  static const fs::path ref = [] {
    const fs::path r = Scratch("ref");
    EXPECT_EQ(MjmRun({"run", "-q", kBallContact, "-o", r.string()}), 0);
    return r;
  }();
  return ref;
}

// Kills a checkpointing run with sig after its first checkpoint, resumes it and compares with
// the uninterrupted run.
void KillAndResume(int sig) {
  const fs::path& ref = ReferenceRun();
  const fs::path out = Scratch(sig == SIGKILL ? "killed" : "terminated");
  {
    fs::remove_all(out);
    // a checkpoint every 10 ms of the 0.3 s run; the first comes after 1/30 of the work
    const pid_t pid =
        Spawn({"run", "-q", kBallContact, "-o", out.string(), "--checkpoint-every", "0.01"});
    ASSERT_TRUE(KillAfterFirstCheckpoint(pid, out, sig)) << "the run ended before the kill";
    const int code = Wait(pid);
    if (sig == SIGKILL) {
      EXPECT_EQ(code, 128 + SIGKILL);
      EXPECT_FALSE(fs::exists(out / "summary.json"));
      // whatever reached the disk ends with a whole row, and nothing claims to be complete
      for (const char* f : {"bodies.csv", "tissues.csv", "contacts.csv"}) {
        EXPECT_FALSE(fs::exists(out / f)) << f;
        const std::string text = Slurp(out / (std::string(f) + ".partial"));
        ASSERT_FALSE(text.empty()) << f;
        EXPECT_EQ(text.back(), '\n') << f;
      }
    } else {
      EXPECT_EQ(code, 130);
      const auto j = nlohmann::json::parse(Slurp(out / "summary.json"));
      EXPECT_EQ(j["status"], "interrupted");
    }
    const std::string rows_before = Slurp(out / "bodies.csv.partial") + Slurp(out / "bodies.csv");
    ASSERT_EQ(MjmRun({"run", "-q", kBallContact, "-o", out.string(), "--resume"}), 0);
    for (const char* f : {"bodies.csv", "tissues.csv", "contacts.csv"}) {
      EXPECT_EQ(Slurp(out / f), Slurp(ref / f)) << f << " differs from the uninterrupted run";
      EXPECT_FALSE(fs::exists(out / (std::string(f) + ".partial"))) << f;
    }
    EXPECT_FALSE(fs::exists(out / "checkpoint.json"));  // completed: nothing to resume
    const auto a = nlohmann::json::parse(Slurp(out / "summary.json"));
    const auto b = nlohmann::json::parse(Slurp(ref / "summary.json"));
    EXPECT_EQ(a["status"], "completed");
    for (const char* k : {"steps", "samples", "t_reached", "channels", "energy", "dt_min_taken"})
      EXPECT_EQ(a[k], b[k]) << k;
    EXPECT_GT(a["resumed_at"].get<double>(), 0.0);
    EXPECT_LT(a["resumed_at"].get<double>(), 0.3);
    EXPECT_LT(rows_before.size(), Slurp(ref / "bodies.csv").size() + 1);
  }
}

TEST(Checkpoint, KilledRunResumesToTheUninterruptedResult) {
  KillAndResume(SIGKILL);
}

TEST(Checkpoint, TerminatedRunResumesToTheUninterruptedResult) {
  KillAndResume(SIGTERM);
}

TEST(Checkpoint, ResumeRefusesWhatItCannotContinue) {
  const fs::path out = Scratch("refuse");
  // nothing to resume from
  fs::create_directories(out);
  EXPECT_EQ(MjmRun({"run", "-q", kBallContact, "-o", out.string(), "--resume"}), 2);
  // a checkpoint of another case
  const pid_t pid =
      Spawn({"run", "-q", kBallContact, "-o", out.string(), "--checkpoint-every", "0.01"});
  ASSERT_TRUE(KillAfterFirstCheckpoint(pid, out, SIGKILL));
  Wait(pid);
  const fs::path other = Scratch("other.yaml");
  std::ofstream(other) << FailureCase("rk4");
  EXPECT_EQ(MjmRun({"run", "-q", other.string(), "-o", out.string(), "--resume"}), 2);
  // --resume with --overwrite
  EXPECT_EQ(MjmRun({"run", "-q", kBallContact, "-o", out.string(), "--resume", "--overwrite"}), 2);
  // a damaged checkpoint
  std::ofstream(out / "checkpoint.json") << "{\"format\": \"mjm checkpoint 1\", \"state\": ";
  EXPECT_EQ(MjmRun({"run", "-q", kBallContact, "-o", out.string(), "--resume"}), 2);
  // a folder holding a checkpoint is occupied for a fresh run
  EXPECT_EQ(MjmRun({"run", "-q", kBallContact, "-o", out.string()}), 2);
}

}  // namespace
}  // namespace mjm
