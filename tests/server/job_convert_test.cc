#include "server/job_convert.h"

#include <google/protobuf/util/time_util.h>
#include <gtest/gtest.h>

#include "server/grpc_status.h"
#include "tests/server/test_server.h"

namespace sorter::server {
namespace {

using google::protobuf::util::TimeUtil;

storage::JobRecord MakeRecord() {
  storage::JobRecord r;
  r.id = "j0123456789abcdef";
  r.seq = 7;
  r.tenant = "local";
  r.request_id = "req-1";
  r.kind = "adjustment";
  r.label = "a label";
  test::MinimalSpec().SerializeToString(&r.spec);
  r.state = storage::JobState::kQueued;
  r.create_time_us = 1'700'000'000'123'456;
  r.update_time_us = 1'700'000'001'000'000;
  return r;
}

TEST(JobConvert, QueuedJob) {
  v1::Job job;
  ASSERT_OK(ToApiJob(MakeRecord(), &job));
  EXPECT_EQ(job.name(), "jobs/j0123456789abcdef");
  EXPECT_EQ(job.id(), "j0123456789abcdef");
  EXPECT_EQ(job.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_QUEUED);
  EXPECT_EQ(job.spec().scenario().materials(0).name(), "brick");
  EXPECT_EQ(TimeUtil::TimestampToMicroseconds(job.create_time()), 1'700'000'000'123'456);
  EXPECT_EQ(TimeUtil::TimestampToMicroseconds(job.update_time()), 1'700'000'001'000'000);
  EXPECT_FALSE(job.has_start_time());
  EXPECT_FALSE(job.has_end_time());
  EXPECT_FALSE(job.has_error());
  EXPECT_EQ(job.request_id(), "req-1");
  EXPECT_EQ(job.run_kind(), "adjustment");
}

TEST(JobConvert, StageMapping) {
  storage::JobRecord r = MakeRecord();
  v1::Job job;
  r.state = storage::JobState::kRunning;
  r.stage = v1::JOB_STAGE_SIMULATING;
  r.start_time_us = r.create_time_us + 5;
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_SIMULATING);
  EXPECT_TRUE(job.has_start_time());
  r.stage = 0;  // nothing reported yet
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_PREPARING);
  r.state = storage::JobState::kQueued;  // re-queued after a lost lease keeps its old stage in the store
  r.stage = v1::JOB_STAGE_SIMULATING;
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_QUEUED);
  r.state = storage::JobState::kSucceeded;
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_DONE);
}

TEST(JobConvert, FailedJobCarriesGoogleRpcCode) {
  storage::JobRecord r = MakeRecord();
  r.state = storage::JobState::kFailed;
  r.error_code = static_cast<int>(Status::Code::kUnavailable);
  r.error_message = "lease expired after 3 attempts (worker lost)";
  r.end_time_us = r.update_time_us;
  v1::Job job;
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.error().code(), 14);  // google.rpc UNAVAILABLE
  EXPECT_EQ(job.error().message(), r.error_message);
  EXPECT_TRUE(job.has_end_time());
}

TEST(JobConvert, LifecycleFields) {
  storage::JobRecord r = MakeRecord();
  v1::Job job;
  // A queued retry: its counters, when it may run, and the error of its last run.
  r.attempts = 2;
  r.lost_worker_attempts = 1;
  r.failed_run_attempts = 1;
  r.not_before_us = r.update_time_us + 5'000'000;
  r.error_code = static_cast<int>(Status::Code::kIoError);
  r.error_message = "disk full";
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.lost_worker_attempts(), 1);
  EXPECT_EQ(job.failed_run_attempts(), 1);
  EXPECT_EQ(TimeUtil::TimestampToMicroseconds(job.not_before()), r.not_before_us);
  EXPECT_EQ(job.error().code(), 14);  // IoError is UNAVAILABLE
  EXPECT_EQ(job.error().message(), "disk full");
  // Running: no not_before, no error of the last run.
  r.state = storage::JobState::kRunning;
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_FALSE(job.has_not_before());
  EXPECT_FALSE(job.has_error());
  // Dead letter: terminal, with its error.
  r.state = storage::JobState::kDeadLetter;
  r.error_message = "the run failed 3 times with a transient error";
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.state(), v1::JOB_STATE_DEAD_LETTER);
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_DONE);
  EXPECT_EQ(job.error().message(), r.error_message);
  // A wall-time stop reads DEADLINE_EXCEEDED, whatever Status code the store kept.
  r.state = storage::JobState::kFailed;
  r.stop_reason = storage::StopReason::kWallTime;
  r.error_code = static_cast<int>(Status::Code::kUnavailable);
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.error().code(), 4);
  // A cache hit names its source as a resource.
  r = MakeRecord();
  r.state = storage::JobState::kSucceeded;
  r.cached_from = "jfedcba9876543210";
  ASSERT_OK(ToApiJob(r, &job));
  EXPECT_EQ(job.cached_from(), "jobs/jfedcba9876543210");
  EXPECT_FALSE(job.has_error());
}

