#include "server/local_workers.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <utility>
#include <vector>

#include "rpc/structured_log.h"

namespace sorter::server {
namespace {

using Clock = std::chrono::steady_clock;
using rpc::Log;
using rpc::LogLevel;

std::string WorkerName(size_t index) { return "local-" + std::to_string(index); }

std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + ::strsignal(WTERMSIG(status));
  return "stopped";
}

}  // namespace

std::string WorkerBinaryNextToSelf() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string self(buf, static_cast<size_t>(n));
  const size_t slash = self.find_last_of('/');
  if (slash == std::string::npos) return "";
  return self.substr(0, slash) + "/sorter-worker";
}

LocalWorkers::LocalWorkers(LocalWorkersOptions options) : options_(std::move(options)) {}

LocalWorkers::~LocalWorkers() { Stop(); }

bool LocalWorkers::Start() {
  if (options_.count <= 0) return false;
  if (::access(options_.binary.c_str(), X_OK) != 0) {
    const int err = errno;
    Log(LogLevel::kError, "local_workers_unavailable",
        {{"binary", options_.binary},
         {"error", std::strerror(err)},
         {"note", "running without local workers; remote workers can still connect"}});
    return false;
  }
  if (thread_.joinable()) return true;
  thread_ = std::thread([this] { Supervise(); });
  return true;
}

void LocalWorkers::Stop() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

pid_t LocalWorkers::Spawn(int index) const {
  // Everything the child needs is built before fork(): between fork and exec a child of a
  // multithreaded process may only make async-signal-safe calls.
  std::vector<std::string> args = {options_.binary,
                                   "--server",
                                   options_.server_address,
                                   "--worker-id",
                                   "local-" + std::to_string(index),
                                   "--threads",
                                   std::to_string(options_.threads),
                                   "--checkpoint-seconds",
                                   std::to_string(options_.checkpoint_seconds)};
  if (!options_.log_format.empty()) {
    args.push_back("--log-format");
    args.push_back(options_.log_format);
  }
  if (!options_.asset_dir.empty()) {
    args.insert(args.end(), {"--asset-dir", options_.asset_dir, "--max-asset-mib", std::to_string(options_.max_asset_mib)});
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    Log(LogLevel::kError, "local_worker_fork_failed",
        {{"worker", WorkerName(static_cast<size_t>(index))}, {"error", std::strerror(err)}});
    return -1;
  }
  if (pid == 0) {
    // sorterd blocks SIGINT/SIGTERM in all its threads (it sigwait()s); the mask survives
    // exec, and a worker that cannot receive SIGTERM could not be stopped gracefully.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    // Exit with sorterd, even if it is killed with -9.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) _exit(0);
    // sorterd's stdout carries the machine-read LISTENING line; worker output is logging.
    dup2(STDERR_FILENO, STDOUT_FILENO);
    close_range(3, ~0U, 0);
    execv(argv[0], argv.data());
    static const char kMsg[] = "sorterd: execv of the local worker failed\n";
    [[maybe_unused]] ssize_t ignored = ::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
    _exit(127);
  }
  Log(LogLevel::kInfo, "local_worker_started",
      {{"worker", WorkerName(static_cast<size_t>(index))}, {"pid", std::to_string(pid)}});
  return pid;
}

void LocalWorkers::Supervise() {
  struct Slot {
    pid_t pid = -1;
    Clock::time_point restart_at;
  };
  std::vector<Slot> slots(static_cast<size_t>(options_.count));
  for (size_t i = 0; i < slots.size(); ++i) {
    slots[i].pid = Spawn(static_cast<int>(i));
    slots[i].restart_at = Clock::now() + options_.restart_delay;
  }

  std::unique_lock lock(mu_);
  while (!stop_) {
    lock.unlock();
    for (size_t i = 0; i < slots.size(); ++i) {
      Slot& slot = slots[i];
      if (slot.pid > 0) {
        int status = 0;
        if (::waitpid(slot.pid, &status, WNOHANG) == slot.pid) {
          Log(LogLevel::kWarn, "local_worker_exited",
              {{"worker", WorkerName(i)},
               {"pid", std::to_string(slot.pid)},
               {"exit", DescribeExit(status)},
               {"restart_in_ms", std::to_string(options_.restart_delay.count())}});
          slot.pid = -1;
          slot.restart_at = Clock::now() + options_.restart_delay;
        }
      } else if (Clock::now() >= slot.restart_at) {
        slot.pid = Spawn(static_cast<int>(i));
        slot.restart_at = Clock::now() + options_.restart_delay;
      }
    }
    lock.lock();
    wake_.wait_for(lock, std::chrono::milliseconds(100), [this] { return stop_; });
  }
  lock.unlock();

  // Graceful first: a worker that gets SIGTERM stops its job and exits; the job's lease
  // then lapses (or it was failed/cancelled) and the job is not lost.
  for (const Slot& slot : slots) {
    if (slot.pid > 0) ::kill(slot.pid, SIGTERM);
  }
  const Clock::time_point deadline = Clock::now() + options_.stop_timeout;
  for (;;) {
    bool alive = false;
    for (size_t i = 0; i < slots.size(); ++i) {
      Slot& slot = slots[i];
      if (slot.pid <= 0) continue;
      int status = 0;
      if (::waitpid(slot.pid, &status, WNOHANG) == slot.pid) {
        Log(LogLevel::kInfo, "local_worker_stopped", {{"worker", WorkerName(i)}, {"exit", DescribeExit(status)}});
        slot.pid = -1;
      } else {
        alive = true;
      }
    }
    if (!alive || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (size_t i = 0; i < slots.size(); ++i) {
    if (slots[i].pid <= 0) continue;
    Log(LogLevel::kWarn, "local_worker_killed",
        {{"worker", WorkerName(i)}, {"stop_timeout_ms", std::to_string(options_.stop_timeout.count())}});
    ::kill(slots[i].pid, SIGKILL);
    int status = 0;
    ::waitpid(slots[i].pid, &status, 0);
  }
}

}  // namespace sorter::server
