// A thread that runs one task now and then every `period` until stopped: the lease reaper's
// and the retention's loop. Stop() wakes a waiting thread at once, so that shutdown never
// waits a period; it returns once a running pass has finished.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace sorter::server {

class PeriodicTask {
 public:
  PeriodicTask() = default;
  ~PeriodicTask() { Stop(); }
  PeriodicTask(const PeriodicTask&) = delete;
  PeriodicTask& operator=(const PeriodicTask&) = delete;

  // Starts the thread (no-op while one runs).
  void Start(std::chrono::milliseconds period, std::function<void()> task) {
    if (thread_.joinable()) return;
    {
      std::lock_guard lock(mu_);
      stop_ = false;
    }
    thread_ = std::thread([this, period, task = std::move(task)] {
      std::unique_lock lock(mu_);
      while (!stop_) {
        lock.unlock();
        task();
        lock.lock();
        wake_.wait_for(lock, period, [this] { return stop_; });
      }
    });
  }

  // Stops and joins the thread; idempotent.
  void Stop() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::mutex mu_;
  std::condition_variable wake_;
  bool stop_ = false;  // guarded by mu_
  std::thread thread_;
};

}  // namespace sorter::server
