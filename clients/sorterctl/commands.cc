#include "clients/sorterctl/commands.h"

#include <grpcpp/client_context.h>

#include <cctype>
#include <fstream>
#include <iterator>
#include <random>

#include "clients/sorterctl/number_format.h"
#include "clients/sorterctl/job_format.h"
#include "clients/sorterctl/proto_json.h"
#include "clients/sorterctl/result_tables_format.h"
#include "clients/sorterctl/rpc_error.h"
#include "clients/sorterctl/scenario_file.h"
#include "clients/sorterctl/watch_job.h"

namespace sorter::cli {
namespace {

void SetDeadline(grpc::ClientContext& context, const GlobalOptions& global) {
  context.set_deadline(std::chrono::system_clock::now() + global.rpc_timeout);
}

std::string Upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// GetResults and print them; shared by `results` and `submit --results`.
int FetchAndPrintResults(Stub& stub, const GlobalOptions& global, const std::string& id, Format format,
                         const Console& console) {
  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::GetResultsRequest request;
  request.set_id(id);
  v1::Results results;
  const grpc::Status status = stub.GetResults(&context, request, &results);
  if (!status.ok()) return ReportRpcError(console.err, "GetResults", status);
  switch (format) {
    case Format::kJson:
      console.out << ToJson(results);
      break;
    case Format::kCsv:
      console.out << FormatResultsCsv(results);
      break;
    case Format::kTable:
      console.out << FormatResultsText(results);
      break;
  }
  return exit_code::kOk;
}

}  // namespace

Format ParseFormat(std::string_view name) {
  if (name == "json") return Format::kJson;
  if (name == "csv") return Format::kCsv;
  return Format::kTable;
}

std::string RandomRequestId() {
  std::random_device device;
  std::string id = "sorterctl-";
  static constexpr char kHex[] = "0123456789abcdef";
  for (int i = 0; i < 4; ++i) {
    const unsigned int bits = device();
    for (int nibble = 0; nibble < 8; ++nibble) id += kHex[(bits >> (4 * nibble)) & 0xF];
  }
  return id;
}

int RunSubmit(Stub& stub, const GlobalOptions& global, const SubmitOptions& options, const Console& console) {
  v1::CreateJobRequest request;
  std::string error;
  if (!ReadJobSpecFile(options.scenario_file, request.mutable_spec(), &error)) {
    console.err << "sorterctl: " << error << '\n';
    return exit_code::kUsage;
  }
  if (options.priority) request.mutable_spec()->set_priority(*options.priority);
  if (options.label) request.mutable_spec()->set_label(*options.label);
  // One id for all of gRPC's retries of this call: a repeated request returns the first job.
  request.set_request_id(options.request_id.empty() ? RandomRequestId() : options.request_id);
  request.set_skip_cache(options.no_cache);

  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::Job job;
  const grpc::Status status = stub.CreateJob(&context, request, &job);
  if (!status.ok()) return ReportRpcError(console.err, "CreateJob", status);

  const bool json = options.format == Format::kJson;
  const bool csv = options.format == Format::kCsv;
  // Machine-readable output owns stdout; the human lines go to stderr.
  std::ostream& human = json || csv ? console.err : console.out;
  auto print_job = [&](const v1::Job& j) {
    if (json) console.out << ToJson(j);
    if (csv) {
      google::protobuf::RepeatedPtrField<v1::Job> one;
      *one.Add() = j;
      console.out << FormatJobsCsv(one);
    }
  };
  if (!job.cached_from().empty()) {
    human << "job " << job.id() << " served from the result cache (" << job.cached_from() << ")\n" << std::flush;
  } else {
    human << "job " << job.id() << " queued\n" << std::flush;
  }
  if (!options.watch && !options.results) {
    print_job(job);
    return exit_code::kOk;
  }

  const WatchOutcome outcome = WatchToEnd(stub, job.id(), console, human);
  if (!outcome.finished) return outcome.exit_code;
  // A sweep that ended with failed or cancelled points still has its table.
  const bool has_results = outcome.job.state() == v1::JOB_STATE_SUCCEEDED ||
                           (outcome.job.run_kind() == "sweep" && !outcome.job.result_file().empty());
  if (options.results && has_results) {
    if (!json && !csv) console.out << '\n';
    const int rc = FetchAndPrintResults(stub, global, job.id(), options.format, console);
    if (rc != exit_code::kOk) return rc;
  } else {
    print_job(outcome.job);
  }
  return outcome.exit_code;
}

int RunWatch(Stub& stub, const std::string& id, Format format, const Console& console) {
  if (format == Format::kJson) return WatchToEndAsJsonLines(stub, id, console).exit_code;
  return WatchToEnd(stub, id, console, console.out).exit_code;
}

int RunGet(Stub& stub, const GlobalOptions& global, const std::string& id, Format format, const Console& console) {
  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::GetJobRequest request;
  request.set_id(id);
  v1::Job job;
  const grpc::Status status = stub.GetJob(&context, request, &job);
  if (!status.ok()) return ReportRpcError(console.err, "GetJob", status);
  if (format == Format::kCsv) {
    google::protobuf::RepeatedPtrField<v1::Job> one;
    *one.Add() = job;
    console.out << FormatJobsCsv(one);
    return exit_code::kOk;
  }
  console.out << (format == Format::kJson ? ToJson(job) : FormatJobDetails(job));
  return exit_code::kOk;
}

std::string BuildListFilter(std::string_view state, std::string_view kind) {
  std::string filter;
  if (!state.empty()) {
    std::string s = Upper(state);
    if (s.rfind("JOB_STATE_", 0) == 0) s = s.substr(10);
    filter = "state=" + s;
  }
  if (!kind.empty()) {
    if (!filter.empty()) filter += " AND ";
    filter += "kind=" + std::string(kind);
  }
  return filter;
}

int RunList(Stub& stub, const GlobalOptions& global, const ListOptions& options, const Console& console) {
  v1::ListJobsRequest request;
  request.set_page_size(options.page_size);
  request.set_page_token(options.page_token);
  request.set_filter(BuildListFilter(options.state, options.kind));
  request.set_parent(options.parent);

  v1::ListJobsResponse all;
  while (true) {
    grpc::ClientContext context;
    SetDeadline(context, global);
    v1::ListJobsResponse page;
    const grpc::Status status = stub.ListJobs(&context, request, &page);
    if (!status.ok()) return ReportRpcError(console.err, "ListJobs", status);
    all.mutable_jobs()->MergeFrom(page.jobs());
    all.set_next_page_token(page.next_page_token());
    if (!options.all || page.next_page_token().empty() || page.next_page_token() == request.page_token()) break;
    request.set_page_token(page.next_page_token());
  }

  if (options.format == Format::kJson) {
    console.out << ToJson(all);
    return exit_code::kOk;
  }
  if (options.format == Format::kCsv) {
    console.out << FormatJobsCsv(all.jobs());
    if (!all.next_page_token().empty()) console.err << "next page: --page-token " << all.next_page_token() << '\n';
    return exit_code::kOk;
  }
  console.out << FormatJobTable(all.jobs());
  if (!all.next_page_token().empty()) console.out << "next page: --page-token " << all.next_page_token() << '\n';
  return exit_code::kOk;
}

int RunCancel(Stub& stub, const GlobalOptions& global, const std::string& id, const Console& console) {
  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::CancelJobRequest request;
  request.set_id(id);
  v1::Job job;
  const grpc::Status status = stub.CancelJob(&context, request, &job);
  if (!status.ok()) return ReportRpcError(console.err, "CancelJob", status);
  console.out << "job " << job.id() << " " << v1::JobState_Name(job.state());
  if (!IsTerminal(job.state()) && job.cancel_requested()) console.out << " (cancel requested)";
  console.out << '\n';
  return exit_code::kOk;
}

int RunDeleteResults(Stub& stub, const GlobalOptions& global, const std::string& id, const Console& console) {
  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::DeleteResultsRequest request;
  request.set_id(id);
  v1::Job job;
  const grpc::Status status = stub.DeleteResults(&context, request, &job);
  if (!status.ok()) return ReportRpcError(console.err, "DeleteResults", status);
  console.out << "job " << job.id() << " results removed\n";
  return exit_code::kOk;
}

int RunUpload(Stub& stub, const GlobalOptions& global, const std::string& path, const Console& console) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    console.err << "sorterctl: cannot read " << path << '\n';
    return exit_code::kUsage;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::Asset asset;
  auto writer = stub.UploadAsset(&context, &asset);
  v1::AssetChunk header;
  header.mutable_header()->set_size(bytes.size());
  bool ok = writer->Write(header);
  constexpr size_t kChunk = size_t{1} << 20;
  for (size_t at = 0; ok && at < bytes.size(); at += kChunk) {
    v1::AssetChunk chunk;
    chunk.set_data(bytes.substr(at, kChunk));
    ok = writer->Write(chunk);
  }
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  if (!status.ok()) return ReportRpcError(console.err, "UploadAsset", status);
  console.out << asset.digest() << '\n';
  return exit_code::kOk;
}

