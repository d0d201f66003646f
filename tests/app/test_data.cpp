// The shared data folder (README "Data"): "shared:" paths resolve against --data-dir,
// MJM_DATA_DIR or the `shared` folder beside the project; a missing file is one line with the
// place, the path tried and what the prefix stood for; and nothing under ../shared is copied
// into the project.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "app_test_util.hpp"
#include "mjm/io/data_path.hpp"

namespace fs = std::filesystem;

namespace {

using mjm::test::RunMjm;
using mjm::test::Slurp;

const fs::path kSource = MJM_SOURCE_DIR;
const fs::path kShared = fs::path(MJM_SOURCE_DIR).parent_path() / "shared";

// a file's size and the FNV-1a hash of its bytes: the identity of its content
std::pair<uintmax_t, uint64_t> ContentKey(const fs::path& p) {
  const std::string b = Slurp(p);
  return {b.size(), mjm::test::Fnv1a(b)};
}

TEST(DataPath, SharedPrefixResolvesAgainstTheDataDirAndOtherPathsAgainstTheFile) {
  ::unsetenv("MJM_DATA_DIR");
  mjm::SetSharedDataDir("");
  EXPECT_EQ(fs::path(mjm::SharedData().path), kShared.lexically_normal());
  EXPECT_EQ(mjm::SharedData().origin, "the default beside the project");
  EXPECT_EQ(mjm::ResolveDataPath("shared:reference/a.csv", "cases/x"),
            (kShared.lexically_normal() / "reference/a.csv").string());
  EXPECT_EQ(mjm::ResolveDataPath("data/a.csv", "cases/x"), "cases/x/data/a.csv");
  EXPECT_EQ(mjm::ResolveDataPath("/abs/a.csv", "cases/x"), "/abs/a.csv");
  EXPECT_EQ(mjm::ResolveDataPath("a.csv", ""), "a.csv");
  ::setenv("MJM_DATA_DIR", "/env/data", 1);
  EXPECT_EQ(mjm::ResolveDataPath("shared:b.csv", "."), "/env/data/b.csv");
  EXPECT_EQ(mjm::SharedData().origin, "MJM_DATA_DIR");
  mjm::SetSharedDataDir("/flag/data");  // the command line's --data-dir wins
  EXPECT_EQ(mjm::ResolveDataPath("shared:b.csv", "."), "/flag/data/b.csv");
  EXPECT_EQ(mjm::LookUpDataFile("shared:b.csv", ".").missing,
            "no such file 'shared:b.csv' (tried /flag/data/b.csv; 'shared:' is /flag/data, from "
            "--data-dir)");
  mjm::SetSharedDataDir("");
  ::unsetenv("MJM_DATA_DIR");
  EXPECT_EQ(mjm::LookUpDataFile("shared:reference/nbdl_15g_frontal/t1_xaccel.csv", ".").missing,
            "");
}

TEST(DataPath, NoFileOfTheProjectIsACopyOfASharedFile) {
  // The shared data are used in place (their licences and provenance stay with them): compare
  // the content of every file of the project's tree (build and output folders aside) with every
  // file under ../shared. Files under 64 bytes are too small to be a copy of anything.
  ASSERT_TRUE(fs::is_directory(kShared / "reference")) << kShared;
  std::map<std::pair<uintmax_t, uint64_t>, fs::path> shared;
  for (const auto& e : fs::recursive_directory_iterator(kShared))
    if (e.is_regular_file() && e.file_size() >= 64) shared[ContentKey(e.path())] = e.path();
  ASSERT_GT(shared.size(), 50u);  // the NBDL, cervical, PMHS, bone and OpenSim files
  size_t seen = 0;
  for (auto it = fs::recursive_directory_iterator(kSource);
       it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && it.depth() == 0 &&
        (name == ".git" || name == "out" || name.rfind("build", 0) == 0)) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || it->file_size() < 64) continue;
    ++seen;
    const auto found = shared.find(ContentKey(it->path()));
    EXPECT_TRUE(found == shared.end())
        << it->path() << " is a copy of " << found->second << ": read it in place as shared:…";
  }
  EXPECT_GT(seen, 100u);
}

