"""The CSV traces the tools write (fcs_sim's trace_*.csv, fcs_record's one file a topic).

fcs_record's columns are the fields of the topic's IDL struct, named by the generated field
table (idl/gen_fields.py, docs/recording.md): nested members joined by '.', array elements
indexed ("header.step", "x[6]", "delta_cmd_rad[0]"), then "writer"."""
import csv
import struct


def read_csv(path):
    """The rows of a CSV file with a header line, as dicts of strings."""
    with open(path) as f:
        return list(csv.DictReader(f))


def read_csv_text(lines):
    """The rows of CSV text (a list of lines, the header first), as dicts of strings."""
    return list(csv.DictReader(lines))


def exact(a, b):
    """The same double, bit for bit: the traces print doubles that read back to the same bits
    (fcs_sim's %.17g, fcs_record's shortest round trip), so a node set
    that computes what fcs_sim computes writes the very same bits (no tolerance hides a change)."""
    return struct.pack("<d", float(a)) == struct.pack("<d", float(b))