int RunRetry(Stub& stub, const GlobalOptions& global, const std::string& id, const Console& console) {
  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::RetryJobRequest request;
  request.set_id(id);
  v1::Job job;
  const grpc::Status status = stub.RetryJob(&context, request, &job);
  if (!status.ok()) return ReportRpcError(console.err, "RetryJob", status);
  console.out << "job " << job.id() << " " << v1::JobState_Name(job.state()) << '\n';
  return exit_code::kOk;
}

int RunResults(Stub& stub, const GlobalOptions& global, const std::string& id, Format format, const Console& console) {
  return FetchAndPrintResults(stub, global, id, format, console);
}

int RunCapabilities(Stub& stub, const GlobalOptions& global, Format format, const Console& console) {
  grpc::ClientContext context;
  SetDeadline(context, global);
  v1::Capabilities caps;
  const grpc::Status status = stub.GetCapabilities(&context, v1::GetCapabilitiesRequest(), &caps);
  if (!status.ok()) return ReportRpcError(console.err, "GetCapabilities", status);
  if (format == Format::kJson) {
    console.out << ToJson(caps);
    return exit_code::kOk;
  }
  auto join = [](const google::protobuf::RepeatedPtrField<std::string>& items, const char* sep = ", ") {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : sep) + item;
    return out;
  };
  if (format == Format::kCsv) {
    // One header line and one row, lists joined by ';'.
    console.out << "engine_version,run_kinds,integrators,max_belt_velocities,max_population\n"
                << CsvText(caps.engine_version()) << ',' << CsvText(join(caps.run_kinds(), ";")) << ','
                << CsvText(join(caps.integrators(), ";")) << ',' << caps.max_belt_velocities() << ','
                << caps.max_population() << '\n';
    return exit_code::kOk;
  }
  console.out << "engine version:       " << caps.engine_version() << '\n'
              << "run kinds:            " << join(caps.run_kinds()) << '\n'
              << "integrators:          " << join(caps.integrators()) << '\n'
              << "max belt velocities:  " << caps.max_belt_velocities() << '\n'
              << "max population:       " << caps.max_population() << '\n';
  return exit_code::kOk;
}

}  // namespace sorter::cli
