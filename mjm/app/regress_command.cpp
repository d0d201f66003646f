// mjm regress: run a case and compare its CSV outputs with committed golden files, column by
// column, within per-column tolerances |fresh − golden| ≤ abs + rel·|golden|; --update writes
// the golden files on purpose.
#include <fnmatch.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mjm/app/commands.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/writers.hpp"

namespace fs = std::filesystem;

namespace mjm {

namespace {

struct Tolerance {
  std::string pattern;  // glob on the column name, e.g. "*.fx"
  double abs = 0, rel = 0;
};

constexpr const char* kDefaultTolerances =
    "# Per-column tolerances for `mjm regress`: a column passes when every row has\n"
    "#   |fresh - golden| <= abs + rel * |golden|\n"
    "# Patterns are globs on the column name (file.csv:column or just column); the first\n"
    "# match wins. Values are in the CSV's units (SI). An optional 'only: [globs]' restricts\n"
    "# the comparison to the matching columns.\n"
    "columns:\n"
    "  - {match: \"*.elements\", abs: 2}           # an element at the edge may flip\n"
    "  - {match: \"*.area\", rel: 1.0e-4, abs: 1.0e-8}\n"
    "  - {match: \"*\", rel: 1.0e-6, abs: 1.0e-9}\n";

// Throws std::runtime_error "file:line:col: message". `only` receives the optional list of
// column globs under regression (empty: every column).
std::vector<Tolerance> ReadTolerances(const std::string& path, const std::string& text,
                                      std::vector<std::string>& only) {
  auto fail = [&](const YAML::Node& n, const std::string& msg) {
    throw std::runtime_error(path + ":" + std::to_string(n.Mark().line + 1) + ":" +
                             std::to_string(n.Mark().column + 1) + ": " + msg);
  };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap() || !root["columns"] || !root["columns"].IsSequence())
    fail(root, "expected 'columns:' with a list of {match, abs, rel}");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "columns" && k != "only") fail(kv.first, "unknown key '" + k + "' (columns, only)");
  }
  if (const YAML::Node o = root["only"]) {
    if (!o.IsSequence()) fail(o, "'only' is a list of column globs");
    for (const YAML::Node& g : o) only.push_back(g.as<std::string>());
  }
  std::vector<Tolerance> out;
  for (const YAML::Node& c : root["columns"]) {
    if (!c.IsMap() || !c["match"]) fail(c, "each entry needs 'match' (a glob on column names)");
    for (const auto& kv : c) {
      const std::string k = kv.first.as<std::string>();
      if (k != "match" && k != "abs" && k != "rel")
        fail(kv.first, "unknown key '" + k + "' (expected match, abs, rel)");
    }
    Tolerance t;
    t.pattern = c["match"].as<std::string>();
    for (const char* k : {"abs", "rel"}) {
      if (!c[k]) continue;
      double v = -1;
      try {
        v = c[k].as<double>();
      } catch (const YAML::Exception&) {
      }
      if (!(v >= 0) || !std::isfinite(v)) fail(c[k], std::string("'") + k + "' must be >= 0");
      (std::string(k) == "abs" ? t.abs : t.rel) = v;
    }
    out.push_back(t);
  }
  return out;
}

