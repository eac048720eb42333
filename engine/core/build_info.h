// What built a binary, for every program's --version: the engine version (bumped when
// results of an unchanged scenario may change) and the git commit of the source tree
// (written at each build by cmake/write_build_info.cmake; "-dirty" with local changes,
// "unknown" outside a git checkout).
#pragma once

#include <string>

#include "engine/core/version.h"

namespace sorter::engine {

const char* BuildCommit();

// "sorterd 0.1.0 (commit 1a2b3c4d5e6f)".
inline std::string VersionLine(const char* program) {
  return std::string(program) + " " + kEngineVersion + " (commit " + BuildCommit() + ")";
}

}  // namespace sorter::engine
