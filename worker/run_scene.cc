// The scene run kind (scene.proto) as a worker job: map, run, write the result file.
//
// Snapshots (outputs.snapshot_interval > 0) go to a sidecar file while the run goes
// (SnapshotOutput); at the end the result file is written under a staging name, the
// sidecar's /snapshots group is copied into it and only then is it renamed to its final
// name, so one file carries everything, uploaded to the server like any result
// (storage/FORMAT.md, "Particle snapshots"). The sidecar is then removed. Offline
// (sorter-sim, job id "offline") an XDMF index for ParaView is written next to the
// result; in the service the worker's scratch folder is not the user's, so no index is
// left there.
#include <filesystem>
#include <memory>
#include <thread>

#include "engine/dem/scene/scene_run.h"
#include "storage/snapshot_file.h"
#include "worker/run_common.h"
#include "scenario/scene_convert.h"
#include "worker/scene_result_convert.h"
#include "worker/snapshot_output.h"

namespace sorter::worker {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

// Below this many particles per thread the per-step cost of sharing the contact stage
// exceeds the work (a drop test runs 200k steps of one sphere).
constexpr size_t kParticlesPerThread = 500;

int SceneThreads(int requested, size_t particles) {
  int threads = requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min<int>(threads, static_cast<int>(particles / kParticlesPerThread)));
}

std::string BaseName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace

Status RunSceneJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                   v1::Results* results) {
  engine::dem::SceneRunConfig config = std::get<engine::dem::SceneRunConfig>(std::move(compiled));
  config.threads = SceneThreads(config.threads > 0 ? config.threads : request.threads, config.particles.size());

  std::unique_ptr<SnapshotOutput> snapshots;
  if (config.snapshot_interval > 0.0) {
    snapshots = std::make_unique<SnapshotOutput>(request.output_path);
    config.snapshots = snapshots.get();
  }
  engine::dem::SceneRunResult run;
  if (Status s = ToStatus(engine::dem::RunScene(config, observer, &run)); !s.ok()) return s;

  v1::Results out;
  *out.mutable_scene() = ToSceneResult(run, config);
  FillProvenance(scenario.has_seed() ? scenario.seed() : 1, run.threads, run.wall_time_seconds, out.mutable_provenance());
  const v1::Scenario effective = FromSceneRunConfig(config, scenario);
  if (!snapshots || !snapshots->started()) {
    if (Status s = WriteRunResults(request, "scene", effective, &out); !s.ok()) return s;
    *results = std::move(out);
    return Status::Ok();
  }

  if (Status s = snapshots->Finish(); !s.ok()) return s;
  RunRequest staged = request;
  staged.output_path = request.output_path + ".staged";
  Status s = WriteRunResults(staged, "scene", effective, &out);
  if (s.ok()) s = storage::PublishWithSnapshots(staged.output_path, snapshots->h5_path(), request.output_path);
  std::error_code ignored;
  std::filesystem::remove(staged.output_path, ignored);
  std::filesystem::remove(snapshots->h5_path(), ignored);
  std::filesystem::remove(snapshots->xdmf_path(), ignored);
  if (!s.ok()) return s;
  out.set_result_file(BaseName(request.output_path));
  if (request.job_id == "offline") {
    if (Status x = storage::WriteXdmfIndex(request.output_path, snapshots->xdmf_path(), BaseName(request.output_path));
        !x.ok()) {
      return x;
    }
  }
  *results = std::move(out);
  return Status::Ok();
}

}  // namespace sorter::worker