TEST(DataPath, AMissingSharedFileIsOneLineWithThePlaceThePathTriedAndTheFolder) {
  const fs::path dir = mjm::test::ScratchRoot("data") / "missing";
  fs::create_directories(dir);
  const fs::path kase = dir / "case.yaml";
  std::ofstream(kase) << "mjm: 1\n"
                         "name: missing_data\n"
                         "settings: {t_end: 0.1 s, integrator: rk4, dt: 1 ms}\n"
                         "bodies:\n"
                         "  - name: T1\n"
                         "    type: prescribed\n"
                         "    motion:\n"
                         "      x: {acceleration: {type: table, file: shared:reference/none.csv, "
                         "value_column: mean}}\n";
  // default: the shared folder beside the project
  auto r = RunMjm("validate " + kase.string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, kase.string() +
                       ":8:45: bodies[0] 'T1': 'motion.x.acceleration.file': no such "
                       "file 'shared:reference/none.csv' (tried " +
                       (kShared.lexically_normal() / "reference/none.csv").string() +
                       "; 'shared:' is " + kShared.lexically_normal().string() +
                       ", from the default beside the project; set --data-dir or MJM_DATA_DIR to "
                       "change it)\n");
  // --data-dir, before or after the subcommand
  r = RunMjm("validate " + kase.string() + " --data-dir /nowhere", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("(tried /nowhere/reference/none.csv; 'shared:' is /nowhere, from "
                       "--data-dir)\n"),
            std::string::npos)
      << r.err;
  // the environment variable
  const std::string exe = MJM_EXE;
  const int status = std::system(("MJM_DATA_DIR=/elsewhere " + exe + " validate " + kase.string() +
                                  " 2>" + (dir / "env_err").string())
                                     .c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(Slurp(dir / "env_err").find("'shared:' is /elsewhere, from MJM_DATA_DIR"),
            std::string::npos)
      << Slurp(dir / "env_err");
  // a reference file of `mjm compare` names its own place the same way
  const fs::path ref = dir / "ref.yaml";
  std::ofstream(ref) << "channels:\n"
                        "  - name: head_rotation\n"
                        "    file: shared:reference/none.csv\n"
                        "    window: [0 ms, 250 ms]\n"
                        "    model: {column: head, twist: y}\n";
  fs::create_directories(dir / "run");
  r = RunMjm("compare " + (dir / "run").string() + " --reference " + ref.string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(ref.string() + ":3:11: 'file': no such file 'shared:reference/none.csv'"),
            std::string::npos)
      << r.err;
}

TEST(DataPath, TheHeadNeckCasesReadTheVolunteersInPlace) {
  // The NBDL case names its T1 drive as shared:…; pointed at an empty folder it cannot run, and
  // beside the real shared folder it validates.
  const fs::path dir = mjm::test::ScratchRoot("data") / "inplace";
  const std::string kase = (kSource / "cases/headneck/nbdl_15g.yaml").string();
  auto r = RunMjm("validate " + kase + " --data-dir " + dir.string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such file 'shared:reference/nbdl_15g_frontal/t1_xaccel.csv'"),
            std::string::npos)
      << r.err;
  r = RunMjm("validate " + kase, dir);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(DataPath, ABoneSurfaceOfTheSharedFolderIsReadInPlace) {
  // the same rule for the bone surfaces (BodyParts3D radius, mm): the body's mass properties
  // come from the shared mesh, which is nowhere in the project
  const fs::path dir = mjm::test::ScratchRoot("data") / "bone";
  fs::create_directories(dir);
  const fs::path kase = dir / "bone.yaml";
  std::ofstream(kase)
      << "mjm: 1\n"
         "name: shared_bone\n"
         "settings: {t_end: 0.01 s, integrator: rk4, dt: 1 ms}\n"
         "bodies:\n"
         "  - name: radius\n"
         "    geometry: {mesh: shared:bones/bodyparts3d_forearm_right/FMA23464.stl,\n"
         "               unit: mm, density: 1850 kg/m^3}\n";
  auto r = RunMjm("validate " + kase.string(), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ok: 1 bodies"), std::string::npos) << r.out;
  r = RunMjm("--data-dir " + dir.string() + " validate " + kase.string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(kase.string() +
                       ":6:22: bodies[0] 'radius': 'geometry.mesh': no such file "
                       "'shared:bones/bodyparts3d_forearm_right/FMA23464.stl' (tried " +
                       dir.string() + "/bones/"),
            std::string::npos)
      << r.err;
}

}  // namespace
