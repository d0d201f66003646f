// The cyclic-movement study (seed 003, issue 6 layer C) that `mjm run` runs on a case with a
// `cyclic:` protocol: cyclic rotations of a joint driven by two antagonistic muscle groups with
// alternating excitation bursts. For each position (an angle range) the burst switch times are
// found by shooting so that every movement reverses at the range's ends (Runner::Tune); the
// command (mjm/app/cyclic.cpp) writes the tuned case, runs it and reports the durations.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_reader.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/core/simulator.hpp"
#include "tissues/muscle.hpp"

namespace mjm::studies::cyclic {

constexpr double kDeg = kPi / 180;

struct Position {
  std::string name;
  double lo = 0, hi = 0;  // [rad]
  int first = -1;         // direction of the first movement: +1 supination, −1 pronation
};

struct Reference {
  std::string position;
  std::vector<std::pair<std::string, std::array<double, 2>>> rows;  // label → (sup, pro) [ms]
};

struct Protocol {
  std::string body1, body2;
  Vec3 axis = Vec3::UnitX();  // in body 1's frame; rotation of body 2 about it, + = supination
  std::vector<std::string> supinators, pronators;
  double excitation = 1;     // burst level
  std::string fit_position;  // non-empty: fit the level to fit_duration at this position
  double fit_duration = 0;   // [s]
  double ramp = 1e-3;        // [s]
  bool balance = false;      // the stronger group's bursts scaled to the weaker's capacity
  int movements = 4;         // after the first
  std::vector<Position> positions;
  std::vector<Reference> reference;
};

// The `cyclic:` map of a case. Throws InputError.
Protocol ReadProtocol(const SpecReader& r, const YAML::Node& c, const CaseSpec& spec);

// Rotation of body 2 relative to body 1 about the axis (fixed in body 1), continuous in time:
// the twist angle 2 atan2(q·â, q_w) of q_12 = q_W1⁻¹ q_W2, unwrapped between samples. [rad]
class AngleProbe final : public SampleSink {
 public:
  AngleProbe(int b1, int b2, const Vec3& axis) : b1_(b1), b2_(b2), axis_(axis) {}
  // Stop at the first sample after t_watch that moves against dir, and report the extremum
  // in direction dir since t_from (refined by a parabola through its neighbours): the end of
  // a movement that started at t_from and whose burst stopped at t_watch.
  void Watch(double t_from, double t_watch, int dir, std::atomic<bool>* stop) {
    t_from_ = t_from;
    t_watch_ = t_watch;
    dir_ = dir;
    stop_ = stop;
  }
  void Sample(const Model&, const Data& d) override;
  std::vector<double> t, theta;
  bool found = false;
  double t_ext = 0, theta_ext = 0;

