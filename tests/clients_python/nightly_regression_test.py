#!/usr/bin/python3
"""The nightly sweep script (clients/python/nightly_sweep.py): the regression rule on
hand-made tables, and end to end on loopback with scenarios/small_sweep.json against a
real sorterd: the dated report (HTML, PNGs, CSV), exit 0 against an equal previous night,
exit 2 when the previous night's rates were better by more than the threshold, exit 1
when the server is not there.

    SORTERD=build/bin/sorterd SORTER_SCENARIOS=scenarios SORTER_CLIENTS=clients/python \\
    PYTHONPATH=build/python:clients/python /usr/bin/python3 nightly_regression_test.py
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from sorter_client import regression
from sorter_client.local_server import LocalServer

SCENARIOS = os.environ.get("SORTER_SCENARIOS", "scenarios")
SCRIPT = os.path.join(os.environ.get("SORTER_CLIENTS", "clients/python"), "nightly_sweep.py")


def row(v, tnr, tpr, state="SUCCEEDED", valves="instantaneous"):
    r = {k: 0.0 for k in regression.CSV_FIELDS}
    r.update(child_job="jobs/x", belt_velocity=v, mass_flow=0.05, mixture="", model="tracking", valve_mode=valves,
             state=state, tnr=tnr, tpr=tpr)
    return r


class RegressionRule(unittest.TestCase):
    def test_a_fall_beyond_the_threshold_is_a_regression_and_one_within_is_not(self):
        before = [row(1.1, 0.90, 0.95), row(1.5, 0.80, 0.97)]
        regs, _ = regression.compare([row(1.1, 0.86, 0.95), row(1.5, 0.80, 0.90)], before, 0.05)
        self.assertEqual(len(regs), 1)  # 1.1: TNR fell 0.04 (allowed); 1.5: TPR fell 0.07
        self.assertIn("belt_velocity=1.5", regs[0])
        self.assertIn("TPR", regs[0])

    def test_improvements_nan_rates_and_changed_grids_are_not_regressions(self):
        before = [row(1.1, 0.90, float("nan")), row(2.0, 0.9, 0.9)]
        regs, notes = regression.compare([row(1.1, 0.99, 0.10), row(1.3, 0.1, 0.1)], before, 0.05)
        self.assertEqual(regs, [])
        self.assertEqual(len(notes), 2)  # 1.3 new, 2.0 gone

    def test_a_point_that_fails_tonight_is_a_regression(self):
        regs, _ = regression.compare([row(1.1, math.nan, math.nan, state="FAILED")], [row(1.1, 0.9, 0.9)], 0.05)
        self.assertEqual(len(regs), 1)
        self.assertIn("FAILED", regs[0])

    def test_csv_round_trips_exactly_and_the_previous_report_is_the_latest_earlier(self):
        d = tempfile.mkdtemp()
        try:
            for date in ("2026-01-01", "2026-01-03", "2026-01-05"):
                os.makedirs(os.path.join(d, date))
                regression.write_csv(os.path.join(d, date, regression.CSV_NAME), [row(1.1, 0.1 + 0.2, 2 / 3)])
            os.makedirs(os.path.join(d, "2026-01-04"))  # no CSV: a night that did not finish
            self.assertEqual(regression.previous_csv(d, "2026-01-05"), os.path.join(d, "2026-01-03", "sweep.csv"))
            self.assertIsNone(regression.previous_csv(d, "2026-01-01"))
            back = regression.read_csv(os.path.join(d, "2026-01-01", "sweep.csv"))
            self.assertEqual(back[0]["tnr"], 0.1 + 0.2)
            self.assertEqual(back[0]["tpr"], 2 / 3)
        finally:
            shutil.rmtree(d)


class NightlyEndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.data = tempfile.mkdtemp(prefix="sorter-nightly-")
        cls.reports = os.path.join(cls.data, "reports")
        cls.server = LocalServer(os.environ["SORTERD"], os.path.join(cls.data, "server"), workers=2, http=False,
                                 extra_args=["--worker-threads", "1"]).start()

    @classmethod
    def tearDownClass(cls):
        code = cls.server.stop()
        shutil.rmtree(cls.data, ignore_errors=True)
        assert code == 0, f"sorterd exited {code}"

    def nightly(self, date, server=None, request_id="nightly-test"):
        # One request_id for every night of this test: the sweep runs once and each later
        # "night" re-attaches to it (the script's idempotent create), which keeps the test short.
        return subprocess.run([sys.executable, SCRIPT, "--server", server or self.server.grpc_address,
                               "--scenario", os.path.join(SCENARIOS, "small_sweep.json"), "--reports", self.reports,
                               "--date", date, "--request-id", request_id, "--timeout", "240"],
                              capture_output=True, text=True, timeout=300)

    def test_report_then_no_regression_then_regression(self):
        first = self.nightly("2026-03-01")
        self.assertEqual(first.returncode, 0, first.stderr)
        out = os.path.join(self.reports, "2026-03-01")
        for name in ("report.html", "tnr_tpr.png", "lost.png", "sweep.csv"):
            self.assertGreater(os.path.getsize(os.path.join(out, name)), 0, name)
        with open(os.path.join(out, "sweep.csv"), newline="") as f:
            table = list(csv.DictReader(f))
        self.assertEqual(len(table), 4)  # the 2 x 2 grid of small_sweep.json
        self.assertTrue(all(r["state"] == "SUCCEEDED" for r in table))
        with open(os.path.join(out, "report.html"), encoding="utf-8") as f:
            self.assertIn("No earlier report", f.read())

        same = self.nightly("2026-03-02")
        self.assertEqual(same.returncode, 0, same.stdout + same.stderr)
        with open(os.path.join(self.reports, "2026-03-02", "report.html"), encoding="utf-8") as f:
            self.assertIn("No regression against", f.read())

        # Make the previous night (03-02) better by 0.2 on every finite TNR: tonight falls.
        prev = os.path.join(self.reports, "2026-03-02", "sweep.csv")
        rows = regression.read_csv(prev)
        for r in rows:
            if math.isfinite(r["tnr"]):
                r["tnr"] += 0.2
        regression.write_csv(prev, rows)
        worse = self.nightly("2026-03-03")
        self.assertEqual(worse.returncode, 2, worse.stdout + worse.stderr)
        self.assertIn("REGRESSION:", worse.stdout)
        with open(os.path.join(self.reports, "2026-03-03", "report.html"), encoding="utf-8") as f:
            self.assertIn("regression(s)", f.read())

    def test_no_server_is_exit_1(self):
        # A port nothing listens on (the test server's own port + 1 is not guaranteed
        # free, so use the discard port on loopback, which no test binds).
        gone = self.nightly("2026-04-01", server="127.0.0.1:9", request_id="nightly-gone")
        self.assertEqual(gone.returncode, 1, gone.stdout + gone.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.reports, "2026-04-01")))


if __name__ == "__main__":
    unittest.main()
