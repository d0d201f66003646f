// Run outputs: bodies.csv, tissues.csv (one row per output sample) and summary.json.
// Files are written as NAME.partial and renamed when the run ends, so a file with its final
// name is always complete up to its last row; summary.json is written last.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjm/core/simulator.hpp"

namespace mjm {

// Column names: "t", then "<body>.<quantity>" for every body.
std::vector<std::string> BodyColumns(const Model& model);
// "t", then "<element>.<channel>" of the tissue elements (contacts = false) or of the contact
// pairs (contacts = true, written to contacts.csv).
std::vector<std::string> TissueColumns(const Model& model, bool contacts = false);

// Running extremes of a column, for summaries.
struct ColumnStats {
  double min = 0, max = 0, t_min = 0, t_max = 0;
  bool seen = false;
  void Add(double t, double v);
};

class CsvRunWriter final : public SampleSink {
 public:
  // Opens OUT/bodies.csv.partial and OUT/tissues.csv.partial. Throws std::runtime_error.
  CsvRunWriter(const Model& model, const std::string& out_dir);
  ~CsvRunWriter() override;
  void Sample(const Model& model, const Data& data) override;
  // Flushes and renames the files to their final names.
  void Finish();
  // Extremes of every column ("t" excluded) over the rows written.
  std::map<std::string, ColumnStats> Stats() const;

 private:
  struct File {
    std::FILE* f = nullptr;
    std::string final_path, partial_path;
    std::vector<std::string> columns;
    std::vector<ColumnStats> stats;
  };
  void Row(File& file, const std::vector<double>& values);
  std::string out_dir_;
  File bodies_, tissues_, contacts_;
  std::vector<double> row_;
  long rows_ = 0;
};

// Writes text to path atomically (temp file + rename). Throws std::runtime_error.
void WriteFileAtomic(const std::string& path, const std::string& text);

nlohmann::json ToJson(const RunResult& r);

}  // namespace mjm