const Tolerance* Match(const std::vector<Tolerance>& tols, const std::string& file,
                       const std::string& column) {
  const std::string qualified = file + ":" + column;
  for (const Tolerance& t : tols)
    if (fnmatch(t.pattern.c_str(), column.c_str(), 0) == 0 ||
        fnmatch(t.pattern.c_str(), qualified.c_str(), 0) == 0)
      return &t;
  return nullptr;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool Selected(const std::vector<std::string>& only, const std::string& file,
              const std::string& column) {
  if (only.empty() || column == "t") return true;
  const std::string qualified = file + ":" + column;
  for (const std::string& g : only)
    if (fnmatch(g.c_str(), column.c_str(), 0) == 0 || fnmatch(g.c_str(), qualified.c_str(), 0) == 0)
      return true;
  return false;
}

// Compares one CSV; prints the failing columns; returns the number of failures.
int CompareCsv(const fs::path& golden, const fs::path& fresh, const std::vector<Tolerance>& tols,
               const std::vector<std::string>& only) {
  const std::string name = golden.filename().string();
  if (!fs::exists(fresh)) {
    std::printf("  FAIL %s: the run wrote no %s\n", name.c_str(), name.c_str());
    return 1;
  }
  const CsvTable g = ReadCsv(golden.string(), golden.string());
  const CsvTable f = ReadCsv(fresh.string(), name + " (fresh run)");
  int failures = 0;
  for (const std::string& c : f.names)
    if (Selected(only, name, c) && !g.Find(c)) {
      std::printf("  FAIL %s: new column '%s' (not in the golden file)\n", name.c_str(), c.c_str());
      ++failures;
    }
  const size_t rows_g = g.columns.empty() ? 0 : g.columns[0].size();
  const size_t rows_f = f.columns.empty() ? 0 : f.columns[0].size();
  if (rows_g != rows_f) {
    std::printf("  FAIL %s: %zu rows, golden %zu\n", name.c_str(), rows_f, rows_g);
    return failures + 1;
  }
  int checked = 0;
  double worst_ratio = 0;
  std::string worst;
  for (size_t ci = 0; ci < g.names.size(); ++ci) {
    const std::string& c = g.names[ci];
    if (!Selected(only, name, c)) continue;
    const std::vector<double>* fc = f.Find(c);
    if (!fc) {
      std::printf("  FAIL %s: column '%s' is missing from the fresh run\n", name.c_str(),
                  c.c_str());
      ++failures;
      continue;
    }
    const Tolerance* t = Match(tols, name, c);
    if (!t) {
      std::printf("  FAIL %s: no tolerance matches column '%s'\n", name.c_str(), c.c_str());
      ++failures;
      continue;
    }
    double max_excess = -1, max_diff = 0, at_t = 0, allowed_there = 0;
    for (size_t r = 0; r < rows_g; ++r) {
      const double gv = g.columns[ci][r], fv = (*fc)[r];
      const double diff = std::abs(fv - gv), allowed = t->abs + t->rel * std::abs(gv);
      const double ratio = allowed > 0 ? diff / allowed : (diff > 0 ? 1e300 : 0);
      if (ratio > worst_ratio) worst_ratio = ratio, worst = c;
      if (!(diff <= allowed) && diff - allowed > max_excess) {
        max_excess = diff - allowed;
        max_diff = diff;
        at_t = g.columns[0][r];
        allowed_there = allowed;
      }
    }
    ++checked;
    if (max_excess >= 0) {
      std::printf("  FAIL %s: %s differs by %.6g at t = %.6g (allowed %.3g; tolerance '%s')\n",
                  name.c_str(), c.c_str(), max_diff, at_t, allowed_there, t->pattern.c_str());
      ++failures;
    }
  }
  char ratio_text[32];  // a ratio, not an int: a failing column can be 1e300 × its tolerance
  std::snprintf(ratio_text, sizeof ratio_text, "%.3g %%", 100 * worst_ratio);
  std::printf("  %s %s: %d columns x %zu rows%s\n", failures ? "FAIL" : "ok  ", name.c_str(),
              checked, rows_g,
              worst.empty() ? ""
                            : (std::string(failures ? ", farthest beyond its tolerance: "
                                                    : ", closest to its tolerance: ") +
                               worst + " at " + ratio_text)
                                  .c_str());
  return failures;
}

}  // namespace

