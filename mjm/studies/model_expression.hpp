// The model side of a measured channel, as `mjm compare`'s reference files and `mjm diagnose`'s
// measured files both write it (docs/user-guide.md, docs/diagnose.md):
//   model: {column, plus: [..], minus, twist: x|y|z, scale, zero_start}   or   model: COLUMN
//   y = scale · (column + Σ plus − minus), less its first sample with zero_start;
//   with twist, column and minus name bodies and y is their rotation about that world axis
//   from the quaternion, 2 atan2(q_axis, q_w) unwrapped (UnwrappedTwist) [rad].
// One reader and one evaluation serve both commands, so the two files cannot drift apart.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "mjm/case/spec_reader.hpp"

namespace mjm {

struct ModelExpression {
  std::string column;             // a table column, or with twist a body
  std::vector<std::string> plus;  // columns added to `column` (a wrench's categories)
  std::string minus;              // subtracted (with twist: a body)
  char twist = 0;                 // 0 | 'x' | 'y' | 'z'
  double scale = 1;               // [-]
  bool zero_start = false;        // less the first sample
  std::string place;              // FILE:LINE:COL of `model`, for errors on its columns

  // The output columns it reads, in the order Evaluate takes them: column (a twist: the body's
  // qw and q_axis), minus's, then plus's.
  std::vector<std::string> Columns() const;
  // y at the run's samples from the columns Columns() names, in its order, times `unit` (the
  // columns' SI factor; compare's `unit` key).
  std::vector<double> Evaluate(const std::vector<const std::vector<double>*>& columns,
                               double unit = 1) const;
};

// Reads `model:` at `m` (a map, or a column name alone). `extra` are the caller's own keys in the
// map (compare's file, unit, time_shift), read by the caller. Throws InputError
// (FILE:LINE:COL: message) on a missing column, an unknown key, a twist axis that is not x, y or
// z, a `plus` that is not a list of columns or goes with twist, a scale or zero_start not read.
ModelExpression ReadModelExpression(const SpecReader& r, const YAML::Node& m,
                                    const std::vector<std::string>& extra = {});

}  // namespace mjm
