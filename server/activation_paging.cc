#include "server/activation_paging.h"

#include <charconv>
#include <vector>

#include "storage/nozzle_log_file.h"

namespace sorter::server {
namespace {

constexpr std::string_view kTokenVersion = "a1";

std::vector<std::string_view> Split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t at = s.find(sep, start);
    parts.push_back(s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

bool ParseCount(std::string_view text, int64_t* out) {
  if (text.empty() || text.size() > 18) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return ec == std::errc() && end == text.data() + text.size() && *out >= 0;
}

std::string FilterText(int nozzle) { return nozzle < 0 ? "*" : std::to_string(nozzle); }

Status BadToken(const std::string& why) { return Status::InvalidArgument("page_token: " + why); }

}  // namespace

std::string EncodeActivationPageToken(const std::string& job_id, int nozzle, const ActivationPagePosition& at) {
  return std::string(kTokenVersion) + ":" + job_id + ":" + FilterText(nozzle) + ":" + std::to_string(at.next_row) +
         ":" + std::to_string(at.returned);
}

Status DecodeActivationPageToken(const std::string& token, const std::string& job_id, int nozzle,
                                 ActivationPagePosition* at) {
  *at = ActivationPagePosition{};
  if (token.empty()) return Status::Ok();
  const std::vector<std::string_view> parts = Split(token, ':');
  if (parts.size() != 5 || parts[0] != kTokenVersion || !ParseCount(parts[3], &at->next_row) ||
      !ParseCount(parts[4], &at->returned)) {
    return BadToken("not a token of ListActivations");
  }
  if (parts[1] != job_id) return BadToken("made for another job");
  if (parts[2] != FilterText(nozzle)) {
    return BadToken("made for another nozzle filter (" + std::string(parts[2]) + "); repeat the request's nozzle");
  }
  if (at->returned > at->next_row) return BadToken("inconsistent");
  return Status::Ok();
}

Status CheckListActivationsRequest(const v1::ListActivationsRequest& r, const std::string& job_id) {
  if (r.page_size() < 0 || r.page_size() > kMaxActivationPageSize) {
    return Status::InvalidArgument("page_size: must be in [0, 10000] (0 = 1000), got " + std::to_string(r.page_size()));
  }
  if (r.has_nozzle() && r.nozzle() < 0) {
    return Status::InvalidArgument("nozzle: must be >= 0 (nozzles are numbered from 0 along y), got " +
                                   std::to_string(r.nozzle()));
  }
  ActivationPagePosition at;
  return DecodeActivationPageToken(r.page_token(), job_id, r.has_nozzle() ? r.nozzle() : -1, &at);
}

Status ListActivationsPage(const std::string& result_path, const std::string& job_id,
                           const v1::ListActivationsRequest& r, v1::ListActivationsResponse* resp) {
  const int nozzle = r.has_nozzle() ? r.nozzle() : -1;
  ActivationPagePosition at;
  if (Status s = DecodeActivationPageToken(r.page_token(), job_id, nozzle, &at); !s.ok()) return s;
  storage::NozzleLogReader reader;
  if (Status s = reader.Open(result_path); !s.ok()) {
    if (s.code() == Status::Code::kNotFound) {
      return Status::FailedPrecondition("job " + job_id + " has no nozzle log in its result");
    }
    return s;
  }
  const int64_t total = nozzle < 0 ? reader.rows() : reader.RowsOfNozzle(nozzle);
  if (at.next_row > reader.rows() || at.returned > total) return BadToken("points past the end of the log");
  const int page_size = r.page_size() == 0 ? kDefaultActivationPageSize : r.page_size();
  int64_t next = 0;
  if (Status s = reader.Read(at.next_row, page_size, nozzle, resp->mutable_rows(), &next); !s.ok()) return s;
  const ActivationPagePosition after{next, at.returned + resp->rows_size()};
  resp->set_total_rows(total);
  if (after.next_row < reader.rows() && after.returned < total) {
    resp->set_next_page_token(EncodeActivationPageToken(job_id, nozzle, after));
  }
  return Status::Ok();
}

}  // namespace sorter::server
