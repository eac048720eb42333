// Structured logs for sorterd and sorter-worker: one event per line on stderr, either as a
// JSON object (--log-format json, for log collectors) or as "key=value" text (the
// default, for a terminal). Every line has the time (UTC, milliseconds), the level, the
// process component and the event name; fields follow in the order given.
//
//   {"ts":"2026-12-14T18:20:01.123Z","level":"info","component":"sorterd","event":"lease_expired","job":"j0123"}
//   2026-12-14T18:20:01.123Z info sorterd lease_expired job=j0123
//
// Thread-safe: a line is written with one call, under a mutex, so lines never interleave.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

namespace sorter::rpc {

enum class LogLevel { kDebug, kInfo, kWarn, kError };
enum class LogFormat { kText, kJson };

// Process-wide settings; call once at start-up, before other threads log.
void SetLogComponent(std::string component);  // "sorterd", "worker local-0", ...
void SetLogFormat(LogFormat format);
void SetMinLogLevel(LogLevel level);
// "json" or "text" -> *format; false for anything else.
bool ParseLogFormat(std::string_view name, LogFormat* format);

using LogField = std::pair<std::string_view, std::string>;
void Log(LogLevel level, std::string_view event, std::initializer_list<LogField> fields = {});

// The line Log would write (without the newline); exposed for tests.
std::string FormatLogLine(LogLevel level, std::string_view event, std::initializer_list<LogField> fields,
                          long long unix_ms);

}  // namespace sorter::rpc
