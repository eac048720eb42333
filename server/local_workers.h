// The local default deployment (DESIGN.md §2): sorterd starts N real `sorter-worker`
// processes that lease jobs over gRPC exactly as remote workers do, and keeps them alive.
//
// Threading: one supervisor thread forks, polls and stops the children. Forking happens on
// that thread only, because PR_SET_PDEATHSIG (which makes a child exit when sorterd dies,
// even by kill -9) fires when the *thread* that forked it exits; the thread lives until
// Stop() has reaped every child.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace sorter::server {

struct LocalWorkersOptions {
  std::string binary;          // the sorter-worker executable
  std::string server_address;  // host:port the workers connect to
  int count = 2;               // worker processes
  int threads = 1;             // --threads of each worker
  double checkpoint_seconds = 60;  // --checkpoint-seconds of each worker (docs/checkpoints.md)
  std::string log_format;      // --log-format of each worker ("text", "json"); "" = the worker's default
  std::string asset_dir;       // --asset-dir of each worker (sorterd's, resolved); "" = none
  int64_t max_asset_mib = 256; // --max-asset-mib of each worker
  std::chrono::milliseconds restart_delay = std::chrono::seconds(1);  // after an unexpected exit
  std::chrono::milliseconds stop_timeout = std::chrono::seconds(5);   // SIGTERM, then SIGKILL
};

// dirname(readlink(/proc/self/exe)) + "/sorter-worker"; "" if /proc is unreadable.
std::string WorkerBinaryNextToSelf();

class LocalWorkers {
 public:
  explicit LocalWorkers(LocalWorkersOptions options);
  ~LocalWorkers();  // Stop()
  LocalWorkers(const LocalWorkers&) = delete;
  LocalWorkers& operator=(const LocalWorkers&) = delete;

  // Starts the supervisor. Returns false, after logging, when there is nothing to start
  // (count 0) or the binary is missing: the server then runs without local workers, and
  // remote workers can still connect.
  bool Start();
  // SIGTERM to every worker, up to stop_timeout for them to exit, then SIGKILL; reaps all.
  // Idempotent.
  void Stop();

 private:
  void Supervise();
  pid_t Spawn(int index) const;

  const LocalWorkersOptions options_;
  std::mutex mu_;
  std::condition_variable wake_;
  bool stop_ = false;  // guarded by mu_
  std::thread thread_;
};

}  // namespace sorter::server
