// The sweep table and final state from the children (server/sweep_aggregation.h).
#include "scenario/run_kinds.h"
#include "server/sweep_aggregation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

using storage::JobState;

std::vector<SweepPoint> Points(int n) {
  std::vector<SweepPoint> points;
  for (int i = 0; i < n; ++i) {
    SweepPoint p;
    p.index = i;
    p.belt_velocity = 0.9 + 0.2 * i;
    p.mass_flow = 0.1;
    p.mixture = i % 2 == 0 ? "20:80" : "50:50";
    p.model = v1::SORTING_MODEL_LINE_SCAN;
    p.valve_mode = v1::VALVE_MODE_LAGGED;
    points.push_back(p);
  }
  return points;
}

v1::SortingResult Result(double tnr, double tpr, int64_t activations) {
  v1::SortingResult r;
  v1::SortingSummaryRow* s = r.add_summary();
  s->set_model("line_scan");
  s->set_valve_mode("lagged");
  s->set_activations(activations);
  s->set_narrowed_share(0.04);
  s->set_measured_particle_velocity(1.05);
  s->set_wall_time_seconds(12.5);
  v1::SortingRateRow* reject = r.add_rates();
  reject->set_particle_class("reject");
  reject->set_rate(tnr);
  reject->set_rate_lo(tnr - 0.05);
  reject->set_rate_hi(tnr + 0.03);
  reject->set_lost_share(0.01);
  v1::SortingRateRow* accept = r.add_rates();
  accept->set_particle_class("accept");
  accept->set_rate(tpr);
  accept->set_rate_lo(tpr - 0.02);
  accept->set_rate_hi(tpr + 0.01);
  accept->set_lost_share(0.07);
  return r;
}

SweepChildResult Child(int point, JobState state) {
  SweepChildResult c;
  c.record.id = "jc" + std::to_string(point);
  c.record.point_index = point;
  c.record.state = state;
  return c;
}

TEST(SweepAggregation, OneRowPerChildWithStatesAndNaNForWhatIsMissing) {
  std::vector<SweepChildResult> children;
  children.push_back(Child(0, JobState::kSucceeded));
  children.back().result = Result(0.93, 0.81, 120);
  children.push_back(Child(1, JobState::kFailed));
  children.back().record.error_code = static_cast<int>(Status::Code::kFailedPrecondition);
  children.back().record.error_message = "unknown run kind";
  children.push_back(Child(2, JobState::kCancelled));
  children.push_back(Child(3, JobState::kSucceeded));
  children.back().read_error = "no such file";

  const SweepAggregate a = AggregateSweep(Points(4), children, /*cancel_requested=*/false);
  ASSERT_EQ(a.table.rows_size(), 4);
  const v1::SweepRow& ok = a.table.rows(0);
  EXPECT_EQ(ok.child_job(), "jobs/jc0");
  EXPECT_EQ(ok.state(), "SUCCEEDED");
  EXPECT_EQ(ok.belt_velocity(), 0.9);
  EXPECT_EQ(ok.mass_flow(), 0.1);
  EXPECT_EQ(ok.mixture(), "20:80");
  EXPECT_EQ(ok.model(), "line_scan");
  EXPECT_EQ(ok.valve_mode(), "lagged");
  EXPECT_EQ(ok.tnr(), 0.93);
  EXPECT_EQ(ok.tnr_lo(), 0.93 - 0.05);
  EXPECT_EQ(ok.tnr_hi(), 0.93 + 0.03);
  EXPECT_EQ(ok.tpr(), 0.81);
  EXPECT_EQ(ok.tpr_lo(), 0.81 - 0.02);
  EXPECT_EQ(ok.tpr_hi(), 0.81 + 0.01);
  EXPECT_EQ(ok.reject_lost_share(), 0.01);
  EXPECT_EQ(ok.accept_lost_share(), 0.07);
  EXPECT_EQ(ok.activations(), 120);
  EXPECT_EQ(ok.narrowed_share(), 0.04);
  EXPECT_EQ(ok.measured_particle_velocity(), 1.05);
  EXPECT_EQ(ok.wall_time_seconds(), 12.5);

  const char* states[] = {"SUCCEEDED", "FAILED", "CANCELLED", "SUCCEEDED"};
  for (int i = 1; i < 4; ++i) {
    const v1::SweepRow& row = a.table.rows(i);
    EXPECT_EQ(row.state(), states[i]);
    EXPECT_EQ(row.child_job(), "jobs/jc" + std::to_string(i));
    EXPECT_DOUBLE_EQ(row.belt_velocity(), 0.9 + 0.2 * i) << "the point's values stay";
    EXPECT_EQ(row.mixture(), i % 2 == 0 ? "20:80" : "50:50");
    for (double v : {row.tnr(), row.tnr_lo(), row.tnr_hi(), row.tpr(), row.tpr_lo(), row.tpr_hi(),
                     row.reject_lost_share(), row.accept_lost_share(), row.narrowed_share(),
                     row.measured_particle_velocity(), row.wall_time_seconds()}) {
      EXPECT_TRUE(std::isnan(v)) << "row " << i;
    }
    EXPECT_EQ(row.activations(), -1);
  }

  EXPECT_EQ(a.state, JobState::kFailed);
  EXPECT_EQ(a.error_code, static_cast<int>(Status::Code::kFailedPrecondition)) << "the first failed child's";
  EXPECT_EQ(a.message,
            "3 of 4 points did not succeed (1 failed, 1 cancelled, 1 succeeded without a readable result); "
            "first: point 1 (jobs/jc1) failed: unknown run kind");
}

