// A hostile tenant against a real sorterd (auth on, tight quotas, an operator asset
// folder, one local worker), on loopback: every attack of the hostile-input issue is
// refused at CreateJob with INVALID_ARGUMENT or RESOURCE_EXHAUSTED naming the field or the
// limit; nothing is queued, no file it names is read or described, and the server keeps
// serving. Then an operator asset, named by relative path, is read by the worker and the
// job succeeds. And sorterd refuses a non-loopback listener without auth.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "tests/common/scenario_json.h"

namespace sorter::testing {
namespace {

v1::Scenario LoadScenario(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/" + name);
}

std::string HashToken(const std::string& token) { return HashTokenWithSorterd(SORTERD_PATH, token); }

constexpr const char* kRamp =
    "solid ramp\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 -1\n   vertex 1 0 -1\n   vertex 0 1 -1\n"
    "  endloop\n endfacet\nendsolid ramp\n";

class HostileTenant : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = MakeTempDir("sorter-e2e-hostile");
    assets_ = data_ + "/assets";
    std::filesystem::create_directories(assets_);
    std::ofstream(assets_ + "/ramp.stl") << kRamp;
    std::filesystem::create_symlink("/etc/passwd", assets_ + "/passwd.stl");
    ::mkfifo((assets_ + "/fifo.stl").c_str(), 0600);
    const std::string config = data_ + "/auth.json";
    std::ofstream(config) << R"({"tenants": [
    {"name": "mallory", "tokenSha256": [")" << HashToken("mallory-secret") << R"("],
     "quotas": {"maxSimulatedTime": 10, "maxParticles": 1000}},
    {"name": "operator", "tokenSha256": [")" << HashToken("operator-secret") << R"("]}]})";
    server_ = new ServerProcess;
    server_->set_extra_args({"--auth-config", config, "--asset-dir", assets_});
    std::string error;
    ASSERT_TRUE(server_->Start(data_ + "/data", 1, &error)) << error;
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->Stop(), 0);
    delete server_;
  }
  void SetUp() override {
    stub_ = v1::SorterService::NewStub(grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  }

  grpc::Status Create(const std::string& token, const v1::Scenario& scenario, v1::Job* job) {
    v1::CreateJobRequest req;
    *req.mutable_spec()->mutable_scenario() = scenario;
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + token);
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    return stub_->CreateJob(&ctx, req, job);
  }
  int JobsOf(const std::string& token) {
    v1::ListJobsRequest req;
    v1::ListJobsResponse resp;
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + token);
    EXPECT_TRUE(stub_->ListJobs(&ctx, req, &resp).ok());
    return resp.jobs_size();
  }
  // The job's last update (WatchJob ends after a terminal state).
  v1::Job WatchToEnd(const std::string& token, v1::Job job) {
    v1::WatchJobRequest req;
    req.set_id(job.id());
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer " + token);
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    auto reader = stub_->WatchJob(&ctx, req);
    v1::Job update;
    while (reader->Read(&update)) job = update;
    return job;
  }
  bool Serving() {
    v1::Capabilities caps;
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer mallory-secret");
    return stub_->GetCapabilities(&ctx, v1::GetCapabilitiesRequest(), &caps).ok();
  }
  // The attack is refused with `code` and a message holding every one of `parts`, and it
  // says nothing a probe of a file would learn.
  void ExpectRefused(const std::string& attack, const v1::Scenario& s, grpc::StatusCode code,
                     const std::vector<std::string>& parts) {
    v1::Job job;
    const grpc::Status st = Create("mallory-secret", s, &job);
    EXPECT_EQ(st.error_code(), code) << attack << ": " << st.error_message();
    for (const std::string& p : parts) EXPECT_NE(st.error_message().find(p), std::string::npos) << attack << ": " << st.error_message();
    for (const char* leak : {"triangles", "bytes at", "HDF5", "No such file", "root:"}) {
      EXPECT_EQ(st.error_message().find(leak), std::string::npos) << attack << " leaks: " << st.error_message();
    }
    std::printf("| %s | %d | %s |\n", attack.c_str(), static_cast<int>(st.error_code()), st.error_message().c_str());
    EXPECT_EQ(JobsOf("mallory-secret"), 0) << attack << ": something was queued";
    EXPECT_TRUE(Serving()) << attack;
  }
  static v1::Scenario SceneWithMesh(const std::string& path) {
    v1::Scenario s = LoadScenario("scenes/drop_cor.json");
    v1::SceneMesh* m = s.mutable_scene()->add_meshes();
    m->mutable_wall()->set_material("W");
    m->set_allow_open(true);
    m->set_stl_path(path);
    return s;
  }

  static inline std::string data_, assets_;
  static inline ServerProcess* server_ = nullptr;
  std::unique_ptr<v1::SorterService::Stub> stub_;
};

