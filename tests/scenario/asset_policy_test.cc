// Which server files a scenario may name (scenario/asset_policy.h): every probe of a file
// the tenant did not send gets the same answer, and only regular files inside the asset
// folder, by a relative path that stays inside it, resolve.
#include "scenario/asset_policy.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenario/scenario_validation.h"
#include "tests/common/temp_dir.h"

namespace sorter::scenario {
namespace {

class AssetFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = dir_.File("assets");
    std::filesystem::create_directories(folder_ + "/meshes");
    std::ofstream(folder_ + "/meshes/ramp.stl") << "solid ramp\nendsolid ramp\n";
    std::ofstream(folder_ + "/big.stl") << std::string(3 << 20, 'x');
    std::filesystem::create_symlink("/etc/passwd", folder_ + "/passwd");
    ASSERT_EQ(::mkfifo((folder_ + "/fifo").c_str(), 0600), 0);
    std::ofstream(dir_.File("outside.h5")) << "hdf5?";
    std::string error;
    ASSERT_TRUE(MakeAssetFolderPolicy(folder_, int64_t{2} << 20, &policy_, &error)) << error;
  }
  bool Resolve(const std::string& given, std::string* resolved, std::string* error) {
    return ResolveAssetPath(policy_, "f", given, resolved, error);
  }

  test_util::TempDir dir_;
  std::string folder_;
  AssetPolicy policy_;
};

TEST_F(AssetFolder, OnlyRegularFilesInsideTheFolderResolve) {
  std::string resolved, error;
  ASSERT_TRUE(Resolve("meshes/ramp.stl", &resolved, &error)) << error;
  EXPECT_EQ(resolved, std::filesystem::canonical(folder_ + "/meshes/ramp.stl").string());
  ASSERT_TRUE(Resolve("meshes/../meshes/ramp.stl", &resolved, &error)) << error;  // stays inside
}

// The attacks of the hostile-input issue, and the refusal they all get: one message, which
// says the rule and nothing of the file (not whether it exists, its type or its size).
TEST_F(AssetFolder, EveryOtherPathGetsTheSameAnswer) {
  std::string resolved, expected;
  ASSERT_FALSE(Resolve("no/such/file.stl", &resolved, &expected));
  EXPECT_EQ(expected, "f: must name a regular file of at most 2 MiB in this server's asset folder, as a relative "
                      "path that stays inside it");
  for (const std::string& probe :
       {std::string("/etc/passwd"), std::string("/proc/self/environ"), std::string("/dev/zero"),
        std::string("../outside.h5"), std::string("meshes/../../outside.h5"), std::string("passwd"),
        std::string("fifo"), std::string("big.stl"), std::string("meshes"), std::string(""),
        std::string("meshes/ramp.stl\0x", 17)}) {
    std::string error;
    EXPECT_FALSE(Resolve(probe, &resolved, &error)) << probe;
    EXPECT_EQ(error, expected) << probe;
  }
}

// The digest against FIPS 180-2's test vector for "abc".
TEST(AssetPolicy, AssetDigestIsTheSha256OfTheBytes) {
  EXPECT_EQ(AssetDigestOf("abc"), "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(IsAssetDigest(AssetDigestOf("")));
  EXPECT_FALSE(IsAssetDigest("sha256:BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD"));
}

TEST(AssetPolicy, WithoutAFolderNoPathIsAccepted) {
  std::string resolved, error;
  EXPECT_FALSE(ResolveAssetPath(AssetPolicy{}, "spec.scenario.jet.grid_file", "/etc/passwd", &resolved, &error));
  EXPECT_EQ(error.rfind("spec.scenario.jet.grid_file: server file paths are not accepted", 0), 0u) << error;
  EXPECT_TRUE(ResolveAssetPath(AssetPolicy::LocalFiles(), "f", "/etc/passwd", &resolved, &error));  // sorter-sim
  AssetPolicy bad;
  EXPECT_FALSE(MakeAssetFolderPolicy("/etc/passwd", 1, &bad, &error));
  EXPECT_NE(error.find("not a directory"), std::string::npos) << error;
}

// Validation applies the policy to both kinds of path before anything is queued.
TEST(AssetPolicy, ValidationRefusesTenantPathsNamingTheField) {
  v1::JobSpec spec;
  v1::Scenario* s = spec.mutable_scenario();
  v1::SceneRun* scene = s->mutable_scene();
  scene->set_duration(0.1);
  v1::SceneMesh* m = scene->add_meshes();
  m->mutable_wall()->set_material("W");
  m->set_stl_path("/etc/passwd");
  const Status st = ValidateJobSpec(spec);
  EXPECT_NE(st.message().find("spec.scenario.scene.meshes[0].stl_path: server file paths are not accepted"),
            std::string::npos)
      << st.ToString();
  EXPECT_EQ(st.message().find("triangles"), std::string::npos) << st.ToString();  // the file was not read
}

}  // namespace
}  // namespace sorter::scenario