TEST(JobConvert, CorruptSpecIsCorruption) {
  storage::JobRecord r = MakeRecord();
  r.spec = "\xff\xff\xff";
  v1::Job job;
  EXPECT_EQ(ToApiJob(r, &job).code(), Status::Code::kCorruption);
}

TEST(JobConvert, GrpcCodesRoundTrip) {
  for (int c = 0; c <= static_cast<int>(Status::Code::kInternal); ++c) {
    const auto code = static_cast<Status::Code>(c);
    if (code == Status::Code::kOk || code == Status::Code::kIoError) continue;  // IoError shares UNAVAILABLE
    EXPECT_EQ(FromGrpcCode(static_cast<int>(ToGrpcCode(code))), code) << CodeName(code);
  }
  EXPECT_EQ(FromGrpcCode(2), Status::Code::kInternal);    // UNKNOWN
  EXPECT_EQ(FromGrpcCode(1234), Status::Code::kInternal);
}

TEST(JobConvert, JobIdFromName) {
  EXPECT_EQ(JobIdFromName("jobs/j1"), "j1");
  EXPECT_EQ(JobIdFromName("j1"), "j1");
}

TEST(PageToken, RoundTrip) {
  for (int64_t seq : {int64_t{1}, int64_t{7}, int64_t{255}, int64_t{1} << 40, std::numeric_limits<int64_t>::max()}) {
    const std::string token = EncodePageToken(seq);
    int64_t back = 0;
    ASSERT_OK(DecodePageToken(token, &back));
    EXPECT_EQ(back, seq) << token;
  }
  EXPECT_EQ(EncodePageToken(0), "");
  int64_t first = -1;
  ASSERT_OK(DecodePageToken("", &first));
  EXPECT_EQ(first, 0);
}

TEST(PageToken, BadTokensNamePageToken) {
  for (const char* bad : {"x", "c", "cz", "c0", "C1f", "c-1", "c8000000000000000", "c11111111111111111", "1f"}) {
    int64_t seq = 0;
    const Status s = DecodePageToken(bad, &seq);
    EXPECT_EQ(s.code(), Status::Code::kInvalidArgument) << bad;
    EXPECT_EQ(s.message().rfind("page_token:", 0), 0u) << s.message();
  }
}

TEST(JobFilterParse, Accepted) {
  JobFilter f;
  ASSERT_OK(ParseJobFilter("", &f));
  EXPECT_FALSE(f.state.has_value());
  EXPECT_EQ(f.kind, "");
  ASSERT_OK(ParseJobFilter("state=SUCCEEDED", &f));
  EXPECT_EQ(f.state, storage::JobState::kSucceeded);
  ASSERT_OK(ParseJobFilter("state=job_state_cancelled", &f));
  EXPECT_EQ(f.state, storage::JobState::kCancelled);
  ASSERT_OK(ParseJobFilter("kind=adjustment", &f));
  EXPECT_EQ(f.kind, "adjustment");
  EXPECT_FALSE(f.state.has_value());
  ASSERT_OK(ParseJobFilter(" state = Queued AND kind=adjustment ", &f));
  EXPECT_EQ(f.state, storage::JobState::kQueued);
  EXPECT_EQ(f.kind, "adjustment");
  ASSERT_OK(ParseJobFilter("kind=adjustment and state=JOB_STATE_FAILED", &f));
  EXPECT_EQ(f.state, storage::JobState::kFailed);
  ASSERT_OK(ParseJobFilter("state=dead_letter", &f));
  EXPECT_EQ(f.state, storage::JobState::kDeadLetter);
}

TEST(JobFilterParse, RefusedWithGrammar) {
  for (const char* bad : {"state", "state=DONE", "state=UNSPECIFIED", "kind=no_such_kind", "owner=me",
                          "state=QUEUED AND state=RUNNING", "state=QUEUED OR kind=adjustment", "state==QUEUED",
                          "state=QUEUED AND", "AND kind=adjustment"}) {
    JobFilter f;
    const Status s = ParseJobFilter(bad, &f);
    EXPECT_EQ(s.code(), Status::Code::kInvalidArgument) << bad;
    EXPECT_EQ(s.message().rfind("filter:", 0), 0u) << s.message();
    EXPECT_NE(s.message().find("grammar"), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace sorter::server
