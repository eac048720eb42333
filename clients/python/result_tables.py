"""Reads a table of a result file (storage/FORMAT.md): one dataset per column, the column
order in the group's "columns" attribute, text columns decoded to str."""
import numpy as np


def read_table(f, path):
    group = f[path]
    columns = [c for c in group.attrs["columns"].split(",") if c]
    table = {}
    for name in columns:
        data = group[name][:]
        if data.dtype.kind in "OS":
            data = np.array([x.decode() if isinstance(x, bytes) else x for x in data])
        table[name] = data
    return table
