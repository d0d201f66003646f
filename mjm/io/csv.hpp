// Numeric CSV tables with a header row ("time_ms,subject_1635,mean,sd"). Lines starting with
// '#' are comments. Every cell must be a finite number; errors name the file and row.
#pragma once

#include <string>
#include <vector>

namespace mjm {

struct CsvTable {
  std::string label;  // file name used in messages
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  // Column by name, or nullptr (callers report the missing column where it was named).
  const std::vector<double>* Find(const std::string& name) const;
  // "a b c": the column names, for messages.
  std::string NameList() const;
};

// A CSV table kept as text (for tables with name columns, e.g. muscle parameters).
struct CsvText {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line;  // file line of each row
};
CsvText ReadCsvText(const std::string& path, const std::string& label);

// path: where to read; label: how to name the file in messages.
CsvTable ReadCsv(const std::string& path, const std::string& label);
CsvTable ParseCsv(const std::string& text, const std::string& label);

}  // namespace mjm
