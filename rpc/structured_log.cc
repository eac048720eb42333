#include "rpc/structured_log.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>

namespace sorter::rpc {
namespace {

struct LogSettings {
  std::mutex mu;
  std::string component = "sorter";
  LogFormat format = LogFormat::kText;
  LogLevel min_level = LogLevel::kInfo;
};

LogSettings& Settings() {
  static LogSettings* settings = new LogSettings();  // never destroyed: threads may log at exit
  return *settings;
}

const char* LevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
  }
  return "info";
}

void AppendJsonString(std::string_view s, std::string* out) {
  out->push_back('"');
  for (char c : s) {
    switch (c) {
      case '"': out->append("\\\""); break;
      case '\\': out->append("\\\\"); break;
      case '\n': out->append("\\n"); break;
      case '\r': out->append("\\r"); break;
      case '\t': out->append("\\t"); break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out->append(buf);
        } else {
          out->push_back(c);
        }
    }
  }
  out->push_back('"');
}

// Text values with spaces, quotes or '=' are quoted so that a line still splits into fields.
void AppendTextValue(std::string_view s, std::string* out) {
  const bool plain = !s.empty() && s.find_first_of(" \t\n\"=") == std::string_view::npos;
  if (plain) {
    out->append(s);
  } else {
    AppendJsonString(s, out);
  }
}

std::string UtcTimestamp(long long unix_ms) {
  const std::time_t seconds = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(unix_ms % 1000));
  return buf;
}

}  // namespace

void SetLogComponent(std::string component) {
  std::lock_guard lock(Settings().mu);
  Settings().component = std::move(component);
}

void SetLogFormat(LogFormat format) {
  std::lock_guard lock(Settings().mu);
  Settings().format = format;
}

void SetMinLogLevel(LogLevel level) {
  std::lock_guard lock(Settings().mu);
  Settings().min_level = level;
}

bool ParseLogFormat(std::string_view name, LogFormat* format) {
  if (name == "json") {
    *format = LogFormat::kJson;
    return true;
  }
  if (name == "text") {
    *format = LogFormat::kText;
    return true;
  }
  return false;
}

std::string FormatLogLine(LogLevel level, std::string_view event, std::initializer_list<LogField> fields,
                          long long unix_ms) {
  LogSettings& settings = Settings();
  std::string line;
  if (settings.format == LogFormat::kJson) {
    line = "{\"ts\":\"" + UtcTimestamp(unix_ms) + "\",\"level\":\"" + LevelName(level) + "\",\"component\":";
    AppendJsonString(settings.component, &line);
    line.append(",\"event\":");
    AppendJsonString(event, &line);
    for (const LogField& f : fields) {
      line.push_back(',');
      AppendJsonString(f.first, &line);
      line.push_back(':');
      AppendJsonString(f.second, &line);
    }
    line.push_back('}');
  } else {
    line = UtcTimestamp(unix_ms) + " " + LevelName(level) + " ";
    AppendTextValue(settings.component, &line);
    line.push_back(' ');
    line.append(event);
    for (const LogField& f : fields) {
      line.push_back(' ');
      line.append(f.first);
      line.push_back('=');
      AppendTextValue(f.second, &line);
    }
  }
  return line;
}

void Log(LogLevel level, std::string_view event, std::initializer_list<LogField> fields) {
  LogSettings& settings = Settings();
  const long long unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count();
  std::lock_guard lock(settings.mu);
  if (level < settings.min_level) return;
  std::string line = FormatLogLine(level, event, fields, unix_ms);
  line.push_back('\n');
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

}  // namespace sorter::rpc
