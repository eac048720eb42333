// sorter-worker: leases jobs from a sorterd over gRPC and runs them.
#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <thread>

#include "worker/worker_loop.h"

namespace {
sorter::worker::WorkerLoop* g_loop = nullptr;
void OnSignal(int) {
  if (g_loop) g_loop->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sorter-worker: runs sorter simulation jobs leased from a sorterd"};
  std::string server = "127.0.0.1:50051";
  sorter::worker::WorkerOptions options;
  options.worker_id = "worker-" + std::to_string(getpid());
  app.add_option("--server", server, "HOST:PORT of the sorterd to lease from");
  app.add_option("--worker-id", options.worker_id, "name shown in the job records");
  app.add_option("--threads", options.threads, "engine threads per job (0 = all cores)")->check(CLI::Range(0, 256));
  app.add_option("--scratch", options.scratch_dir, "folder for result files before upload (default: a temp folder)");
  app.add_option("--max-jobs", options.max_jobs, "exit after this many jobs (0 = never)")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  if (options.scratch_dir.empty()) {
    options.scratch_dir = (std::filesystem::temp_directory_path() / ("sorter-worker-" + std::to_string(getpid()))).string();
  }
  std::filesystem::create_directories(options.scratch_dir);

  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(16 << 20);
  sorter::worker::WorkerLoop loop(grpc::CreateCustomChannel(server, grpc::InsecureChannelCredentials(), args),
                                  options);
  g_loop = &loop;
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  std::fprintf(stderr, "sorter-worker %s: leasing from %s\n", options.worker_id.c_str(), server.c_str());
  loop.Run();
  std::error_code ignored;
  std::filesystem::remove_all(options.scratch_dir, ignored);
  return 0;
}
