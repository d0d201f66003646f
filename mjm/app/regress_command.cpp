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
#include "mjm/app/golden_files.hpp"
#include "mjm/io/csv.hpp"
#include "mjm/io/writers.hpp"

namespace fs = std::filesystem;

namespace mjm {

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
