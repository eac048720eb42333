// sorterctl: command-line client of sorter.v1.SorterService. CLI11 wiring only; the
// commands are in commands.h.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>

#include "engine/core/build_info.h"
#include "clients/sorterctl/activations_command.h"
#include "clients/sorterctl/download_command.h"
#include "clients/sorterctl/channel.h"
#include "clients/sorterctl/commands.h"
#include "clients/sorterctl/rpc_error.h"
#include "clients/sorterctl/terminal.h"

namespace cli = sorter::cli;

int main(int argc, char** argv) {
  CLI::App app{"sorterctl: submit and follow simulation jobs of the optical belt sorter service"};
  app.set_version_flag("--version", sorter::engine::VersionLine("sorterctl"));
  app.require_subcommand(1);
  app.fallthrough();  // --server works before or after the subcommand

  std::string server = "127.0.0.1:50051";
  app.add_option("--server", server, "HOST:PORT of the sorter service")
      ->envname("SORTER_SERVER")
      ->capture_default_str();
  // Auth and TLS (README "Authentication and tenants"): needed only when the server has
  // --auth-config or --tls-cert.
  sorter::rpc::ClientChannelOptions channel_options;
  app.add_option("--token", channel_options.token, "bearer token of your tenant (prefer the environment variable)")
      ->envname("SORTER_TOKEN");
  app.add_flag("--tls", channel_options.tls, "connect with TLS, checking the server against the system's CAs");
  app.add_option("--tls-ca", channel_options.tls_ca, "PEM file of the CA that signed the server certificate (implies --tls)")
      ->envname("SORTER_TLS_CA");
  app.add_option("--tls-cert", channel_options.tls_cert, "PEM client certificate, for servers that require one");
  app.add_option("--tls-key", channel_options.tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-server-name", channel_options.tls_server_name,
                 "name to check in the server certificate (default: the host of --server)");

  const cli::Console console = cli::StdConsole();
  const cli::GlobalOptions global;
  std::function<int(cli::Stub&)> run;
  const auto table_json = CLI::IsMember({"table", "json"});
  const auto table_json_csv = CLI::IsMember({"table", "json", "csv"});
  std::string format = "table";

  cli::SubmitOptions submit;
  CLI::App* submit_cmd = app.add_subcommand("submit", "Queue a job from a scenario file (Scenario or JobSpec JSON)");
  submit_cmd->add_option("scenario", submit.scenario_file, "SCENARIO.json")->required();
  submit_cmd->add_option("--request-id", submit.request_id, "Idempotency key (default: random)");
  submit_cmd->add_option("--priority", submit.priority, "Priority, higher runs first [-100, 100]");
  submit_cmd->add_option("--label", submit.label, "Free-text label");
  submit_cmd->add_flag("--watch", submit.watch, "Follow the job until it ends");
  submit_cmd->add_flag("--results", submit.results, "Print the results when it succeeded (implies --watch)");
  submit_cmd->add_flag("--no-cache", submit.no_cache,
                       "Run the job even if an identical one (same scenario and engine version) already succeeded");
  submit_cmd->add_option("--format", format, "Output format (csv: the job, or with --results the result tables)")
      ->check(table_json_csv)
      ->capture_default_str();
  submit_cmd->callback([&] {
    submit.format = cli::ParseFormat(format);
    run = [&](cli::Stub& stub) { return cli::RunSubmit(stub, global, submit, console); };
  });

  std::string id;
  CLI::App* watch_cmd = app.add_subcommand("watch", "Follow a job with a progress bar until it ends");
  watch_cmd->add_option("id", id, "Job id")->required();
  watch_cmd->add_option("--format", format, "table: a progress bar; json: every update as one JSON line on stdout")
      ->check(table_json)
      ->capture_default_str();
  watch_cmd->callback([&] {
    run = [&](cli::Stub& stub) { return cli::RunWatch(stub, id, cli::ParseFormat(format), console); };
  });

  CLI::App* get_cmd = app.add_subcommand("get", "Show a job");
  get_cmd->add_option("id", id, "Job id")->required();
  get_cmd->add_option("--format", format, "Output format")->check(table_json_csv)->capture_default_str();
  get_cmd->callback([&] {
    run = [&](cli::Stub& stub) { return cli::RunGet(stub, global, id, cli::ParseFormat(format), console); };
  });

  cli::ListOptions list;
  CLI::App* list_cmd = app.add_subcommand("list", "List jobs, oldest first");
  list_cmd->add_option("--state", list.state, "Only jobs in this state (e.g. SUCCEEDED)");
  list_cmd->add_option("--kind", list.kind, "Only jobs of this run kind (e.g. adjustment)");
  list_cmd->add_option("--parent", list.parent, "Only the points (child jobs) of this sweep, in grid order");
  list_cmd->add_option("--page-size", list.page_size, "Jobs per page (server default 50, at most 1000)");
  list_cmd->add_option("--page-token", list.page_token, "Continue from a previous page");
  list_cmd->add_flag("--all", list.all, "Follow the pages to the end");
  list_cmd->add_option("--format", format, "Output format")->check(table_json_csv)->capture_default_str();
  list_cmd->callback([&] {
    list.format = cli::ParseFormat(format);
    run = [&](cli::Stub& stub) { return cli::RunList(stub, global, list, console); };
  });

  CLI::App* cancel_cmd = app.add_subcommand("cancel", "Cancel a job");
  cancel_cmd->add_option("id", id, "Job id")->required();
  cancel_cmd->callback([&] { run = [&](cli::Stub& stub) { return cli::RunCancel(stub, global, id, console); }; });

  cli::DownloadOptions download;
  CLI::App* download_cmd = app.add_subcommand(
      "download", "Download a finished job's result file (or --name another of its files), checksum checked, resumable");
  download_cmd->add_option("id", download.job, "Job id")->required();
  download_cmd->add_option("--out", download.out_dir, "Folder to write into")->capture_default_str();
  download_cmd->add_option("--name", download.name, "A file of the job other than its result file");
  download_cmd->callback([&] { run = [&](cli::Stub& stub) { return cli::RunDownload(stub, download, console); }; });

  CLI::App* delete_cmd = app.add_subcommand(
      "delete-results", "Remove the result files of a finished job (a sweep: with its points'); the job record stays");
  delete_cmd->add_option("id", id, "Job id")->required();
  delete_cmd->callback([&] { run = [&](cli::Stub& stub) { return cli::RunDeleteResults(stub, global, id, console); }; });

  CLI::App* retry_cmd =
      app.add_subcommand("retry", "Queue a dead-lettered or failed job again (its retry counters start from zero)");
  retry_cmd->add_option("id", id, "Job id")->required();
  retry_cmd->callback([&] { run = [&](cli::Stub& stub) { return cli::RunRetry(stub, global, id, console); }; });

  CLI::App* results_cmd =
      app.add_subcommand("results", "Print the results of a succeeded job (of a sweep: once it ended)");
  results_cmd->add_option("id", id, "Job id")->required();
  results_cmd->add_option("--format", format, "Output format")
      ->check(CLI::IsMember({"table", "json", "csv"}))
      ->capture_default_str();
  results_cmd->callback([&] {
    run = [&](cli::Stub& stub) { return cli::RunResults(stub, global, id, cli::ParseFormat(format), console); };
  });

  cli::ActivationsOptions activations;
  CLI::App* activations_cmd =
      app.add_subcommand("activations", "Print the nozzle log (every nozzle command) of a succeeded sorting job");
  activations_cmd->add_option("job", activations.job, "Job id")->required();
  activations_cmd->add_option("--nozzle", activations.nozzle, "Only this nozzle's commands (0-based along y)")
      ->check(CLI::NonNegativeNumber);
  std::string activations_format = "table";
  activations_cmd->add_option("--format", activations_format, "table, or csv with the proto field names (times in s)")
      ->check(CLI::IsMember({"table", "csv"}))
      ->capture_default_str();
  activations_cmd->add_flag("--csv", activations.csv, "the same as --format csv (kept for scripts)");
  activations_cmd->callback([&] {
    activations.csv = activations.csv || activations_format == "csv";
    run = [&](cli::Stub& stub) { return cli::RunActivations(stub, global, activations, console); };
  });

  std::string upload_path;
  CLI::App* upload_cmd = app.add_subcommand(
      "upload", "Upload a mesh or grid field file; prints the digest a scenario names (stlAsset, gridAsset)");
  upload_cmd->add_option("file", upload_path, "STL mesh or grid field (HDF5) file")->required();
  upload_cmd->callback([&] { run = [&](cli::Stub& stub) { return cli::RunUpload(stub, global, upload_path, console); }; });

  CLI::App* caps_cmd = app.add_subcommand("capabilities", "Show what the service can run");
  caps_cmd->add_option("--format", format, "Output format")->check(table_json_csv)->capture_default_str();
  caps_cmd->callback([&] {
    run = [&](cli::Stub& stub) { return cli::RunCapabilities(stub, global, cli::ParseFormat(format), console); };
  });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::exit_code::kOk : cli::exit_code::kUsage;
  }

  channel_options.target = server;
  std::shared_ptr<grpc::Channel> channel;
  if (std::string error; !cli::MakeChannel(channel_options, &channel, &error)) {
    std::cerr << "sorterctl: " << error << std::endl;
    return cli::exit_code::kUsage;
  }
  const auto stub = sorter::v1::SorterService::NewStub(channel);
  return run(*stub);
}
