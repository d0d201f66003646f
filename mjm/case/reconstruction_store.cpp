#include "mjm/case/reconstruction_store.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>
#include <thread>

namespace mjm {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[] = "mjm-surface 1\n";  // the format; the reconstruction is the binary's

// The program or library this code is in (dladdr: the executable, or the Python module), by
// its file's size and modification time: a rebuild may reconstruct differently. Empty when it
// cannot be found (then nothing is stored: a stale surface could not be told).
const std::string& BinaryIdentity() {
  static const std::string id = [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&ReconstructionStoreDir), &info) == 0 || !info.dli_fname)
      return std::string();
    std::error_code ec;
    const fs::path p = fs::canonical("/proc/self/exe", ec);
    const fs::path file = (info.dli_fname[0] == '/' || ec) ? fs::path(info.dli_fname) : p;
    const auto size = fs::file_size(file, ec);
    if (ec) return std::string();
    const auto time = fs::last_write_time(file, ec);
    if (ec) return std::string();
    return file.string() + " " + std::to_string(size) + " " +
           std::to_string(time.time_since_epoch().count());
  }();
  return id;
}

// What a stored file is stored under: the caller's key and the binary that made the surface.
std::string FullKey(const std::string& key) {
  return key + '\n' + BinaryIdentity();
}

// FNV-1a, 64 bits: a file name, not a check (the whole key is stored and compared).
std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

template <class T>
bool ReadPod(std::istream& in, T& v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), sizeof v));
}
template <class T>
void WritePod(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}

std::optional<TriMesh> Read(const fs::path& file, const std::string& key) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(file, ec);
  char magic[sizeof kMagic - 1];
  std::uint64_t key_size = 0, nv = 0, nf = 0;
  if (ec || !in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0 ||
      !ReadPod(in, key_size) || key_size != key.size())
    return std::nullopt;
  std::string stored(key_size, '\0');
  if (!in.read(stored.data(), key_size) || stored != key || !ReadPod(in, nv) || !ReadPod(in, nf))
    return std::nullopt;
  if (nv > bytes || nf > bytes) return std::nullopt;  // a header no file this size holds
  const std::uintmax_t expect = sizeof magic + 3 * sizeof(std::uint64_t) + key_size +
                                nv * 3 * sizeof(double) + nf * 3 * sizeof(std::int32_t);
  if (bytes != expect) return std::nullopt;  // truncated, or something else
  TriMesh m;
  m.vertices.resize(nv);
  m.faces.resize(nf);
  for (Vec3& v : m.vertices)
    for (int i = 0; i < 3; ++i)
      if (!ReadPod(in, v[i])) return std::nullopt;
  for (auto& f : m.faces)
    for (int i = 0; i < 3; ++i) {
      std::int32_t k = 0;
      if (!ReadPod(in, k) || k < 0 || static_cast<std::uint64_t>(k) >= nv) return std::nullopt;
      f[i] = k;
    }
  return m;
}

void Write(const fs::path& dir, const fs::path& file, const std::string& key, const TriMesh& m) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return;
  // one temporary name per process and thread: two writers of one key never share a file
  const fs::path tmp = file.string() + ".tmp" + std::to_string(::getpid()) + "." +
                       std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(kMagic, sizeof kMagic - 1);
    WritePod(out, static_cast<std::uint64_t>(key.size()));
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    WritePod(out, static_cast<std::uint64_t>(m.vertices.size()));
    WritePod(out, static_cast<std::uint64_t>(m.faces.size()));
    for (const Vec3& v : m.vertices)
      for (int i = 0; i < 3; ++i) WritePod(out, v[i]);
    for (const auto& f : m.faces)
      for (int i = 0; i < 3; ++i) WritePod(out, static_cast<std::int32_t>(f[i]));
    if (!out.flush()) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, file, ec);  // atomic: a reader sees the old file or the whole new one
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

std::optional<fs::path> ReconstructionStoreDir() {
  if (const char* env = std::getenv("MJM_SURFACE_CACHE")) {
    if (!*env || std::strcmp(env, "off") == 0) return std::nullopt;
    return fs::path(env);
  }
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "mjm" / "surfaces";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "mjm" / "surfaces";
  return std::nullopt;
}

fs::path StoredReconstructionFile(const fs::path& dir, const std::string& key) {
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.surface",
                static_cast<unsigned long long>(Fnv1a(FullKey(key))));
  return dir / name;
}

TriMesh StoredReconstruction(const std::optional<fs::path>& dir, const std::string& key,
                             const std::function<TriMesh()>& make, bool* read) {
  if (read) *read = false;
  if (!dir || BinaryIdentity().empty()) return make();
  const std::string full = FullKey(key);
  const fs::path file = StoredReconstructionFile(*dir, key);
  if (std::optional<TriMesh> m = Read(file, full)) {
    if (read) *read = true;
    return *std::move(m);
  }
  TriMesh m = make();
  Write(*dir, file, full, m);
  return m;
}

}  // namespace mjm
