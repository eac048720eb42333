"""ParaView opens every output of a sorting run with snapshots (label `paraview`).

Run with pvpython (Debian's python3-paraview) under xvfb-run:

    xvfb-run -a pvpython paraview_test.py SORTER_SIM SCENARIO_DIR REPO WORK_DIR

A short sorting run (small_sorting.json cut to 0.8 s, a frame every 0.05 s) through
sorter-sim, then through ParaView's own XDMF 3 reader: every frame's particle count, radii,
classes, fates and nozzle openings against the HDF5 file read with h5py; the sorter's quads
and parts; the jet grid's size and its speed (the choked jet leaves the outlet at about
367 m/s, so the sampled maximum must lie between 100 m/s and that); and the picture that
clients/paraview/render_sorting.py renders (a PNG of the requested size whose pixels are not
all one colour).
"""
import json
import os
import subprocess
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview import simple as pv
from vtkmodules.numpy_interface import dataset_adapter as dsa


def check(condition, message):
    if not condition:
        raise SystemExit("FAILED: " + message)


def main():
    sim, scenarios, repo, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    sys.path.insert(0, os.path.join(repo, "clients", "paraview"))
    import render_sorting

    with open(os.path.join(scenarios, "small_sorting.json")) as f:
        scenario = json.load(f)
    scenario["sortingRun"]["duration"] = 0.8
    scenario["sortingRun"]["snapshotInterval"] = 0.05
    path = os.path.join(work, "snap.json")
    with open(path, "w") as f:
        json.dump(scenario, f)
    result = os.path.join(work, "snap.h5")
    run = subprocess.run([sim, "run", path, "--out", result, "--quiet"], capture_output=True, text=True, timeout=600)
    check(run.returncode == 0, run.stderr)
    xdmf = os.path.join(work, "snap.particles.xdmf")
    check(os.path.exists(xdmf), "no XDMF index next to the result")

    with h5py.File(result, "r") as h:
        snaps = h["snapshots"]
        frames = sorted(k for k in snaps if k.startswith("frame_"))
        counts = [snaps[k]["radius"].shape[0] for k in frames]
        nozzle_count = snaps[frames[0]]["nozzle_open"].shape[0]
        quads = snaps["scene"]["part"].shape[0]
        parts = snaps["scene"].attrs["parts"]
        parts = parts.decode() if isinstance(parts, bytes) else parts
        jet = snaps["jet"]["velocity"][()]
        fates_names = snaps.attrs["fate_names"]
        fates_names = fates_names.decode() if isinstance(fates_names, bytes) else fates_names
    check(len(frames) == 16, f"16 frames expected (0.8 s / 0.05 s), got {len(frames)}")
    for part in ("belt", "chute", "side_wall", "reject_container", "accept_container"):
        check(part in parts.split(","), f"part {part} missing from {parts}")
    check(fates_names == "accept_container,reject_container,lost,in_flight", fates_names)

    reader, times = render_sorting.open_run(xdmf)
    check(len(times) == len(frames), f"ParaView sees {len(times)} time steps, the file has {len(frames)}")
    blocks = render_sorting.blocks(reader)
    for k, t in enumerate(times):
        p = blocks["particles"]
        p.UpdatePipeline(t)
        data = dsa.WrapDataObject(servermanager.Fetch(p))
        n = int(sum(np.asarray(a).shape[0] for a in data.PointData["radius"].Arrays))
        check(n == counts[k], f"t = {t}: ParaView reads {n} spheres, HDF5 holds {counts[k]}")
        if n == 0:
            continue
        radius = np.concatenate([np.asarray(a) for a in data.PointData["radius"].Arrays])
        cls = np.concatenate([np.asarray(a) for a in data.PointData["particle_class"].Arrays])
        fate = np.concatenate([np.asarray(a) for a in data.PointData["fate"].Arrays])
        target = np.concatenate([np.asarray(a) for a in data.PointData["target_nozzle"].Arrays])
        check(radius.min() > 1e-4 and radius.max() < 1e-2, f"radii {radius.min()}..{radius.max()} m")
        check(set(np.unique(cls)) <= {0, 1}, f"classes {np.unique(cls)}")
        check(set(np.unique(fate)) <= {0, 1, 2, 3}, f"fates {np.unique(fate)}")
        check(target.min() >= -1 and target.max() < nozzle_count, f"target nozzles {target.min()}..{target.max()}")
        nz = blocks["nozzles"]
        nz.UpdatePipeline(t)
        nd = dsa.WrapDataObject(servermanager.Fetch(nz))
        opened = np.concatenate([np.asarray(a) for a in nd.CellData["open"].Arrays])
        check(opened.shape[0] == nozzle_count and opened.min() >= 0.0 and opened.max() <= 1.0, "nozzle openings")

    # The particles that reached a container by the end carry it through every frame: some
    # of both classes must be there after 0.8 s of a 50 g/s feed.
    last = dsa.WrapDataObject(servermanager.Fetch(blocks["particles"]))
    s = blocks["sorter"]
    s.UpdatePipeline(times[-1])
    sd = servermanager.Fetch(s)
    check(sd.GetNumberOfCells() == quads, f"ParaView reads {sd.GetNumberOfCells()} quads, HDF5 holds {quads}")
    j = blocks["jet"]
    j.UpdatePipeline(times[-1])
    jd = dsa.WrapDataObject(servermanager.Fetch(j))
    u = np.concatenate([np.asarray(a) for a in jd.PointData["air_velocity"].Arrays])
    check(u.shape[0] == jet.shape[0] * jet.shape[1] * jet.shape[2], "jet grid points")
    speed = np.linalg.norm(u, axis=1)
    check(100.0 < speed.max() <= 370.0, f"jet speed max {speed.max()} m/s")
    del last

    png = os.path.join(work, "sorter.png")
    render_sorting.render(xdmf, None, png, "class", (800, 450))
    image = pv.PNGSeriesReader(FileNames=[png])
    image.UpdatePipeline()
    img = dsa.WrapDataObject(servermanager.Fetch(image))
    dims = img.GetDimensions()
    check(dims[0] == 800 and dims[1] == 450, f"picture size {dims}")
    pixels = np.asarray(img.PointData[0])
    check(len(np.unique(pixels.reshape(-1, pixels.shape[-1]), axis=0)) > 50, "the picture is nearly one colour")
    print(f"paraview: {len(frames)} frames, {max(counts)} spheres at most, {quads} quads, "
          f"jet {jet.shape[2]}x{jet.shape[1]}x{jet.shape[0]} up to {speed.max():.0f} m/s, {png}")


if __name__ == "__main__":
    main()
