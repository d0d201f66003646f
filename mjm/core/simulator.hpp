// The run loop: integrate from 0 to t_end, sample outputs every output_dt, watch for
// divergence (NaN/Inf, energy created, runaway speeds) and for a stop request.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "mjm/core/model.hpp"

namespace mjm {

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  // Called at t = 0 and every output interval with data evaluated at (t, x).
  virtual void Sample(const Model& model, const Data& data) = 0;
};

struct EnergyReport {
  double initial = 0;     // kinetic + potential at t = 0 [J]
  double final = 0;       // at the last sample [J]
  double work_in = 0;     // work of loads, gravity and driven bodies on the system [J]
  double dissipated = 0;  // energy dissipated by dampers [J]
  double max_drift = 0;   // max |E + D − W − E0| over the samples [J]
  double scale = 0;       // max of KE + |PE| + |W| + D over the samples [J]
};

// Wall time by stage [s] (issue 9): measured around the loop's parts, and for the parts of an
// evaluation from the timed evaluations (StageProfile), scaled to all of them.
struct StageTimes {
  double total = 0;                // the run loop
  double contact_detection = 0;    // FCL broad and narrow phase, penetration search
  double contact_forces = 0;       // contact laws, pressures, friction
  double tissues = 0;              // the other force elements
  double kinematics_dynamics = 0;  // kinematics, loads, Newton–Euler per body
  double integration = 0;          // the integrator's own arithmetic, latches, checks
  double output = 0;               // samples to the sinks, checkpoints
  long evaluations = 0, timed_evaluations = 0;
  long contact_evaluations = 0, full_detections = 0;  // pair evaluations, and full ones of them
  // Rejected adaptive steps by what had the largest scaled error in them, most first: a free
  // body's name (any of its 13 states), an element's name (its internal states), or "energy
  // balance" (the work and dissipation integrals). Counted since the run (or its resume) began.
  std::vector<std::pair<std::string, long>> rejected_steps;
};

struct RunResult {
  std::string status = "completed";  // completed | failed | interrupted
  std::string message;
  long steps = 0;
  long samples = 0;
  double t_reached = 0;                       // time of the last sample [s]
  double dt_min_taken = 0, dt_max_taken = 0;  // [s]
  EnergyReport energy;
  std::vector<std::string> warnings;
  std::vector<ElementEvent> events;  // e.g. ligament failures, with their times
  StageTimes profile;                // filled when RunControl::profile_every > 0
};

// Everything the run loop needs to continue exactly where it stopped: a run resumed from it
// gives bit-identical samples to one that never stopped (issue 10).
struct SimulatorState {
  double t = 0;                      // time of the last sample [s]
  Eigen::VectorXd x;                 // full state at t
  std::vector<double> discrete;      // element latches
  std::vector<ElementEvent> events;  // element events so far
  long sample_index = 0;             // samples taken after t = 0
  double h_adaptive = 0;             // next adaptive step [s]
  double err_adaptive = 1e-4;        // scaled error of the last accepted adaptive step
  double energy_balance0 = 0;        // E + D − W at t = 0 [J]
  RunResult result;                  // counters, extremes and energy report so far
};

struct RunControl {
  const std::atomic<bool>* stop = nullptr;        // set asynchronously to interrupt
  std::function<void(double fraction)> progress;  // called a few times per second at most
  // Checkpoints: after the sample that first reaches each multiple of checkpoint_every
  // (simulated time, so the instants do not depend on the machine) the loop hands its state
  // to checkpoint, after the sink has seen that sample.
  double checkpoint_every = 0;  // [s]; 0: no checkpoints
  std::function<void(const SimulatorState&)> checkpoint;
  const SimulatorState* resume = nullptr;  // continue from this state instead of t = 0
  int profile_every = 0;  // time every this many evaluations (RunResult::profile); 0: off
  // Threads for an evaluation's contact detections (WorkerPool), the calling one included; the
  // samples do not depend on it, bit for bit.
  int threads = 1;
};

// Initialises data from the model (or from control.resume) and runs. The caller has checked
// stability. When resuming, the sink does not see the resumed sample again.
RunResult Simulate(const Model& model, Data& data, SampleSink& sink, const RunControl& control);

// Current energy balance E + D − W (conserved quantity) and its parts, from the last
// evaluation in data. [J]
struct EnergyState {
  double kinetic, potential, work_in, dissipated;
  double Balance() const { return kinetic + potential + dissipated - work_in; }
};
EnergyState CurrentEnergy(const Model& model, const Data& data);

}  // namespace mjm
