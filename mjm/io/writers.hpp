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

// The values of one sample in the order of BodyColumns / TissueColumns (row[0] = t).
void BodyRow(const Model& model, const Data& data, std::vector<double>& row);
void TissueRow(const Model& model, const Data& data, bool contacts, std::vector<double>& row);

// Picks named output columns (of bodies.csv, tissues.csv, contacts.csv) from a sample, for
// sinks that need a few channels rather than the files (sweeps, diagnose).
class ChannelPicker {
 public:
  // Throws std::runtime_error naming a channel the model does not output.
  ChannelPicker(const Model& model, const std::vector<std::string>& channels);
  // values[i] = channel i at the sample in data.
  void Pick(const Model& model, const Data& data, std::vector<double>& values);
  // SI per unit of channel i as written: π/180 for bodies.csv's Cardan angles (degrees), else 1.
  double SiFactor(size_t i) const { return si_factor_[i]; }

 private:
  std::vector<std::pair<int, int>> where_;  // file (bodies, tissues, contacts), column
  std::vector<double> si_factor_;
  bool need_[3] = {false, false, false};
  std::vector<double> rows_[3];
};

// Running extremes of a column, for summaries, and its latest value.
struct ColumnStats {
  double min = 0, max = 0, t_min = 0, t_max = 0;
  bool seen = false;
  double last = 0;
  void Add(double t, double v);
};

// Where a CsvRunWriter stood at a checkpoint: per file its name, length and column extremes.
struct CsvWriterState {
  struct FileState {
    std::string name;     // e.g. "bodies.csv"
    long long bytes = 0;  // length of the file at the checkpoint [bytes]
    std::vector<ColumnStats> stats;
  };
  std::vector<FileState> files;
  long rows = 0;
};

// Rows go to the files whole: the writer buffers complete rows and hands them to the system in
// one write, so a run killed at any instant leaves each .partial file ending with a full row.
class CsvRunWriter final : public SampleSink {
 public:
  // Opens OUT/bodies.csv.partial and OUT/tissues.csv.partial (and contacts.csv.partial when
  // the model has contact pairs). Throws std::runtime_error.
  CsvRunWriter(const Model& model, const std::string& out_dir);
  // Reopens the files of an earlier run (FILE.partial, or FILE when that run ended and renamed
  // it) cut back to their lengths at the checkpoint. Throws std::runtime_error when a file is
  // missing, shorter than recorded, or has other columns.
  CsvRunWriter(const Model& model, const std::string& out_dir, const CsvWriterState& resume);
  ~CsvRunWriter() override;
  void Sample(const Model& model, const Data& data) override;
  // Writes out every row so far, syncs the files to disk and returns where they stand.
  CsvWriterState Checkpoint();
  // Flushes and renames the files to their final names.
  void Finish();
  // Extremes of every column ("t" excluded) over the rows written.
  std::map<std::string, ColumnStats> Stats() const;

 private:
  struct File {
    int fd = -1;
    std::string name, final_path, partial_path;
    std::vector<std::string> columns;
    std::vector<ColumnStats> stats;
    std::string buffer;   // complete rows not yet written
    long long bytes = 0;  // written to the file so far
  };
  void Open(File& f, const std::string& name, std::vector<std::string> columns);
  void Row(File& file, const std::vector<double>& values);
  void Drain(File& file);  // writes the buffer out; throws on a write error
  std::string out_dir_;
  File bodies_, tissues_, contacts_;
  std::vector<double> row_;
  long rows_ = 0;
};

// Writes text to path atomically (temp file + rename). Throws std::runtime_error.
void WriteFileAtomic(const std::string& path, const std::string& text);

nlohmann::json ToJson(const RunResult& r);

}  // namespace mjm