int CmdRegress(const RegressOptions& o) {
  const fs::path golden(o.golden_dir);
  std::error_code ec;
  if (!o.update && !fs::is_directory(golden, ec)) {
    std::fprintf(stderr,
                 "%s: no golden folder (create it on purpose with `mjm regress %s --golden %s "
                 "--update`)\n",
                 o.golden_dir.c_str(), o.case_path.c_str(), o.golden_dir.c_str());
    return kExitBadInput;
  }
  const fs::path tmp = fs::temp_directory_path() / ("mjm-regress-" + std::to_string(getpid()));
  fs::remove_all(tmp, ec);
  RunOptions run;
  run.case_path = o.case_path;
  run.out_dir = tmp.string();
  run.quiet = true;
  const int rc = CmdRun(run);
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code e;
      fs::remove_all(p, e);
    }
  } cleanup{tmp};
  if (rc != kExitOk) {
    std::fprintf(stderr, "%s: the run did not complete (exit %d); nothing compared\n",
                 o.case_path.c_str(), rc);
    return rc;
  }
  // the files under regression: the golden folder's CSVs, or on a first --update the contact
  // forces (else the tissues and bodies)
  std::vector<std::string> files;
  if (fs::is_directory(golden, ec))
    for (const auto& e : fs::directory_iterator(golden))
      if (e.path().extension() == ".csv") files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    if (!o.update) {
      std::fprintf(stderr, "%s: holds no golden .csv files\n", o.golden_dir.c_str());
      return kExitBadInput;
    }
    if (fs::exists(tmp / "contacts.csv"))
      files = {"contacts.csv"};
    else
      files = {"bodies.csv", "tissues.csv"};
  }
  const fs::path tol_path = golden / "tolerances.yaml";
  if (o.update) {
    fs::create_directories(golden, ec);
    // with 'only' in an existing tolerance file, keep just the selected columns
    std::vector<std::string> only;
    if (fs::exists(tol_path)) {
      try {
        ReadTolerances(tol_path.string(), ReadText(tol_path), only);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return kExitBadInput;
      }
    }
    for (const std::string& f : files) {
      if (!fs::exists(tmp / f)) {
        std::fprintf(stderr, "%s: the run wrote no %s\n", o.case_path.c_str(), f.c_str());
        return kExitRunFailed;
      }
      std::string text = ReadText(tmp / f);
      if (!only.empty()) {
        std::istringstream in(text);
        std::string line, out;
        std::vector<bool> keep;
        int selected = 0;
        for (bool header = true; std::getline(in, line); header = false) {
          std::vector<std::string> cells;
          std::stringstream ls(line);
          for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
          if (header)
            for (const std::string& c : cells) {
              keep.push_back(Selected(only, f, c));
              selected += keep.back() && c != "t";
            }
          std::string row;
          for (size_t k = 0; k < cells.size() && k < keep.size(); ++k)
            if (keep[k]) row += (row.empty() ? "" : ",") + cells[k];
          out += row + "\n";
        }
        if (selected == 0) continue;  // nothing of this file is under regression
        text = out;
      }
      WriteFileAtomic((golden / f).string(), text);
      std::printf("  wrote %s\n", (golden / f).string().c_str());
    }
    if (!fs::exists(tol_path)) {
      WriteFileAtomic(tol_path.string(), kDefaultTolerances);
      std::printf("  wrote %s (default tolerances; edit them per column)\n",
                  tol_path.string().c_str());
    }
    return kExitOk;
  }
  std::vector<Tolerance> tols;
  std::vector<std::string> only;
  try {
    if (!fs::exists(tol_path))
      throw std::runtime_error(tol_path.string() +
                               ": missing (per-column tolerances; `--update` writes defaults)");
    tols = ReadTolerances(tol_path.string(), ReadText(tol_path), only);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  int failures = 0;
  std::printf("regression of %s against %s:\n", o.case_path.c_str(), o.golden_dir.c_str());
  try {
    for (const std::string& f : files) failures += CompareCsv(golden / f, tmp / f, tols, only);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  if (failures) {
    std::printf("FAILED: %d difference(s) beyond tolerance\n", failures);
    return kExitRegression;
  }
  std::printf("passed\n");
  return kExitOk;
}

}  // namespace mjm
