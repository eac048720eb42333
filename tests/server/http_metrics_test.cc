// GET /metrics (server/metrics.h, server/http_server.h): the Prometheus text exposition of
// the counters and the store's counts, and its listener rules: no token, read-only, and a
// metrics-only listener (sorterd --metrics-port) that serves nothing else. The format is
// checked line by line here; tests/deploy/metrics_e2e_test.py checks a real sorterd's
// scrape (and with promtool, when installed).
#include <gtest/gtest.h>
#include <httplib.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "server/http_server.h"
#include "server/metrics.h"
#include "tests/server/test_server.h"

namespace sorter::server::test {
namespace {

// Sample lines by "name{labels}" (labels as rendered), and the HELP/TYPE of each family.
struct Parsed {
  std::map<std::string, std::string> samples;
  std::map<std::string, std::string> types;
  std::set<std::string> helps;
};

Parsed Parse(const std::string& text) {
  Parsed out;
  std::istringstream in(text);
  std::string line;
  static const std::regex kSample(R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{[^}]*\})? (\S+)$)");
  static const std::regex kType(R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (counter|gauge|histogram|summary|untyped)$)");
  static const std::regex kHelp(R"(^# HELP ([a-zA-Z_:][a-zA-Z0-9_:]*) .+$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, kType)) {
      EXPECT_EQ(out.types.count(m[1]), 0u) << "TYPE twice: " << line;
      EXPECT_EQ(out.helps.count(m[1]), 1u) << "TYPE without HELP before it: " << line;
      out.types[m[1]] = m[2];
    } else if (std::regex_match(line, m, kHelp)) {
      out.helps.insert(m[1]);
    } else if (std::regex_match(line, m, kSample)) {
      std::string family = m[1];
      for (const char* suffix : {"_bucket", "_sum", "_count"}) {
        const std::string s = suffix;
        if (family.size() > s.size() && family.compare(family.size() - s.size(), s.size(), s) == 0 &&
            out.types.count(family.substr(0, family.size() - s.size())) != 0) {
          family.resize(family.size() - s.size());
        }
      }
      EXPECT_EQ(out.types.count(family), 1u) << "sample before its TYPE: " << line;
      out.samples[std::string(m[1]) + std::string(m[2])] = m[3];
    } else {
      ADD_FAILURE() << "not a line of the text format: \"" << line << "\"";
    }
  }
  EXPECT_TRUE(text.empty() || text.back() == '\n');
  return out;
}

MetricsScrape SomeScrape() {
  MetricsScrape scrape;
  scrape.version = "1.2.3";
  scrape.engine_version = "0.1.0";
  scrape.start_time_seconds = 1000.5;
  scrape.now_seconds = 1010.5;
  scrape.jobs_by_state = {{storage::JobState::kQueued, 3}, {storage::JobState::kSucceeded, 7}};
  return scrape;
}

TEST(Metrics, EveryFamilyIsPresentAtZeroWithHelpAndType) {
  const Parsed p = Parse(RenderPrometheusText(ServerMetrics::Snapshot{}, SomeScrape()));
  for (const char* family : {"sorter_build_info", "process_start_time_seconds", "sorter_uptime_seconds",
                             "sorter_job_store_up", "sorter_jobs", "sorter_job_duration_seconds",
                             "sorter_lease_expiries_total", "sorter_job_retries_total", "sorter_dead_letters_total",
                             "sorter_creates_total", "sorter_worker_sphere_steps_per_second"}) {
    EXPECT_EQ(p.types.count(family), 1u) << family;
  }
  EXPECT_EQ(p.types.at("sorter_job_duration_seconds"), "histogram");
  EXPECT_EQ(p.types.at("sorter_creates_total"), "counter");
  EXPECT_EQ(p.samples.at("sorter_build_info{version=\"1.2.3\",engine_version=\"0.1.0\"}"), "1");
  EXPECT_EQ(p.samples.at("process_start_time_seconds"), "1000.5");
  EXPECT_EQ(p.samples.at("sorter_uptime_seconds"), "10");
  EXPECT_EQ(p.samples.at("sorter_job_store_up"), "1");
  // The store leaves out states without jobs; the exposition does not.
  EXPECT_EQ(p.samples.at("sorter_jobs{state=\"queued\"}"), "3");
  EXPECT_EQ(p.samples.at("sorter_jobs{state=\"running\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_jobs{state=\"succeeded\"}"), "7");
  EXPECT_EQ(p.samples.at("sorter_jobs{state=\"failed\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_jobs{state=\"cancelled\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_jobs{state=\"dead_letter\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_lease_expiries_total"), "0");
  EXPECT_EQ(p.samples.at("sorter_job_retries_total{reason=\"lost_worker\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_job_retries_total{reason=\"failed_run\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_dead_letters_total"), "0");
  EXPECT_EQ(p.samples.at("sorter_creates_total{result=\"new\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_creates_total{result=\"repeated\"}"), "0");
  EXPECT_EQ(p.samples.at("sorter_creates_total{result=\"cache_hit\"}"), "0");
}

