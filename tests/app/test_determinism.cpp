// Determinism: the same case gives the same bytes, and bytes that hash to the values recorded
// here — in the optimised, the sanitizer and the unoptimised Debug build alike (.ci/run).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "app_test_util.hpp"

namespace fs = std::filesystem;

namespace {

using mjm::test::Fnv1a;

TEST(Cli, RunsAreBitIdenticalAndMatchTheirRecordedHash) {
  // Two runs of the same case give the same bytes; and the bytes hash to the value recorded
  // here, so this test also fails when another build (Release, the sanitizer build of
  // .ci/run) computes different numbers. mjm steps on one thread: thread count plays no part.
  // Regenerate a hash on purpose by printing Fnv1a of the file after a deliberate change.
  const std::string examples = (std::filesystem::path(MJM_SOURCE_DIR) / "cases/examples/").string();
  const struct {
    const char* kase;
    const char* file;
    uint64_t hash;
  } cases[] = {{"spring_pendulum", "bodies.csv", 0x182bce6ec7c5b54cull},
               // session 21: dopri5's PI step control (integrator.cpp) changes the steps taken
               {"elbow_tissues", "tissues.csv", 0x5b21725b040f0453ull},
               // session 17: contact elements summed in vertex order and closest-face ties
               // to the lower index (temporal coherence, contact/mesh_contact.hpp); session
               // 21: the PI step control, and closest points on edges and at vertices computed
               // from the feature (mesh_query.hpp)
               {"ball_contact", "contacts.csv", 0xf319f400057049deull}};
  const fs::path root = mjm::test::ScratchRoot("determinism");
  for (const auto& c : cases) {
    std::string bytes[2];
    for (int k = 0; k < 2; ++k) {
      const fs::path out = root / (std::string(c.kase) + std::to_string(k));
      fs::remove_all(out);
      const auto r =
          mjm::test::RunMjm("run " + examples + c.kase + ".yaml -o " + out.string(), root / "log");
      ASSERT_EQ(r.code, 0) << r.err;
      bytes[k] = mjm::test::Slurp(out / c.file);
    }
    EXPECT_EQ(bytes[0], bytes[1]) << c.kase;
    std::printf("%s/%s: %016llx\n", c.kase, c.file,
                static_cast<unsigned long long>(Fnv1a(bytes[0])));
    EXPECT_EQ(Fnv1a(bytes[0]), c.hash) << c.kase;
  }
}

}  // namespace
