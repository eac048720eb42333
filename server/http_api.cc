#include "server/http_api.h"

#include <google/protobuf/util/json_util.h>

#include <charconv>
#include <chrono>
#include <set>
#include <string_view>

#include "server/http_status.h"

namespace sorter::server {
namespace {

HttpResponse Error(grpc::StatusCode code, const std::string& message) {
  const grpc::Status status(code, message);
  HttpResponse r;
  r.status = HttpStatusOf(code);
  r.body = ErrorJson(status);
  return r;
}

HttpResponse Json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  HttpResponse response;
  if (!google::protobuf::util::MessageToJsonString(message, &response.body, options).ok()) {
    return Error(grpc::StatusCode::INTERNAL, "cannot render the response as JSON");
  }
  return response;
}

HttpResponse FromCall(const grpc::Status& status, const google::protobuf::Message& message) {
  if (!status.ok()) return Error(status.error_code(), status.error_message());
  return Json(message);
}

// A ClientContext carrying what the gRPC handlers read from a caller.
std::unique_ptr<grpc::ClientContext> CallContext(const HttpRequest& request) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  if (!request.authorization.empty()) ctx->AddMetadata("authorization", request.authorization);
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(kHttpCallDeadlineSeconds));
  return ctx;
}

// Checks that every query parameter is one of `allowed` and appears at most once.
bool CheckQuery(const HttpRequest& request, const std::set<std::string_view>& allowed, HttpResponse* error) {
  for (auto it = request.query.begin(); it != request.query.end(); ++it) {
    if (allowed.count(it->first) == 0) {
      std::string names;
      for (std::string_view name : allowed) names += (names.empty() ? "" : ", ") + std::string(name);
      *error = Error(grpc::StatusCode::INVALID_ARGUMENT,
                     it->first + ": unknown query parameter" + (names.empty() ? "" : " (allowed: " + names + ")"));
      return false;
    }
    if (request.query.count(it->first) > 1) {
      *error = Error(grpc::StatusCode::INVALID_ARGUMENT, it->first + ": given more than once");
      return false;
    }
  }
  return true;
}

const std::string* Param(const HttpRequest& request, const std::string& name) {
  const auto it = request.query.find(name);
  return it == request.query.end() ? nullptr : &it->second;
}

// An int32 parameter; absent leaves *value untouched.
bool IntParam(const HttpRequest& request, const std::string& name, int32_t* value, bool* present,
              HttpResponse* error) {
  const std::string* text = Param(request, name);
  *present = text != nullptr;
  if (text == nullptr) return true;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, *value);
  if (text->empty() || ec != std::errc() || ptr != end) {
    *error = Error(grpc::StatusCode::INVALID_ARGUMENT, name + ": must be an integer, got \"" + *text + "\"");
    return false;
  }
  return true;
}

}  // namespace

HttpApi::HttpApi(v1::SorterService::StubInterface* stub) : stub_(stub) {}

HttpResponse HttpApi::Handle(const HttpRequest& request) const {
  constexpr std::string_view kPrefix = "/api/v1/";
  std::string_view path = request.path;
  if (path.substr(0, kPrefix.size()) != kPrefix) {
    return Error(grpc::StatusCode::NOT_FOUND, "no such API route: " + request.path);
  }
  path.remove_prefix(kPrefix.size());
  if (!path.empty() && path.back() == '/') path.remove_suffix(1);
  if (request.method == "POST") return Post(request, path);
  if (request.method != "GET" && request.method != "HEAD") {
    HttpResponse r = Error(grpc::StatusCode::UNIMPLEMENTED,
                           "method " + request.method + " not allowed: GET and HEAD read, POST creates, cancels and retries");
    r.status = 405;
    r.allow = "GET, HEAD, POST";
    return r;
  }
  if (path == "capabilities") {
    HttpResponse error;
    if (!CheckQuery(request, {}, &error)) return error;
    v1::Capabilities caps;
    auto ctx = CallContext(request);
    return FromCall(stub_->GetCapabilities(ctx.get(), v1::GetCapabilitiesRequest(), &caps), caps);
  }
  if (path == "jobs") return ListJobs(request);
  constexpr std::string_view kJobs = "jobs/";
  if (path.substr(0, kJobs.size()) == kJobs) {
    path.remove_prefix(kJobs.size());
    const size_t slash = path.find('/');
    const std::string id(path.substr(0, slash));
    const std::string view(slash == std::string_view::npos ? "" : path.substr(slash + 1));
    constexpr std::string_view kFiles = "files/";
    if (!id.empty() && view.rfind(kFiles, 0) == 0 && view.size() > kFiles.size()) {
      return FileRoute(request, id, view.substr(kFiles.size()));
    }
    if (!id.empty() && view.find('/') == std::string::npos) return JobRoute(request, id, view);
  }
  return Error(grpc::StatusCode::NOT_FOUND, "no such API route: " + request.path);
}

