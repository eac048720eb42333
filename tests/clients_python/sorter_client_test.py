#!/usr/bin/python3
"""The Python client (clients/python/sorter_client) against a real sorterd with one local
worker: submit scenarios/small_sorting.json, watch it to the end, results as numpy arrays
equal to the messages, the whole nozzle log paged, the server's errors as gRPC codes, and
DeleteResults.

    SORTERD=build/bin/sorterd SORTER_SCENARIOS=scenarios \\
    PYTHONPATH=build/python:clients/python /usr/bin/python3 sorter_client_test.py
"""
import math
import os
import shutil
import tempfile
import unittest

import grpc
import numpy as np

from sorter.v1 import job_pb2
from sorter_client import SorterClient, activation_arrays, sorting_arrays, sweep_arrays
from sorter_client.local_server import LocalServer

SCENARIOS = os.environ.get("SORTER_SCENARIOS", "scenarios")


class SorterClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.data = tempfile.mkdtemp(prefix="sorter-pyclient-")
        cls.server = LocalServer(os.environ["SORTERD"], cls.data, workers=1, http=False).start()
        cls.client = SorterClient(cls.server.grpc_address)
        cls.job = cls.client.submit(os.path.join(SCENARIOS, "small_sorting.json"), label="py client",
                                    request_id="py-client-test")
        cls.updates = list(cls.client.watch(cls.job.id, timeout=120))

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        code = cls.server.stop()
        shutil.rmtree(cls.data, ignore_errors=True)
        assert code == 0, f"sorterd exited {code}"

    def test_watch_ends_succeeded_with_progress_that_never_goes_back(self):
        self.assertEqual(self.updates[-1].state, job_pb2.JOB_STATE_SUCCEEDED)
        fractions = [u.progress.fraction for u in self.updates]
        self.assertEqual(fractions, sorted(fractions))
        self.assertEqual(self.updates[-1].progress.fraction, 1.0)

    def test_submit_is_idempotent_by_request_id(self):
        again = self.client.submit(os.path.join(SCENARIOS, "small_sorting.json"), request_id="py-client-test")
        self.assertEqual(again.id, self.job.id)

    def test_results_as_numpy_arrays_equal_the_messages(self):
        results = self.client.results(self.job.id)
        arrays = sorting_arrays(results)
        rates = arrays["rates"]
        self.assertEqual(list(rates["particle_class"]), [r.particle_class for r in results.sorting.rates])
        self.assertEqual(rates["rate"].dtype, np.float64)
        self.assertEqual(rates["with_fate"].dtype, np.int64)
        for i, r in enumerate(results.sorting.rates):
            self.assertEqual(rates["rate"][i], r.rate)  # exact: the same binary64
            self.assertEqual(rates["correct"][i], r.correct)
        series = arrays["rate_series"]
        self.assertEqual(len(series["time"]), len(results.sorting.rate_series))
        self.assertTrue(np.all(np.diff(series["time"]) > 0))
        self.assertEqual(len(arrays["fates"]["particle"]), len(results.sorting.fates))
        with self.assertRaises(ValueError):
            sweep_arrays(results)

    def test_the_whole_nozzle_log_in_small_pages(self):
        results = self.client.results(self.job.id)
        log = activation_arrays(self.client, self.job.id)
        self.assertEqual(len(log["nozzle"]), results.sorting.nozzle_log_rows)
        self.assertGreater(len(log["nozzle"]), 0)
        paged = list(self.client.activations(self.job.id, page_size=7))
        self.assertEqual([r.particle for r in paged], list(log["particle"]))
        self.assertTrue(np.all(log["effective_end"] >= log["effective_start"]))
        nozzle = int(log["nozzle"][0])
        only = activation_arrays(self.client, self.job.id, nozzle=nozzle)
        self.assertEqual(len(only["nozzle"]), int(np.sum(log["nozzle"] == nozzle)))

    def test_errors_carry_the_servers_codes(self):
        with self.assertRaises(grpc.RpcError) as e:
            self.client.get("no-such-job")
        self.assertEqual(e.exception.code(), grpc.StatusCode.NOT_FOUND)
        with self.assertRaises(grpc.RpcError) as e:
            self.client.submit({"name": "no run kind"})
        self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)

    def test_list_finds_the_job_by_filter(self):
        ids = [j.id for j in self.client.list(filter="kind=sorting AND state=SUCCEEDED")]
        self.assertIn(self.job.id, ids)
        self.assertEqual([j.id for j in self.client.list(filter="state=FAILED")], [])

    def test_download_equals_the_servers_file_and_resumes_a_part(self):
        out = tempfile.mkdtemp(prefix="sorter-pyclient-download-")
        try:
            path = self.client.download(self.job.id, out)
            server_file = os.path.join(self.data, "results", self.job.result_file if self.job.result_file
                                       else self.client.get(self.job.id).result_file)
            with open(path, "rb") as a, open(server_file, "rb") as b:
                whole = b.read()
                self.assertEqual(a.read(), whole)
            # A part holding the first bytes is resumed, not started over.
            os.remove(path)
            with open(path + ".part", "wb") as part:
                part.write(whole[:1000])
            self.assertEqual(self.client.download(self.job.id, path), path)
            with open(path, "rb") as a:
                self.assertEqual(a.read(), whole)
            self.assertFalse(os.path.exists(path + ".part"))
            # A part that is not the file's beginning fails the checksum and is removed.
            os.remove(path)
            with open(path + ".part", "wb") as part:
                part.write(b"x" * 1000)
            with self.assertRaises(ValueError):
                self.client.download(self.job.id, path)
            self.assertFalse(os.path.exists(path + ".part"))
        finally:
            shutil.rmtree(out, ignore_errors=True)

    # Named to run last (unittest orders by name): it removes the files the others read.
    def test_zz_delete_results_removes_the_files_and_keeps_the_record(self):
        job = self.client.delete_results(self.job.id)
        self.assertTrue(job.HasField("results_remove_time"))
        self.assertEqual(job.state, job_pb2.JOB_STATE_SUCCEEDED)
        with self.assertRaises(grpc.RpcError) as e:
            self.client.results(self.job.id)
        self.assertEqual(e.exception.code(), grpc.StatusCode.FAILED_PRECONDITION)
        self.assertIn("were removed at", e.exception.details())


if __name__ == "__main__":
    unittest.main()
