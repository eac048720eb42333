// The HTTP listener of sorterd: the JSON API (http_api.h) under /api/ and the dashboard
// (http_dashboard.h) everywhere else, on cpp-httplib (Debian's libcpp-httplib-dev) with
// its own thread pool, beside the gRPC server.
//
// Security (DESIGN.md §6): the dashboard's files are compiled into the binary, so no
// request path reaches the filesystem. CORS is off by default: no Access-Control-*
// header is sent, so a page of another origin cannot read the API through a visitor's
// browser; `cors_origin` names the one origin allowed when a dashboard is served
// elsewhere. Every response says nosniff; the dashboard's pages allow scripts of their
// own origin only (Content-Security-Policy), so nothing is fetched from elsewhere.
//
// GET /metrics (when `metrics` is set) is the Prometheus text exposition of the server
// (server/metrics.h). It is served without a token, like a scraper expects, because it
// holds aggregate numbers only: no job id, tenant, label or token (docs/observability.md).
// sorterd --metrics-port serves it on a listener of its own (serve_api = false: that
// listener answers /metrics only) and then leaves it off the API's port. GET /healthz (when
// `health` is set) is the probe of container orchestrators, on either listener and also
// without a token: 200 "ok", or 503 with the reason.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "server/http_api.h"
#include "storage/status.h"

namespace httplib {
class Server;
}

namespace sorter::server {

struct HttpServerOptions {
  std::string host = "127.0.0.1";  // address to listen on
  int port = 0;                    // 0 picks a free port
  std::string cors_origin;         // "" = CORS off; else the value of Access-Control-Allow-Origin
  // The body of GET /metrics (Prometheus text format 0.0.4); unset = no /metrics route.
  std::function<std::string()> metrics;
  // GET /healthz: "" = healthy (200), else the reason it is not (503); unset = no route.
  std::function<std::string()> health;
  // false: only /metrics and /healthz are served (every other path is 404), and `api` may be null.
  bool serve_api = true;
};

class HttpServer {
 public:
  // `api` must outlive the server (null only with serve_api = false).
  HttpServer(const HttpApi* api, HttpServerOptions options);
  ~HttpServer();  // Stop()
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and starts serving on a background thread; *bound_port is the port in use.
  // IoError when the address cannot be bound.
  Status Start(int* bound_port);
  // Stops accepting, finishes the requests in progress, joins the thread. Idempotent.
  void Stop();

 private:
  const HttpApi* const api_;
  const HttpServerOptions options_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
};

}  // namespace sorter::server