TEST(Metrics, AFailedStoreCountDropsTheJobGaugesAndSaysSo) {
  MetricsScrape scrape = SomeScrape();
  scrape.store_ok = false;
  const Parsed p = Parse(RenderPrometheusText(ServerMetrics::Snapshot{}, scrape));
  EXPECT_EQ(p.samples.at("sorter_job_store_up"), "0");
  EXPECT_EQ(p.samples.count("sorter_jobs{state=\"queued\"}"), 0u);
  EXPECT_EQ(p.types.count("sorter_jobs"), 1u);
}

TEST(Metrics, CountersAndTheCreateResultsArePartitioned) {
  ServerMetrics m;
  m.CountCreate(true, false);
  m.CountCreate(true, false);
  m.CountCreate(false, false);
  m.CountCreate(false, true);  // a cache hit answered without queueing
  m.CountCreate(true, true);   // a cache hit recorded as a new job
  m.CountLeaseExpiries(2);
  m.CountLeaseExpiries(1);
  m.CountRetry("lost_worker");
  m.CountRetry("lost_worker");
  m.CountRetry("failed_run");
  m.CountDeadLetter();
  const ServerMetrics::Snapshot s = m.Read();
  EXPECT_EQ(s.creates_new, 3);
  EXPECT_EQ(s.creates_repeated, 2);
  EXPECT_EQ(s.cache_hits, 2);
  const Parsed p = Parse(RenderPrometheusText(s, SomeScrape()));
  EXPECT_EQ(p.samples.at("sorter_creates_total{result=\"new\"}"), "2");
  EXPECT_EQ(p.samples.at("sorter_creates_total{result=\"repeated\"}"), "1");
  EXPECT_EQ(p.samples.at("sorter_creates_total{result=\"cache_hit\"}"), "2");
  EXPECT_EQ(p.samples.at("sorter_lease_expiries_total"), "3");
  EXPECT_EQ(p.samples.at("sorter_job_retries_total{reason=\"lost_worker\"}"), "2");
  EXPECT_EQ(p.samples.at("sorter_job_retries_total{reason=\"failed_run\"}"), "1");
  EXPECT_EQ(p.samples.at("sorter_dead_letters_total"), "1");
}

TEST(Metrics, DurationHistogramIsCumulativeWithSumAndCountPerKindAndState) {
  ServerMetrics m;
  m.ObserveJobDuration("sorting", "SUCCEEDED", 0.5);
  m.ObserveJobDuration("sorting", "SUCCEEDED", 10);
  m.ObserveJobDuration("sorting", "SUCCEEDED", 20000);  // past the largest bound
  m.ObserveJobDuration("transport", "FAILED", 61);
  const Parsed p = Parse(RenderPrometheusText(m.Read(), SomeScrape()));
  const std::string sorting = "sorter_job_duration_seconds_bucket{kind=\"sorting\",state=\"succeeded\",le=\"";
  EXPECT_EQ(p.samples.at(sorting + "1\"}"), "1");
  EXPECT_EQ(p.samples.at(sorting + "5\"}"), "1");
  EXPECT_EQ(p.samples.at(sorting + "15\"}"), "2");
  EXPECT_EQ(p.samples.at(sorting + "14400\"}"), "2");
  EXPECT_EQ(p.samples.at(sorting + "+Inf\"}"), "3");
  EXPECT_EQ(p.samples.at("sorter_job_duration_seconds_sum{kind=\"sorting\",state=\"succeeded\"}"), "20010.5");
  EXPECT_EQ(p.samples.at("sorter_job_duration_seconds_count{kind=\"sorting\",state=\"succeeded\"}"), "3");
  const std::string transport = "sorter_job_duration_seconds_bucket{kind=\"transport\",state=\"failed\",le=\"";
  EXPECT_EQ(p.samples.at(transport + "60\"}"), "0");
  EXPECT_EQ(p.samples.at(transport + "300\"}"), "1");
  EXPECT_EQ(p.samples.at("sorter_job_duration_seconds_count{kind=\"transport\",state=\"failed\"}"), "1");
  // Buckets never decrease and end at the count.
  const std::vector<double>& bounds = ServerMetrics::DurationBucketsSeconds();
  long long previous = 0;
  for (size_t i = 0; i < bounds.size(); ++i) {
    std::ostringstream le;
    le << bounds[i];
    const long long n = std::stoll(p.samples.at(sorting + le.str() + "\"}"));
    EXPECT_GE(n, previous) << le.str();
    previous = n;
  }
}

