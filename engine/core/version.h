#pragma once

namespace sorter::engine {
// Bumped whenever results of an unchanged scenario may change.
inline constexpr const char* kEngineVersion = "0.1.0";
}  // namespace sorter::engine
