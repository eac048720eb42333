#include "clients/sorterctl/watch_job.h"

#include <grpcpp/client_context.h>

#include <algorithm>
#include <memory>

#include "clients/sorterctl/job_format.h"
#include "clients/sorterctl/progress_bar.h"
#include "clients/sorterctl/proto_json.h"

namespace sorter::cli {
namespace {

// Draws the progress of the updates RedrawPolicy lets through: in place on a terminal, as
// separate lines otherwise.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(const Console& console) : console_(console), policy_(console.err_is_tty) {}

  void Update(const v1::Job& job) {
    v1::Progress progress = job.progress();
    if (progress.detail().empty()) progress.set_detail(StageLabel(job.stage()));
    // An unset ETA reads 0: unknown until the job has made progress.
    if (job.state() == v1::JOB_STATE_QUEUED || (progress.fraction() <= 0 && progress.eta_seconds() == 0)) {
      progress.set_eta_seconds(-1);
    }
    const bool terminal = IsTerminal(job.state());
    const std::string key = v1::JobStage_Name(job.stage()) + "|" + StageText(progress.detail());
    const bool draw = policy_.ShouldDraw(key, RedrawPolicy::Clock::now());

    if (console_.err_is_tty) {
      // The last state is always drawn so that the bar stays on screen at its final value.
      if (!draw && !terminal) return;
      const std::size_t width = std::max<std::size_t>(console_.err_width, 2) - 1;  // no wrap
      console_.err << '\r' << FormatProgressLine(progress, width) << "\x1b[K" << std::flush;
      line_open_ = true;
    } else if (draw && !terminal) {
      console_.err << FormatProgressLine(progress, 0) << '\n' << std::flush;
    }
  }

  // Ends the redrawn line, before anything else is written.
  void End() {
    if (line_open_) console_.err << '\n' << std::flush;
    line_open_ = false;
  }

 private:
  const Console& console_;
  RedrawPolicy policy_;
  bool line_open_ = false;
};

}  // namespace

int ExitCodeForJob(const v1::Job& job) {
  switch (job.state()) {
    case v1::JOB_STATE_SUCCEEDED:
      return exit_code::kOk;
    case v1::JOB_STATE_CANCELLED:
      return exit_code::kCancelled;
    default:
      return exit_code::kFailed;
  }
}

namespace {

// Reads the stream to its end, handing every update to `on_update`; then reports a broken
// stream. `after_stream` runs between the stream's end and any report.
template <typename OnUpdate, typename AfterStream>
WatchOutcome ReadWatch(v1::SorterService::StubInterface& stub, const std::string& id, const Console& console,
                       OnUpdate on_update, AfterStream after_stream) {
  WatchOutcome outcome;
  grpc::ClientContext context;  // no deadline: a run may take hours
  v1::WatchJobRequest request;
  request.set_id(id);
  std::unique_ptr<grpc::ClientReaderInterface<v1::Job>> reader = stub.WatchJob(&context, request);
  v1::Job job;
  while (reader->Read(&job)) {
    on_update(job);
    outcome.job = job;
    if (IsTerminal(job.state())) outcome.finished = true;
  }
  const grpc::Status status = reader->Finish();
  after_stream();
  if (!outcome.finished) {
    if (!status.ok()) {
      outcome.exit_code = ReportRpcError(console.err, "WatchJob", status);
    } else {
      console.err << "sorterctl: WatchJob: the stream ended before job " << id
                  << " finished; run `sorterctl watch " << id << "` again\n";
      outcome.exit_code = exit_code::kTransport;
    }
    return outcome;
  }
  outcome.exit_code = ExitCodeForJob(outcome.job);
  return outcome;
}

}  // namespace

WatchOutcome WatchToEndAsJsonLines(v1::SorterService::StubInterface& stub, const std::string& id,
                                   const Console& console) {
  return ReadWatch(
      stub, id, console, [&](const v1::Job& job) { console.out << ToJsonLine(job) << std::flush; }, [] {});
}

WatchOutcome WatchToEnd(v1::SorterService::StubInterface& stub, const std::string& id, const Console& console,
                        std::ostream& final_line) {
  ProgressDisplay display(console);
  WatchOutcome outcome = ReadWatch(
      stub, id, console, [&](const v1::Job& job) { display.Update(job); }, [&] { display.End(); });
  if (!outcome.finished) return outcome;
  final_line << FormatFinalLine(outcome.job) << '\n' << std::flush;
  return outcome;
}

}  // namespace sorter::cli
