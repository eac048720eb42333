"""python3 -m sorter_client (or the `sorter-client` script): the client from a shell.

    python3 -m sorter_client submit SCENARIO.json [--watch] [--results] [--label L] [--priority P]
    python3 -m sorter_client watch ID [--format text|json]
    python3 -m sorter_client download ID [--out DIR_OR_FILE] [--name FILE]
    python3 -m sorter_client results ID [--format text|json]

--server (default $SORTER_SERVER, else 127.0.0.1:50051) and --token (default $SORTER_TOKEN)
as for sorterctl. JSON is protobuf's mapping in lowerCamelCase, as sorterctl and the HTTP
API print it. Exit codes as sorterctl's: 0 done (SUCCEEDED), 1 the job failed, 2 bad
usage, 3 cancelled, 4 an RPC error (its code and message on stderr).
"""
import argparse
import json
import sys

import grpc
from google.protobuf import json_format

from sorter_client.arrays import rows_to_arrays
from sorter_client.client import SorterClient, is_terminal
from sorter.v1 import job_pb2

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_CANCELLED, EXIT_RPC = 0, 1, 2, 3, 4


def _json(message, indent=2):
    return json_format.MessageToJson(message, including_default_value_fields=True, indent=indent)


def _exit_for(job):
    if job.state == job_pb2.JOB_STATE_SUCCEEDED:
        return EXIT_OK
    if job.state == job_pb2.JOB_STATE_CANCELLED:
        return EXIT_CANCELLED
    return EXIT_FAILED


def _progress_line(job):
    state = job_pb2.JobState.Name(job.state).removeprefix("JOB_STATE_").lower()
    detail = job.progress.detail
    return f"{job.id} {state} {100 * job.progress.fraction:5.1f}%" + (f" {detail}" if detail else "")


def _watch(client, job_id, as_json, out, err):
    last = None
    for last in client.watch(job_id):
        if as_json:
            out.write(_json(last, indent=None) + "\n")
            out.flush()
        else:
            err.write(_progress_line(last) + "\n")
            err.flush()
    if last is None or not is_terminal(last):
        last = client.get(job_id)
    return last


def _print_results(results, as_json, out):
    if as_json:
        out.write(_json(results) + "\n")
        return
    # Every repeated table of the result kind, as columns (sorter_client.arrays).
    kind = results.WhichOneof("result")
    body = getattr(results, kind) if kind else None
    out.write(f"{results.job}: {kind or 'no result'}; HDF5 {results.result_file}\n")
    if body is None:
        return
    for field, value in body.ListFields():
        if field.label != field.LABEL_REPEATED or field.message_type is None or not len(value):
            continue
        columns = rows_to_arrays(value, field.message_type)
        names = list(columns)
        out.write(f"\n{field.name} ({len(value)} rows)\n")
        out.write("  ".join(names) + "\n")
        for k in range(min(len(value), 50)):
            out.write("  ".join(_cell(columns[n][k]) for n in names) + "\n")
        if len(value) > 50:
            out.write(f"... {len(value) - 50} more rows (--format json for all)\n")


def _cell(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m sorter_client", description=__doc__.split("\n\n")[0])
    parser.add_argument("--server", default=None, help="host:port of sorterd (default $SORTER_SERVER)")
    parser.add_argument("--token", default=None, help="bearer token (default $SORTER_TOKEN)")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("submit", help="queue a job from a scenario file")
    p.add_argument("scenario")
    p.add_argument("--label", default="")
    p.add_argument("--priority", type=int, default=0)
    p.add_argument("--watch", action="store_true", help="follow it to its end")
    p.add_argument("--results", action="store_true", help="print its results when it succeeded (implies --watch)")
    p.add_argument("--format", choices=["text", "json"], default="text")
    p = sub.add_parser("watch", help="follow a job to its end")
    p.add_argument("id")
    p.add_argument("--format", choices=["text", "json"], default="text",
                   help="text: progress lines on stderr; json: every update as one JSON line on stdout")
    p = sub.add_parser("download", help="a finished job's result file, SHA-256 checked, resumable")
    p.add_argument("id")
    p.add_argument("--out", default=".", help="folder (the server's file name) or file path")
    p.add_argument("--name", default="", help="another file of the job (nozzle log, snapshots, XDMF)")
    p = sub.add_parser("results", help="a finished job's result tables")
    p.add_argument("id")
    p.add_argument("--format", choices=["text", "json"], default="text")
    args = parser.parse_args(argv)
    out, err = sys.stdout, sys.stderr
    try:
        with SorterClient(args.server, token=args.token) as client:
            if args.command == "submit":
                job = client.submit(args.scenario, label=args.label, priority=args.priority)
                out.write(job.id + "\n")
                if not (args.watch or args.results):
                    return EXIT_OK
                last = _watch(client, job.id, False, out, err)
                if args.results and last.state == job_pb2.JOB_STATE_SUCCEEDED:
                    _print_results(client.results(job.id), args.format == "json", out)
                return _exit_for(last)
            if args.command == "watch":
                return _exit_for(_watch(client, args.id, args.format == "json", out, err))
            if args.command == "download":
                path = client.download(args.id, args.out, name=args.name)
                out.write(path + "\n")
                return EXIT_OK
            if args.command == "results":
                _print_results(client.results(args.id), args.format == "json", out)
                return EXIT_OK
    except grpc.RpcError as e:
        err.write(f"sorter_client: {e.code().name}: {e.details()}\n")
        return EXIT_RPC
    except (OSError, ValueError) as e:
        err.write(f"sorter_client: {e}\n")
        return EXIT_FAILED
    return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
