// The HTTP listener (server/http_server.h) over a real socket on 127.0.0.1:0 with
// cpp-httplib's client: the API under /api/, the embedded dashboard everywhere else,
// no filesystem behind any path, and CORS headers only when configured.
#include <gtest/gtest.h>
#include <httplib.h>

#include <fstream>
#include <optional>

#include "server/auth_config.h"
#include "server/clock.h"
#include "server/http_dashboard.h"
#include "server/http_server.h"
#include "tests/server/test_server.h"

namespace sorter::server::test {
namespace {

class HttpServerTest : public ::testing::Test {
 protected:
  void StartWith(HttpServerOptions options) {
    http_ = std::make_unique<HttpServer>(&api_, options);
    ASSERT_OK(http_->Start(&port_));
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  }

  TestServer server_;
  HttpApi api_{&server_.sorter()};
  std::unique_ptr<HttpServer> http_;
  std::unique_ptr<httplib::Client> client_;
  int port_ = 0;
};

TEST_F(HttpServerTest, ServesTheApiAndTheDashboard) {
  ASSERT_NO_FATAL_FAILURE(StartWith({}));
  const v1::Job job = server_.Create(MinimalSpec());
  auto r = client_->Get("/api/v1/jobs/" + job.id());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(r->get_header_value("Cache-Control"), "no-store");
  EXPECT_NE(r->body.find(job.id()), std::string::npos);
  // Query strings are decoded by the listener and checked by the API.
  r = client_->Get("/api/v1/jobs?page_size=1&filter=state%3DQUEUED");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  r = client_->Get("/api/v1/jobs/nope");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);

  r = client_->Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(r->body, std::string(FindDashboardAsset("/index.html")->body));
  EXPECT_NE(r->get_header_value("Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  for (const char* asset : {"/app.js", "/charts.js", "/style.css"}) {
    r = client_->Get(asset);
    ASSERT_TRUE(r) << asset;
    EXPECT_EQ(r->status, 200) << asset;
    EXPECT_FALSE(r->body.empty()) << asset;
  }
  r = client_->Put("/api/v1/jobs", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "GET, HEAD, POST");
  r = client_->Post("/api/v1/jobs/j1/results", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "GET, HEAD");
}

TEST_F(HttpServerTest, NoPathReachesTheFilesystem) {
  ASSERT_NO_FATAL_FAILURE(StartWith({}));
  for (const char* path : {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/etc/passwd", "/CMakeLists.txt",
                           "/dashboard/app.js"}) {
    auto r = client_->Get(path);
    ASSERT_TRUE(r) << path;
    // 404 from the asset table, or 400 where httplib refuses the path itself.
    EXPECT_TRUE(r->status == 404 || r->status == 400) << path << ": " << r->status;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
  }
}

TEST_F(HttpServerTest, CorsIsOffByDefaultAndOnForTheConfiguredOrigin) {
  ASSERT_NO_FATAL_FAILURE(StartWith({}));
  auto r = client_->Get("/api/v1/jobs", {{"Origin", "http://elsewhere.example"}});
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->has_header("Access-Control-Allow-Origin"));
  http_->Stop();

  HttpServerOptions options;
  options.cors_origin = "http://dash.example";
  ASSERT_NO_FATAL_FAILURE(StartWith(options));
  r = client_->Get("/api/v1/jobs", {{"Origin", "http://dash.example"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), "http://dash.example");
  r = client_->Options("/api/v1/jobs");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Headers"), "Authorization, Content-Type");
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Methods"), "GET, HEAD, POST");
}

// A job's file over HTTP: the bytes whole with their ETag, a Range request resumed (206 with
// Content-Range), If-None-Match answered 304, and a name that is no file of the job 404.
TEST_F(HttpServerTest, AJobsFileWithItsEtagAndARangeThatResumes) {
  ASSERT_NO_FATAL_FAILURE(StartWith({}));
  const v1::Job job = server_.Create(MinimalSpec());
  std::optional<storage::JobRecord> leased;
  ASSERT_OK(server_.store()->LeaseNext("w1", 60'000'000, NowMicros(), &leased));
  ASSERT_TRUE(leased.has_value());
  std::string bytes(3 * (1 << 20) + 123, '\0');  // several chunks of GetResultFile
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 7919) % 251);
  const std::string name = job.id() + "-a1.h5";
  std::ofstream(server_.results_dir() + "/" + name, std::ios::binary) << bytes;
  ASSERT_OK(server_.store()->Complete(job.id(), leased->lease_token, name, NowMicros()));

  const std::string route = "/api/v1/jobs/" + job.id() + "/files/" + name;
  auto r = client_->Get(route);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, bytes);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/x-hdf5");
  const std::string etag = r->get_header_value("ETag");
  EXPECT_EQ(etag, "\"" + Sha256Hex(bytes) + "\"");
  EXPECT_EQ(r->get_header_value("Accept-Ranges"), "bytes");

  r = client_->Get(route, {{"Range", "bytes=1000000-"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 206);
  EXPECT_EQ(r->body, bytes.substr(1000000));
  EXPECT_EQ(r->get_header_value("Content-Range"),
            "bytes 1000000-" + std::to_string(bytes.size() - 1) + "/" + std::to_string(bytes.size()));

  r = client_->Get(route, {{"If-None-Match", etag}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 304);
  EXPECT_EQ(r->body, "");

  r = client_->Get("/api/v1/jobs/" + job.id() + "/files/elsewhere.h5");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
}

TEST(HttpServerStop, StopRightAfterStartReturns) {
  TestServer server;
  HttpApi api(&server.sorter());
  HttpServer http(&api, {});
  int port = 0;
  ASSERT_OK(http.Start(&port));
  EXPECT_GT(port, 0);
  http.Stop();
  http.Stop();  // idempotent
}

}  // namespace
}  // namespace sorter::server::test
