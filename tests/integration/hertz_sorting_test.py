"""One sorting run with Hertz-Mindlin contacts, through sorter-sim (the worker's code).

scenarios/small_sorting_hertz.json at its 6e-6 s step must run and sort: both rates at
least 0.75 (the same scene with the linear law sorts 0.95 / 0.93 on the same arrangement,
and with the arrangement optimised per run the GA's scatter moves a 1.2 s run's rates by up
to 15 points), every particle with a fate accounted for, and the result file's effective
scenario naming the Hertz-Mindlin pair. At the linear law's 2.5e-5 s the engine must refuse
and name the largest step allowed.

usage: hertz_sorting_test.py SORTER_SIM SCENARIO_DIR WORK_DIR
"""
import json
import os
import subprocess
import sys

import h5py


def main():
    sim, scenarios, work = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    path = os.path.join(scenarios, "small_sorting_hertz.json")
    out = os.path.join(work, "hertz.h5")
    run = subprocess.run([sim, "run", path, "--out", out, "--quiet"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    sorting = json.loads(run.stdout)["sorting"]
    rates = {r["particleClass"]: r for r in sorting["rates"]}
    for cls in ("reject", "accept"):
        r = rates[cls]
        parts = sum(int(r.get(k, "0")) for k in ("correct", "wrong", "lost"))
        assert parts == int(r["withFate"]), (cls, r)
        assert int(r["withFate"]) >= 30, (cls, r)
        assert r["rate"] >= 0.75, (cls, r)
    summary = sorting["summary"][0]
    assert int(summary["steps"]) == 200000, summary["steps"]  # 1.2 s / 6e-6 s
    # Hertz-Mindlin is not the fused kernels' law: the run took the sub-model calls, and says so.
    assert summary.get("demKernel") == "sub_models", summary.get("demKernel")
    with h5py.File(out, "r") as h:
        effective = json.loads(h["scenario"][()])
    models = effective["sortingRun"]["dem"]["contactModels"]
    assert models["normal"] == "hertz_mindlin" and models["tangential"] == "mindlin_no_slip", models
    assert effective["sortingRun"]["dem"]["youngModulus"] == 5e7, effective["sortingRun"]["dem"]

    with open(path) as f:
        coarse = json.load(f)
    coarse["sortingRun"]["dem"]["timeStep"] = 2.5e-5
    coarse_path = os.path.join(work, "hertz_coarse.json")
    with open(coarse_path, "w") as f:
        json.dump(coarse, f)
    refused = subprocess.run([sim, "run", coarse_path, "--out", os.path.join(work, "coarse.h5"), "--quiet"],
                             capture_output=True, text=True, timeout=120)
    assert refused.returncode != 0
    assert "resolves the shortest Hertz contact" in refused.stderr, refused.stderr
    assert "use a time step of at most 6.75e-06 s" in refused.stderr, refused.stderr
    # The transport run takes the same DEM settings: small_transport.json with Hertz-Mindlin
    # at 6e-6 s runs, and its particles reach the edge near the linear law's velocity
    # (within 15 %: the contact law changes the chute's and the belt's friction contacts,
    # not the belt speed they approach).
    with open(os.path.join(scenarios, "small_transport.json")) as f:
        transport = json.load(f)
    linear_out = subprocess.run([sim, "run", os.path.join(scenarios, "small_transport.json"), "--out",
                                 os.path.join(work, "linear_transport.h5"), "--quiet"],
                                capture_output=True, text=True, timeout=600)
    assert linear_out.returncode == 0, linear_out.stderr
    transport["transport"]["dem"] = {"timeStep": 6e-6, "contactModels": {"normal": "hertz_mindlin"}}
    transport_path = os.path.join(work, "hertz_transport.json")
    with open(transport_path, "w") as f:
        json.dump(transport, f)
    hertz_out = subprocess.run([sim, "run", transport_path, "--out", os.path.join(work, "hertz_transport.h5"), "--quiet"],
                               capture_output=True, text=True, timeout=600)
    assert hertz_out.returncode == 0, hertz_out.stderr

    def edge_velocity(stdout):
        # Mean over the materials' edge rows, weighted by the clumps that crossed.
        rows = json.loads(stdout)["transport"]["edge"]
        n = sum(int(r["count"]) for r in rows)
        assert n >= 10, rows
        return sum(int(r["count"]) * float(r["meanVelocity"]) for r in rows) / n

    v_linear, v_hertz = edge_velocity(linear_out.stdout), edge_velocity(hertz_out.stdout)
    assert abs(v_hertz / v_linear - 1.0) < 0.15, (v_linear, v_hertz)
    print("hertz sorting: TNR %.3f TPR %.3f, %s steps; coarse step refused; transport edge velocity %.3f m/s "
          "(linear %.3f)" % (rates["reject"]["rate"], rates["accept"]["rate"], summary["steps"], v_hertz, v_linear))


if __name__ == "__main__":
    main()
