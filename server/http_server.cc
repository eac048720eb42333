#include "server/http_server.h"

#include <httplib.h>

#include <chrono>
#include <exception>
#include <utility>

#include "rpc/structured_log.h"
#include "server/http_dashboard.h"
#include "server/http_status.h"

namespace sorter::server {
namespace {

HttpRequest ToApiRequest(const httplib::Request& req) {
  HttpRequest out;
  out.method = req.method;
  out.path = req.path;
  for (const auto& [key, value] : req.params) out.query.emplace(key, value);
  out.authorization = req.get_header_value("Authorization");
  out.content_type = req.get_header_value("Content-Type");
  out.body = req.body;
  return out;
}

constexpr const char* kMetricsContentType = "text/plain; version=0.0.4; charset=utf-8";

void NotFound(const httplib::Request& req, httplib::Response& res) {
  res.status = 404;
  res.set_content(ErrorJson(grpc::Status(grpc::StatusCode::NOT_FOUND, "no such page: " + req.path)),
                  "application/json");
}

}  // namespace

HttpServer::HttpServer(const HttpApi* api, HttpServerOptions options)
    : api_(api), options_(std::move(options)), server_(std::make_unique<httplib::Server>()) {}

HttpServer::~HttpServer() { Stop(); }

Status HttpServer::Start(int* bound_port) {
  const HttpApi* api = api_;
  const std::string cors = options_.cors_origin;
  const std::function<std::string()> metrics = options_.metrics;
  const std::function<std::string()> health = options_.health;
  const bool serve_api = options_.serve_api && api != nullptr;
  // One handler for every method and path: routing is HttpApi's and the asset table's.
  auto handle = [api, cors, metrics, health, serve_api](const httplib::Request& req, httplib::Response& res) {
    res.set_header("X-Content-Type-Options", "nosniff");
    if (req.path == "/healthz" && health && (req.method == "GET" || req.method == "HEAD")) {
      res.set_header("Cache-Control", "no-store");
      const std::string problem = health();
      res.status = problem.empty() ? 200 : 503;
      res.set_content(problem.empty() ? "ok\n" : problem + "\n", "text/plain; charset=utf-8");
      return;
    }
    if (req.path == "/metrics" && metrics) {
      // For the scraper: no CORS headers, no token (aggregate numbers only, metrics.h).
      res.set_header("Cache-Control", "no-store");
      if (req.method != "GET" && req.method != "HEAD") {
        res.status = 405;
        res.set_header("Allow", "GET, HEAD");
        res.set_content(ErrorJson(grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "/metrics is read-only")),
                        "application/json");
        return;
      }
      res.set_content(metrics(), kMetricsContentType);
      return;
    }
    if (!serve_api) {
      NotFound(req, res);
      return;
    }
    if (!cors.empty()) {
      res.set_header("Access-Control-Allow-Origin", cors);
      res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type");
      res.set_header("Vary", "Origin");
    }
    if (req.path.rfind("/api/", 0) == 0) {
      HttpResponse r = api->Handle(ToApiRequest(req));
      res.status = r.status;
      res.set_header("Cache-Control", "no-store");
      if (r.status == 405) res.set_header("Allow", r.allow.empty() ? "GET, HEAD" : r.allow);
      // RFC 7235: a 401 names the scheme the client should use (the tenant's bearer token).
      if (r.status == 401) res.set_header("WWW-Authenticate", "Bearer realm=\"sorter\"");
      if (r.status >= 500) {
        rpc::Log(rpc::LogLevel::kWarn, "http_error",
                 {{"method", req.method}, {"path", req.path}, {"status", std::to_string(r.status)}});
      }
      for (const auto& [name, value] : r.headers) res.set_header(name, value);
      // A file's body is whole: the HTTP server cuts the requested range from it and
      // sets Content-Range; the status says so.
      if (r.ranges && r.status == 200 && !req.ranges.empty()) res.status = 206;
      if (!r.etag.empty()) {
        res.set_header("ETag", r.etag);
        if (req.get_header_value("If-None-Match") == r.etag) {
          res.status = 304;
          return;
        }
      }
      res.set_content(std::move(r.body), r.content_type.c_str());
      return;
    }
    const DashboardAsset* asset = FindDashboardAsset(req.path);
    if (asset == nullptr || (req.method != "GET" && req.method != "HEAD")) {
      NotFound(req, res);
      return;
    }
    res.set_header("Content-Security-Policy", "default-src 'self'; style-src 'self' 'unsafe-inline'");
    res.set_content(std::string(asset->body), std::string(asset->content_type).c_str());
  };
  // A handler that throws (std::bad_alloc rendering a huge page) is a 500 and a log line,
  // not a dropped connection without a word.
  server_->set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    rpc::Log(rpc::LogLevel::kError, "http_handler_exception",
             {{"method", req.method}, {"path", req.path}, {"error", what}});
    res.status = 500;
    res.set_content(ErrorJson(grpc::Status(grpc::StatusCode::INTERNAL, "internal error")), "application/json");
  });
  server_->Get(".*", handle);
  server_->Post(".*", handle);
  server_->Put(".*", handle);
  server_->Patch(".*", handle);
  server_->Delete(".*", handle);
  if (!cors.empty() && serve_api) {
    // The browser's preflight for a request with an Authorization header.
    server_->Options(".*", [cors](const httplib::Request&, httplib::Response& res) {
      res.set_header("Access-Control-Allow-Origin", cors);
      res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type");
      res.set_header("Access-Control-Allow-Methods", "GET, HEAD, POST");
      res.set_header("Access-Control-Allow-Methods", "GET, HEAD");
      res.status = 204;
    });
  }
  const int port = options_.port == 0 ? server_->bind_to_any_port(options_.host)
                                      : (server_->bind_to_port(options_.host, options_.port) ? options_.port : -1);
  if (port < 0) {
    return Status::IoError("http: cannot listen on " + options_.host + ":" + std::to_string(options_.port));
  }
  *bound_port = port;
  rpc::Log(rpc::LogLevel::kInfo, "http_listening",
           {{"address", options_.host + ":" + std::to_string(port)},
            {"serves", serve_api ? (metrics ? "api,dashboard,metrics" : "api,dashboard") : "metrics"}});
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // stop() is a no-op until the accept loop runs: wait for it, so Stop() right after
  // Start() cannot leave the thread listening forever.
  while (!server_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return Status::Ok();
}

void HttpServer::Stop() {
  if (!thread_.joinable()) return;
  server_->stop();
  thread_.join();
}

}  // namespace sorter::server
