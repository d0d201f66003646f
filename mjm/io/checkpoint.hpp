// Checkpoint files (`mjm run --checkpoint-every`): the run loop's state, where each output file
// stood and what else the run had gathered, in one JSON file written atomically. Doubles are
// written with round-trip precision, so a resumed run continues from bit-identical numbers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjm/core/simulator.hpp"
#include "mjm/io/writers.hpp"

namespace mjm {

struct Checkpoint {
  std::string case_digest;  // FNV-1a of the case file's bytes, hex: a resume checks it
  int num_states = 0;       // a resume checks it too
  SimulatorState sim;
  CsvWriterState csv;
  nlohmann::json extra = nlohmann::json::object();  // other writers' state (e.g. VTK series)
  double wall_s = 0;                                // wall time of the segments before this one [s]
};

// FNV-1a 64 of a file's bytes, as 16 hex digits. Throws std::runtime_error if unreadable.
std::string FileDigest(const std::string& path);

// Writes checkpoint to path atomically. Throws std::runtime_error.
void WriteCheckpoint(const std::string& path, const Checkpoint& c);
// Reads a checkpoint. Throws std::runtime_error naming the file and what is wrong.
Checkpoint ReadCheckpoint(const std::string& path);

}  // namespace mjm
