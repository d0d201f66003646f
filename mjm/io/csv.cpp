#include "mjm/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mjm/core/input_error.hpp"

namespace mjm {

namespace {
std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r' || s[a] == '"')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r' || s[b - 1] == '"')) --b;
  return s.substr(a, b - a);
}
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}
}  // namespace

const std::vector<double>* CsvTable::Find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return &columns[i];
  return nullptr;
}

std::string CsvTable::NameList() const {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : " ") + n;
  return s;
}

CsvTable ParseCsv(const std::string& text, const std::string& label) {
  CsvTable t;
  t.label = label;
  std::istringstream in(text);
  std::string line;
  int row = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++row;
    const std::string tl = Trim(line);
    if (tl.empty() || tl[0] == '#') continue;
    auto cells = Split(line);
    if (!header) {
      t.names = cells;
      t.columns.assign(cells.size(), {});
      header = true;
      continue;
    }
    if (cells.size() != t.names.size())
      throw InputError(label, {row, 1}, "",
                       "row has " + std::to_string(cells.size()) + " cells, the header has " +
                           std::to_string(t.names.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      double v = 0;
      const std::string& s = cells[c];
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || p != s.data() + s.size() || s.empty())
        throw InputError(label, {row, static_cast<int>(c) + 1}, "",
                         "column '" + t.names[c] + "': '" + s + "' is not a number");
      if (!std::isfinite(v))
        throw InputError(label, {row, static_cast<int>(c) + 1}, "",
                         "column '" + t.names[c] + "': '" + s + "' is not finite");
      t.columns[c].push_back(v);
    }
  }
  if (!header) throw InputError(label, {}, "", "empty CSV file (no header row)");
  if (t.columns.empty() || t.columns[0].empty())
    throw InputError(label, {}, "", "CSV file has a header but no data rows");
  return t;
}

CsvText ReadCsvText(const std::string& path, const std::string& label) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(label, {}, "", "cannot open the CSV file '" + path + "'");
  CsvText t;
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    const std::string tl = Trim(line);
    if (tl.empty() || tl[0] == '#') continue;
    auto cells = Split(line);
    if (t.names.empty()) {
      t.names = cells;
      continue;
    }
    if (cells.size() != t.names.size())
      throw InputError(label, {row, 1}, "",
                       "row has " + std::to_string(cells.size()) + " cells, the header has " +
                           std::to_string(t.names.size()));
    t.rows.push_back(cells);
    t.line.push_back(row);
  }
  if (t.names.empty()) throw InputError(label, {}, "", "empty CSV file (no header row)");
  return t;
}

CsvTable ReadCsv(const std::string& path, const std::string& label) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(label, {}, "", "cannot open the CSV file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseCsv(ss.str(), label);
}

}  // namespace mjm
