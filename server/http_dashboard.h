// The dashboard's files (server/dashboard/), compiled into the binary at build time by
// server/dashboard/embed_assets.cmake, so sorterd serves them without reading any file
// and nothing is fetched at run time.
#pragma once

#include <string_view>

namespace sorter::server {

struct DashboardAsset {
  std::string_view path;          // "/index.html", "/app.js", ...
  std::string_view content_type;  // e.g. "text/html; charset=utf-8"
  std::string_view body;
};

// The file served at `path`; "/" is "/index.html". nullptr when there is none.
const DashboardAsset* FindDashboardAsset(std::string_view path);

}  // namespace sorter::server