TEST(SweepAggregation, SucceedsOnlyWhenEveryChildHasAResult) {
  std::vector<SweepChildResult> children;
  for (int i = 0; i < 3; ++i) {
    children.push_back(Child(i, JobState::kSucceeded));
    children.back().result = Result(0.9, 0.8, 10 * i);
  }
  const SweepAggregate a = AggregateSweep(Points(3), children, false);
  EXPECT_EQ(a.state, JobState::kSucceeded);
  EXPECT_EQ(a.message, "");
  ASSERT_EQ(a.table.rows_size(), 3);
  EXPECT_EQ(a.table.rows(2).activations(), 20);

  children[1].result.reset();
  children[1].read_error = "the result holds no sorting tables";
  const SweepAggregate b = AggregateSweep(Points(3), children, false);
  EXPECT_EQ(b.state, JobState::kFailed);
  EXPECT_EQ(b.error_code, static_cast<int>(Status::Code::kCorruption));
  EXPECT_EQ(b.message,
            "1 of 3 points did not succeed (1 succeeded without a readable result); first: point 1 (jobs/jc1) has no "
            "readable sorting result: the result holds no sorting tables");
}

TEST(SweepAggregation, ADeadLetteredPointCountsAsFailed) {
  std::vector<SweepChildResult> children;
  children.push_back(Child(0, JobState::kSucceeded));
  children.back().result = Result(0.9, 0.8, 3);
  children.push_back(Child(1, JobState::kDeadLetter));
  children.back().record.error_code = static_cast<int>(Status::Code::kIoError);
  children.back().record.error_message =
      "the run failed 3 times with a transient error (max_failed_run_attempts = 3); last error: disk full";
  const SweepAggregate a = AggregateSweep(Points(2), children, false);
  EXPECT_EQ(a.state, JobState::kFailed);
  EXPECT_EQ(a.error_code, static_cast<int>(Status::Code::kIoError));
  EXPECT_EQ(a.message,
            "1 of 2 points did not succeed (1 failed); first: point 1 (jobs/jc1) is dead-lettered: the run failed 3 "
            "times with a transient error (max_failed_run_attempts = 3); last error: disk full");
  EXPECT_EQ(a.table.rows(1).state(), "DEAD_LETTER");
  EXPECT_TRUE(std::isnan(a.table.rows(1).tnr()));
}

TEST(SweepAggregation, ACancelledSweepIsCancelledWithItsTable) {
  std::vector<SweepChildResult> children;
  children.push_back(Child(0, JobState::kSucceeded));
  children.back().result = Result(1.0, 1.0, 1);
  children.push_back(Child(1, JobState::kCancelled));
  const SweepAggregate a = AggregateSweep(Points(2), children, /*cancel_requested=*/true);
  EXPECT_EQ(a.state, JobState::kCancelled);
  ASSERT_EQ(a.table.rows_size(), 2);
  EXPECT_EQ(a.table.rows(0).tnr(), 1.0);
  EXPECT_EQ(a.table.rows(1).state(), "CANCELLED");
}

TEST(SweepAggregation, AClassThatIsAbsentHasNaNRate) {
  v1::SortingResult pure_reject = Result(0.97, 0.0, 5);
  pure_reject.mutable_rates()->RemoveLast();  // no accept particles in a pure reject stream
  std::vector<SweepChildResult> children;
  children.push_back(Child(0, JobState::kSucceeded));
  children.back().result = pure_reject;
  const SweepAggregate a = AggregateSweep(Points(1), children, false);
  EXPECT_EQ(a.state, JobState::kSucceeded);
  EXPECT_EQ(a.table.rows(0).tnr(), 0.97);
  EXPECT_TRUE(std::isnan(a.table.rows(0).tpr()));
  EXPECT_TRUE(std::isnan(a.table.rows(0).accept_lost_share()));
}

}  // namespace
}  // namespace sorter::server