TEST(Metrics, WorkerRatesAreEscapedBoundedAndForgottenAfterTheTtl) {
  ServerMetrics m;
  m.ObserveSphereStepsPerSecond("pod-a", 1.5e6);
  m.ObserveSphereStepsPerSecond("we\"ird\\na\nme", 2);
  m.ObserveSphereStepsPerSecond("pod-b", std::nan(""));  // not a rate: ignored
  m.ObserveSphereStepsPerSecond("pod-c", -1);             // neither
  m.ObserveSphereStepsPerSecond(std::string(500, 'x'), 3);
  Parsed p = Parse(RenderPrometheusText(m.Read(), SomeScrape()));
  EXPECT_EQ(p.samples.at("sorter_worker_sphere_steps_per_second{worker=\"pod-a\"}"), "1500000");
  EXPECT_EQ(p.samples.at("sorter_worker_sphere_steps_per_second{worker=\"we\\\"ird\\\\na\\nme\"}"), "2");
  EXPECT_EQ(p.samples.count("sorter_worker_sphere_steps_per_second{worker=\"pod-b\"}"), 0u);
  EXPECT_EQ(p.samples.count("sorter_worker_sphere_steps_per_second{worker=\"pod-c\"}"), 0u);
  EXPECT_EQ(p.samples.at("sorter_worker_sphere_steps_per_second{worker=\"" +
                         std::string(ServerMetrics::kMaxWorkerIdLength, 'x') + "\"}"),
            "3");
  m.SetWorkerTtl(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  m.ObserveSphereStepsPerSecond("pod-d", 4);
  p = Parse(RenderPrometheusText(m.Read(), SomeScrape()));
  EXPECT_EQ(p.samples.count("sorter_worker_sphere_steps_per_second{worker=\"pod-a\"}"), 0u);
  EXPECT_EQ(p.samples.at("sorter_worker_sphere_steps_per_second{worker=\"pod-d\"}"), "4");
}

TEST(Metrics, ScrapeCountsTheJobsOfTheStoreOverAllTenants) {
  TestServer server;
  server.Create(MinimalSpec());
  server.Create(MinimalSpec());
  const Parsed p = Parse(ScrapeMetrics(server.store(), "v", "e", 0));
  EXPECT_EQ(p.samples.at("sorter_jobs{state=\"queued\"}"), "2");
  EXPECT_EQ(p.samples.at("sorter_job_store_up"), "1");
}

class HttpMetricsTest : public ::testing::Test {
 protected:
  void StartWith(HttpServerOptions options, const HttpApi* api) {
    http_ = std::make_unique<HttpServer>(api, options);
    ASSERT_OK(http_->Start(&port_));
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  }

  TestServer server_;
  HttpApi api_{&server_.sorter()};
  std::unique_ptr<HttpServer> http_;
  std::unique_ptr<httplib::Client> client_;
  int port_ = 0;
};

TEST_F(HttpMetricsTest, MetricsAreServedWithoutATokenAsPrometheusText) {
  HttpServerOptions options;
  options.metrics = [] { return std::string("# HELP up x\n# TYPE up gauge\nup 1\n"); };
  options.cors_origin = "https://dash.example";
  ASSERT_NO_FATAL_FAILURE(StartWith(options, &api_));
  auto r = client_->Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  EXPECT_EQ(r->body, "# HELP up x\n# TYPE up gauge\nup 1\n");
  // Not for other origins' pages: no CORS headers on /metrics.
  EXPECT_FALSE(r->has_header("Access-Control-Allow-Origin"));
  r = client_->Post("/metrics", "", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  // The API and the dashboard are still there.
  r = client_->Get("/api/v1/capabilities");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(HttpMetricsTest, WithoutMetricsThePathIsNotFound) {
  ASSERT_NO_FATAL_FAILURE(StartWith({}, &api_));
  auto r = client_->Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
}

TEST_F(HttpMetricsTest, AMetricsOnlyListenerServesNothingElse) {
  HttpServerOptions options;
  options.metrics = [] { return std::string("up 1\n"); };
  options.serve_api = false;
  ASSERT_NO_FATAL_FAILURE(StartWith(options, nullptr));
  auto r = client_->Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  for (const char* path : {"/api/v1/capabilities", "/api/v1/jobs", "/", "/index.html", "/app.js"}) {
    r = client_->Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
  }
}

TEST_F(HttpMetricsTest, HealthzIsTheProbeOnEitherListener) {
  std::string problem;
  HttpServerOptions options;
  options.health = [&problem] { return problem; };
  options.serve_api = false;
  ASSERT_NO_FATAL_FAILURE(StartWith(options, nullptr));
  auto r = client_->Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, "ok\n");
  problem = "job store: disk I/O error";
  r = client_->Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_EQ(r->body, "job store: disk I/O error\n");
}

}  // namespace
}  // namespace sorter::server::test
