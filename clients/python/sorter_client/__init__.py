"""Python client of the sorter service (sorter.v1 over gRPC, Debian's python3-grpcio).

    from sorter_client import SorterClient, sorting_arrays
    client = SorterClient("127.0.0.1:50051")
    job = client.submit("scenarios/small_sorting.json")
    for update in client.watch(job.id):
        print(update.state, update.progress.fraction)
    arrays = sorting_arrays(client.results(job.id))
    arrays["rates"]["rate"]            # numpy float64 array, one entry per class

The generated stubs (sorter/v1/*_pb2*.py) are made at build time from proto/ by Debian's
protoc and grpc_python_plugin (clients/python/CMakeLists.txt writes them to
<build>/python); put that folder and clients/python on PYTHONPATH.
"""
from sorter_client.arrays import activation_arrays, convergence_arrays, rows_to_arrays, sorting_arrays, sweep_arrays
from sorter_client.client import JobFailed, SorterClient, is_terminal

__all__ = [
    "SorterClient", "JobFailed", "is_terminal",
    "rows_to_arrays", "sorting_arrays", "sweep_arrays", "activation_arrays", "convergence_arrays",
]
