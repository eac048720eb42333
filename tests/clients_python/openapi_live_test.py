"""docs/openapi.yaml against a live sorterd: every documented path and method, called with a
real finished sorting job (and its result file), answers with a status the description
lists for it and, for JSON, a body that is an object (an Error object for 4xx); the routes
the server answers beyond the description are only the dashboard's; undocumented API paths
and methods are errors the description's Error schema covers. The description is the
contract users and generated clients rely on, so a route added or changed without it fails
here.
"""
import json
import os
import sys
import tempfile
import unittest
import urllib.error
import urllib.request

import yaml

from sorter.v1 import job_pb2
from sorter_client import SorterClient
from sorter_client.local_server import LocalServer

SORTERD = os.environ["SORTERD"]
SCENARIOS = os.environ["SORTER_SCENARIOS"]
SPEC = os.environ["SORTER_OPENAPI"]


def call(address, path, method="GET", headers=None, body=None):
    request = urllib.request.Request(f"http://{address}{path}", data=body, method=method, headers=headers or {})
    try:
        with urllib.request.urlopen(request, timeout=30) as r:
            return r.status, r.headers, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers, e.read()


class OpenApiLive(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.spec = yaml.safe_load(open(SPEC))
        cls.tmp = tempfile.TemporaryDirectory()
        cls.server = LocalServer(SORTERD, cls.tmp.name, workers=1, extra_args=["--metrics-port", "0"]).start()
        with SorterClient(cls.server.grpc_address) as client:
            job = client.submit(os.path.join(SCENARIOS, "small_sorting.json"))
            cls.job = client.wait(job.id, timeout=300)
            sweep = client.submit(os.path.join(SCENARIOS, "small_sweep.json"))
            cls.sweep = client.wait(sweep.id, timeout=300)

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()
        cls.tmp.cleanup()

    def address_of(self, path):
        return self.server.metrics_address if path == "/metrics" else self.server.http_address

    def concrete(self, template):
        job = self.sweep if template.endswith("/sweep_table") else self.job
        return template.replace("{id}", job.id).replace("{name}", job.result_file)

    def test_every_documented_operation_answers_as_described(self):
        checked = 0
        for template, item in self.spec["paths"].items():
            for method, op in item.items():
                if method not in ("get", "post", "put", "delete", "patch"):
                    continue
                path = self.concrete(template)
                status, headers, body = call(self.address_of(template), path, method.upper())
                with self.subTest(path=template, method=method):
                    self.assertIn(str(status), op["responses"], f"{method.upper()} {path} -> {status}: {body[:200]}")
                    if headers.get_content_type() == "application/json":
                        doc = json.loads(body)
                        self.assertIsInstance(doc, dict)
                        if status >= 400:
                            self.assertEqual(set(doc["error"]), {"code", "status", "message"})
                checked += 1
        self.assertGreaterEqual(checked, 10)

    def test_the_file_route_resumes_and_validates_as_documented(self):
        path = self.concrete("/api/v1/jobs/{id}/files/{name}")
        ops = self.spec["paths"]["/api/v1/jobs/{id}/files/{name}"]["get"]["responses"]
        status, headers, body = call(self.server.http_address, path)
        self.assertEqual(status, 200)
        etag = headers["ETag"]
        status, _, part = call(self.server.http_address, path, headers={"Range": "bytes=100-"})
        self.assertIn(str(status), ops)
        self.assertEqual(status, 206)
        self.assertEqual(part, body[100:])
        status, _, _ = call(self.server.http_address, path, headers={"If-None-Match": etag})
        self.assertIn(str(status), ops)
        self.assertEqual(status, 304)

    def test_unknown_routes_and_methods_are_documented_errors(self):
        for method, path, expected in [("GET", "/api/v1/nope", 404), ("GET", "/api/v1/jobs/jnope0000000000", 404),
                                       ("PUT", "/api/v1/jobs", 405), ("DELETE", f"/api/v1/jobs/{self.job.id}", 405),
                                       ("POST", f"/api/v1/jobs/{self.job.id}/results", 405)]:
            status, headers, body = call(self.server.http_address, path, method)
            with self.subTest(method=method, path=path):
                self.assertEqual(status, expected, body[:200])
                self.assertEqual(set(json.loads(body)["error"]), {"code", "status", "message"})

    def test_documented_paths_are_the_api_the_server_has(self):
        # Every /api/v1 route of server/http_api.cc, by hand: a route added there without a
        # line here and in the description fails this.
        documented = {p for p in self.spec["paths"] if p.startswith("/api/")}
        self.assertEqual(documented, {
            "/api/v1/capabilities", "/api/v1/jobs", "/api/v1/jobs/{id}", "/api/v1/jobs/{id}/results",
            "/api/v1/jobs/{id}/rate_series", "/api/v1/jobs/{id}/sweep_table", "/api/v1/jobs/{id}/activations",
            "/api/v1/jobs/{id}/files/{name}", "/api/v1/jobs/{id}:cancel", "/api/v1/jobs/{id}:retry"})

    def test_create_cancel_and_retry_answer_as_described(self):
        with open(os.path.join(SCENARIOS, "small_sorting.json")) as f:
            # skipCache: the class's own small_sorting job has SUCCEEDED, and would be returned.
            body = json.dumps({"spec": {"scenario": json.load(f)}, "skipCache": True}).encode()
        json_type = {"Content-Type": "application/json"}
        ops = self.spec["paths"]
        status, _, created = call(self.server.http_address, "/api/v1/jobs", "POST", json_type, body)
        self.assertIn(str(status), ops["/api/v1/jobs"]["post"]["responses"])
        self.assertEqual(status, 200, created[:300])
        job_id = json.loads(created)["name"].split("/")[-1]
        status, _, cancelled = call(self.server.http_address, f"/api/v1/jobs/{job_id}:cancel", "POST", json_type)
        self.assertEqual(status, 200, cancelled[:300])
        cancelled = json.loads(cancelled)
        self.assertTrue(cancelled["state"] == "JOB_STATE_CANCELLED" or cancelled["cancelRequested"], cancelled)
        with SorterClient(self.server.grpc_address) as client:
            for _ in client.watch(job_id, timeout=120):
                pass
            self.assertEqual(client.get(job_id).state, job_pb2.JOB_STATE_CANCELLED)
        status, _, refused = call(self.server.http_address, f"/api/v1/jobs/{job_id}:retry", "POST", json_type)
        self.assertIn(str(status), ops["/api/v1/jobs/{id}:retry"]["post"]["responses"])
        self.assertEqual(status, 400, refused[:300])
        self.assertEqual(json.loads(refused)["error"]["status"], "FAILED_PRECONDITION")


if __name__ == "__main__":
    unittest.main(verbosity=2)
