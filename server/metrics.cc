#include "server/metrics.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace sorter::server {

ServerMetrics& ServerMetrics::Global() {
  static ServerMetrics* metrics = new ServerMetrics();  // never destroyed: used until exit
  return *metrics;
}

const std::vector<double>& ServerMetrics::DurationBucketsSeconds() {
  // Jobs run from a second (adjustment tables) to hours (long sorting runs).
  static const std::vector<double> bounds = {1, 5, 15, 60, 300, 900, 3600, 4 * 3600.0};
  return bounds;
}

void ServerMetrics::CountCreate(bool created, bool cache_hit) {
  std::lock_guard lock(mu_);
  if (created) {
    ++s_.creates_new;
  } else {
    ++s_.creates_repeated;
  }
  if (cache_hit) {
    ++s_.cache_hits;
    if (!created) ++s_.cache_hits_repeated;
  }
}

void ServerMetrics::CountLeaseExpiries(int n) {
  std::lock_guard lock(mu_);
  s_.lease_expiries += n;
}

void ServerMetrics::CountRetry(const std::string& reason) {
  std::lock_guard lock(mu_);
  ++s_.retries[reason];
}

void ServerMetrics::CountDeadLetter() {
  std::lock_guard lock(mu_);
  ++s_.dead_letters;
}

void ServerMetrics::ObserveJobDuration(const std::string& run_kind, const std::string& state, double seconds) {
  const std::vector<double>& bounds = DurationBucketsSeconds();
  std::lock_guard lock(mu_);
  Snapshot::Histogram& h = s_.durations[{run_kind, state}];
  if (h.cumulative.empty()) h.cumulative.assign(bounds.size() + 1, 0);
  for (size_t i = 0; i < bounds.size(); ++i) {
    if (seconds <= bounds[i]) ++h.cumulative[i];
  }
  ++h.cumulative.back();
  h.sum_seconds += seconds;
  ++h.count;
}

void ServerMetrics::ObserveSphereStepsPerSecond(const std::string& worker_id, double sphere_steps_per_second) {
  if (!std::isfinite(sphere_steps_per_second) || sphere_steps_per_second < 0) return;
  const std::string id = worker_id.substr(0, kMaxWorkerIdLength);
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mu_);
  if (s_.sphere_steps_per_second.count(id) == 0 && s_.sphere_steps_per_second.size() >= kMaxWorkers) return;
  s_.sphere_steps_per_second[id] = sphere_steps_per_second;
  worker_seen_[id] = now;
}

void ServerMetrics::SetWorkerTtl(std::chrono::milliseconds ttl) {
  std::lock_guard lock(mu_);
  worker_ttl_ = ttl;
}

