// Bad user input: carries file:line:col and the path of the offending element; the CLI
// prints what() as its one line and exits 2.
#pragma once

#include <stdexcept>
#include <string>

namespace mjm {

struct Mark {
  int line = 0, col = 0;  // 1-based; 0 = unknown
};

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, Mark mark, const std::string& element,
             const std::string& message)
      : std::runtime_error(Format(file, mark, element, message)) {}
  // A message that already names its place ("sweep.yaml:4: the case has no tissue 'ACL'").
  explicit InputError(const std::string& placed_message) : std::runtime_error(placed_message) {}

  static std::string Format(const std::string& file, Mark mark, const std::string& element,
                            const std::string& message) {
    std::string s = file;
    if (mark.line > 0) s += ":" + std::to_string(mark.line) + ":" + std::to_string(mark.col);
    s += ": ";
    if (!element.empty()) s += element + ": ";
    return s + message;
  }
};

}  // namespace mjm