 private:
  int b1_, b2_;
  Vec3 axis_;
  double t_from_ = 0, t_watch_ = 0;
  int dir_ = 1;
  long best_ = -1;
  std::atomic<bool>* stop_ = nullptr;
};

// Root of f between a and b, f(a) < 0 < f(b), by the Illinois variant of regula falsi (Dowell
// & Jarratt 1971): the retained end's value is halved when the same end is kept twice. Stops
// when |f| < f_tol or the bracket is narrower than x_tol (a > b is allowed); returns the last
// point and its f.
template <class F>
std::pair<double, double> Illinois(F&& f, double a, double fa, double b, double fb, double f_tol,
                                   double x_tol, int max_iterations) {
  double x = a, fx = fa;
  int side = 0;
  for (int it = 0; it < max_iterations && std::abs(b - a) > x_tol; ++it) {
    x = (a * fb - b * fa) / (fb - fa);
    fx = f(x);
    if (std::abs(fx) < f_tol) break;
    if (fx < 0) {
      a = x, fa = fx;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = x, fb = fx;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return {x, fx};
}

struct TooWeak : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Tuned {
  double level_sup = 1, level_pro = 1;  // burst levels of the two groups
  std::vector<double> switches;         // burst switch times [s]
  std::vector<double> reversals;        // times of the movements' ends [s]
  std::vector<double> angles;           // angles there [rad]
  std::vector<int> dirs;                // each movement's direction
};

// Moment arm r = −dL/dφ [m] of a muscle about the axis (body 1's frame) through body 2's
// origin, body 2 turned by φ from the initial pose (central differences of the path length).
double MomentArm(const Model& model, const HillMuscle& m, int b1, int b2, const Vec3& axis,
                 double phi);

// Direction of movement k at a position.
inline int Direction(const Position& q, int k) {
  return k % 2 == 0 ? q.first : -q.first;
}

class Runner {
 public:
  // base: the case's tree, with its `cyclic:` protocol (throws InputError when it does not parse)
  Runner(const YAML::Node& base, const Protocol& P, std::string label, std::string base_dir,
         const Model& model, int b1, int b2, SurfaceCache* surfaces)
      : base_(base),
        base_spec_(WithoutProtocol(base, label, base_dir)),
        P_(P),
        label_(std::move(label)),
        dir_(std::move(base_dir)),
        model_(model),
        b1_(b1),
        b2_(b2),
        surfaces_(surfaces) {}

  // Burst levels (supinators, pronators) at a position for the base level: with `balance`, the
  // stronger group's level is scaled down so that both groups' capacities Σ F_max |r| at the
  // middle of the range are equal (seed 003 after Winter & Kleweno 1993: harmonic movement
  // needs equal torques both ways).
  std::pair<double, double> Levels(const Position& q, double level) const;

  // The case with the bursts of the given switch times and t_end, as a tree (to write).
  YAML::Node Variant(std::pair<double, double> levels, const std::vector<double>& sw, int first,
                     double t_end, const std::string& name) const;
  // The same case set in a copy of the base's parsed spec (the tuning's runs: no YAML written or
  // read per run); the same model as Variant's tree parsed, bit for bit.
  CaseSpec VariantSpec(std::pair<double, double> levels, const std::vector<double>& sw, int first,
                       double t_end, const std::string& name) const;

  // Runs a variant, stopping at the end of the movement in direction dir that started at
  // t_from once its burst has stopped at t_watch (t_watch < 0: to the end). Throws on a refused or
  // failed run.
  AngleProbe Run(const CaseSpec& variant, double t_from, double t_watch, int dir) const;

  // Shooting: switch k is placed so that movement k reverses at its end of the range
  // (bracketed root of the overshoot by the Illinois method, to 0.01° or 10 µs).
  Tuned Tune(const Position& q, double level) const;

  static std::string FormatAngle(double a);

 private:
  // The case without its protocol, parsed (the spec the tuning's variants copy).
  static CaseSpec WithoutProtocol(const YAML::Node& base, const std::string& label,
                                  const std::string& base_dir);
  // A group's excitation: (t [s], u) points of its bursts, on at the start when `on`.
  std::vector<std::pair<double, double>> Bursts(double level, const std::vector<double>& sw,
                                                bool on, double t_end) const;

  YAML::Node base_;
  CaseSpec base_spec_;  // base_ without its protocol, parsed once
  const Protocol& P_;
  std::string label_, dir_;
  const Model& model_;
  int b1_, b2_;
  SurfaceCache* surfaces_;  // shared by every run of the tuning and the final runs
};

// Mean duration [s] of the supinations (s = +1) or pronations (−1) after the first movement.
double MeanDuration(const Tuned& T, int s);

// The burst level whose mean movement duration at P.fit_position is P.fit_duration (Illinois
// on the log of the level, to 0.05 ms; a level too weak to reach the ends counts as 1 s).
struct LevelFit {
  double level = 1;
  int iterations = 0;
  bool full_too_slow = false;  // even full excitation is slower: level 1
  double full_duration = 0;    // [s] the mean duration at full excitation
};
LevelFit FitLevel(const Runner& runner, const Protocol& P);

}  // namespace mjm::studies::cyclic
