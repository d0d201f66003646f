// An in-process run that keeps every sample's state and element outputs and the checkpoints it
// hands out: the resume tests compare such runs bit for bit.
#pragma once

#include <vector>

#include "mjm/core/simulator.hpp"

namespace mjm::test {

struct RecordedRun {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> x;
  std::vector<std::vector<double>> out;  // Data::element_out at each sample
  std::vector<SimulatorState> checkpoints;
  RunResult result;
};

class SampleRecorder final : public SampleSink {
 public:
  explicit SampleRecorder(RecordedRun& r) : r_(r) {}
  void Sample(const Model&, const Data& d) override {
    r_.t.push_back(d.t);
    r_.x.push_back(d.x);
    r_.out.push_back(d.element_out);
  }

 private:
  RecordedRun& r_;
};

// Runs model from t = 0 or from `resume`, with checkpoints every checkpoint_every [s] and
// `threads` threads, the stages profiled (RunResult::profile).
inline RecordedRun SimulateRecorded(const Model& model, double checkpoint_every,
                                    const SimulatorState* resume, int threads = 1) {
  RecordedRun r;
  Data data(model);
  SampleRecorder sink(r);
  RunControl control;
  control.checkpoint_every = checkpoint_every;
  control.checkpoint = [&](const SimulatorState& s) { r.checkpoints.push_back(s); };
  control.resume = resume;
  control.profile_every = 1;
  control.threads = threads;
  r.result = Simulate(model, data, sink, control);
  return r;
}

}  // namespace mjm::test
