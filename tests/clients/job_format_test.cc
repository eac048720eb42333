#include "clients/sorterctl/job_format.h"

#include <gtest/gtest.h>

#include "clients/sorterctl/commands.h"

namespace sorter::cli {
namespace {

google::protobuf::Timestamp At(long long seconds, int nanos = 0) {
  google::protobuf::Timestamp t;
  t.set_seconds(seconds);
  t.set_nanos(nanos);
  return t;
}

v1::Job FinishedJob(v1::JobState state) {
  v1::Job job;
  job.set_id("a1b2c3");
  job.set_name("jobs/a1b2c3");
  job.set_state(state);
  *job.mutable_create_time() = At(1714564800);
  *job.mutable_start_time() = At(1714564801, 500000000);
  *job.mutable_end_time() = At(1714564805, 700000000);
  return job;
}

TEST(FinalLine, Succeeded) {
  EXPECT_EQ(FormatFinalLine(FinishedJob(v1::JOB_STATE_SUCCEEDED)), "job a1b2c3 JOB_STATE_SUCCEEDED in 4.2 s");
}

TEST(FinalLine, FailedNamesTheErrorCode) {
  v1::Job job = FinishedJob(v1::JOB_STATE_FAILED);
  job.mutable_error()->set_code(9);
  job.mutable_error()->set_message("the flight integration produced NaN/Inf; reduce the time step");
  EXPECT_EQ(FormatFinalLine(job),
            "job a1b2c3 JOB_STATE_FAILED in 4.2 s: FAILED_PRECONDITION: the flight integration produced NaN/Inf; "
            "reduce the time step");
}

TEST(FinalLine, CancelledWhileQueuedCountsFromCreation) {
  v1::Job job = FinishedJob(v1::JOB_STATE_CANCELLED);
  job.clear_start_time();
  EXPECT_EQ(FormatFinalLine(job), "job a1b2c3 JOB_STATE_CANCELLED in 5.7 s");
}

TEST(JobFormat, Names) {
  EXPECT_EQ(ShortStateName(v1::JOB_STATE_RUNNING), "RUNNING");
  EXPECT_EQ(StageLabel(v1::JOB_STAGE_WRITING_RESULTS), "writing results");
  EXPECT_EQ(FormatTimestamp(At(1714564800)), "2024-05-01T12:00:00Z");
  EXPECT_EQ(FormatTimestamp(google::protobuf::Timestamp()), "-");
  EXPECT_TRUE(IsTerminal(v1::JOB_STATE_CANCELLED));
  EXPECT_FALSE(IsTerminal(v1::JOB_STATE_RUNNING));
}

TEST(JobFormat, TableHasOneRowPerJob) {
  google::protobuf::RepeatedPtrField<v1::Job> jobs;
  v1::Job* a = jobs.Add();
  *a = FinishedJob(v1::JOB_STATE_SUCCEEDED);
  a->set_run_kind("adjustment");
  a->mutable_progress()->set_fraction(1.0);
  a->mutable_spec()->set_label("seed paper");
  v1::Job* b = jobs.Add();
  b->set_id("zz9");
  b->set_state(v1::JOB_STATE_RUNNING);
  b->mutable_progress()->set_fraction(0.5);
  const std::string table = FormatJobTable(jobs);
  EXPECT_EQ(table,
            "id      state      kind        progress  created               label\n"
            "------  ---------  ----------  --------  --------------------  ----------\n"
            "a1b2c3  SUCCEEDED  adjustment    100.0%  2024-05-01T12:00:00Z  seed paper\n"
            "zz9     RUNNING                   50.0%  -\n");
  EXPECT_EQ(FormatJobTable({}), "no jobs\n");
}

// `list --format csv`: the header, then one row per job; unset times are empty, a label
// with a comma or a quote is quoted (RFC 4180).
TEST(JobFormat, CsvHasAHeaderAndOneRowPerJob) {
  google::protobuf::RepeatedPtrField<v1::Job> jobs;
  v1::Job* a = jobs.Add();
  *a = FinishedJob(v1::JOB_STATE_SUCCEEDED);
  a->set_run_kind("sorting");
  a->set_stage(v1::JOB_STAGE_DONE);
  a->mutable_progress()->set_fraction(1.0);
  a->mutable_spec()->set_label("seed, \"fast\"");
  a->set_result_file("a1b2c3-a1.h5");
  v1::Job* b = jobs.Add();
  b->set_id("zz9");
  b->set_state(v1::JOB_STATE_FAILED);
  b->mutable_progress()->set_fraction(0.25);
  b->mutable_error()->set_message("dem.time_step: too large");
  EXPECT_EQ(FormatJobsCsv(jobs),
            "id,state,run_kind,stage,progress,create_time,start_time,end_time,label,result_file,error\n"
            "a1b2c3,JOB_STATE_SUCCEEDED,sorting,JOB_STAGE_DONE,1,2024-05-01T12:00:00Z,2024-05-01T12:00:01.500Z,"
            "2024-05-01T12:00:05.700Z,\"seed, \"\"fast\"\"\",a1b2c3-a1.h5,\n"
            "zz9,JOB_STATE_FAILED,,JOB_STAGE_UNSPECIFIED,0.25,,,,,,dem.time_step: too large\n");
}

TEST(ListFilter, JoinsStateAndKind) {
  EXPECT_EQ(BuildListFilter("", ""), "");
  EXPECT_EQ(BuildListFilter("succeeded", ""), "state=SUCCEEDED");
  EXPECT_EQ(BuildListFilter("JOB_STATE_FAILED", ""), "state=FAILED");
  EXPECT_EQ(BuildListFilter("", "adjustment"), "kind=adjustment");
  EXPECT_EQ(BuildListFilter("RUNNING", "adjustment"), "state=RUNNING AND kind=adjustment");
}

TEST(RequestId, IsRandomAndShortEnough) {
  const std::string a = RandomRequestId();
  const std::string b = RandomRequestId();
  EXPECT_NE(a, b);
  EXPECT_EQ(a.size(), 42u);
  EXPECT_LE(a.size(), 128u);
}

}  // namespace
}  // namespace sorter::cli
