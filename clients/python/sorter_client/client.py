"""SorterClient: submit, get, watch, wait, results, download and the paged nozzle log.

Errors are grpc.RpcError as the server sends them (INVALID_ARGUMENT names the field,
NOT_FOUND also for another tenant's job, UNAUTHENTICATED without a valid token). A bearer
token, when given, goes with every call as the metadata "authorization: Bearer <token>",
the header the server's HTTP API forwards too (sorter_client.http for that API).

Like sorterctl, the client reads its defaults from the environment:
    SORTER_SERVER   host:port of sorterd          (default 127.0.0.1:50051)
    SORTER_TOKEN    the tenant's bearer token      (default: none)
    SORTER_TLS_CA   PEM of the CA of the server certificate: connect with TLS
An argument given to SorterClient wins over the environment; token="" sends no token even
when SORTER_TOKEN is set.
"""
import hashlib
import json
import os

import grpc
from google.protobuf import json_format

from sorter.v1 import job_pb2, scenario_pb2, sorter_service_pb2, sorter_service_pb2_grpc

_TERMINAL = {job_pb2.JOB_STATE_SUCCEEDED, job_pb2.JOB_STATE_FAILED, job_pb2.JOB_STATE_CANCELLED,
             job_pb2.JOB_STATE_DEAD_LETTER}
# Results of long runs hold a row per particle: well above gRPC's 4 MB default.
_MAX_MESSAGE_BYTES = 256 << 20


def is_terminal(job):
    return job.state in _TERMINAL


class JobFailed(RuntimeError):
    """wait() ended with a job that did not succeed."""

    def __init__(self, job):
        state = job_pb2.JobState.Name(job.state)
        super().__init__(f"job {job.id} ended {state}: {job.error.message}")
        self.job = job


def load_scenario(scenario):
    """A sorter.v1.Scenario from a message, a dict, a JSON text or a path to a JSON file."""
    if isinstance(scenario, scenario_pb2.Scenario):
        return scenario
    if isinstance(scenario, dict):
        text = json.dumps(scenario)
    elif isinstance(scenario, (str, os.PathLike)) and os.path.exists(scenario):
        with open(scenario, encoding="utf-8") as f:
            text = f.read()
    else:
        text = str(scenario)
    return json_format.Parse(text, scenario_pb2.Scenario())


def resolve_token(token=None):
    """The bearer token to send: `token` when given (None reads $SORTER_TOKEN; "" is none)."""
    if token is None:
        token = os.environ.get("SORTER_TOKEN", "")
    token = token.strip()
    if any(c in token for c in "\r\n"):
        raise ValueError("the bearer token must be one line")
    return token


def auth_metadata(token=None):
    """gRPC metadata carrying the bearer token (empty without a token)."""
    token = resolve_token(token)
    return (("authorization", f"Bearer {token}"),) if token else ()


def _read(path):
    with open(path, "rb") as f:
        return f.read()


