#include "server/job_convert.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <string_view>
#include <vector>

#include "server/auth_config.h"
#include "server/grpc_status.h"
#include "server/metrics.h"
#include "scenario/run_kinds.h"
#include "scenario/scenario_validation.h"

namespace sorter::server {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

using google::protobuf::util::TimeUtil;

constexpr std::string_view kFilterGrammar =
    "grammar: <clause> [AND <clause>], clause: state=<QUEUED|RUNNING|SUCCEEDED|FAILED|CANCELLED|DEAD_LETTER> "
    "or kind=<run kind, e.g. adjustment>";

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

Status BadFilter(const std::string& why) {
  return Status::InvalidArgument("filter: " + why + "; " + std::string(kFilterGrammar));
}

v1::JobStage ApiStage(const storage::JobRecord& r) {
  if (r.state == storage::JobState::kQueued) return v1::JOB_STAGE_QUEUED;
  if (storage::IsTerminal(r.state)) return v1::JOB_STAGE_DONE;
  // RUNNING: what the worker reported, limited to the stages a running job can be in.
  if (r.stage >= v1::JOB_STAGE_PREPARING && r.stage <= v1::JOB_STAGE_WRITING_RESULTS) {
    return static_cast<v1::JobStage>(r.stage);
  }
  return v1::JOB_STAGE_PREPARING;
}

void SetTime(int64_t us, google::protobuf::Timestamp* out) { *out = TimeUtil::MicrosecondsToTimestamp(us); }

}  // namespace

Status ToApiJob(const storage::JobRecord& r, v1::Job* out) {
  out->Clear();
  if (!out->mutable_spec()->ParseFromString(r.spec)) {
    return Status::Corruption("job " + r.id + ": stored spec does not parse as sorter.v1.JobSpec");
  }
  out->set_name("jobs/" + r.id);
  out->set_id(r.id);
  out->set_state(static_cast<v1::JobState>(static_cast<int>(r.state)));
  out->set_stage(ApiStage(r));
  v1::Progress* p = out->mutable_progress();
  p->set_fraction(r.progress.fraction);
  p->set_detail(r.progress.detail);
  p->set_step_index(r.progress.step_index);
  p->set_step_count(r.progress.step_count);
  p->set_eta_seconds(r.progress.eta_seconds);
  SetTime(r.create_time_us, out->mutable_create_time());
  if (r.start_time_us != 0) SetTime(r.start_time_us, out->mutable_start_time());
  if (r.end_time_us != 0) SetTime(r.end_time_us, out->mutable_end_time());
  SetTime(r.update_time_us, out->mutable_update_time());
  out->set_attempts(r.attempts);
  const bool ended_badly = r.state == storage::JobState::kFailed || r.state == storage::JobState::kDeadLetter;
  const bool retry_after_error = r.state == storage::JobState::kQueued && r.error_code != 0;
  if (ended_badly || retry_after_error) {
    // The store keeps Status codes; the API speaks google.rpc codes.
    const auto code = static_cast<Status::Code>(r.error_code);
    const bool wall_time = r.state == storage::JobState::kFailed && r.stop_reason == storage::StopReason::kWallTime;
    out->mutable_error()->set_code(static_cast<int>(wall_time ? grpc::StatusCode::DEADLINE_EXCEEDED : ToGrpcCode(code)));
    out->mutable_error()->set_message(r.error_message);
  }
  out->set_lost_worker_attempts(r.lost_worker_attempts);
  out->set_failed_run_attempts(r.failed_run_attempts);
  if (r.state == storage::JobState::kQueued && r.not_before_us > 0) SetTime(r.not_before_us, out->mutable_not_before());
  if (!r.cached_from.empty()) out->set_cached_from("jobs/" + r.cached_from);
  if (r.results_removed_us != 0) SetTime(r.results_removed_us, out->mutable_results_remove_time());
  out->set_request_id(r.request_id);
  out->set_run_kind(r.kind);
  out->set_result_file(r.result_file);
  out->set_cancel_requested(r.cancel_requested);
  if (!r.parent_id.empty()) out->set_parent("jobs/" + r.parent_id);
  out->set_point_index(r.parent_id.empty() ? -1 : r.point_index);
  return Status::Ok();
}

