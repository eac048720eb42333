#include "clients/sorterctl/activations_command.h"

#include <grpcpp/client_context.h>

#include "clients/sorterctl/rpc_error.h"
#include "clients/sorterctl/sorting_format.h"

namespace sorter::cli {

int RunActivations(Stub& stub, const GlobalOptions& global, const ActivationsOptions& options, const Console& console) {
  v1::ListActivationsRequest request;
  request.set_job(options.job);
  request.set_page_size(options.page_size);
  if (options.nozzle) request.set_nozzle(*options.nozzle);
  bool first = true;
  while (true) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + global.rpc_timeout);
    v1::ListActivationsResponse page;
    const grpc::Status status = stub.ListActivations(&context, request, &page);
    if (!status.ok()) return ReportRpcError(console.err, "ListActivations", status);
    if (first) {
      if (options.csv) {
        console.out << ActivationsCsvHeader();
      } else {
        console.out << "nozzle log of " << options.job << ": " << page.total_rows() << " rows"
                    << (options.nozzle ? " of nozzle " + std::to_string(*options.nozzle) : std::string()) << "\n"
                    << ActivationsTableHeader();
      }
      first = false;
    }
    console.out << (options.csv ? FormatActivationsCsvRows(page.rows()) : FormatActivationsTableRows(page.rows()));
    // A server that repeats its token would loop forever; stop instead.
    if (page.next_page_token().empty() || page.next_page_token() == request.page_token()) break;
    request.set_page_token(page.next_page_token());
  }
  console.out << std::flush;
  return exit_code::kOk;
}

}  // namespace sorter::cli
