// mjm diagnose (issue 8): where a case disagrees with measured channels, which named effect
// is missing, the case with that effect added and fitted, and the gap before and after.
//
//   compare → locate (windows, structure of the residual) → hypothesise (candidate effects,
//   each a model augmentation with a few bounded parameters) → fit each on the first half of
//   every channel's window (Levenberg–Marquardt, Eigen) → select by AICc and by the error on the
//   held-out second half, rejecting fits on a bound or not identifiable → add the winner, refit
//   on all data → repeat while a further effect is significant.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjm/studies/case_variants.hpp"
#include "mjm/studies/model_expression.hpp"

namespace mjm::diagnose {

// One measured channel, resampled nowhere: the model is interpolated at the measured times.
struct Channel {
  std::string name;
  // `model:` (as `mjm compare`'s reference files): a column of bodies.csv / tissues.csv /
  // contacts.csv, or {column, plus, minus, twist, scale, zero_start} (ModelExpression)
  ModelExpression model;
  std::vector<size_t> raw;     // the output columns it reads (Measured::columns), in order
  std::string abscissa_place;  // FILE:LINE:COL of `abscissa.model`, for errors
  // measured, SI, inside the window; t is the abscissa: time [s], or the driving variable
  std::vector<double> t, y;
  // The driving variable as the abscissa (e.g. the pronation angle): the model column whose
  // value the measured abscissa gives; the model is read where that column first reaches each
  // measured value. Empty: time.
  std::string abscissa_model;
  std::string abscissa_unit = "s";  // how t is shown (plots, report); t itself stays SI
  double abscissa_scale = 1;        // SI per shown unit
  std::vector<double> sd;           // per sample: given, or the estimated noise level
  bool sd_estimated = false;
  double t0 = 0, t1 = 0;  // window [s]
  // the window cut into this many equal blocks: fitted on the even ones, held out on the odd
  // (2: the first half fitted, the second held out)
  int split_blocks = 2;
};

struct ParameterSpec {
  std::string name, unit;  // unit of the values written into the case ("" SI)
  double lo = 0, hi = 1, initial = 0;
  // At its lower bound the element no longer acts on the motion (a stiffness decades below
  // what matters): a fit there means "free", reported as such, not a rejection on the bound.
  bool free_below = false;
  // For the first parameter: the fit first scans its range at this many evenly spaced points
  // (0: none), the others at their start, and starts from the best: for responses flat over
  // part of the range (a stiffness far above what matters, a friction torque far below, a limit
  // beyond the motion), where a local start would not see the way.
  int scan = 0;
};

struct Effect {
  std::string id;       // unique: family and target, e.g. "damping:spring_dashpot"
  std::string family;   // e.g. "viscous damping in a tissue group"
  std::string meaning;  // one sentence of physics
  std::vector<ParameterSpec> parameters;
  // What the effect adds to the case's structure (an element, a law of another kind), written
  // into a case tree once before it is fitted, its values those of the parameters' start; null:
  // nothing. Returns "" or what is wrong.
  std::function<std::string(YAML::Node root)> structure;
  // The values it sets for parameter values theta (each in its parameter's unit), at dotted
  // paths of the tree with its structure: a fit sets them typed in the parsed case
  // (studies::BaseCase) at each evaluation.
  std::function<std::vector<studies::ValueEdit>(const std::vector<double>& theta)> values;
};

// The effect with parameter values theta written into a case tree (its structure, then its
// values): "" or what is wrong.
std::string Apply(const Effect& e, YAML::Node root, const std::vector<double>& theta);

struct Measured {
  std::string file;
  std::vector<Channel> channels;
  std::vector<std::string> columns;  // the output columns the channels read, once each
  // Point data (a channel of fewer than 10 samples, e.g. a paper's table of maxima): candidates
  // are scored on all of it and held out one channel at a time (fitted to the others); AICc is
  // left out where a candidate has as many parameters as data.
  bool channel_folds = false;
  std::vector<Effect> user_effects;  // `effects:` of the measured file
  // `refit:` of the measured file: the baseline's own free parameters, refitted on all data
  // before any effect and jointly with every candidate (no parameters: none)
  Effect refit;
};

// The user's own candidate effects: `effects:` of a measured file or `diagnose_effects:` of a
// case, [{name, meaning, parameters: [{path, unit, min, max, initial}]}]. Throws InputError.
std::vector<Effect> ReadUserEffects(const std::string& file, const YAML::Node& effects,
                                    const std::string& key);

// Reads the measured-data mapping (docs/diagnose.md). Throws InputError.
Measured ReadMeasured(const std::string& path);

// Peak relative angular speed |ω₂ − ω₁| [rad/s] of two bodies (by name) in the baseline run: the
// rate a joint between them works at (0 when it does not move or is not known).
using JointRate = std::function<double(const std::string& body1, const std::string& body2)>;

// The built-in candidates that apply to this case (tissue damping per group, toe region per
// linear ligament, slack length / pre-strain per tissue, mass per free body, gravity, friction
// and a limit per compliant joint axis) plus the user's. joint_rate sets the friction
// candidates' slip rate (null: the fallback 0.1 rad/s). The case's numbers that set the
// candidates' ranges are read by the case reader (relative files from base_dir).
std::vector<Effect> Candidates(const YAML::Node& root, const std::string& base_dir,
                               const std::vector<Effect>& user,
                               const JointRate& joint_rate = nullptr);

// One candidate acting on several targets with shared parameters, asked for by an id
// "FAMILY:A+B+C.SUFFIX" (e.g. "limit:C5C6+C6C7+C7T1.ry": one limit and one sharpness at the
// three joints): the members are FAMILY:A.SUFFIX, … (a target written with its own suffix keeps
// it), each a candidate of the case with the same parameters; the group adds every member's
// structure and sets every member's values from the one theta. Throws std::invalid_argument
// naming a missing member or parameters that differ.
Effect GroupedEffect(const std::string& id, const std::vector<Effect>& candidates);

struct Options {
  int threads = 1;
  int max_effects = 3;
  // restrict candidates to these ids or families' prefixes; an id with '+' asks for a group
  // (GroupedEffect)
  std::vector<std::string> only;
  // One line at a time as the diagnosis goes (the baseline, each candidate's fit as it ends,
  // each iteration's choice), called from the worker threads one at a time; empty: silent.
  std::function<void(const std::string&)> progress;
};

// A stop request (studies::RequestStop, case_variants.hpp): the running simulations stop at
// their next step, no further one is compiled or run, and Diagnose returns at once; what it
// returns then is not a diagnosis (the command writes nothing).

// The whole loop; returns diagnosis.json's content. The augmented case tree goes to *augmented
// (unchanged when nothing was added); the per-channel series (measured, baseline, final) to
// *plots as {channel: {t, measured, baseline, final}}.
nlohmann::json Diagnose(const YAML::Node& root, const std::string& case_label,
                        const std::string& base_dir, const Measured& measured, const Options& opt,
                        YAML::Node* augmented, nlohmann::json* plots);

}  // namespace mjm::diagnose
