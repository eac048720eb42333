#include "clients/sorterctl/download_command.h"

#include <grpcpp/client_context.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "clients/sorterctl/progress_bar.h"
#include "clients/sorterctl/rpc_error.h"
#include "rpc/file_digest.h"

namespace sorter::cli {
namespace {

namespace fs = std::filesystem;

std::string MegaBytes(int64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

// The byte counter as a progress line, through the same bar and redraw rules as `watch`.
class ByteProgress {
 public:
  ByteProgress(const Console& console, const std::string& name) : console_(console), policy_(console.err_is_tty), name_(name) {}

  void Update(int64_t done, int64_t total, bool last) {
    if (!policy_.ShouldDraw(name_, RedrawPolicy::Clock::now()) && !last) return;
    v1::Progress p;
    p.set_fraction(total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
    p.set_detail(name_ + " " + MegaBytes(done) + " of " + MegaBytes(total));
    p.set_eta_seconds(-1);
    if (console_.err_is_tty) {
      const std::size_t width = std::max<std::size_t>(console_.err_width, 2) - 1;
      console_.err << '\r' << FormatProgressLine(p, width) << "\x1b[K" << (last ? "\n" : "") << std::flush;
    } else {
      console_.err << FormatProgressLine(p, 0) << '\n' << std::flush;
    }
  }

 private:
  const Console& console_;
  RedrawPolicy policy_;
  std::string name_;
};

}  // namespace

int RunDownload(Stub& stub, const DownloadOptions& options, const Console& console) {
  // The file's name first (the part to resume is named after it): the result file's from
  // the job unless one is given.
  std::string name = options.name;
  if (name.empty()) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    v1::GetJobRequest request;
    request.set_id(options.job);
    v1::Job job;
    if (const grpc::Status s = stub.GetJob(&context, request, &job); !s.ok()) {
      return ReportRpcError(console.err, "GetJob", s);
    }
    name = job.result_file();
    if (name.empty()) {
      console.err << "sorterctl: job " << job.id() << " has no result file (it is " << v1::JobState_Name(job.state())
                  << ")\n";
      return exit_code::kFailed;
    }
  }
  if (name.find('/') != std::string::npos || name == "." || name == "..") {
    console.err << "sorterctl: --name: must be a file name, got " << name << '\n';
    return exit_code::kUsage;
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  const fs::path final_path = fs::path(options.out_dir) / name;
  const fs::path part_path = fs::path(options.out_dir) / (name + ".part");
  const int64_t resume_from = fs::exists(part_path, ec) ? static_cast<int64_t>(fs::file_size(part_path, ec)) : 0;

  grpc::ClientContext context;  // no deadline: a large file takes as long as it takes
  v1::GetResultFileRequest request;
  request.set_id(options.job);
  request.set_name(options.name);
  request.set_offset(resume_from);
  auto reader = stub.GetResultFile(&context, request);
  std::ofstream out(part_path, std::ios::binary | std::ios::app);
  if (!out) {
    context.TryCancel();
    reader->Finish();
    console.err << "sorterctl: cannot write " << part_path.string() << '\n';
    return exit_code::kFailed;
  }
  v1::ResultFileHeader header;
  int64_t written = resume_from;
  ByteProgress progress(console, name);
  for (v1::ResultFileChunk chunk; reader->Read(&chunk);) {
    if (chunk.has_header()) header = chunk.header();
    if (chunk.offset() != written) {
      context.TryCancel();
      reader->Finish();
      console.err << "sorterctl: the server sent byte " << chunk.offset() << " where " << written << " was due\n";
      return exit_code::kFailed;
    }
    out.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
    written += static_cast<int64_t>(chunk.data().size());
    progress.Update(written, header.size(), false);
  }
  out.close();
  const grpc::Status status = reader->Finish();
  if (!status.ok()) {
    // A part that the server says lies past the end cannot be resumed: start over next time.
    if (status.error_code() == grpc::StatusCode::OUT_OF_RANGE) fs::remove(part_path, ec);
    return ReportRpcError(console.err, "GetResultFile", status);
  }
  progress.Update(written, header.size(), true);
  std::string sha;
  int64_t size = 0;
  if (Status s = rpc::FileSha256Hex(part_path.string(), &sha, &size); !s.ok() || sha != header.sha256() ||
                                                                     size != header.size()) {
    fs::remove(part_path, ec);
    console.err << "sorterctl: " << name << ": the bytes received (" << size << ", sha256 " << sha
                << ") are not the server's (" << header.size() << ", sha256 " << header.sha256()
                << "); removed, run again\n";
    return exit_code::kFailed;
  }
  fs::rename(part_path, final_path, ec);
  if (ec) {
    console.err << "sorterctl: cannot rename " << part_path.string() << ": " << ec.message() << '\n';
    return exit_code::kFailed;
  }
  console.out << final_path.string() << "  sha256 " << sha << '\n';
  return exit_code::kOk;
}

}  // namespace sorter::cli
