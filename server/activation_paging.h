// ListActivations' paging over the nozzle log of a result file (storage/nozzle_log_file.h):
// the page tokens and one page. The service class only resolves the job and its file.
//
// A token says where the next page starts in the log and how many matching rows earlier
// pages returned, so that the last page has no next token even when a nozzle filter
// leaves rows unmatched after it. It also names the job and the filter it was made for:
// "a1:<job id>:<nozzle or *>:<next row>:<rows returned>". Tokens are opaque to clients; a
// token from another job or filter, or one that does not parse, is INVALID_ARGUMENT.
#pragma once

#include <cstdint>
#include <string>

#include "sorter/v1/sorter_service.pb.h"
#include "storage/status.h"

namespace sorter::server {

inline constexpr int kDefaultActivationPageSize = 1000;
inline constexpr int kMaxActivationPageSize = 10000;

struct ActivationPagePosition {
  int64_t next_row = 0;  // first log row the page scans
  int64_t returned = 0;  // matching rows returned by earlier pages
};

// nozzle < 0: no filter.
std::string EncodeActivationPageToken(const std::string& job_id, int nozzle, const ActivationPagePosition& at);
// An empty token is the first page.
Status DecodeActivationPageToken(const std::string& token, const std::string& job_id, int nozzle,
                                 ActivationPagePosition* at);

// The request's own fields: page_size in [0, 10000], nozzle >= 0 when set, a token that
// decodes for `job_id`. INVALID_ARGUMENT naming the field.
Status CheckListActivationsRequest(const v1::ListActivationsRequest& request, const std::string& job_id);

// One page from the file at `result_path` (request already checked). FailedPrecondition
// when the file has no nozzle log; InvalidArgument when the token points past the log.
Status ListActivationsPage(const std::string& result_path, const std::string& job_id,
                           const v1::ListActivationsRequest& request, v1::ListActivationsResponse* response);

}  // namespace sorter::server
