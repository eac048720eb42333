#include "clients/sorterctl/job_format.h"

#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <utility>
#include <vector>

#include "clients/sorterctl/number_format.h"
#include "clients/sorterctl/progress_bar.h"
#include "clients/sorterctl/rpc_error.h"
#include "clients/sorterctl/text_table.h"

namespace sorter::cli {
namespace {

std::string ProgressPercent(double fraction) {
  if (!std::isfinite(fraction)) fraction = 0;
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f%%", std::clamp(fraction, 0.0, 1.0) * 100.0);
  return buf;
}

double Seconds(const google::protobuf::Timestamp& from, const google::protobuf::Timestamp& to) {
  return static_cast<double>(to.seconds() - from.seconds()) + (to.nanos() - from.nanos()) * 1e-9;
}

std::string StripPrefix(const std::string& name, std::string_view prefix) {
  return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : name;
}

}  // namespace

bool IsTerminal(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_CANCELLED ||
         state == v1::JOB_STATE_DEAD_LETTER;
}

std::string ShortStateName(v1::JobState state) { return StripPrefix(v1::JobState_Name(state), "JOB_STATE_"); }

std::string StageLabel(v1::JobStage stage) {
  std::string label = StripPrefix(v1::JobStage_Name(stage), "JOB_STAGE_");
  for (char& c : label) c = c == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return label;
}

std::string FormatTimestamp(const google::protobuf::Timestamp& t) {
  if (t.seconds() == 0 && t.nanos() == 0) return "-";
  const std::time_t seconds = static_cast<std::time_t>(t.seconds());
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double JobDurationSeconds(const v1::Job& job) {
  const google::protobuf::Timestamp& end = job.has_end_time() ? job.end_time() : job.update_time();
  const google::protobuf::Timestamp& begin = job.has_start_time() ? job.start_time() : job.create_time();
  return std::max(0.0, Seconds(begin, end));
}

std::string FormatFinalLine(const v1::Job& job) {
  char duration[32];
  std::snprintf(duration, sizeof duration, "%.1f", JobDurationSeconds(job));
  std::string line = "job " + job.id() + " " + v1::JobState_Name(job.state()) + " in " + duration + " s";
  if ((job.state() == v1::JOB_STATE_FAILED || job.state() == v1::JOB_STATE_DEAD_LETTER) && job.has_error()) {
    line += ": " + StatusCodeName(job.error().code()) + ": " + job.error().message();
  }
  if (job.state() == v1::JOB_STATE_DEAD_LETTER) line += " (sorterctl retry " + job.id() + " queues it again)";
  if (!job.cached_from().empty()) line += " (from the result cache: " + job.cached_from() + ")";
  return line;
}

std::string FormatJobDetails(const v1::Job& job) {
  std::vector<std::pair<std::string, std::string>> rows = {
      {"id", job.id()},
      {"state", ShortStateName(job.state()) + " (" + StageLabel(job.stage()) + ")"},
      {"kind", job.run_kind()},
      {"progress", FormatProgressLine(job.progress(), 0)},
      {"label", job.spec().label()},
      {"priority", std::to_string(job.spec().priority())},
      {"scenario", job.spec().scenario().name()},
      {"request id", job.request_id()},
      {"created", FormatTimestamp(job.create_time())},
      {"started", FormatTimestamp(job.start_time())},
      {"ended", FormatTimestamp(job.end_time())},
      {"attempts", std::to_string(job.attempts())},
  };
  if (job.lost_worker_attempts() > 0 || job.failed_run_attempts() > 0) {
    rows.emplace_back("retries", std::to_string(job.lost_worker_attempts()) + " lost worker, " +
                                     std::to_string(job.failed_run_attempts()) + " failed run");
  }
  if (job.has_not_before()) rows.emplace_back("next try", FormatTimestamp(job.not_before()));
  if (!job.cached_from().empty()) rows.emplace_back("cached from", job.cached_from());
  if (!job.parent().empty()) rows.emplace_back("sweep", job.parent() + ", point " + std::to_string(job.point_index()));
  if (!job.result_file().empty()) rows.emplace_back("result file", job.result_file());
  if (job.has_error()) rows.emplace_back("error", StatusCodeName(job.error().code()) + ": " + job.error().message());
  if (job.cancel_requested()) rows.emplace_back("cancel", "requested");

  std::size_t width = 0;
  for (const auto& [label, value] : rows) width = std::max(width, label.size());
  std::string out;
  for (const auto& [label, value] : rows) {
    out += label + ":" + std::string(width - label.size() + 2, ' ') + (value.empty() ? "-" : value) + "\n";
  }
  return out;
}

std::string FormatJobTable(const google::protobuf::RepeatedPtrField<v1::Job>& jobs) {
  if (jobs.empty()) return "no jobs\n";
  TextTable table({{"id", Align::kLeft},
                   {"state", Align::kLeft},
                   {"kind", Align::kLeft},
                   {"progress", Align::kRight},
                   {"created", Align::kLeft},
                   {"label", Align::kLeft}});
  for (const v1::Job& job : jobs) {
    table.AddRow({job.id(), ShortStateName(job.state()), job.run_kind(), ProgressPercent(job.progress().fraction()),
                  FormatTimestamp(job.create_time()), job.spec().label()});
  }
  return table.Render();
}

std::string FormatJobsCsv(const google::protobuf::RepeatedPtrField<v1::Job>& jobs) {
  auto when = [](const google::protobuf::Timestamp& t) {
    return t.seconds() == 0 && t.nanos() == 0 ? std::string() : google::protobuf::util::TimeUtil::ToString(t);
  };
  std::ostringstream out;
  out.precision(17);
  out << "id,state,run_kind,stage,progress,create_time,start_time,end_time,label,result_file,error\n";
  for (const v1::Job& job : jobs) {
    out << CsvText(job.id()) << ',' << v1::JobState_Name(job.state()) << ',' << CsvText(job.run_kind()) << ','
        << v1::JobStage_Name(job.stage()) << ',' << job.progress().fraction() << ',' << when(job.create_time()) << ','
        << when(job.start_time()) << ',' << when(job.end_time()) << ',' << CsvText(job.spec().label()) << ','
        << CsvText(job.result_file()) << ',' << CsvText(job.error().message()) << '\n';
  }
  return out.str();
}

}  // namespace sorter::cli
