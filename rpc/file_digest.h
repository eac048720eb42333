// The SHA-256 of a file, read in blocks (result files reach hundreds of MB): what
// GetResultFile announces and the HTTP route's ETag is (sorterd), and what sorterctl
// download checks the received bytes against.
#pragma once

#include <cstdint>
#include <string>

#include "storage/status.h"

namespace sorter::rpc {

// Lowercase hex SHA-256 of the file at `path` and its size in bytes.
Status FileSha256Hex(const std::string& path, std::string* hex, int64_t* size);

}  // namespace sorter::rpc
