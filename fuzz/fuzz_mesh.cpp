// libFuzzer target: mesh and point-cloud readers (assimp formats, OFF, xyz/csv clouds, IGES) on
// arbitrary bytes written to a file; the first byte picks the extension. Bad input must be a
// std::exception with a message, never a crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "geometry/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* ext[] = {".stl", ".obj", ".ply", ".off", ".xyz", ".csv", ".igs"};
  const int k = data[0] % 7;
  const std::string path = "/tmp/mjm_fuzz_" + std::to_string(getpid()) + ext[k];
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  }
  try {
    if (k < 4)
      (void)mjm::geometry::ReadMesh(path, 1e-3);
    else
      (void)mjm::geometry::ReadPointCloud(path, 1e-3);
  } catch (const std::exception&) {
  }
  std::remove(path.c_str());
  return 0;
}
