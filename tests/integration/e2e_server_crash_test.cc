// Fault: sorterd killed with SIGKILL in the middle of a burst of creates
// (docs/load-and-faults.md). Several clients, each a thread with its own connection, send
// CreateJob calls with unique request_ids and record which the server acknowledged. The
// server is killed mid-burst, restarted on the same data folder, and then:
//  - every acknowledged job exists, with its request_id, and no request_id is there twice;
//  - re-sending each acknowledged request_id returns the same job id (and creates nothing);
//  - every job is in a possible state (QUEUED, never leased: the server has no workers),
//    and SQLite's integrity check passes on jobs.db.
// Three kill/restart rounds on the same folder.
#include <grpc/grpc.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <google/protobuf/util/json_util.h>

#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::testing {
namespace {

constexpr int kClients = 4;
constexpr int kRounds = 3;

v1::Scenario LoadScenario(const std::string& name) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/" + name);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &s).ok());
  return s;
}

std::unique_ptr<v1::SorterService::Stub> OwnConnection(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  return v1::SorterService::NewStub(grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
}

std::vector<v1::Job> ListAll(v1::SorterService::Stub* stub) {
  std::vector<v1::Job> all;
  v1::ListJobsRequest req;
  req.set_page_size(1000);
  while (true) {
    grpc::ClientContext ctx;
    v1::ListJobsResponse resp;
    const grpc::Status s = stub->ListJobs(&ctx, req, &resp);
    EXPECT_TRUE(s.ok()) << s.error_message();
    if (!s.ok()) break;
    all.insert(all.end(), resp.jobs().begin(), resp.jobs().end());
    if (resp.next_page_token().empty()) break;
    req.set_page_token(resp.next_page_token());
  }
  return all;
}

TEST(ServerCrash, AcknowledgedCreatesSurviveKill9WithoutDuplicates) {
  const std::string data = MakeTempDir("sorter-crash");
  ASSERT_FALSE(data.empty());
  const v1::Scenario scenario = LoadScenario("small_adjustment.json");

  std::map<std::string, std::string> acknowledged;  // request_id -> job id, over all rounds
  std::set<std::string> sent;                        // every request_id sent (acknowledged or not)
  for (int round = 0; round < kRounds; ++round) {
    ServerProcess server;
    std::string error;
    ASSERT_TRUE(server.Start(data, 0, &error)) << error;

    std::mutex mu;
    std::atomic<bool> stop{false};
    std::atomic<int> acks_this_round{0};
    std::vector<std::thread> clients;
    for (int c = 0; c < kClients; ++c) {
      clients.emplace_back([&, c] {
        auto stub = OwnConnection(server.address());
        v1::CreateJobRequest req;
        *req.mutable_spec()->mutable_scenario() = scenario;
        for (int n = 0; !stop.load(); ++n) {
          const std::string rid = "crash-r" + std::to_string(round) + "-c" + std::to_string(c) + "-" + std::to_string(n);
          req.set_request_id(rid);
          {
            std::lock_guard lock(mu);
            sent.insert(rid);
          }
          grpc::ClientContext ctx;
          ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
          v1::Job job;
          const grpc::Status s = stub->CreateJob(&ctx, req, &job);
          if (!s.ok()) break;  // the server is gone
          std::lock_guard lock(mu);
          acknowledged[rid] = job.id();
          acks_this_round.fetch_add(1);
        }
      });
    }
    // Kill once the burst is well under way: enough acknowledged, and calls in flight.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (acks_this_round.load() < 200 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    server.Kill();
    stop.store(true);
    for (std::thread& t : clients) t.join();
    ASSERT_GE(acks_this_round.load(), 200) << "the burst did not get going in round " << round;
  }
  ASSERT_GT(sent.size(), acknowledged.size()) << "no call was in flight at a kill";

  // Restart on the same folder and check what survived.
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 0, &error)) << error;
  auto stub = OwnConnection(server.address());
  const std::vector<v1::Job> all = ListAll(stub.get());
  std::map<std::string, std::string> by_request;  // request_id -> job id
  std::set<std::string> ids;
  for (const v1::Job& job : all) {
    EXPECT_TRUE(ids.insert(job.id()).second) << "job " << job.id() << " listed twice";
    EXPECT_FALSE(job.request_id().empty()) << job.id();
    EXPECT_TRUE(by_request.emplace(job.request_id(), job.id()).second)
        << "request_id " << job.request_id() << " has two jobs: " << by_request[job.request_id()] << " and "
        << job.id();
    EXPECT_TRUE(sent.count(job.request_id())) << "job " << job.id() << " has a request_id nobody sent";
    // No workers ever ran: every job must still be exactly as created.
    EXPECT_EQ(job.state(), v1::JOB_STATE_QUEUED) << job.id();
    EXPECT_EQ(job.attempts(), 0) << job.id();
    EXPECT_FALSE(job.has_start_time()) << job.id();
    EXPECT_FALSE(job.has_end_time()) << job.id();
    EXPECT_TRUE(job.has_create_time()) << job.id();
    EXPECT_EQ(job.run_kind(), "adjustment") << job.id();
  }
  int missing = 0;
  for (const auto& [rid, id] : acknowledged) {
    const auto it = by_request.find(rid);
    if (it == by_request.end()) {
      ++missing;
      ADD_FAILURE() << "acknowledged job " << id << " (request_id " << rid << ") is gone after the crash";
    } else {
      EXPECT_EQ(it->second, id) << rid;
    }
  }
  EXPECT_EQ(missing, 0);
  std::cout << "crash test: " << sent.size() << " creates sent, " << acknowledged.size() << " acknowledged, "
            << all.size() << " jobs after " << kRounds << " kills" << std::endl;

  // Re-sending an acknowledged request_id answers with the same job and queues nothing.
  v1::CreateJobRequest req;
  *req.mutable_spec()->mutable_scenario() = scenario;
  for (const auto& [rid, id] : acknowledged) {
    req.set_request_id(rid);
    grpc::ClientContext ctx;
    v1::Job job;
    const grpc::Status s = stub->CreateJob(&ctx, req, &job);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(job.id(), id) << "request_id " << rid << " answered with another job";
  }
  EXPECT_EQ(ListAll(stub.get()).size(), all.size()) << "re-sent request_ids created jobs";
  EXPECT_EQ(server.Stop(), 0);

  // The database itself is intact.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((data + "/jobs.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "ok");
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

}  // namespace
}  // namespace sorter::testing