class SorterClient:
    def __init__(self, target=None, token=None, timeout=30.0, channel=None, tls=None, tls_ca=None,
                 tls_cert=None, tls_key=None, tls_server_name=None):
        """target: host:port of sorterd (None: $SORTER_SERVER, else 127.0.0.1:50051);
        token: a bearer token (None: $SORTER_TOKEN; "": none); timeout: seconds per unary
        call (watch has its own). TLS: tls=True checks the server against the system's
        CAs, tls_ca a PEM file of its CA (None: $SORTER_TLS_CA; implies TLS); tls_cert and
        tls_key a client certificate for a server with --tls-client-ca; tls_server_name the
        name to check in the server certificate (default: the target's host)."""
        target = target or os.environ.get("SORTER_SERVER") or "127.0.0.1:50051"
        if tls_ca is None:
            tls_ca = os.environ.get("SORTER_TLS_CA") or None
        options = [("grpc.max_receive_message_length", _MAX_MESSAGE_BYTES)]
        if channel is None:
            if tls or tls_ca or tls_cert:
                if bool(tls_cert) != bool(tls_key):
                    raise ValueError("tls_cert and tls_key go together")
                credentials = grpc.ssl_channel_credentials(
                    root_certificates=_read(tls_ca) if tls_ca else None,
                    private_key=_read(tls_key) if tls_key else None,
                    certificate_chain=_read(tls_cert) if tls_cert else None)
                if tls_server_name:
                    options.append(("grpc.ssl_target_name_override", tls_server_name))
                channel = grpc.secure_channel(target, credentials, options=options)
            else:
                channel = grpc.insecure_channel(target, options=options)
        self.target = target
        self._channel = channel
        self._stub = sorter_service_pb2_grpc.SorterServiceStub(self._channel)
        self._metadata = auth_metadata(token)
        self._timeout = timeout

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def submit(self, scenario, label="", priority=0, request_id=""):
        """Creates a job; returns the sorter.v1.Job at once (QUEUED). A non-empty
        request_id makes the call idempotent: the same id returns the same job."""
        req = sorter_service_pb2.CreateJobRequest(request_id=request_id)
        req.spec.scenario.CopyFrom(load_scenario(scenario))
        req.spec.label = label
        req.spec.priority = priority
        return self._stub.CreateJob(req, timeout=self._timeout, metadata=self._metadata)

    def get(self, job_id):
        return self._stub.GetJob(sorter_service_pb2.GetJobRequest(id=job_id), timeout=self._timeout,
                                 metadata=self._metadata)

    def list(self, filter="", parent="", page_size=0):
        """Every job matching filter (e.g. "state=RUNNING AND kind=sorting"), all pages."""
        token = ""
        while True:
            page = self._stub.ListJobs(
                sorter_service_pb2.ListJobsRequest(page_size=page_size, page_token=token, filter=filter,
                                                   parent=parent),
                timeout=self._timeout, metadata=self._metadata)
            yield from page.jobs
            token = page.next_page_token
            if not token:
                return

    def watch(self, job_id, timeout=None):
        """Yields the job now and on every change of state, stage or progress, until it
        ends (the stream closes) or `timeout` seconds pass (grpc.RpcError
        DEADLINE_EXCEEDED)."""
        yield from self._stub.WatchJob(sorter_service_pb2.WatchJobRequest(id=job_id), timeout=timeout,
                                       metadata=self._metadata)

    def wait(self, job_id, timeout=None, on_update=None):
        """Watches until the job ends; returns it when SUCCEEDED, else raises JobFailed."""
        last = None
        for last in self.watch(job_id, timeout=timeout):
            if on_update:
                on_update(last)
        if last is None or not is_terminal(last):
            last = self.get(job_id)
        if last.state != job_pb2.JOB_STATE_SUCCEEDED:
            raise JobFailed(last)
        return last

    def results(self, job_id):
        return self._stub.GetResults(sorter_service_pb2.GetResultsRequest(id=job_id), timeout=self._timeout,
                                     metadata=self._metadata)

    def delete_results(self, job_id):
        """Removes a finished job's result files (a sweep's with its points'); returns the Job."""
        return self._stub.DeleteResults(sorter_service_pb2.DeleteResultsRequest(id=job_id), timeout=self._timeout,
                                        metadata=self._metadata)

    def download(self, job_id, path, name=""):
        """Writes a finished job's result file (or its file `name`) to `path`, checked.

        `path` is a file, or a folder to write the server's file name into. The bytes go to
        <path>.part first, a part left by an interrupted call is resumed from its size, and
        the file gets its name only when its SHA-256 equals the one the server announced
        (else the part is removed and ValueError raised). Returns the path written.
        """
        if os.path.isdir(path):
            if not name:
                name = self.get(job_id).result_file
            path = os.path.join(path, name)
        part = path + ".part"
        offset = os.path.getsize(part) if os.path.exists(part) else 0
        request = sorter_service_pb2.GetResultFileRequest(id=job_id, name=name, offset=offset)
        header = None
        with open(part, "ab") as out:
            for chunk in self._stub.GetResultFile(request, metadata=self._metadata):
                if chunk.HasField("header"):
                    header = chunk.header
                if chunk.offset != offset:
                    raise ValueError(f"the server sent byte {chunk.offset} where {offset} was due")
                out.write(chunk.data)
                offset += len(chunk.data)
        digest = hashlib.sha256()
        with open(part, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
        if header is None or digest.hexdigest() != header.sha256 or offset != header.size:
            os.remove(part)
            raise ValueError(f"{path}: the bytes received are not the server's file (sha256 {digest.hexdigest()})")
        os.replace(part, path)
        return path

    def activations(self, job_id, nozzle=None, page_size=10000):
        """Every row of a sorting job's nozzle log (optionally one nozzle's), page by page."""
        token = ""
        while True:
            req = sorter_service_pb2.ListActivationsRequest(job=job_id, page_size=page_size, page_token=token)
            if nozzle is not None:
                req.nozzle = nozzle
            page = self._stub.ListActivations(req, timeout=self._timeout, metadata=self._metadata)
            yield from page.rows
            token = page.next_page_token
            if not token:
                return
