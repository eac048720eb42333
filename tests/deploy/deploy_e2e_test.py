#!/usr/bin/python3
"""The observability and remote-worker setup of docker/ on real processes, on loopback:

- a sorterd with --log-format json, --metrics-port and one local worker runs a small
  sorting job; its /metrics scrape is parsed by the rules of the text format 0.0.4, read
  by Debian's python3-prometheus-client parser with the same samples (and checked by
  `promtool check metrics` when Debian's prometheus is installed) and its
  numbers checked: job gauges, creates by result, the duration histogram, the worker's
  sphere-steps rate; every log line of sorterd and its worker is a JSON object with ts,
  level, component and event;
- the compose/Kubernetes arrangement without containers: docker/make-dev-secrets.sh
  makes the CA, certificate, tokens and auth config; sorterd serves TLS with them and no
  local workers; a separate sorter-worker connects with --tls-ca and --token-file (as
  in compose.yaml) and runs a job submitted with the tenant token over TLS. A worker with
  a wrong token leases nothing.

    SORTERD=build/bin/sorterd SORTER_WORKER=build/bin/sorter-worker SORTER_REPO=. \\
    PYTHONPATH=build/python:clients/python /usr/bin/python3 tests/deploy/deploy_e2e_test.py
"""
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
import time
import unittest
import urllib.error
import urllib.request

from prometheus_client.parser import text_string_to_metric_families
from sorter.v1 import job_pb2
from sorter_client import SorterClient
from sorter_client.local_server import LocalServer

REPO = os.environ.get("SORTER_REPO", ".")
SCENARIO = os.path.join(REPO, "scenarios", "small_sorting.json")
PROMTOOL = shutil.which("promtool")

METRIC_NAME = r"[a-zA-Z_:][a-zA-Z0-9_:]*"
LABEL = r'[a-zA-Z_][a-zA-Z0-9_]*="(?:[^"\\\n]|\\[\\"n])*"'
SAMPLE = re.compile(rf"^({METRIC_NAME})(\{{(?:{LABEL}(?:,{LABEL})*)?\}})? (\S+)(?: (-?\d+))?$")
FAMILY_SUFFIXES = {"histogram": ("_bucket", "_sum", "_count"), "summary": ("_sum", "_count", "")}


def parse_exposition(text):
    """{(name, frozenset(labels)): value} of a text-format scrape, and {family: type};
    raises AssertionError naming the line on anything the format does not allow."""
    samples, types, helps = {}, {}, set()
    assert text.endswith("\n"), "the exposition must end with a line feed"
    for n, line in enumerate(text.split("\n")[:-1], 1):
        if line.startswith("# HELP "):
            name = line.split(" ", 3)[2]
            assert re.fullmatch(METRIC_NAME, name), f"line {n}: bad name in HELP: {line}"
            assert name not in helps, f"line {n}: HELP twice for {name}"
            helps.add(name)
        elif line.startswith("# TYPE "):
            parts = line.split(" ")
            assert len(parts) == 4 and parts[3] in ("counter", "gauge", "histogram", "summary", "untyped"), \
                f"line {n}: bad TYPE line: {line}"
            assert parts[2] not in types, f"line {n}: TYPE twice for {parts[2]}"
            assert not any(k[0] == parts[2] for k in samples), f"line {n}: TYPE after samples of {parts[2]}"
            types[parts[2]] = parts[3]
        elif line.startswith("#"):
            continue
        else:
            m = SAMPLE.match(line)
            assert m, f"line {n}: not a sample line: {line!r}"
            name, labels, value = m.group(1), m.group(2) or "", m.group(3)
            family = name
            for fam, kind in types.items():
                if any(name == fam + s for s in FAMILY_SUFFIXES.get(kind, ())):
                    family = fam
            assert family in types, f"line {n}: sample of {name} without a TYPE before it"
            if types[family] == "counter":
                assert name.endswith("_total"), f"line {n}: counter {name} must end in _total"
            pairs = frozenset(re.findall(r'([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\]|\\.)*)"', labels))
            key = (name, pairs)
            assert key not in samples, f"line {n}: the same series twice: {line}"
            v = float(value.replace("+Inf", "inf").replace("-Inf", "-inf"))
            samples[key] = v
    for fam, kind in types.items():
        if kind == "histogram":
            series = {}
            for (name, labels), v in samples.items():
                if name == fam + "_bucket":
                    le = dict(labels)["le"]
                    rest = frozenset((k, x) for k, x in labels if k != "le")
                    series.setdefault(rest, []).append((float(le.replace("+Inf", "inf")), v))
            for rest, buckets in series.items():
                buckets.sort()
                counts = [c for _, c in buckets]
                assert counts == sorted(counts), f"{fam}{dict(rest)}: buckets are not cumulative"
                assert math.isinf(buckets[-1][0]), f"{fam}{dict(rest)}: no +Inf bucket"
                assert samples[(fam + "_count", rest)] == counts[-1], f"{fam}{dict(rest)}: _count != +Inf bucket"
                assert (fam + "_sum", rest) in samples, f"{fam}{dict(rest)}: no _sum"
    return samples, types


