// Sweep jobs through a real server (tests/server/test_server.h): validation and the grid
// limit, parent and children in the store, listing by parent, cancel cascading, the
// aggregation when the last child ends, and its resumption after a restart. Children are
// driven through the worker protocol (or the store, to stand for a crash) with result
// files written here, so no engine runs.
#include "scenario/run_kinds.h"
#include "server/sweep_jobs.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "server/job_events.h"
#include "scenario/scenario_validation.h"
#include "scenario/sweep_validation.h"
#include "storage/result_tables.h"
#include "tests/server/test_server.h"

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

using test::TestServer;

v1::Scenario LoadScenario(const std::string& name) {
  std::ifstream in(std::string(SORTER_SOURCE_DIR) + "/scenarios/" + name);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  const auto status = google::protobuf::util::JsonStringToMessage(text.str(), &s);
  EXPECT_TRUE(status.ok()) << name << ": " << status.message();
  return s;
}

// scenarios/small_sweep.json: 2 belt velocities × 2 valve modes.
v1::JobSpec SmallSweep() {
  v1::JobSpec spec;
  *spec.mutable_scenario() = LoadScenario("small_sweep.json");
  spec.set_label("small sweep");
  return spec;
}

grpc::Status CreateRaw(TestServer& server, const v1::JobSpec& spec, v1::Job* job) {
  grpc::ClientContext ctx;
  v1::CreateJobRequest req;
  *req.mutable_spec() = spec;
  return server.sorter().CreateJob(&ctx, req, job);
}

grpc::Status ListChildren(TestServer& server, const std::string& parent, int page_size, const std::string& token,
                          v1::ListJobsResponse* resp) {
  grpc::ClientContext ctx;
  v1::ListJobsRequest req;
  req.set_page_size(page_size);
  req.set_page_token(token);
  req.set_parent(parent);
  return server.sorter().ListJobs(&ctx, req, resp);
}

