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
  // SIGTERM, then waits; returns the exit status (0 = clean).
  int Stop();
  const std::string& address() const { return address_; }

 private:
  pid_t pid_ = -1;
  std::string address_;
  std::vector<std::string> extra_args_;
};

// Runs a command, returns its exit code and captures stdout (and stderr, merged).
int RunCommand(const std::vector<std::string>& argv, std::string* output);

std::string MakeTempDir(const std::string& prefix);

}  // namespace sorter::testing
