// The mjm subcommands. Exit codes: 0 success, 2 bad input (one line on stderr),
// 3 the run failed numerically (outputs kept up to the failure), 130 interrupted.
#pragma once

#include <string>

namespace mjm {

inline constexpr int kExitOk = 0, kExitBadInput = 2, kExitRunFailed = 3, kExitInterrupted = 130;

struct RunOptions {
  std::string case_path, out_dir;
  bool quiet = false, overwrite = false;
};

int CmdRun(const RunOptions& opt);
int CmdValidate(const std::string& case_path);

}  // namespace mjm