std::vector<v1::Job> AllChildren(TestServer& server, const std::string& parent) {
  v1::ListJobsResponse resp;
  const grpc::Status s = ListChildren(server, parent, 1000, "", &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return {resp.jobs().begin(), resp.jobs().end()};
}

v1::Job GetJob(TestServer& server, const std::string& id) {
  v1::Job job;
  const grpc::Status s = server.Get(id, &job);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return job;
}

struct Leased {
  std::string id;
  std::string token;
  int point_index = -1;
};

Leased LeaseOne(TestServer& server) {
  v1::LeaseJobResponse lease;
  const grpc::Status s = server.Lease("w1", &lease);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_TRUE(lease.leased());
  return {lease.job().id(), lease.lease_token(), lease.job().point_index()};
}

// A sorting result as a worker would write it (storage/result_tables.h), for one child.
v1::Results SortingResults(double tnr, double tpr) {
  v1::Results r;
  v1::Provenance* p = r.mutable_provenance();
  p->set_engine_version("0.1.0");
  p->set_git_commit("abcdef123456");
  p->set_seed(7);
  p->set_threads(1);
  p->set_created_utc("2026-12-14T08:00:00Z");
  p->set_host("test-host");
  v1::SortingResult* so = r.mutable_sorting();
  v1::SortingSummaryRow* s = so->add_summary();
  s->set_model("tracking");
  s->set_valve_mode("lagged");
  s->set_activations(42);
  s->set_narrowed_share(0.125);
  s->set_measured_particle_velocity(1.02);
  s->set_wall_time_seconds(3.5);
  v1::SortingRateRow* reject = so->add_rates();
  reject->set_particle_class("reject");
  reject->set_rate(tnr);
  reject->set_rate_lo(tnr - 0.1);
  reject->set_rate_hi(tnr + 0.05);
  reject->set_lost_share(0.02);
  v1::SortingRateRow* accept = so->add_rates();
  accept->set_particle_class("accept");
  accept->set_rate(tpr);
  accept->set_rate_lo(tpr - 0.1);
  accept->set_rate_hi(tpr + 0.05);
  accept->set_lost_share(0.03);
  return r;
}

// Uploads a real result file for a leased child (CompleteJob, the worker's way).
grpc::Status Complete(TestServer& server, const Leased& l, const v1::Results& results) {
  const std::string path = server.dir().File("upload-" + l.id + ".h5");
  if (Status s = storage::WriteResultFile(path, l.id, "sorting", "{}", results); !s.ok()) {
    return grpc::Status(grpc::StatusCode::INTERNAL, s.ToString());
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  grpc::ClientContext ctx;
  v1::CompleteJobResponse resp;
  auto writer = server.worker().CompleteJob(&ctx, &resp);
  v1::CompleteJobChunk header;
  header.mutable_header()->set_worker_id("w1");
  header.mutable_header()->set_job_id(l.id);
  header.mutable_header()->set_lease_token(l.token);
  header.mutable_header()->set_file_size(bytes.size());
  writer->Write(header);
  v1::CompleteJobChunk data;
  data.set_data(bytes);
  writer->Write(data);
  writer->WritesDone();
  return writer->Finish();
}

grpc::Status Fail(TestServer& server, const Leased& l, bool cancelled, const std::string& message) {
  grpc::ClientContext ctx;
  v1::FailJobRequest req;
  req.set_worker_id("w1");
  req.set_job_id(l.id);
  req.set_lease_token(l.token);
  req.set_cancelled(cancelled);
  req.mutable_error()->set_code(cancelled ? 1 : 3);
  req.mutable_error()->set_message(message);
  v1::FailJobResponse resp;
  return server.worker().FailJob(&ctx, req, &resp);
}

grpc::Status Results(TestServer& server, const std::string& id, v1::Results* out) {
  grpc::ClientContext ctx;
  v1::GetResultsRequest req;
  req.set_id(id);
  return server.sorter().GetResults(&ctx, req, out);
}

// ---- the scenario files -----------------------------------------------------------------

TEST(SweepScenarioFiles, AreValidSweepsOfTheDocumentedSize) {
  const struct {
    const char* file;
    size_t points;
  } files[] = {{"small_sweep.json", 4},
               {"seed_sweep_section6.json", 264},
               {"seed_sweep_section6_1_open_nozzles.json", 44},
               {"seed_sweep_section6_1_pulsed.json", 132}};
  for (const auto& f : files) {
    v1::JobSpec spec;
    *spec.mutable_scenario() = LoadScenario(f.file);
    ASSERT_TRUE(spec.scenario().has_sweep()) << f.file;
    const Status valid = ValidateJobSpec(spec);
    EXPECT_TRUE(valid.ok()) << f.file << ": " << valid.ToString();
    std::vector<SweepChild> children;
    const Status expanded = ExpandSweepJob(spec, kDefaultMaxSweepPoints, &children);
    EXPECT_TRUE(expanded.ok()) << f.file << ": " << expanded.ToString();
    EXPECT_EQ(children.size(), f.points) << f.file;
  }
}

// ---- validation --------------------------------------------------------------------------

TEST(SweepValidation, GridAboveTheLimitNamesSweepTheLimitAndTheSize) {
  v1::JobSpec spec = SmallSweep();
  v1::SweepRun* sweep = spec.mutable_scenario()->mutable_sweep();
  sweep->clear_belt_velocities();
  for (int i = 0; i < 11; ++i) sweep->add_belt_velocities(0.9 + 0.2 * i);
  sweep->add_mass_flows(0.05);
  sweep->add_mass_flows(0.1);
  for (const char* label : {"a", "b"}) {
    v1::SweepMixture* m = sweep->add_mixtures();
    m->set_label(label);
    *m->mutable_feed() = sweep->base().feed();
  }
  for (v1::SortingModel m : {v1::SORTING_MODEL_LINE_SCAN, v1::SORTING_MODEL_TRACKING,
                             v1::SORTING_MODEL_IDEAL_CONSTANT_VELOCITY}) {
    sweep->add_models(m);
  }
  sweep->add_valve_modes(v1::VALVE_MODE_LAGGED);
  sweep->add_valve_modes(v1::VALVE_MODE_INSTANTANEOUS);  // 4 valve modes now: repeats are replicates
  ASSERT_TRUE(ValidateJobSpec(spec).ok()) << ValidateJobSpec(spec).ToString();
  std::vector<SweepChild> children;
  const Status s = ExpandSweepJob(spec, 500, &children);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(),
            "spec.scenario.sweep: the grid has 528 points (belt_velocities 11 × mass_flows 2 × mixtures 2 × models 3 "
            "× valve_modes 4), more than this server's limit of 500 points (--max-sweep-points)");
  EXPECT_TRUE(children.empty());
  EXPECT_TRUE(ExpandSweepJob(spec, 528, &children).ok());
  EXPECT_EQ(children.size(), 528u);
}

TEST(SweepValidation, CreateJobRefusesAGridAboveTheServersLimitAndQueuesNothing) {
  test::TestServerOptions options;
  options.max_sweep_points = 3;
  TestServer server(options);
  v1::Job job;
  const grpc::Status s = CreateRaw(server, SmallSweep(), &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("spec.scenario.sweep: the grid has 4 points"), std::string::npos)
      << s.error_message();
  EXPECT_NE(s.error_message().find("limit of 3 points"), std::string::npos) << s.error_message();
  v1::ListJobsResponse all;
  ASSERT_GRPC_OK(server.List(1000, "", "", &all));
  EXPECT_EQ(all.jobs_size(), 0);
}

TEST(SweepValidation, TheSweepsOwnFieldsAreChecked) {
  struct Case {
    const char* name;
    void (*mutate)(v1::SweepRun*);
    const char* expected;
  };
  const Case cases[] = {
      {"axis too long",
       [](v1::SweepRun* w) {
         for (int i = 0; i < 1001; ++i) w->add_mass_flows(0.1);
       },
       "spec.scenario.sweep.mass_flows: at most 1000 values, got 1001"},
      {"belt velocity out of range", [](v1::SweepRun* w) { w->add_belt_velocities(11); },
       "spec.scenario.sweep.belt_velocities[2]: must be in (0, 10] m/s, got 11"},
      {"empty grid",
       [](v1::SweepRun* w) {
         w->clear_belt_velocities();
         w->clear_valve_modes();
       },
       "spec.scenario.sweep: the grid is empty"},
      {"unset model in the axis", [](v1::SweepRun* w) { w->add_models(v1::SORTING_MODEL_UNSPECIFIED); },
       "spec.scenario.sweep.models[0]: required"},
      {"bad mixture label",
       [](v1::SweepRun* w) {
         v1::SweepMixture* m = w->add_mixtures();
         m->set_label("20/80");
         *m->mutable_feed() = w->base().feed();
       },
       "spec.scenario.sweep.mixtures[0].label: must match [A-Za-z0-9_:.-]{1,64}"},
      {"repeated mixture label",
       [](v1::SweepRun* w) {
         for (int i = 0; i < 2; ++i) {
           v1::SweepMixture* m = w->add_mixtures();
           m->set_label("50:50");
           *m->mutable_feed() = w->base().feed();
         }
       },
       "spec.scenario.sweep.mixtures[1].label: must be unique in the sweep"},
      {"mixture without feed", [](v1::SweepRun* w) { w->add_mixtures()->set_label("none"); },
       "spec.scenario.sweep.mixtures[0].feed: at least 1 component is required"},
  };
  for (const Case& c : cases) {
    v1::JobSpec spec = SmallSweep();
    c.mutate(spec.mutable_scenario()->mutable_sweep());
    const Status s = ValidateJobSpec(spec);
    EXPECT_EQ(s.code(), Status::Code::kInvalidArgument) << c.name;
    EXPECT_NE(s.message().find(c.expected), std::string::npos) << c.name << ": " << s.message();
  }
}

TEST(SweepValidation, EveryPointIsValidatedAsASortingJob) {
  v1::JobSpec spec = SmallSweep();
  v1::SweepRun* sweep = spec.mutable_scenario()->mutable_sweep();
  v1::SweepMixture* good = sweep->add_mixtures();
  good->set_label("50:50");
  *good->mutable_feed() = sweep->base().feed();
  v1::SweepMixture* bad = sweep->add_mixtures();
  bad->set_label("granite");
  v1::TransportFeed* f = bad->add_feed();
  f->set_material("granite");  // not a material of the scenario
  f->set_mass_fraction(1.0);
  ASSERT_TRUE(ValidateJobSpec(spec).ok()) << "the sweep's own fields are fine";
  std::vector<SweepChild> children;
  const Status s = ExpandSweepJob(spec, 500, &children);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  // Points: v × mixture × valve = 2 × 2 × 2; the "granite" ones are 2, 3, 6, 7.
  EXPECT_EQ(s.message().rfind("spec.scenario.sweep: point 2 (v=1.1 m/s, 0.05 kg/s, granite, tracking, instantaneous) "
                              "is not a valid sorting run: spec.scenario.sorting_run.feed[0].material",
                              0),
            0u)
      << s.message();
  EXPECT_NE(s.message().find("(4 of 8 points fail; also points 3, 6, 7)"), std::string::npos) << s.message();
  EXPECT_TRUE(children.empty());
}

// ---- the job model -----------------------------------------------------------------------

TEST(SweepJobs, CreateQueuesTheParentAndEveryChildListedByParent) {
  TestServer server;
  const v1::Job parent = server.Create(SmallSweep(), "sweep-1");
  EXPECT_EQ(parent.run_kind(), "sweep");
  EXPECT_EQ(parent.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(parent.parent(), "");
  EXPECT_EQ(parent.point_index(), -1);
  EXPECT_EQ(parent.progress().detail(), "0/4 points done");
  EXPECT_EQ(parent.progress().step_count(), 4);
  EXPECT_EQ(server.Create(SmallSweep(), "sweep-1").id(), parent.id()) << "idempotent by request_id";

  const std::vector<v1::Job> children = AllChildren(server, parent.name());
  ASSERT_EQ(children.size(), 4u);
  const double velocities[] = {1.1, 1.1, 1.5, 1.5};
  const v1::ValveMode valves[] = {v1::VALVE_MODE_INSTANTANEOUS, v1::VALVE_MODE_LAGGED, v1::VALVE_MODE_INSTANTANEOUS,
                                  v1::VALVE_MODE_LAGGED};
  for (int i = 0; i < 4; ++i) {
    const v1::Job& c = children[static_cast<size_t>(i)];
    EXPECT_EQ(c.parent(), parent.name());
    EXPECT_EQ(c.point_index(), i);
    EXPECT_EQ(c.run_kind(), "sorting");
    EXPECT_EQ(c.state(), v1::JOB_STATE_QUEUED);
    EXPECT_EQ(c.spec().scenario().run_case(), v1::Scenario::kSortingRun);
    EXPECT_EQ(c.spec().scenario().sorting_run().belt_velocity(), velocities[i]);
    EXPECT_EQ(c.spec().scenario().sorting().valve_mode(), valves[i]);
    EXPECT_EQ(c.spec().scenario().seed(), SweepChildSeed(7, i));
    EXPECT_EQ(c.spec().label().rfind("point " + std::to_string(i) + ": v=", 0), 0u) << c.spec().label();
  }
  v1::ListJobsResponse all;
  ASSERT_GRPC_OK(server.List(1000, "", "", &all));
  EXPECT_EQ(all.jobs_size(), 5) << "children are listed by default";
  v1::ListJobsResponse sweeps;
  ASSERT_GRPC_OK(server.List(1000, "", "kind=sweep", &sweeps));
  ASSERT_EQ(sweeps.jobs_size(), 1);
  EXPECT_EQ(sweeps.jobs(0).id(), parent.id());
}

// The base is stored once: a point's row holds only its own fields (no scenario), and the
// API and the lease hand out the point's whole spec, the same as expanding the sweep.
TEST(SweepJobs, APointIsStoredWithoutTheBaseAndReadWhole) {
  TestServer server;
  const v1::JobSpec sweep = SmallSweep();
  const v1::Job parent = server.Create(sweep, "sweep-stored-once");
  std::vector<storage::JobRecord> rows;
  ASSERT_TRUE(server.store()->ListChildren(parent.id(), &rows).ok());
  ASSERT_EQ(rows.size(), 4u);
  storage::JobRecord parent_row;
  ASSERT_TRUE(server.store()->GetById(parent.id(), &parent_row).ok());
  std::vector<SweepChild> expanded;
  ASSERT_TRUE(ExpandSweepJob(sweep, kDefaultMaxSweepPoints, &expanded).ok());
  for (const storage::JobRecord& row : rows) {
    v1::JobSpec own;
    ASSERT_TRUE(own.ParseFromString(row.spec));
    EXPECT_FALSE(own.has_scenario()) << "point " << row.point_index << " stores the base again";
    EXPECT_LT(row.spec.size(), 200u);
    EXPECT_LT(row.spec.size() * 10, parent_row.spec.size());
  }
  const std::vector<v1::Job> children = AllChildren(server, parent.name());
  ASSERT_EQ(children.size(), expanded.size());
  for (size_t i = 0; i < children.size(); ++i) {
    EXPECT_EQ(children[i].spec().scenario().SerializeAsString(), expanded[i].spec.scenario().SerializeAsString())
        << "point " << i;
    EXPECT_EQ(children[i].spec().label(), expanded[i].spec.label());
  }
  // A worker leasing a point gets its whole spec too.
  v1::LeaseJobResponse lease;
  ASSERT_TRUE(server.Lease("w1", &lease).ok());
  ASSERT_TRUE(lease.leased());
  ASSERT_EQ(lease.job().spec().scenario().run_case(), v1::Scenario::kSortingRun);
  EXPECT_EQ(lease.job().spec().scenario().SerializeAsString(),
            expanded[static_cast<size_t>(lease.job().point_index())].spec.scenario().SerializeAsString());
}

TEST(SweepJobs, ListByParentPagesThroughTheChildrenOnce) {
  TestServer server;
  server.Create(test::MinimalSpec());
  const v1::Job a = server.Create(SmallSweep());
  const v1::Job b = server.Create(SmallSweep());
  std::vector<int> points;
  std::string token;
  int pages = 0;
  do {
    v1::ListJobsResponse page;
    ASSERT_GRPC_OK(ListChildren(server, a.id(), 3, token, &page));  // the bare id works too
    ++pages;
    for (const v1::Job& j : page.jobs()) {
      EXPECT_EQ(j.parent(), a.name());
      points.push_back(j.point_index());
    }
    token = page.next_page_token();
  } while (!token.empty());
  EXPECT_EQ(points, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(pages, 2);
  EXPECT_EQ(AllChildren(server, b.name()).size(), 4u);

  v1::ListJobsResponse none;
  const grpc::Status s = ListChildren(server, "jobs/j0000000000000000", 10, "", &none);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND) << s.error_message();
  EXPECT_NE(s.error_message().find("parent"), std::string::npos);
  v1::ListJobsResponse plain;
  ASSERT_GRPC_OK(ListChildren(server, a.id(), 10, "", &plain));
}

TEST(SweepJobs, WorkersLeaseTheChildrenNeverTheParent) {
  TestServer server;
  const v1::Job parent = server.Create(SmallSweep());
  std::vector<int> leased;
  for (int i = 0; i < 4; ++i) leased.push_back(LeaseOne(server).point_index);
  EXPECT_EQ(leased, (std::vector<int>{0, 1, 2, 3}));
  v1::LeaseJobResponse nothing;
  ASSERT_GRPC_OK(server.Lease("w2", &nothing));
  EXPECT_FALSE(nothing.leased());
  const v1::Job p = GetJob(server, parent.id());
  EXPECT_EQ(p.state(), v1::JOB_STATE_RUNNING);
  EXPECT_TRUE(p.has_start_time());
}

TEST(SweepJobs, CancelWithNothingRunningCancelsEverythingAtOnce) {
  TestServer server;
  const v1::Job parent = server.Create(SmallSweep());
  v1::Job cancelled;
  ASSERT_GRPC_OK(server.Cancel(parent.id(), &cancelled));
  EXPECT_EQ(cancelled.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(cancelled.progress().detail(), "4/4 points done");
  for (const v1::Job& c : AllChildren(server, parent.id())) EXPECT_EQ(c.state(), v1::JOB_STATE_CANCELLED);
  v1::Results results;
  ASSERT_GRPC_OK(Results(server, parent.id(), &results));
  ASSERT_EQ(results.sweep().rows_size(), 4);
  for (const v1::SweepRow& row : results.sweep().rows()) EXPECT_EQ(row.state(), "CANCELLED");
}

TEST(SweepJobs, CancelCascadesAndTheParentEndsWhenTheRunningChildStops) {
  TestServer server;
  const v1::Job parent = server.Create(SmallSweep());
  const Leased done = LeaseOne(server);
  ASSERT_GRPC_OK(Complete(server, done, SortingResults(0.9, 0.8)));
  const Leased running = LeaseOne(server);

  v1::Job after;
  ASSERT_GRPC_OK(server.Cancel(parent.name(), &after));
  EXPECT_EQ(after.state(), v1::JOB_STATE_RUNNING) << "point 1 is still running";
  EXPECT_TRUE(after.cancel_requested());
  std::vector<v1::Job> children = AllChildren(server, parent.id());
  EXPECT_EQ(children[0].state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(children[1].state(), v1::JOB_STATE_RUNNING);
  EXPECT_TRUE(children[1].cancel_requested());
  EXPECT_EQ(children[2].state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(children[3].state(), v1::JOB_STATE_CANCELLED);

  v1::HeartbeatResponse hb;
  {
    grpc::ClientContext ctx;
    v1::HeartbeatRequest req;
    req.set_worker_id("w1");
    req.set_job_id(running.id);
    req.set_lease_token(running.token);
    ASSERT_GRPC_OK(server.worker().Heartbeat(&ctx, req, &hb));
  }
  EXPECT_TRUE(hb.cancel_requested()) << "the running child gets the normal cancel path";
  ASSERT_GRPC_OK(Fail(server, running, /*cancelled=*/true, "stopped"));

  for (const v1::Job& c : AllChildren(server, parent.id())) {
    EXPECT_NE(c.state(), v1::JOB_STATE_QUEUED) << c.point_index();
    EXPECT_NE(c.state(), v1::JOB_STATE_RUNNING) << c.point_index();
  }
  const v1::Job p = GetJob(server, parent.id());
  EXPECT_EQ(p.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(p.result_file(), SweepJobs::TableFileName(parent.id()));
  v1::Results results;
  ASSERT_GRPC_OK(Results(server, parent.id(), &results));
  ASSERT_EQ(results.sweep().rows_size(), 4);
  EXPECT_EQ(results.sweep().rows(0).state(), "SUCCEEDED");
  EXPECT_EQ(results.sweep().rows(0).tnr(), 0.9);
  EXPECT_EQ(results.sweep().rows(1).state(), "CANCELLED");
}

TEST(SweepJobs, TheLastChildToEndAggregatesTheTable) {
  TestServer server;
  const v1::Job parent = server.Create(SmallSweep());
  std::vector<Leased> leased;
  for (int i = 0; i < 4; ++i) leased.push_back(LeaseOne(server));
  ASSERT_GRPC_OK(Complete(server, leased[0], SortingResults(0.95, 0.85)));
  ASSERT_GRPC_OK(Fail(server, leased[1], false, "unknown run kind"));
  ASSERT_GRPC_OK(Complete(server, leased[2], SortingResults(0.75, 0.65)));
  v1::Job midway = GetJob(server, parent.id());
  EXPECT_EQ(midway.state(), v1::JOB_STATE_RUNNING);
  EXPECT_EQ(midway.progress().detail(), "3/4 points done");
  EXPECT_DOUBLE_EQ(midway.progress().fraction(), 0.75);
  v1::Results none;
  EXPECT_EQ(Results(server, parent.id(), &none).error_code(), grpc::StatusCode::FAILED_PRECONDITION);

  ASSERT_GRPC_OK(Complete(server, leased[3], SortingResults(0.55, 0.45)));
  const v1::Job p = GetJob(server, parent.id());
  EXPECT_EQ(p.state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(p.error().message(),
            "1 of 4 points did not succeed (1 failed); first: point 1 (jobs/" + leased[1].id +
                ") failed: unknown run kind");
  EXPECT_EQ(p.error().code(), 3) << "INVALID_ARGUMENT, as the failed child reported";
  EXPECT_EQ(p.progress().detail(), "4/4 points done");

  v1::Results results;
  ASSERT_GRPC_OK(Results(server, parent.id(), &results));  // a failed sweep still has its table
  ASSERT_EQ(results.sweep().rows_size(), 4);
  const char* states[] = {"SUCCEEDED", "FAILED", "SUCCEEDED", "SUCCEEDED"};
  const double tnr[] = {0.95, NAN, 0.75, 0.55};
  for (int i = 0; i < 4; ++i) {
    const v1::SweepRow& row = results.sweep().rows(i);
    EXPECT_EQ(row.child_job(), "jobs/" + leased[static_cast<size_t>(i)].id);
    EXPECT_EQ(row.state(), states[i]);
    EXPECT_EQ(row.belt_velocity(), i < 2 ? 1.1 : 1.5);
    EXPECT_EQ(row.valve_mode(), i % 2 == 0 ? "instantaneous" : "lagged") << "the point's, as the child was asked";
    if (i == 1) {
      EXPECT_TRUE(std::isnan(row.tnr()));
      EXPECT_EQ(row.activations(), -1);
    } else {
      EXPECT_EQ(row.tnr(), tnr[i]);
      EXPECT_EQ(row.activations(), 42);
      EXPECT_EQ(row.narrowed_share(), 0.125);
      EXPECT_EQ(row.measured_particle_velocity(), 1.02);
    }
  }
  EXPECT_EQ(results.provenance().git_commit(), "abcdef123456");
  EXPECT_EQ(results.provenance().seed(), 7u);
}

TEST(SweepJobs, AllChildrenSucceededMeansTheSweepSucceeded) {
  TestServer server;
  const v1::Job parent = server.Create(SmallSweep());
  for (int i = 0; i < 4; ++i) ASSERT_GRPC_OK(Complete(server, LeaseOne(server), SortingResults(0.9, 0.1 * i)));
  const v1::Job p = GetJob(server, parent.id());
  EXPECT_EQ(p.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_FALSE(p.has_error());
  v1::Results results;
  ASSERT_GRPC_OK(Results(server, parent.id(), &results));
  ASSERT_EQ(results.sweep().rows_size(), 4);
  EXPECT_DOUBLE_EQ(results.sweep().rows(3).tpr(), 0.3);
}

TEST(SweepJobs, AnExpiredLastChildFinishesTheSweep) {
  test::TestServerOptions options;
  options.lease = std::chrono::milliseconds(200);
  options.run_reaper = true;
  options.retry.max_lost_worker_attempts = 3;
  TestServer server(options);
  v1::JobSpec spec = SmallSweep();
  spec.mutable_scenario()->mutable_sweep()->clear_valve_modes();  // 2 points
  const v1::Job parent = server.Create(spec);
  ASSERT_GRPC_OK(Complete(server, LeaseOne(server), SortingResults(0.9, 0.9)));
  LeaseOne(server);  // and never heard of again; attempts run out after 3 leases
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  v1::Job p;
  while (std::chrono::steady_clock::now() < deadline) {
    v1::LeaseJobResponse again;
    ASSERT_GRPC_OK(server.Lease("w1", &again));  // re-lease the expired child until it fails for good
    p = GetJob(server, parent.id());
    if (p.state() == v1::JOB_STATE_FAILED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(p.state(), v1::JOB_STATE_FAILED);
  EXPECT_NE(p.error().message().find("lease expired"), std::string::npos) << p.error().message();
  EXPECT_NE(p.error().message().find("is dead-lettered"), std::string::npos) << p.error().message();
}

// ---- the job lifecycle (docs/job-lifecycle.md) ---------------------------------------------

grpc::Status CreateWith(TestServer& server, const v1::JobSpec& spec, bool skip_cache, v1::Job* job) {
  grpc::ClientContext ctx;
  v1::CreateJobRequest req;
  *req.mutable_spec() = spec;
  req.set_skip_cache(skip_cache);
  return server.sorter().CreateJob(&ctx, req, job);
}

TEST(SweepJobsCache, ARepeatedSweepRunsOnlyThePointsThatChanged) {
  TestServer server;
  const v1::Job first = server.Create(SmallSweep());
  for (int i = 0; i < 4; ++i) ASSERT_GRPC_OK(Complete(server, LeaseOne(server), SortingResults(0.9, 0.1 * i)));
  ASSERT_EQ(GetJob(server, first.id()).state(), v1::JOB_STATE_SUCCEEDED);
  const std::vector<v1::Job> ran = AllChildren(server, first.id());

  // The same grid again (tomorrow's nightly run): every point is served, the sweep is done
  // at once, with a table of its own.
  v1::JobSpec same = SmallSweep();
  same.set_label("nightly, day 2");
  v1::Job again;
  ASSERT_GRPC_OK(CreateWith(server, same, false, &again));
  EXPECT_EQ(again.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(again.progress().detail(), "4/4 points done");
  const std::vector<v1::Job> served = AllChildren(server, again.id());
  ASSERT_EQ(served.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(served[i].state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(served[i].cached_from(), ran[i].name()) << "point by point";
    EXPECT_EQ(served[i].result_file(), ran[i].result_file());
  }
  v1::Results table;
  ASSERT_GRPC_OK(Results(server, again.id(), &table));
  ASSERT_EQ(table.sweep().rows_size(), 4);
  EXPECT_EQ(table.job(), again.name());
  EXPECT_DOUBLE_EQ(table.sweep().rows(3).tpr(), 0.3) << "the served point's numbers";
  EXPECT_EQ(table.sweep().rows(3).child_job(), served[3].name());

  // One velocity changed: only its two points run.
  v1::JobSpec changed = SmallSweep();
  changed.mutable_scenario()->mutable_sweep()->set_belt_velocities(1, 1.7);
  v1::Job partly;
  ASSERT_GRPC_OK(CreateWith(server, changed, false, &partly));
  EXPECT_EQ(partly.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(partly.progress().detail(), "2/4 points done");
  std::vector<int> leased;
  for (int k = 0; k < 2; ++k) {
    const Leased l = LeaseOne(server);
    leased.push_back(l.point_index);
    ASSERT_GRPC_OK(Complete(server, l, SortingResults(0.8, 0.7)));
  }
  EXPECT_EQ(leased, (std::vector<int>{2, 3}));
  EXPECT_EQ(GetJob(server, partly.id()).state(), v1::JOB_STATE_SUCCEEDED);

  // skip_cache runs every point.
  v1::Job fresh;
  ASSERT_GRPC_OK(CreateWith(server, SmallSweep(), true, &fresh));
  EXPECT_EQ(fresh.progress().detail(), "0/4 points done");
}

TEST(SweepJobsLifecycle, TheSweepsWallTimeLimitIsEachPointsLimit) {
  TestServer server;
  v1::JobSpec spec = SmallSweep();
  spec.set_max_wall_seconds(90);
  const v1::Job parent = server.Create(spec);
  for (const v1::Job& c : AllChildren(server, parent.id())) {
    EXPECT_EQ(c.spec().max_wall_seconds(), 90);
    storage::JobRecord record;
    ASSERT_OK(server.store()->GetById(c.id(), &record));
    EXPECT_EQ(record.max_wall_us, 90'000'000);
  }
}

TEST(SweepJobsLifecycle, ADeadLetteredPointFailsTheSweepAndRetryJobRunsItAgain) {
  test::TestServerOptions options;
  options.retry.max_failed_run_attempts = 1;
  TestServer server(options);
  v1::JobSpec spec = SmallSweep();
  spec.mutable_scenario()->mutable_sweep()->clear_valve_modes();  // 2 points
  const v1::Job parent = server.Create(spec);
  ASSERT_GRPC_OK(Complete(server, LeaseOne(server), SortingResults(0.9, 0.9)));
  const Leased flaky = LeaseOne(server);
  {
    grpc::ClientContext ctx;
    v1::FailJobRequest req;
    req.set_worker_id("w1");
    req.set_job_id(flaky.id);
    req.set_lease_token(flaky.token);
    req.mutable_error()->set_code(14);  // UNAVAILABLE: transient, but no retries are left
    req.mutable_error()->set_message("scratch disk gone");
    v1::FailJobResponse resp;
    ASSERT_GRPC_OK(server.worker().FailJob(&ctx, req, &resp));
  }
  EXPECT_EQ(GetJob(server, flaky.id).state(), v1::JOB_STATE_DEAD_LETTER);
  const v1::Job failed = GetJob(server, parent.id());
  EXPECT_EQ(failed.state(), v1::JOB_STATE_FAILED) << "a dead-lettered point counts as failed";
  EXPECT_NE(failed.error().message().find("is dead-lettered"), std::string::npos) << failed.error().message();
  v1::Results table;
  ASSERT_GRPC_OK(Results(server, parent.id(), &table));
  EXPECT_EQ(table.sweep().rows(1).state(), "DEAD_LETTER");

  // RetryJob of the sweep runs its failed point again and aggregates once more.
  grpc::ClientContext ctx;
  v1::RetryJobRequest req;
  req.set_id(parent.id());
  v1::Job retried;
  ASSERT_GRPC_OK(server.sorter().RetryJob(&ctx, req, &retried));
  EXPECT_EQ(retried.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(retried.progress().detail(), "1/2 points done");
  EXPECT_EQ(Results(server, parent.id(), &table).error_code(), grpc::StatusCode::FAILED_PRECONDITION)
      << "a live sweep has no table";
  const Leased again = LeaseOne(server);
  EXPECT_EQ(again.id, flaky.id);
  ASSERT_GRPC_OK(Complete(server, again, SortingResults(0.5, 0.5)));
  EXPECT_EQ(GetJob(server, parent.id()).state(), v1::JOB_STATE_SUCCEEDED);
  ASSERT_GRPC_OK(Results(server, parent.id(), &table));
  EXPECT_EQ(table.sweep().rows(1).state(), "SUCCEEDED");
  EXPECT_DOUBLE_EQ(table.sweep().rows(1).tnr(), 0.5);
}

// ---- restart -----------------------------------------------------------------------------

TEST(SweepJobsRestart, AnAggregationCutShortByACrashIsFinishedAtStartup) {
  test::TempDir dir;
  const std::string db = dir.File("jobs.db");
  const std::string results_dir = dir.File("results");
  std::filesystem::create_directories(results_dir);
  JobEvents events;
  SweepJobsOptions options;
  options.results_dir = results_dir;
  std::string parent_id;
  {
    std::unique_ptr<storage::JobStore> store;
    ASSERT_OK(storage::OpenSqliteJobStore(db, &store));
    SweepJobs sweeps(store.get(), &events, options);
    v1::CreateJobRequest req;
    *req.mutable_spec() = SmallSweep();
    storage::JobRecord parent;
    bool created = false;
    ASSERT_OK(sweeps.Create("local", req, &parent, &created));
    parent_id = parent.id;
    // Every child ends through the store alone: the server "crashed" before it could run
    // the aggregation hook.
    for (int i = 0; i < 4; ++i) {
      std::optional<storage::JobRecord> child;
      ASSERT_OK(store->LeaseNext("w1", 10'000'000, 1, &child));
      ASSERT_TRUE(child.has_value());
      ASSERT_OK(store->Fail(child->id, child->lease_token, 3, "boom " + std::to_string(i), 2));
    }
    // It even got as far as a half-written table.
    std::ofstream(results_dir + "/" + SweepJobs::TableFileName(parent_id)) << "not hdf5";
    storage::JobRecord live;
    ASSERT_OK(store->GetById(parent_id, &live));
    ASSERT_EQ(live.state, storage::JobState::kRunning);
  }

  std::unique_ptr<storage::JobStore> store;
  ASSERT_OK(storage::OpenSqliteJobStore(db, &store));
  SweepJobs sweeps(store.get(), &events, options);
  EXPECT_EQ(sweeps.ResumeAll(), 1);
  storage::JobRecord parent;
  ASSERT_OK(store->GetById(parent_id, &parent));
  EXPECT_EQ(parent.state, storage::JobState::kFailed);
  EXPECT_EQ(parent.error_message.rfind("4 of 4 points did not succeed (4 failed); first: point 0", 0), 0u)
      << parent.error_message;
  EXPECT_EQ(parent.result_file, SweepJobs::TableFileName(parent_id));
  v1::Results table;
  ASSERT_OK(storage::ReadResultFile(results_dir + "/" + parent.result_file, &table));
  ASSERT_EQ(table.sweep().rows_size(), 4);
  for (const v1::SweepRow& row : table.sweep().rows()) EXPECT_EQ(row.state(), "FAILED");
  EXPECT_EQ(table.job(), "jobs/" + parent_id);
  EXPECT_EQ(sweeps.ResumeAll(), 0) << "nothing left to finish";
}

}  // namespace
}  // namespace sorter::server
