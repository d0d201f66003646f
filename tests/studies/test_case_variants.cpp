// Studies on shared surfaces: the variants of a case run with one SurfaceCache read each bone
// mesh and build each contact surface once, and give, bit for bit, what each variant gives
// when it reads and builds its own (the reference: no cache). The cache's key tells meshes
// apart by everything that makes them.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/surface_cache.hpp"
#include "mjm/studies/case_variants.hpp"
#include "test_util.hpp"

using namespace mjm;

namespace {

const std::string kHip = std::string(MJM_SOURCE_DIR) + "/cases/regression/hip_contact.yaml";

// Every element output at every sample of a variant of the hip case with the cartilage's
// Young's modulus E [MPa].
std::vector<std::vector<double>> HipVariant(double E_MPa, SurfaceCache* surfaces,
                                            std::string* status) {
  const YAML::Node root = YAML::Clone(YAML::LoadFile(kHip));
  EXPECT_EQ(studies::SetPath(root, "settings.t_end", "0.3 s"), "");
  EXPECT_EQ(studies::SetPath(root, "contacts.hip.youngs_modulus", studies::WithUnit(E_MPa, "MPa")),
            "");
  std::unique_ptr<test::Recorder> rec;
  const studies::YamlRun run = studies::RunVariant(
      root, kHip, std::filesystem::path(kHip).parent_path().string(),
      [&](const Model&) -> SampleSink& {
        rec = std::make_unique<test::Recorder>(
            [](const Model&, const Data& d) { return d.element_out; });
        return *rec;
      },
      nullptr, surfaces);
  *status = run.status == "completed" ? run.status : run.status + ": " + run.message;
  return rec ? rec->rows : std::vector<std::vector<double>>{};
}

}  // namespace

TEST(CaseVariants, HipContactSweepReadsAndBuildsItsSurfacesOnce) {
  SurfaceCache surfaces;
  std::vector<std::vector<std::vector<double>>> shared;
  for (double E : {6.0, 8.0, 10.0}) {
    std::string status;
    shared.push_back(HipVariant(E, &surfaces, &status));
    ASSERT_EQ(status, "completed");
  }
  EXPECT_EQ(surfaces.meshes_loaded(), 2);   // femoral head, acetabulum
  EXPECT_EQ(surfaces.surfaces_built(), 2);  // their contact trees
  for (size_t i = 0; i < shared.size(); ++i) {
    std::string status;
    const auto own = HipVariant(6.0 + 2.0 * i, nullptr, &status);
    ASSERT_EQ(status, "completed");
    EXPECT_EQ(shared[i], own) << "variant " << i;  // exact
  }
  // the variants differ: a stiffer cartilage carries the same drive with a larger force
  ASSERT_GT(shared[0].size(), 10u);
  EXPECT_LT(shared[0][20][3], shared[2][20][3]);  // |F| at 0.2 s
}

TEST(SurfaceCache, AMeshIsKnownByEverythingThatMakesIt) {
  SurfaceCache cache;
  int loads = 0;
  auto load = [&] {
    ++loads;
    TriMesh m;
    m.vertices = {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0.01, 0), Vec3(0, 0, 0.01)};
    m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    return m;
  };
  GeometrySpec g;
  g.path = MJM_SOURCE_DIR "/cases/geometry/ball_r20.stl";  // (a literal: GCC 12 warns on the +)
  const auto first = cache.Mesh(g, load);
  EXPECT_EQ(cache.Mesh(g, load), first);  // the same pointer
  EXPECT_EQ(loads, 1);
  GeometrySpec moved = g;
  moved.position.z() = 1e-3;
  GeometrySpec scaled = g;
  scaled.scale.x() = 1.1;
  GeometrySpec in_mm = g;
  in_mm.unit = 1e-3;
  GeometrySpec turned = g;
  turned.orientation = Quat(Eigen::AngleAxisd(0.1, Vec3::UnitZ()));
  GeometrySpec cloud = g;
  cloud.points = true;
  for (const GeometrySpec* other : {&moved, &scaled, &in_mm, &turned, &cloud})
    EXPECT_NE(cache.Mesh(*other, load), first);
  EXPECT_EQ(loads, 6);
  EXPECT_EQ(cache.meshes_loaded(), 6);
  // a load that throws leaves nothing behind
  GeometrySpec bad = g;
  bad.edge = 1e-3;
  EXPECT_THROW(cache.Mesh(bad, []() -> TriMesh { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_EQ(cache.meshes_loaded(), 6);
  EXPECT_EQ(cache.Mesh(bad, load)->vertices.size(), 4u);
  // contact surfaces: one per mesh of the cache
  EXPECT_EQ(cache.Contact(first), cache.Contact(first));
  EXPECT_EQ(cache.surfaces_built(), 1);
}
