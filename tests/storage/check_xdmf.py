"""Checks an XDMF index against its HDF5 file: well-formed XML, a temporal collection of
Polyvertex grids, and every DataItem naming an existing dataset with the stated dimensions
and number type. Exit 0 when all hold; prints the first problem otherwise.
Usage: check_xdmf.py FILE.xdmf EXPECTED_FRAMES"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py

TYPES = {("Float", "8"): "f8", ("UInt", "4"): "u4", ("Int", "4"): "i4"}


def main(path, expected_frames):
    root = ET.parse(path).getroot()
    assert root.tag == "Xdmf" and root.get("Version") == "3.0", "root"
    collection = root.find("Domain/Grid")
    assert collection.get("GridType") == "Collection" and collection.get("CollectionType") == "Temporal", "collection"
    grids = collection.findall("Grid")
    assert len(grids) == expected_frames, f"{len(grids)} frames, expected {expected_frames}"
    times = []
    for grid in grids:
        times.append(float(grid.find("Time").get("Value")))
        topo = grid.find("Topology")
        n = int(topo.get("NodesPerElement"))
        assert topo.get("TopologyType") == "Polyvertex", "topology"
        names = {a.get("Name") for a in grid.findall("Attribute")}
        assert names == {"radius", "velocity", "clump_id", "material"}, names
        for item in grid.iter("DataItem"):
            file_name, dataset = item.text.strip().split(":", 1)
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            with h5py.File(os.path.join(os.path.dirname(path), file_name), "r") as f:
                d = f[dataset]
                assert d.shape == dims, f"{dataset}: shape {d.shape} vs {dims}"
                assert d.shape[0] == n, f"{dataset}: {d.shape[0]} points vs {n}"
                want = TYPES[(item.get("NumberType"), item.get("Precision"))]
                assert d.dtype.str.endswith(want), f"{dataset}: {d.dtype} vs {want}"
    assert times == sorted(times), "times not ascending"
    print("ok", len(grids), "frames")


if __name__ == "__main__":
    try:
        main(sys.argv[1], int(sys.argv[2]))
    except Exception as e:  # noqa: BLE001 - any failure is the answer
        print("FAIL", repr(e))
        sys.exit(1)
