// The create -> watch to the end -> get results sequence the end-to-end tests share.
// Failures are gtest fatal failures inside these helpers; callers follow each call with
// `if (HasFatalFailure()) return;` (or ASSERT_NO_FATAL_FAILURE).
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <google/protobuf/util/json_util.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::testing {

// scenarios/small_adjustment.json as a create request, with its own seed (so that no result
// cache answers one job with another's result) and request id.
inline v1::CreateJobRequest SmallAdjustmentJob(const std::string& request_id, uint64_t seed) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/small_adjustment.json");
  std::stringstream text;
  text << in.rdbuf();
  v1::CreateJobRequest req;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), req.mutable_spec()->mutable_scenario()).ok());
  req.mutable_spec()->mutable_scenario()->set_seed(seed);
  req.set_request_id(request_id);
  return req;
}

// Creates the job (*job) and reads WatchJob until the job ends (*last, which must have
// SUCCEEDED); on_update sees every update.
inline void CreateAndWatchToSuccess(v1::SorterService::Stub* stub, const v1::CreateJobRequest& create,
                                    int timeout_seconds, v1::Job* job, v1::Job* last,
                                    const std::function<void(const v1::Job&)>& on_update = {}) {
  {
    grpc::ClientContext ctx;
    const grpc::Status s = stub->CreateJob(&ctx, create, job);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }
  v1::WatchJobRequest watch;
  watch.set_id(job->id());
  grpc::ClientContext watch_ctx;
  watch_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(timeout_seconds));
  auto reader = stub->WatchJob(&watch_ctx, watch);
  for (v1::Job update; reader->Read(&update);) {
    if (on_update) on_update(update);
    *last = update;
  }
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(last->state(), v1::JOB_STATE_SUCCEEDED) << last->error().message();
}

inline void GetJobResults(v1::SorterService::Stub* stub, const std::string& id, v1::Results* served) {
  grpc::ClientContext ctx;
  v1::GetResultsRequest get;
  get.set_id(id);
  ASSERT_TRUE(stub->GetResults(&ctx, get, served).ok());
}

}  // namespace sorter::testing
