"""Result tables as numpy arrays: one array per column, named as the proto field.

Repeated row messages (SortingRateRow, SweepRow, NozzleLogRow, ...) become a dict
{field name: numpy array}; float fields float64 (NaN kept), integer fields int64, bools
bool, strings numpy unicode arrays. Empty tables give empty arrays of the same dtypes.
"""
import numpy as np
from google.protobuf.descriptor import FieldDescriptor

_DTYPES = {
    FieldDescriptor.TYPE_DOUBLE: np.float64, FieldDescriptor.TYPE_FLOAT: np.float64,
    FieldDescriptor.TYPE_INT64: np.int64, FieldDescriptor.TYPE_UINT64: np.uint64,
    FieldDescriptor.TYPE_INT32: np.int64, FieldDescriptor.TYPE_UINT32: np.int64,
    FieldDescriptor.TYPE_SINT32: np.int64, FieldDescriptor.TYPE_SINT64: np.int64,
    FieldDescriptor.TYPE_BOOL: np.bool_, FieldDescriptor.TYPE_ENUM: np.int64,
}


def rows_to_arrays(rows, descriptor):
    """rows: a sequence of messages of `descriptor`'s type (scalar fields only are taken)."""
    rows = list(rows)
    out = {}
    for field in descriptor.fields:
        if field.label == FieldDescriptor.LABEL_REPEATED or field.type == FieldDescriptor.TYPE_MESSAGE:
            continue
        values = [getattr(r, field.name) for r in rows]
        if field.type == FieldDescriptor.TYPE_STRING:
            out[field.name] = np.array(values, dtype=str)
        else:
            out[field.name] = np.array(values, dtype=_DTYPES.get(field.type, object))
    return out


def _table(results_part, name):
    field = results_part.DESCRIPTOR.fields_by_name[name]
    return rows_to_arrays(getattr(results_part, name), field.message_type)


def sorting_arrays(results):
    """A sorter.v1.Results of a sorting job -> {"summary", "rates", "rate_series", "fates"}."""
    if not results.HasField("sorting"):
        raise ValueError(f"{results.job} holds no sorting result")
    s = results.sorting
    return {name: _table(s, name) for name in ("summary", "rates", "rate_series", "fates")}


def convergence_arrays(results):
    """A sorter.v1.Results of a convergence job -> {"rows", "orders"} (the work-precision table)."""
    if not results.HasField("convergence"):
        raise ValueError(f"{results.job} holds no convergence result")
    c = results.convergence
    return {name: _table(c, name) for name in ("rows", "orders")}


def sweep_arrays(results):
    """A sorter.v1.Results of a sweep -> the sweep table's columns."""
    if not results.HasField("sweep"):
        raise ValueError(f"{results.job} holds no sweep table")
    return _table(results.sweep, "rows")


def activation_arrays(client, job_id, nozzle=None):
    """The whole nozzle log of a sorting job (SorterClient.activations) as columns."""
    from sorter.v1 import sorting_pb2
    return rows_to_arrays(client.activations(job_id, nozzle=nozzle), sorting_pb2.NozzleLogRow.DESCRIPTOR)