TEST_F(HostileTenant, EveryAttackIsRefusedAtCreateAndNothingIsQueued) {
  const auto inv = grpc::StatusCode::INVALID_ARGUMENT;
  const auto exh = grpc::StatusCode::RESOURCE_EXHAUSTED;
  const std::string rule = "must name a regular file of at most 256 MiB in this server's asset folder";
  for (const std::string& path : {std::string("/etc/passwd"), std::string("/proc/self/environ"),
                                  std::string("/dev/zero"), std::string("../data/jobs.db"), std::string("passwd.stl"),
                                  std::string("fifo.stl")}) {
    ExpectRefused("scene.meshes[0].stlPath = " + path, SceneWithMesh(path), inv,
                  {"spec.scenario.scene.meshes[0].stl_path: " + rule});
  }
  v1::Scenario grid = LoadScenario("small_sorting.json");
  for (const std::string& path : {std::string("/etc/passwd"), std::string("../data/results/j0-a1.h5")}) {
    grid.mutable_jet()->set_grid_file(path);
    ExpectRefused("jet.gridFile = " + path, grid, inv, {"spec.scenario.jet.grid_file: " + rule});
  }
  v1::Scenario lift = LoadScenario("calibration/small_static_repose.json");
  lift.mutable_static_repose()->mutable_setup()->set_lift_speed(1e-300);
  ExpectRefused("static_repose.setup.liftSpeed = 1e-300", lift, inv,
                {"spec.scenario.static_repose.setup.lift_speed: must be in [0.001, 1] m/s"});
  v1::Scenario drum = LoadScenario("calibration/small_rotating_drum.json");
  drum.mutable_rotating_drum()->mutable_setup()->clear_speeds_rpm();
  drum.mutable_rotating_drum()->mutable_setup()->add_speeds_rpm(1e-9);
  ExpectRefused("rotating_drum.setup.speedsRpm = [1e-9]", drum, inv,
                {"spec.scenario.rotating_drum.setup.speeds_rpm[0]: must be in [0.5,"});
  v1::Scenario fill = LoadScenario("calibration/small_static_repose.json");
  fill.mutable_static_repose()->mutable_setup()->set_fill_mass(100);
  ExpectRefused("static_repose.setup.fillMass = 100 kg", fill, exh,
                {"quota max_particles of tenant mallory: limit 1000 particles at once, this job's estimate is"});
  v1::Scenario transport = LoadScenario("small_transport.json");
  transport.mutable_transport()->clear_belt_velocities();
  for (int i = 0; i < 50; ++i) transport.mutable_transport()->add_belt_velocities(0.5 + 0.05 * i);
  transport.mutable_transport()->set_duration(9);
  ExpectRefused("transport of 50 belt velocities x 9 s", transport, exh,
                {"quota max_simulated_time of tenant mallory: limit 10 s simulated, this job's estimate is 450 s"});
  v1::Scenario ga = LoadScenario("small_adjustment.json");
  ga.mutable_adjustment()->mutable_genetic_algorithm()->set_population(10000);
  ga.mutable_adjustment()->mutable_genetic_algorithm()->set_max_generations(10000);
  ExpectRefused("adjustment with population 10000 x 10000 generations", ga, exh,
                {"server limit --max-job-flight-steps: 1e+12 flight steps, this job's estimate is"});
}

