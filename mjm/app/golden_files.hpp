// The golden files of `mjm regress`: the per-column tolerances file and the comparison of a
// fresh CSV with its golden one, column by column, |fresh − golden| ≤ abs + rel·|golden|.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mjm {

struct Tolerance {
  std::string pattern;  // glob on the column name, e.g. "*.fx"
  double abs = 0, rel = 0;
};

// The tolerances file `mjm regress --update` writes when there is none.
extern const char* const kDefaultTolerances;

// Reads a tolerances file's text. Throws InputError (file:line:col: message). `only` receives the
// optional list of column globs under regression (empty: every column).
std::vector<Tolerance> ReadTolerances(const std::string& path, const std::string& text,
                                      std::vector<std::string>& only);

// Whether column (of file) is under regression: t always, else a match of `only` (empty: all).
bool Selected(const std::vector<std::string>& only, const std::string& file,
              const std::string& column);

std::string ReadText(const std::filesystem::path& p);

// Compares one CSV; prints the failing columns; returns the number of failures.
int CompareCsv(const std::filesystem::path& golden, const std::filesystem::path& fresh,
               const std::vector<Tolerance>& tols, const std::vector<std::string>& only);

}  // namespace mjm