std::string ResultCacheKey(const v1::Scenario& scenario, const std::string& engine_version) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    scenario.SerializeToCodedStream(&coded);
  }
  // The version first, with its length, so that no (version, scenario) pair can collide
  // with another by moving bytes between the two.
  return Sha256Hex("sorter-result-cache/1\n" + std::to_string(engine_version.size()) + ":" + engine_version + bytes);
}

void ObserveJobEnd(const storage::JobRecord& r) {
  if (!storage::IsTerminal(r.state) || r.start_time_us <= 0) return;
  const int64_t end = r.end_time_us > 0 ? r.end_time_us : r.update_time_us;
  const double seconds = std::max<int64_t>(0, end - r.start_time_us) * 1e-6;
  ServerMetrics::Global().ObserveJobDuration(r.kind, storage::JobStateName(r.state), seconds);
}

std::string JobIdFromName(const std::string& id_or_name) {
  constexpr std::string_view kPrefix = "jobs/";
  if (id_or_name.compare(0, kPrefix.size(), kPrefix) == 0) return id_or_name.substr(kPrefix.size());
  return id_or_name;
}

std::string EncodePageToken(int64_t after_seq) {
  if (after_seq <= 0) return "";
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (auto v = static_cast<uint64_t>(after_seq); v != 0; v >>= 4) hex.insert(hex.begin(), kHex[v & 0xF]);
  return "c" + hex;
}

Status DecodePageToken(const std::string& token, int64_t* after_seq) {
  *after_seq = 0;
  if (token.empty()) return Status::Ok();
  const Status bad = Status::InvalidArgument("page_token: not a token from a previous ListJobs response");
  if (token.size() < 2 || token.size() > 17 || token[0] != 'c') return bad;
  uint64_t v = 0;
  for (size_t i = 1; i < token.size(); ++i) {
    const char c = token[i];
    int d;
    if (c >= '0' && c <= '9') {
      d = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      d = c - 'a' + 10;
    } else {
      return bad;
    }
    v = (v << 4) | static_cast<uint64_t>(d);
  }
  if (v == 0 || v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) return bad;
  *after_seq = static_cast<int64_t>(v);
  return Status::Ok();
}

Status ParseJobFilter(const std::string& filter, JobFilter* out) {
  *out = JobFilter{};
  if (Trim(filter).empty()) return Status::Ok();

  // Split at " AND " (any case); `upper` has the same offsets as `filter`.
  const std::string upper = Upper(filter);
  std::vector<std::string_view> clauses;
  size_t begin = 0;
  for (;;) {
    const size_t at = upper.find(" AND ", begin);
    clauses.push_back(std::string_view(filter).substr(begin, at == std::string::npos ? std::string::npos : at - begin));
    if (at == std::string::npos) break;
    begin = at + 5;
  }

  bool have_state = false;
  bool have_kind = false;
  for (std::string_view raw : clauses) {
    const std::string_view clause = Trim(raw);
    const size_t eq = clause.find('=');
    if (clause.empty() || eq == std::string_view::npos || clause.find('=', eq + 1) != std::string_view::npos) {
      return BadFilter("cannot parse \"" + std::string(clause.substr(0, 100)) + "\"");
    }
    const std::string key = Upper(Trim(clause.substr(0, eq)));
    const std::string_view value = Trim(clause.substr(eq + 1));
    if (key == "STATE") {
      if (have_state) return BadFilter("state appears twice");
      have_state = true;
      std::string name = Upper(value);
      if (name.rfind("JOB_STATE_", 0) != 0) name = "JOB_STATE_" + name;
      v1::JobState state;
      if (!v1::JobState_Parse(name, &state) || state == v1::JOB_STATE_UNSPECIFIED) {
        return BadFilter("unknown state \"" + std::string(value.substr(0, 100)) + "\"");
      }
      out->state = static_cast<storage::JobState>(static_cast<int>(state));
    } else if (key == "KIND") {
      if (have_kind) return BadFilter("kind appears twice");
      have_kind = true;
      std::string kind(value);
      for (char& c : kind) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (scenario::FindRunKindByName(kind) == nullptr) return BadFilter("unknown run kind \"" + std::string(value.substr(0, 100)) + "\"");
      out->kind = kind;
    } else {
      return BadFilter("unknown key \"" + std::string(Trim(clause.substr(0, eq)).substr(0, 100)) + "\"");
    }
  }
  return Status::Ok();
}

}  // namespace sorter::server
