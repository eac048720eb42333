// sorter-worker: leases jobs from a sorterd over gRPC and runs them. Against a server with
// --auth-config it needs a worker token (--token or SORTER_WORKER_TOKEN; sorterd hands its
// local workers one through the environment), and --tls-* for a server with TLS.
// Logs: structured lines on stderr (rpc/structured_log.h), --log-format text|json, with
// the component "worker <id>".
#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <cctype>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/core/build_info.h"
#include "rpc/client_channel.h"
#include "rpc/structured_log.h"
#include "worker/worker_loop.h"

namespace {
sorter::worker::WorkerLoop* g_loop = nullptr;
void OnSignal(int) {
  if (g_loop) g_loop->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sorter-worker: runs sorter simulation jobs leased from a sorterd"};
  app.set_version_flag("--version", sorter::engine::VersionLine("sorter-worker"));
  std::string server = "127.0.0.1:50051";
  sorter::worker::WorkerOptions options;
  // Host name and pid: unique also for containers, where every worker is pid 1 (the host
  // name is then the container's or pod's).
  {
    char host[256] = {0};
    if (::gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::snprintf(host, sizeof host, "worker");
    options.worker_id = std::string(host) + "-" + std::to_string(getpid());
  }
  app.add_option("--server", server, "HOST:PORT of the sorterd to lease from")->envname("SORTER_SERVER");
  app.add_option("--worker-id", options.worker_id, "name shown in the job records and metrics (default HOSTNAME-PID)")
      ->envname("SORTER_WORKER_ID");
  app.add_option("--threads", options.threads, "engine threads per job (0 = all cores)")->check(CLI::Range(0, 256));
  app.add_option("--scratch", options.scratch_dir, "folder for result files before upload (default: a temp folder)");
  app.add_option("--max-jobs", options.max_jobs, "exit after this many jobs (0 = never)")->check(CLI::NonNegativeNumber);
  app.add_option("--checkpoint-seconds", options.checkpoint_seconds,
                 "wall time between checkpoints of a long run, uploaded to the server so that another worker can "
                 "resume it (0 = none; docs/checkpoints.md)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  sorter::rpc::ClientChannelOptions channel_options;
  app.add_option("--token", channel_options.token, "worker token of the server (prefer the environment variable)")
      ->envname("SORTER_WORKER_TOKEN");
  std::string token_file;
  app.add_option("--token-file", token_file, "file whose first line is the worker token (a mounted secret)")
      ->check(CLI::ExistingFile);
  app.add_flag("--tls", channel_options.tls, "connect with TLS, checking the server against the system's CAs");
  app.add_option("--tls-ca", channel_options.tls_ca, "PEM file of the CA that signed the server certificate (implies --tls)");
  app.add_option("--tls-cert", channel_options.tls_cert, "PEM client certificate (servers with --tls-client-ca)");
  app.add_option("--tls-key", channel_options.tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-server-name", channel_options.tls_server_name,
                 "name to check in the server certificate (default: the host of --server)");
  std::string asset_dir;
  int64_t max_asset_mib = 256;
  app.add_option("--asset-dir", asset_dir,
                 "folder of the operator's meshes and fields that scenarios may name by relative path "
                 "(default: none, every server path is refused)")
      ->envname("SORTER_ASSET_DIR");
  app.add_option("--max-asset-mib", max_asset_mib, "largest file under --asset-dir a scenario may name, MiB")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 20));
  std::string log_format = "text";
  app.add_option("--log-format", log_format, "log lines on stderr: text (key=value) or json (one object a line)")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "json"}));
  CLI11_PARSE(app, argc, argv);
  {
    sorter::rpc::LogFormat format = sorter::rpc::LogFormat::kText;
    sorter::rpc::ParseLogFormat(log_format, &format);
    sorter::rpc::SetLogFormat(format);
    sorter::rpc::SetLogComponent("worker " + options.worker_id);
  }
  // A token from a secret file or variable may end in a line feed; it is not part of it.
  while (!channel_options.token.empty() && std::isspace(static_cast<unsigned char>(channel_options.token.back()))) {
    channel_options.token.pop_back();
  }
  if (!token_file.empty()) {
    std::ifstream in(token_file);
    std::string line;
    std::getline(in, line);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) {
      sorter::rpc::Log(sorter::rpc::LogLevel::kError, "startup_failed",
                       {{"error", "--token-file " + token_file + ": no token in its first line"}});
      return 2;
    }
    channel_options.token = line;
  }

  if (!asset_dir.empty()) {
    std::string error;
    if (!sorter::scenario::MakeAssetFolderPolicy(asset_dir, max_asset_mib << 20, &options.assets, &error)) {
      sorter::rpc::Log(sorter::rpc::LogLevel::kError, "startup_failed", {{"error", error}});
      return 2;
    }
  }

  if (options.scratch_dir.empty()) {
    options.scratch_dir = (std::filesystem::temp_directory_path() / ("sorter-worker-" + std::to_string(getpid()))).string();
  }
  std::filesystem::create_directories(options.scratch_dir);

  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(16 << 20);
  channel_options.target = server;
  std::shared_ptr<grpc::Channel> channel;
  if (std::string error; !sorter::rpc::MakeClientChannel(channel_options, args, &channel, &error)) {
    sorter::rpc::Log(sorter::rpc::LogLevel::kError, "startup_failed", {{"error", error}});
    return 2;
  }
  sorter::worker::WorkerLoop loop(channel, options);
  g_loop = &loop;
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  sorter::rpc::Log(sorter::rpc::LogLevel::kInfo, "worker_started",
                   {{"server", server},
                    {"tls", channel_options.tls || !channel_options.tls_ca.empty() ? "on" : "off"},
                    {"token", channel_options.token.empty() ? "none" : "set"},
                    {"threads", std::to_string(options.threads)}});
  loop.Run();
  sorter::rpc::Log(sorter::rpc::LogLevel::kInfo, "worker_stopped");
  std::error_code ignored;
  std::filesystem::remove_all(options.scratch_dir, ignored);
  return 0;
}
