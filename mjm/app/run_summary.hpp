// The lines `mjm run` prints at the end of a run (summary.json holds the same and more).
#pragma once

#include <map>
#include <string>

#include "mjm/core/model.hpp"
#include "mjm/core/simulator.hpp"
#include "mjm/io/writers.hpp"

namespace mjm {

// Status, steps, energy balance, element forces, stage times, warnings and the outputs written
// (wall [s]).
void PrintRunSummary(const Model& model, const RunResult& res,
                     const std::map<std::string, ColumnStats>& stats, double wall,
                     const std::string& case_path, const std::string& out_dir, bool vtk);

}  // namespace mjm
