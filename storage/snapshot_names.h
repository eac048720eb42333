// Names inside /snapshots shared by the snapshot writer, its scene part and the XDMF
// index (storage/FORMAT.md, "Particle snapshots").
#pragma once

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace sorter::storage {

// "frame_000003": zero-padded, so name order is frame order.
inline std::string SnapshotFrameName(size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06zu", index);
  return buf;
}

inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

inline std::vector<std::string> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

}  // namespace sorter::storage
