// Helpers of the end-to-end tests that run the mjm executable.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mjm::test {

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// This test process's scratch folder for `tag`: TMP/mjm_<tag>_<pid>/ (created).
inline std::filesystem::path ScratchRoot(const std::string& tag) {
  const auto d =
      std::filesystem::temp_directory_path() / ("mjm_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// FNV-1a, 64 bit: the identity of a file's bytes in the determinism and data tests
inline uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

struct CliResult {
  int code;
  std::string out, err;
};

// Runs `mjm ARGS` (a shell command line); stdout and stderr pass through files in log_dir.
inline CliResult RunMjm(const std::string& args, const std::filesystem::path& log_dir) {
  std::filesystem::create_directories(log_dir);
  // a stream, not `std::string(MJM_EXE) + ...`: GCC 12 warns -Warray-bounds on that (a false
  // positive in libstdc++'s inlined memcpy, GCC bug 105329)
  std::ostringstream cmd;
  cmd << MJM_EXE << ' ' << args << " >" << (log_dir / "out").string() << " 2>"
      << (log_dir / "err").string();
  const int status = std::system(cmd.str().c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(log_dir / "out"),
          Slurp(log_dir / "err")};
}

}  // namespace mjm::test