HttpResponse HttpApi::Post(const HttpRequest& request, std::string_view path) const {
  HttpResponse error;
  if (!CheckQuery(request, {}, &error)) return error;
  constexpr std::string_view kJobs = "jobs/";
  const auto action = [&](std::string_view suffix) -> std::string {
    if (path.substr(0, kJobs.size()) != kJobs || path.size() <= kJobs.size() + suffix.size() ||
        path.substr(path.size() - suffix.size()) != suffix) {
      return "";
    }
    const std::string_view id = path.substr(kJobs.size(), path.size() - kJobs.size() - suffix.size());
    return id.find('/') == std::string_view::npos ? std::string(id) : "";
  };
  const std::string cancel = action(":cancel"), retry = action(":retry");
  if (path != "jobs" && cancel.empty() && retry.empty()) {
    HttpResponse r = Error(grpc::StatusCode::UNIMPLEMENTED,
                           "POST is for /api/v1/jobs, /api/v1/jobs/{id}:cancel and /api/v1/jobs/{id}:retry; got " + request.path);
    r.status = 405;
    r.allow = "GET, HEAD";
    return r;
  }
  // application/json only (with any parameters): the CORS guard in http_api.h.
  const std::string_view type = std::string_view(request.content_type).substr(0, request.content_type.find(';'));
  if (type != "application/json") {
    HttpResponse r = Error(grpc::StatusCode::INVALID_ARGUMENT,
                           "Content-Type must be application/json, got \"" + request.content_type + "\"");
    r.status = 415;
    return r;
  }
  v1::Job job;
  auto ctx = CallContext(request);
  if (path == "jobs") {
    v1::CreateJobRequest req;
    const auto parsed = google::protobuf::util::JsonStringToMessage(request.body, &req);
    if (!parsed.ok()) {
      return Error(grpc::StatusCode::INVALID_ARGUMENT,
                   "body: not a sorter.v1.CreateJobRequest in JSON: " + std::string(parsed.message()));
    }
    return FromCall(stub_->CreateJob(ctx.get(), req, &job), job);
  }
  // The actions take no body ("" or "{}").
  if (request.body.find_first_not_of(" \t\r\n{}") != std::string::npos) {
    return Error(grpc::StatusCode::INVALID_ARGUMENT, "body: " + request.path + " takes no body (or {})");
  }
  if (!cancel.empty()) {
    v1::CancelJobRequest req;
    req.set_id(cancel);
    return FromCall(stub_->CancelJob(ctx.get(), req, &job), job);
  }
  v1::RetryJobRequest req;
  req.set_id(retry);
  return FromCall(stub_->RetryJob(ctx.get(), req, &job), job);
}