// The operator's folder works: a mesh named by relative path is read by the worker.
TEST_F(HostileTenant, AnOperatorAssetByRelativePathRuns) {
  v1::Job job;
  const grpc::Status st = Create("operator-secret", SceneWithMesh("ramp.stl"), &job);
  ASSERT_TRUE(st.ok()) << st.error_message();
  job = WatchToEnd("operator-secret", job);
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.error().message();
}

// A tenant sends content, not paths: uploaded once (sorterctl upload), named by digest,
// fetched by the worker under the job's lease, and usable only by the tenant that sent it.
TEST_F(HostileTenant, AssetsAreNamedByDigestAndOnlyByTheirTenant) {
  const std::string file = data_ + "/my_ramp.stl";
  std::ofstream(file) << kRamp;
  std::string out;
  ASSERT_EQ(RunCommand({SORTERCTL_PATH, "--server", server_->address(), "--token", "operator-secret", "upload", file},
                       &out),
            0)
      << out;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  ASSERT_EQ(out.rfind("sha256:", 0), 0u) << out;
  const std::string digest = out;
  // The same bytes again: the same digest.
  std::string again;
  ASSERT_EQ(RunCommand({SORTERCTL_PATH, "--server", server_->address(), "--token", "operator-secret", "upload", file},
                       &again),
            0);
  EXPECT_EQ(again, digest + "\n");

  v1::Scenario scene = LoadScenario("scenes/drop_cor.json");
  v1::SceneMesh* m = scene.mutable_scene()->add_meshes();
  m->mutable_wall()->set_material("W");
  m->set_allow_open(true);
  m->set_stl_asset(digest);
  v1::Job job;
  ASSERT_TRUE(Create("operator-secret", scene, &job).ok());
  job = WatchToEnd("operator-secret", job);
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.error().message();

  // Another tenant cannot name it, nor a digest it never uploaded, nor a malformed one.
  ExpectRefused("scene.meshes[0].stlAsset = another tenant's asset", scene, grpc::StatusCode::INVALID_ARGUMENT,
                {"spec.scenario.scene.meshes[0].stl_asset: " + digest + " is not an asset of tenant mallory"});
  m->set_stl_asset("sha256:" + std::string(64, '0'));
  ExpectRefused("scene.meshes[0].stlAsset = a digest never uploaded", scene, grpc::StatusCode::INVALID_ARGUMENT,
                {"is not an asset of tenant mallory"});
  m->set_stl_asset("../../etc/passwd");
  ExpectRefused("scene.meshes[0].stlAsset = ../../etc/passwd", scene, grpc::StatusCode::INVALID_ARGUMENT,
                {"spec.scenario.scene.meshes[0].stl_asset: must be \"sha256:\" and 64 lowercase hex digits"});

  // An upload whose bytes do not have the digest it declares is refused and stores nothing.
  v1::Asset asset;
  grpc::ClientContext up;
  up.AddMetadata("authorization", "Bearer mallory-secret");
  auto writer = stub_->UploadAsset(&up, &asset);
  v1::AssetChunk header;
  header.mutable_header()->set_size(5);
  header.mutable_header()->set_digest(digest);
  writer->Write(header);
  v1::AssetChunk data;
  data.set_data("hello");
  writer->Write(data);
  writer->WritesDone();
  const grpc::Status st = writer->Finish();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  EXPECT_NE(st.error_message().find("header.digest: the bytes have digest sha256:"), std::string::npos)
      << st.error_message();
}

TEST(SecureDefaults, NoNonLoopbackListenerWithoutAuth) {
  const std::string data = MakeTempDir("sorter-e2e-insecure");
  std::string out;
  EXPECT_NE(RunCommand({SORTERD_PATH, "--data", data, "--port", "0", "--workers", "0", "--host", "0.0.0.0"}, &out), 0);
  EXPECT_NE(out.find("refusing to listen on 0.0.0.0 without --auth-config"), std::string::npos) << out;
}

}  // namespace
}  // namespace sorter::testing