ServerMetrics::Snapshot ServerMetrics::Read() const {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mu_);
  Snapshot out = s_;
  for (auto it = out.sphere_steps_per_second.begin(); it != out.sphere_steps_per_second.end();) {
    const auto seen = worker_seen_.find(it->first);
    if (seen == worker_seen_.end() || now - seen->second > worker_ttl_) {
      it = out.sphere_steps_per_second.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

void ServerMetrics::ResetForTest() {
  std::lock_guard lock(mu_);
  s_ = Snapshot{};
  worker_seen_.clear();
  worker_ttl_ = std::chrono::seconds(60);
}

// ---- exposition ------------------------------------------------------------------------

namespace {

// A sample value: integers without a fraction, others in the shortest form that reads
// back to the same double; the format's spellings of infinities and NaN.
std::string Number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return "NaN";
  return std::string(buf, end);
}

std::string Number(long long v) { return std::to_string(v); }

// Label values escape backslash, double quote and line feed (exposition format 0.0.4).
std::string LabelValue(std::string_view v) {
  std::string out;
  out.reserve(v.size());
  for (char c : v) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

class Writer {
 public:
  void Family(std::string_view name, std::string_view type, std::string_view help) {
    out_ += "# HELP ";
    out_ += name;
    out_ += ' ';
    out_ += help;  // constant texts of this file: no backslash or line feed to escape
    out_ += "\n# TYPE ";
    out_ += name;
    out_ += ' ';
    out_ += type;
    out_ += '\n';
  }
  // labels: {{"state", "queued"}, ...}; values are escaped here.
  void Sample(std::string_view name, std::initializer_list<std::pair<std::string_view, std::string_view>> labels,
              const std::string& value) {
    out_ += name;
    if (labels.size() > 0) {
      out_ += '{';
      bool first = true;
      for (const auto& [k, v] : labels) {
        if (!first) out_ += ',';
        first = false;
        out_ += k;
        out_ += "=\"";
        out_ += LabelValue(v);
        out_ += '"';
      }
      out_ += '}';
    }
    out_ += ' ';
    out_ += value;
    out_ += '\n';
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

}  // namespace

std::string RenderPrometheusText(const ServerMetrics::Snapshot& s, const MetricsScrape& scrape) {
  Writer w;
  w.Family("sorter_build_info", "gauge", "Always 1; the labels name the sorterd version and the engine version.");
  w.Sample("sorter_build_info", {{"version", scrape.version}, {"engine_version", scrape.engine_version}}, "1");
  w.Family("process_start_time_seconds", "gauge", "Start time of the sorterd process since the Unix epoch in seconds.");
  w.Sample("process_start_time_seconds", {}, Number(scrape.start_time_seconds));
  w.Family("sorter_uptime_seconds", "gauge", "Seconds since the sorterd process started.");
  w.Sample("sorter_uptime_seconds", {}, Number(std::max(0.0, scrape.now_seconds - scrape.start_time_seconds)));

  w.Family("sorter_job_store_up", "gauge", "1 when the job store answered this scrape's count of jobs, else 0.");
  w.Sample("sorter_job_store_up", {}, scrape.store_ok ? "1" : "0");
  w.Family("sorter_jobs", "gauge",
           "Jobs in the job store by state, over all tenants, read at scrape time (queued = queue depth; "
           "sweep parents included).");
  if (scrape.store_ok) {
    // Every state has a series, also at zero: the store leaves out states without jobs.
    std::map<std::string, int64_t> by_name;
    for (storage::JobState st : {storage::JobState::kQueued, storage::JobState::kRunning, storage::JobState::kSucceeded,
                                 storage::JobState::kFailed, storage::JobState::kCancelled,
                                 storage::JobState::kDeadLetter}) {
      by_name[Lower(storage::JobStateName(st))] = 0;
    }
    for (const auto& [st, n] : scrape.jobs_by_state) by_name[Lower(storage::JobStateName(st))] += n;
    for (const auto& [name, n] : by_name) w.Sample("sorter_jobs", {{"state", name}}, Number(static_cast<long long>(n)));
  }

  w.Family("sorter_job_duration_seconds", "histogram",
           "Wall time of jobs that ran, from their first lease to their terminal state, by run kind and state.");
  const std::vector<double>& bounds = ServerMetrics::DurationBucketsSeconds();
  for (const auto& [key, h] : s.durations) {
    const std::string state = Lower(key.second);
    for (size_t i = 0; i < h.cumulative.size(); ++i) {
      const std::string le = i < bounds.size() ? Number(bounds[i]) : "+Inf";
      w.Sample("sorter_job_duration_seconds_bucket", {{"kind", key.first}, {"state", state}, {"le", le}},
               Number(h.cumulative[i]));
    }
    w.Sample("sorter_job_duration_seconds_sum", {{"kind", key.first}, {"state", state}}, Number(h.sum_seconds));
    w.Sample("sorter_job_duration_seconds_count", {{"kind", key.first}, {"state", state}}, Number(h.count));
  }

  w.Family("sorter_lease_expiries_total", "counter",
           "Leases that lapsed without a heartbeat and were reclaimed by the lease reaper.");
  w.Sample("sorter_lease_expiries_total", {}, Number(s.lease_expiries));
  w.Family("sorter_job_retries_total", "counter", "Jobs sent back to the queue for another attempt, by reason.");
  std::map<std::string, long long> retries = {{"lost_worker", 0}, {"failed_run", 0}};
  for (const auto& [reason, n] : s.retries) retries[reason] += n;
  for (const auto& [reason, n] : retries) w.Sample("sorter_job_retries_total", {{"reason", reason}}, Number(n));
  w.Family("sorter_dead_letters_total", "counter", "Jobs that used up their attempts and were moved to the dead letters.");
  w.Sample("sorter_dead_letters_total", {}, Number(s.dead_letters));

  w.Family("sorter_creates_total", "counter",
           "CreateJob calls answered, by result: new (a job was queued), repeated (an idempotent repeat of a "
           "request id) or cache_hit (answered from the result cache).");
  const long long cache_hits_new = s.cache_hits - s.cache_hits_repeated;
  w.Sample("sorter_creates_total", {{"result", "new"}}, Number(std::max(0LL, s.creates_new - cache_hits_new)));
  w.Sample("sorter_creates_total", {{"result", "repeated"}},
           Number(std::max(0LL, s.creates_repeated - s.cache_hits_repeated)));
  w.Sample("sorter_creates_total", {{"result", "cache_hit"}}, Number(s.cache_hits));

  w.Family("sorter_worker_sphere_steps_per_second", "gauge",
           "Engine throughput (spheres advanced times time steps, per wall second) each worker reported with its "
           "last heartbeat; a worker without a report for a while is left out.");
  for (const auto& [worker, rate] : s.sphere_steps_per_second) {
    w.Sample("sorter_worker_sphere_steps_per_second", {{"worker", worker}}, Number(rate));
  }
  return w.Take();
}

std::string ScrapeMetrics(storage::JobStore* store, const std::string& version, const std::string& engine_version,
                          double start_time_seconds) {
  MetricsScrape scrape;
  scrape.version = version;
  scrape.engine_version = engine_version;
  scrape.start_time_seconds = start_time_seconds;
  scrape.now_seconds =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  scrape.store_ok = store != nullptr && store->CountByState(&scrape.jobs_by_state).ok();
  return RenderPrometheusText(ServerMetrics::Global().Read(), scrape);
}

}  // namespace sorter::server