HttpResponse HttpApi::ListJobs(const HttpRequest& request) const {
  HttpResponse error;
  if (!CheckQuery(request, {"page_size", "page_token", "filter", "parent"}, &error)) return error;
  v1::ListJobsRequest req;
  int32_t page_size = 0;
  bool present = false;
  if (!IntParam(request, "page_size", &page_size, &present, &error)) return error;
  req.set_page_size(page_size);
  if (const std::string* v = Param(request, "page_token")) req.set_page_token(*v);
  if (const std::string* v = Param(request, "filter")) req.set_filter(*v);
  if (const std::string* v = Param(request, "parent")) req.set_parent(*v);
  v1::ListJobsResponse resp;
  auto ctx = CallContext(request);
  return FromCall(stub_->ListJobs(ctx.get(), req, &resp), resp);
}

HttpResponse HttpApi::FileRoute(const HttpRequest& request, const std::string& id, const std::string& name) const {
  HttpResponse error;
  if (!CheckQuery(request, {}, &error)) return error;
  v1::GetResultFileRequest req;
  req.set_id(id);
  req.set_name(name);
  auto ctx = CallContext(request);
  auto reader = stub_->GetResultFile(ctx.get(), req);
  HttpResponse r;
  v1::ResultFileHeader header;
  for (v1::ResultFileChunk chunk; reader->Read(&chunk);) {
    if (chunk.has_header()) {
      header = chunk.header();
      r.body.reserve(static_cast<size_t>(header.size()));
    }
    r.body += chunk.data();
  }
  if (const grpc::Status status = reader->Finish(); !status.ok()) return Error(status.error_code(), status.error_message());
  const bool xdmf = name.size() > 5 && name.compare(name.size() - 5, 5, ".xdmf") == 0;
  r.content_type = xdmf ? "application/xml" : "application/x-hdf5";
  r.etag = "\"" + header.sha256() + "\"";
  r.headers.emplace_back("Accept-Ranges", "bytes");
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + header.name() + "\"");
  r.ranges = true;
  return r;
}

HttpResponse HttpApi::JobRoute(const HttpRequest& request, const std::string& id, const std::string& view) const {
  HttpResponse error;
  if (view.empty()) {
    if (!CheckQuery(request, {}, &error)) return error;
    v1::GetJobRequest req;
    req.set_id(id);
    v1::Job job;
    auto ctx = CallContext(request);
    return FromCall(stub_->GetJob(ctx.get(), req, &job), job);
  }
  if (view == "activations") {
    if (!CheckQuery(request, {"page_size", "page_token", "nozzle"}, &error)) return error;
    v1::ListActivationsRequest req;
    req.set_job(id);
    int32_t value = 0;
    bool present = false;
    if (!IntParam(request, "page_size", &value, &present, &error)) return error;
    if (present) req.set_page_size(value);
    if (!IntParam(request, "nozzle", &value, &present, &error)) return error;
    if (present) req.set_nozzle(value);
    if (const std::string* v = Param(request, "page_token")) req.set_page_token(*v);
    v1::ListActivationsResponse resp;
    auto ctx = CallContext(request);
    return FromCall(stub_->ListActivations(ctx.get(), req, &resp), resp);
  }
  if (view != "results" && view != "rate_series" && view != "sweep_table") {
    return Error(grpc::StatusCode::NOT_FOUND, "no such API route: " + request.path);
  }
  if (!CheckQuery(request, {}, &error)) return error;
  v1::GetResultsRequest req;
  req.set_id(id);
  v1::Results results;
  auto ctx = CallContext(request);
  const grpc::Status status = stub_->GetResults(ctx.get(), req, &results);
  if (!status.ok() || view == "results") return FromCall(status, results);
  if (view == "rate_series") {
    if (!results.has_sorting()) {
      return Error(grpc::StatusCode::FAILED_PRECONDITION, "job " + id + " is not a sorting job; it has no rate series");
    }
    v1::SortingResult series;
    *series.mutable_rate_series() = results.sorting().rate_series();
    return Json(series);
  }
  if (!results.has_sweep()) {
    return Error(grpc::StatusCode::FAILED_PRECONDITION, "job " + id + " is not a sweep; it has no sweep table");
  }
  return Json(results.sweep());
}

}  // namespace sorter::server
