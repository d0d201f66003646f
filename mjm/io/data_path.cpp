#include "mjm/io/data_path.hpp"

#include <cstdlib>
#include <filesystem>

namespace mjm {
namespace fs = std::filesystem;

namespace {
std::string& DataDirOverride() {
  static std::string dir;
  return dir;
}
}  // namespace

SharedDataDir SharedData() {
  if (!DataDirOverride().empty()) return {DataDirOverride(), "--data-dir"};
  if (const char* env = std::getenv("MJM_DATA_DIR"); env && *env) return {env, "MJM_DATA_DIR"};
  // MJM_DEFAULT_SHARED_DIR: <source tree>/../shared, set by CMake (mjm/io/CMakeLists.txt)
  return {fs::path(MJM_DEFAULT_SHARED_DIR).lexically_normal().string(),
          "the default beside the project"};
}

void SetSharedDataDir(const std::string& dir) {
  DataDirOverride() = dir;
}

bool IsSharedPath(std::string_view text) {
  return text.substr(0, kSharedPrefix.size()) == kSharedPrefix;
}

std::string ResolveDataPath(const std::string& text, const std::string& base_dir) {
  if (IsSharedPath(text))
    return (fs::path(SharedData().path) / text.substr(kSharedPrefix.size())).string();
  const fs::path p(text);
  if (p.is_absolute() || base_dir.empty()) return text;
  return (fs::path(base_dir) / p).string();
}

DataFileLookup LookUpDataFile(const std::string& text, const std::string& base_dir) {
  DataFileLookup f{ResolveDataPath(text, base_dir), ""};
  std::error_code ec;
  if (fs::is_regular_file(f.path, ec)) return f;
  f.missing = "no such file '" + text + "' (tried " + f.path;
  if (IsSharedPath(text)) {
    const SharedDataDir d = SharedData();
    f.missing += "; 'shared:' is " + d.path + ", from " + d.origin +
                 (d.origin == "--data-dir" ? "" : "; set --data-dir or MJM_DATA_DIR to change it");
  }
  f.missing += ")";
  return f;
}

}  // namespace mjm
