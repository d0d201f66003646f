// Paths named in case files and the other YAML inputs (README "Data: the shared folder").
// A path that starts with "shared:" names a file of the shared data folder — measured data,
// bone surfaces, OpenSim models — used in place, never copied into the project; any other
// relative path is relative to the file that names it.
#pragma once

#include <string>
#include <string_view>

namespace mjm {

inline constexpr std::string_view kSharedPrefix = "shared:";

// The folder "shared:" stands for, and where that choice came from (for messages).
struct SharedDataDir {
  std::string path;
  std::string origin;  // "--data-dir", "MJM_DATA_DIR" or "the default beside the project"
};

// --data-dir DIR, else $MJM_DATA_DIR, else the `shared` folder beside the project's source tree
// (fixed when the project is configured).
SharedDataDir SharedData();
// Set by the command line's --data-dir before any input is read (not thread-safe).
void SetSharedDataDir(const std::string& dir);

bool IsSharedPath(std::string_view text);

// The file to open for `text` as written in a file whose folder is base_dir.
std::string ResolveDataPath(const std::string& text, const std::string& base_dir);

// The file `text` (written in a file in base_dir): the path to open and, when there is no such
// file, the message for the one-line error — what was written, the path tried and, for
// "shared:" paths, the folder the prefix stood for and why ("" when the file exists).
struct DataFileLookup {
  std::string path, missing;
};
DataFileLookup LookUpDataFile(const std::string& text, const std::string& base_dir);

}  // namespace mjm
