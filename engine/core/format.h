// printf-style formatting into a std::string, for the engine's error messages (which name
// a field and its allowed range with numbers). Messages longer than 511 characters are cut.
#pragma once

#include <cstdio>
#include <string>

namespace sorter::engine {

template <typename... Args>
std::string Format(const char* fmt, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace sorter::engine
