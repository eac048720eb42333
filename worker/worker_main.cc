// sorter-worker: leases jobs from a sorterd over gRPC and runs them. Against a server with
// --auth-config it needs a worker token (--token or SORTER_WORKER_TOKEN; sorterd hands its
// local workers one through the environment), and --tls-* for a server with TLS.
#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <thread>

#include "rpc/client_channel.h"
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
  sorter::rpc::ClientChannelOptions channel_options;
  app.add_option("--token", channel_options.token, "worker token of the server (prefer the environment variable)")
      ->envname("SORTER_WORKER_TOKEN");
  app.add_flag("--tls", channel_options.tls, "connect with TLS, checking the server against the system's CAs");
  app.add_option("--tls-ca", channel_options.tls_ca, "PEM file of the CA that signed the server certificate (implies --tls)");
  app.add_option("--tls-cert", channel_options.tls_cert, "PEM client certificate (servers with --tls-client-ca)");
  app.add_option("--tls-key", channel_options.tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-server-name", channel_options.tls_server_name,
                 "name to check in the server certificate (default: the host of --server)");
  CLI11_PARSE(app, argc, argv);

  if (options.scratch_dir.empty()) {
    options.scratch_dir = (std::filesystem::temp_directory_path() / ("sorter-worker-" + std::to_string(getpid()))).string();
  }
  std::filesystem::create_directories(options.scratch_dir);

  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(16 << 20);
  channel_options.target = server;
  std::shared_ptr<grpc::Channel> channel;
  if (std::string error; !sorter::rpc::MakeClientChannel(channel_options, args, &channel, &error)) {
    std::fprintf(stderr, "sorter-worker: %s\n", error.c_str());
    return 2;
  }
  sorter::worker::WorkerLoop loop(channel, options);
  g_loop = &loop;
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  std::fprintf(stderr, "sorter-worker %s: leasing from %s\n", options.worker_id.c_str(), server.c_str());
  loop.Run();
  std::error_code ignored;
  std::filesystem::remove_all(options.scratch_dir, ignored);
  return 0;
}
