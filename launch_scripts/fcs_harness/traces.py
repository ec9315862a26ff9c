"""The CSV traces the tools write (fcs_sim's trace_*.csv, fcs_record's one file a topic)."""
import csv
import struct


def read_csv(path):
    """The rows of a CSV file with a header line, as dicts of strings."""
    with open(path) as f:
        return list(csv.DictReader(f))


def exact(a, b):
    """The same double, bit for bit: the traces print %.17g, which round-trips, so a node set
    that computes what fcs_sim computes writes the very same bits (no tolerance hides a change)."""
    return struct.pack("<d", float(a)) == struct.pack("<d", float(b))
