"""Python client of the sorter service (sorter.v1 over gRPC, Debian's python3-grpcio).

    from sorter_client import SorterClient, sorting_arrays
    client = SorterClient("127.0.0.1:50051")       # token: $SORTER_TOKEN, or token="..."
    job = client.submit("scenarios/small_sorting.json")
    for update in client.watch(job.id):
        print(update.state, update.progress.fraction)
    arrays = sorting_arrays(client.results(job.id))
    arrays["rates"]["rate"]            # numpy float64 array, one entry per class

The generated stubs (sorter/v1/*_pb2*.py) are made at build time from proto/ by Debian's
protoc and grpc_python_plugin (clients/python/CMakeLists.txt writes them to
<build>/python); put that folder and clients/python on PYTHONPATH.

A server with --auth-config needs the tenant's bearer token: SorterClient(token=...) or
$SORTER_TOKEN, sent as the gRPC metadata "authorization: Bearer <token>"; the HTTP/JSON
API (sorter_client.http.SorterHttpClient) sends the same token as the Authorization header.
"""
from sorter_client.arrays import activation_arrays, convergence_arrays, rows_to_arrays, sorting_arrays, sweep_arrays
from sorter_client.client import JobFailed, SorterClient, auth_metadata, is_terminal
from sorter_client.http import HttpError, SorterHttpClient

__all__ = [
    "SorterClient", "JobFailed", "is_terminal", "auth_metadata", "SorterHttpClient", "HttpError",
    "rows_to_arrays", "sorting_arrays", "sweep_arrays", "activation_arrays", "convergence_arrays",
]
