// A real sorterd process for end-to-end tests: started with its own data folder and a
// free port, stopped with SIGTERM (and checked to exit cleanly).
#pragma once

#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace sorter::testing {

class ServerProcess {
 public:
  ServerProcess() = default;
  ~ServerProcess();
  // Starts `sorterd --data <data_dir> --port 0 --workers <workers>` and waits for its
  // LISTENING line. Returns false with a message on failure.
  bool Start(const std::string& data_dir, int workers, std::string* error);
  // Extra sorterd flags for the next Start (e.g. --auth-config FILE, --tls-cert FILE).
  void set_extra_args(std::vector<std::string> args) { extra_args_ = std::move(args); }
  // --lease-seconds of the next Start (default 3).
  void set_lease_seconds(double seconds) { lease_seconds_ = seconds; }
  // SIGTERM, then waits; returns the exit status (0 = clean).
  int Stop();
  // SIGKILL (a crash: nothing is flushed or closed), then reaps it.
  void Kill();
  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string address_;
  std::vector<std::string> extra_args_;
  double lease_seconds_ = 3;
};

// Any other child process of a test (a sorter-worker, ...): stdout and stderr go to a log
// file the test can read while it runs.
class ChildProcess {
 public:
  ChildProcess() = default;
  ~ChildProcess();  // SIGKILL and reap if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  bool Start(const std::vector<std::string>& argv, const std::string& log_path, std::string* error);
  void Signal(int sig) const;
  // Waits up to `seconds` for the exit; returns the exit status (128 + signal when killed),
  // or -1 on timeout (the process keeps running).
  int Wait(double seconds);
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  std::string ReadLog() const;

 private:
  pid_t pid_ = -1;
  std::string log_path_;
};

// Runs a command, returns its exit code and captures stdout (and stderr, merged).
int RunCommand(const std::vector<std::string>& argv, std::string* output);

std::string MakeTempDir(const std::string& prefix);

// `SORTERD --hash-token TOKEN`: the tool the README tells operators to use for
// --auth-config; "" (and a test failure) when it does not print a 64-digit hash.
std::string HashTokenWithSorterd(const std::string& sorterd, const std::string& token);

}  // namespace sorter::testing
