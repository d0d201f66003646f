// The reference mapping of `mjm compare` (docs/user-guide.md): measured channels (mean and sd
// columns, one column per subject, or corridor bounds), each with its window and the model
// column it is compared with, and planar paths made of two channels.
#pragma once

#include <string>
#include <vector>

#include "mjm/analysis/compare.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/studies/model_expression.hpp"

namespace mjm {

struct ChannelSpec {
  std::string name, file, time_column, mean_column = "mean", sd_column = "sd", subject_prefix;
  std::string lower_column, upper_column;  // corridor bounds (both or neither)
  double corridor_margin = 0;              // bounds widened by this fraction of max|mean| [-]
  std::string unit_text;
  double time_unit = 1, unit = 1;         // factors to SI
  double t0 = 0, t1 = 0;                  // window [s]
  std::string model_file = "bodies.csv";  // the run's table the model expression reads
  ModelExpression model;                  // with compare's own keys file, unit, time_shift
  double model_unit = 1, time_shift = 0;  // the columns' SI factor [-], the shift [s]
};

// A planar path made of two channels (the head's x and z displacement: its trajectory).
struct PathSpec {
  std::string name, x, y;
};

struct ReferenceSpec {
  std::vector<ChannelSpec> channels;
  std::vector<PathSpec> paths;
};

// Reads a reference mapping. Throws InputError (FILE:LINE:COL: message).
ReferenceSpec ReadReferenceSpec(const std::string& path);

// The channel's measured signal in SI units, from its file. Throws InputError.
ReferenceSignal LoadReferenceSignal(const ChannelSpec& s);
// The channel's model signal from a run's table (read from `path`):
//   y = scale · (column + Σ plus − minus) · unit, at t + time_shift, less its first value with
//   zero_start. Throws InputError naming a missing column.
Signal ModelSignal(const ChannelSpec& s, const CsvTable& table, const std::string& path);

}  // namespace mjm
