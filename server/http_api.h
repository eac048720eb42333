// The HTTP/JSON API for dashboards (DESIGN.md §3): read-only views of the jobs, results,
// nozzle logs, rate series and sweep tables of the caller's tenant.
//
// Every route is one SorterService call made through a gRPC stub (in sorterd: over the
// server's in-process channel), so the HTTP API cannot drift from the gRPC one: the same
// validation, paging, tenancy and error codes. The request's Authorization header is
// forwarded as the call's `authorization` metadata, which is where TenantOf()
// (server/tenant.h) reads the bearer token: HTTP has the same auth as gRPC by
// construction. Another tenant's job is 404, as NOT_FOUND is in gRPC.
//
// Routes (GET and HEAD, except the three POSTs; another method is 405 with Allow):
//   /api/v1/capabilities                  -> sorter.v1.Capabilities
//   /api/v1/jobs?page_size&page_token&filter&parent
//                                         -> sorter.v1.ListJobsResponse
//   /api/v1/jobs/{id}                     -> sorter.v1.Job
//   /api/v1/jobs/{id}/results             -> sorter.v1.Results
//   /api/v1/jobs/{id}/activations?page_size&page_token&nozzle
//                                         -> sorter.v1.ListActivationsResponse
//   /api/v1/jobs/{id}/rate_series         -> sorter.v1.SortingResult, only rate_series
//   /api/v1/jobs/{id}/sweep_table         -> sorter.v1.SweepResult
//   POST /api/v1/jobs                     body sorter.v1.CreateJobRequest -> sorter.v1.Job
//   POST /api/v1/jobs/{id}:cancel         -> sorter.v1.Job (CancelJob)
//   POST /api/v1/jobs/{id}:retry          -> sorter.v1.Job (RetryJob)
//     A POST needs Content-Type: application/json (415 otherwise): a page on another
//     origin cannot send that without the CORS preflight, which sorterd answers only for
//     --http-cors-origin, so a local install without tokens cannot be driven by a site the
//     user visits. Bodies use protobuf's JSON mapping; an unknown field is 400 naming it.
//     The custom-method suffix ":cancel" follows Google's REST transcoding.
//   /api/v1/jobs/{id}/files/{name}        -> the bytes of the job's file {name} (its
//                                            result_file, or a companion): GetResultFile
//                                            read whole, application/x-hdf5 (or XML for
//                                            .xdmf), ETag = "<sha256>", Accept-Ranges; a
//                                            Range request is answered 206 by the HTTP
//                                            server. Large files: sorterctl download streams.
// Query parameters carry the request message's proto field names; an unknown or repeated
// parameter, or a number that does not parse, is 400 naming it (a misspelt `pageSize`
// would otherwise silently give the default page). Bodies are protobuf's JSON mapping
// with fields at their default values printed too (a rate of 0 is shown, not dropped);
// int64 fields are JSON strings, as the mapping says. Errors: http_status.h.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::server {

struct HttpRequest {
  std::string method;                           // "GET", ...
  std::string path;                             // without the query, e.g. "/api/v1/jobs/ab12"
  std::multimap<std::string, std::string> query;  // decoded query parameters
  std::string authorization;                    // the Authorization header; "" when absent
  std::string content_type;                     // the Content-Type header; "" when absent
  std::string body;                             // POST bodies
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // extra response headers
  // A whole file: Range requests may select from it, and its ETag ("<sha256>") answers
  // If-None-Match with 304.
  bool ranges = false;
  std::string etag;
  std::string allow;  // the Allow header of a 405 ("" = "GET, HEAD")
};

// Each call's deadline: the dashboard's requests are all single reads.
inline constexpr int kHttpCallDeadlineSeconds = 30;

class HttpApi {
 public:
  // `stub` must outlive the api; calls may come from any number of threads at once.
  explicit HttpApi(v1::SorterService::StubInterface* stub);

  // REQUIRES: request.path starts with "/api/". Unknown routes are 404.
  HttpResponse Handle(const HttpRequest& request) const;

 private:
  HttpResponse ListJobs(const HttpRequest& request) const;
  HttpResponse Post(const HttpRequest& request, std::string_view path) const;
  HttpResponse FileRoute(const HttpRequest& request, const std::string& id, const std::string& name) const;
  HttpResponse JobRoute(const HttpRequest& request, const std::string& id, const std::string& view) const;

  v1::SorterService::StubInterface* const stub_;
};

}  // namespace sorter::server
