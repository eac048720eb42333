#include "server/job_events.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace sorter::server {
namespace {

using namespace std::chrono_literals;

TEST(JobEvents, WaitTimesOutWithoutChange) {
  JobEvents events;
  const uint64_t v = events.Version("j1");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(events.WaitForChange("j1", v, 50ms));
  EXPECT_GE(std::chrono::steady_clock::now() - start, 45ms);
}

TEST(JobEvents, NotifyBeforeWaitIsNotMissed) {
  JobEvents events;
  const uint64_t v = events.Version("j1");
  events.Notify("j1");
  EXPECT_NE(events.Version("j1"), v);
  EXPECT_TRUE(events.WaitForChange("j1", v, 0ms));
}

TEST(JobEvents, NotifyWakesAWaiterInAnotherThread) {
  JobEvents events;
  const uint64_t v = events.Version("j1");
  std::atomic<bool> woke{false};
  std::thread waiter([&] { woke = events.WaitForChange("j1", v, 10s); });
  std::this_thread::sleep_for(20ms);
  events.Notify("j1");
  waiter.join();
  EXPECT_TRUE(woke);
}

}  // namespace
}  // namespace sorter::server