def value(samples, name, **labels):
    return samples.get((name, frozenset(labels.items())))


def get(url, headers=None):
    req = urllib.request.Request(url, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=10) as res:
            return res.status, res.headers.get("Content-Type"), res.read().decode("utf-8")
    except urllib.error.HTTPError as e:
        return e.code, e.headers.get("Content-Type"), e.read().decode("utf-8")


class MetricsAndLogs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sorter-deploy-e2e-")
        cls.log_path = os.path.join(cls.tmp, "sorterd.log")
        cls.log = open(cls.log_path, "w", encoding="utf-8")
        cls.server = LocalServer(os.environ["SORTERD"], os.path.join(cls.tmp, "data"), workers=1, http=True,
                                 extra_args=["--log-format", "json", "--metrics-port", "0", "--worker-threads", "2"],
                                 stderr=cls.log).start()
        cls.client = SorterClient(cls.server.grpc_address, token="")
        job = cls.client.submit(SCENARIO, label="metrics", request_id="deploy-e2e")
        cls.client.submit(SCENARIO, label="metrics", request_id="deploy-e2e")  # a repeat
        cls.job = cls.client.wait(job.id, timeout=120)
        cls.creates = 2
        cls.scrape_status, cls.content_type, cls.text = get(f"http://{cls.server.metrics_address}/metrics")
        cls.client.close()
        cls.exit_code = cls.server.stop()
        cls.log.close()
        with open(cls.log_path, encoding="utf-8") as f:
            cls.log_lines = [line for line in f.read().split("\n") if line]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_sorterd_exits_cleanly(self):
        self.assertEqual(self.exit_code, 0)

    def test_prometheus_client_reads_the_same_samples(self):
        # Debian's python3-prometheus-client, the parser a Python scraper would use, reads
        # every series with the value and labels the strict reading above finds.
        samples, types = parse_exposition(self.text)
        theirs, kinds = {}, {}
        for family in text_string_to_metric_families(self.text):
            kinds[family.name] = family.type
            for sample in family.samples:
                theirs[(sample.name, frozenset(sample.labels.items()))] = sample.value
        self.assertEqual(set(theirs), set(samples))
        for key, v in samples.items():
            self.assertTrue(theirs[key] == v or (math.isnan(v) and math.isnan(theirs[key])), key)
        self.assertEqual(kinds.get("sorter_job_duration_seconds"), "histogram")
        self.assertEqual(kinds.get("sorter_jobs"), "gauge")
        # The library names a counter family without its _total suffix.
        self.assertEqual(kinds.get("sorter_creates"), "counter")
        self.assertGreaterEqual(len(theirs), 10)

    def test_scrape_is_the_text_format(self):
        self.assertEqual(self.scrape_status, 200)
        self.assertEqual(self.content_type, "text/plain; version=0.0.4; charset=utf-8")
        samples, types = parse_exposition(self.text)
        for family, kind in (("sorter_jobs", "gauge"), ("sorter_job_duration_seconds", "histogram"),
                             ("sorter_lease_expiries_total", "counter"), ("sorter_job_retries_total", "counter"),
                             ("sorter_dead_letters_total", "counter"), ("sorter_creates_total", "counter"),
                             ("sorter_worker_sphere_steps_per_second", "gauge"), ("sorter_build_info", "gauge"),
                             ("sorter_uptime_seconds", "gauge"), ("process_start_time_seconds", "gauge")):
            self.assertEqual(types.get(family), kind, family)

    @unittest.skipUnless(PROMTOOL, "promtool (Debian's prometheus) is not installed")
    def test_promtool_accepts_the_scrape(self):
        run = subprocess.run([PROMTOOL, "check", "metrics"], input=self.text, capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stdout + run.stderr)

    def test_values_after_one_job(self):
        samples, _ = parse_exposition(self.text)
        self.assertEqual(self.job.state, job_pb2.JOB_STATE_SUCCEEDED)
        self.assertEqual(value(samples, "sorter_jobs", state="succeeded"), 1)
        self.assertEqual(value(samples, "sorter_jobs", state="queued"), 0)
        self.assertEqual(value(samples, "sorter_jobs", state="running"), 0)
        self.assertEqual(value(samples, "sorter_job_store_up"), 1)
        self.assertEqual(value(samples, "sorter_lease_expiries_total"), 0)
        self.assertEqual(value(samples, "sorter_dead_letters_total"), 0)
        # Every CreateJob answer is counted once, in one of the three results.
        creates = {r: value(samples, "sorter_creates_total", result=r) for r in ("new", "repeated", "cache_hit")}
        self.assertEqual(sum(creates.values()), self.creates, creates)
        self.assertEqual(creates["new"], 1, creates)
        self.assertEqual(creates["repeated"], 1, creates)
        count = value(samples, "sorter_job_duration_seconds_count", kind="sorting", state="succeeded")
        self.assertEqual(count, 1)
        total = value(samples, "sorter_job_duration_seconds_sum", kind="sorting", state="succeeded")
        wall = self.job.end_time.ToMicroseconds() - self.job.start_time.ToMicroseconds()
        self.assertAlmostEqual(total, wall * 1e-6, delta=0.01)
        self.assertGreater(value(samples, "sorter_uptime_seconds"), 0)
        self.assertEqual(value(samples, "sorter_build_info", version="0.1.0", engine_version="0.1.0"), 1)

    def test_the_worker_reported_its_engine_throughput(self):
        samples, _ = parse_exposition(self.text)
        rates = {dict(labels)["worker"]: v for (name, labels), v in samples.items()
                 if name == "sorter_worker_sphere_steps_per_second"}
        self.assertIn("local-0", rates, self.text)
        self.assertGreater(rates["local-0"], 0)

    def test_no_job_id_or_label_in_the_metrics(self):
        self.assertNotIn(self.job.id, self.text)
        self.assertNotIn("deploy-e2e", self.text)

    def test_every_log_line_is_a_json_event(self):
        self.assertTrue(self.log_lines)
        events = []
        for line in self.log_lines:
            try:
                event = json.loads(line)
            except ValueError:
                self.fail(f"not a JSON log line: {line!r}")
            for key in ("ts", "level", "component", "event"):
                self.assertIn(key, event, line)
            self.assertRegex(event["ts"], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z$")
            self.assertIn(event["level"], ("debug", "info", "warn", "error"))
            events.append((event["component"], event["event"]))
        for expected in (("sorterd", "grpc_listening"), ("sorterd", "http_listening"),
                         ("sorterd", "local_worker_started"), ("worker local-0", "worker_started"),
                         ("sorterd", "shutting_down"), ("sorterd", "stopped")):
            self.assertIn(expected, events)


class RemoteWorkerWithTlsAndToken(unittest.TestCase):
    def test_compose_arrangement_on_loopback(self):
        tmp = tempfile.mkdtemp(prefix="sorter-deploy-tls-")
        try:
            self._run(tmp)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def _run(self, tmp):
        secrets = os.path.join(tmp, "secrets")
        subprocess.run(["bash", os.path.join(REPO, "docker", "make-dev-secrets.sh"), secrets], check=True,
                       capture_output=True)
        read = lambda name: open(os.path.join(secrets, name), encoding="utf-8").read()  # noqa: E731
        # The auth config's hashes are those sorterd computes of the tokens.
        for token_file, section in (("worker-token", "workers"), ("nightly-token", "tenants")):
            hashed = subprocess.run([os.environ["SORTERD"], "--hash-token", "-"], input=read(token_file),
                                    capture_output=True, text=True, check=True).stdout.strip()
            self.assertIn(hashed, read("auth.json"), section)
        log = open(os.path.join(tmp, "sorterd.log"), "w", encoding="utf-8")
        server = LocalServer(os.environ["SORTERD"], os.path.join(tmp, "data"), workers=0, http=False, stderr=log,
                             extra_args=["--auth-config", os.path.join(secrets, "auth.json"),
                                         "--tls-cert", os.path.join(secrets, "tls.crt"),
                                         "--tls-key", os.path.join(secrets, "tls.key"),
                                         "--log-format", "json"]).start()
        workers = []
        try:
            port = server.grpc_address.rsplit(":", 1)[1]
            target = "127.0.0.1:" + port
            bad_token = os.path.join(tmp, "bad-token")
            with open(bad_token, "w", encoding="utf-8") as f:
                f.write("not-the-worker-token\n")
            env = dict(os.environ, SORTER_WORKER_ID="remote-bad")
            workers.append(subprocess.Popen(
                [os.environ["SORTER_WORKER"], "--server", target, "--tls-ca", os.path.join(secrets, "ca.crt"),
                 "--token-file", bad_token, "--log-format", "json"], env=env, stderr=subprocess.PIPE, text=True))
            client = SorterClient(target, token=read("nightly-token"), tls_ca=os.path.join(secrets, "ca.crt"))
            job = client.submit(SCENARIO, label="remote")
            time.sleep(2)  # the bad worker tries meanwhile, and leases nothing
            self.assertEqual(client.get(job.id).state, job_pb2.JOB_STATE_QUEUED)
            env = dict(os.environ, SORTER_WORKER_ID="remote-1")
            workers.append(subprocess.Popen(
                [os.environ["SORTER_WORKER"], "--server", target, "--tls-ca", os.path.join(secrets, "ca.crt"),
                 "--token-file", os.path.join(secrets, "worker-token"), "--threads", "2", "--max-jobs", "1",
                 "--log-format", "json"], env=env, stderr=subprocess.PIPE, text=True))
            done = client.wait(job.id, timeout=120)
            self.assertEqual(done.state, job_pb2.JOB_STATE_SUCCEEDED)
            self.assertEqual(workers[1].wait(timeout=30), 0, "the worker exits after --max-jobs 1")
            client.close()
        finally:
            for w in workers:
                if w.poll() is None:
                    w.terminate()
                w.wait(timeout=30)
            logs = [w.stderr.read() for w in workers]
            for w in workers:
                w.stderr.close()
            self.assertEqual(server.stop(), 0)
            log.close()
        events = [[json.loads(line) for line in text.split("\n") if line.strip()] for text in logs]
        # The bad worker was refused (16 = UNAUTHENTICATED) and never leased; the good one
        # logged under its SORTER_WORKER_ID.
        refused = [e for e in events[0] if e["event"] == "lease_failed"]
        self.assertTrue(refused, logs[0])
        self.assertEqual(refused[0]["code"], "16")
        self.assertEqual(refused[0]["component"], "worker remote-bad")
        self.assertIn(("worker remote-1", "worker_started"), [(e["component"], e["event"]) for e in events[1]])


if __name__ == "__main__":
    unittest.main()
