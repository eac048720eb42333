#!/usr/bin/python3
"""Bearer tokens from the Python client and the dashboard against a real sorterd with
--auth-config (two tenants, no workers: the jobs stay queued, which is all tenancy needs):

- SorterClient(token=...) and $SORTER_TOKEN send "authorization: Bearer ..." metadata; no
  or a bad token is UNAUTHENTICATED, another tenant's job NOT_FOUND;
- SorterHttpClient sends the same token on the HTTP/JSON API: 401 without it, 404 for
  another tenant's job; /metrics needs none and names no job or tenant;
- the dashboard in headless Chromium (when installed) with a token given once as
  ?token=... shows the tenant's job, and without one says that a token is needed.

    SORTERD=build/bin/sorterd SORTER_SCENARIOS=scenarios \\
    PYTHONPATH=build/python:clients/python /usr/bin/python3 auth_client_test.py
"""
import json
import os
import shutil
import subprocess
import tempfile
import unittest
from unittest import mock

import grpc

from sorter_client import HttpError, SorterClient, SorterHttpClient
from sorter_client.local_server import LocalServer

SCENARIOS = os.environ.get("SORTER_SCENARIOS", "scenarios")
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def hash_token(token):
    out = subprocess.run([os.environ["SORTERD"], "--hash-token", "-"], input=token + "\n", capture_output=True,
                         text=True, check=True)
    return out.stdout.strip()


def browse(url):
    out = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                          "--virtual-time-budget=8000", "--dump-dom", url],
                         capture_output=True, text=True, timeout=45)
    return out.stdout


class AuthClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.data = tempfile.mkdtemp(prefix="sorter-pyauth-")
        config = os.path.join(cls.data, "auth.json")
        with open(config, "w", encoding="utf-8") as f:
            json.dump({"tenants": [{"name": "alice", "tokenSha256": [hash_token("alice-secret")]},
                                   {"name": "bob", "tokenSha256": [hash_token("bob-secret")]}]}, f)
        cls.server = LocalServer(os.environ["SORTERD"], os.path.join(cls.data, "server"), workers=0,
                                 extra_args=["--auth-config", config]).start()
        with SorterClient(cls.server.grpc_address, token="alice-secret") as alice:
            cls.job = alice.submit(os.path.join(SCENARIOS, "small_sorting.json"), label="alice's job")

    @classmethod
    def tearDownClass(cls):
        code = cls.server.stop()
        shutil.rmtree(cls.data, ignore_errors=True)
        assert code == 0, f"sorterd exited {code}"

    def assertCode(self, call, code):
        with self.assertRaises(grpc.RpcError) as e:
            call()
        self.assertEqual(e.exception.code(), code, e.exception.details())

    def test_the_token_argument_names_the_tenant(self):
        with SorterClient(self.server.grpc_address, token="alice-secret") as alice:
            self.assertEqual(alice.get(self.job.id).spec.label, "alice's job")
            self.assertIn(self.job.id, [j.id for j in alice.list()])
        with SorterClient(self.server.grpc_address, token="bob-secret") as bob:
            self.assertCode(lambda: bob.get(self.job.id), grpc.StatusCode.NOT_FOUND)
            self.assertNotIn(self.job.id, [j.id for j in bob.list()])

    def test_sorter_token_from_the_environment_and_an_explicit_empty_token(self):
        with mock.patch.dict(os.environ, {"SORTER_TOKEN": "alice-secret", "SORTER_SERVER": self.server.grpc_address}):
            with SorterClient() as client:
                self.assertEqual(client.get(self.job.id).id, self.job.id)
            with SorterClient(token="") as client:  # "" = no token, whatever the environment says
                self.assertCode(lambda: client.get(self.job.id), grpc.StatusCode.UNAUTHENTICATED)

    def test_no_or_a_bad_token_is_unauthenticated(self):
        with mock.patch.dict(os.environ, {}, clear=False):
            os.environ.pop("SORTER_TOKEN", None)
            with SorterClient(self.server.grpc_address) as client:
                self.assertCode(lambda: client.get(self.job.id), grpc.StatusCode.UNAUTHENTICATED)
        with SorterClient(self.server.grpc_address, token="wrong") as client:
            self.assertCode(lambda: client.get(self.job.id), grpc.StatusCode.UNAUTHENTICATED)
        with self.assertRaises(ValueError):
            SorterClient(self.server.grpc_address, token="two\nlines")

    def test_http_api_with_the_same_token(self):
        base = "http://" + self.server.http_address
        self.assertEqual(SorterHttpClient(base, token="alice-secret").job(self.job.id)["id"], self.job.id)
        self.assertIn(self.job.id, [j["id"] for j in SorterHttpClient(base, token="alice-secret").jobs()])
        with mock.patch.dict(os.environ, {"SORTER_TOKEN": "alice-secret"}):
            self.assertEqual(SorterHttpClient(base).job(self.job.id)["state"], "JOB_STATE_QUEUED")
        for token, status, code in (("", 401, "UNAUTHENTICATED"), ("wrong", 401, "UNAUTHENTICATED"),
                                    ("bob-secret", 404, "NOT_FOUND")):
            with self.assertRaises(HttpError) as e:
                SorterHttpClient(base, token=token).job(self.job.id)
            self.assertEqual((e.exception.status, e.exception.code), (status, code), token)

    def test_metrics_need_no_token_and_name_no_job_or_tenant(self):
        text = SorterHttpClient("http://" + self.server.http_address, token="").metrics()
        self.assertIn('sorter_jobs{state="queued"}', text)
        for secret in (self.job.id, "alice", "bob", "alice's job"):
            self.assertNotIn(secret, text)

    @unittest.skipUnless(CHROMIUM, "chromium is not installed")
    def test_dashboard_sends_the_token_it_was_given(self):
        base = "http://" + self.server.http_address + "/"
        dom = browse(base + "?token=alice-secret#/")
        self.assertIn(f'data-job="{self.job.id}"', dom)
        self.assertIn("token set", dom)
        dom = browse(base + "?token=bob-secret#/")
        self.assertNotIn(f'data-job="{self.job.id}"', dom)
        dom = browse(base + "#/")
        self.assertNotIn(f'data-job="{self.job.id}"', dom)
        self.assertIn("needs a bearer token", dom)


if __name__ == "__main__":
    unittest.main()
