#!/usr/bin/env python3
"""Writes the hand-made seeds of the fuzz targets (checked in; rerun after a format change).

validation/: inputs in fuzz_validation.cpp's byte format (fuzz_bytes.hpp): a config
flag byte, then operations (op byte % 7) whose values are a mode byte plus payload.
config/: a selector byte (file index, % the number of fuzzed files) then YAML that
probes the loader's parser edges. The shipped files themselves need no seed here:
fuzz_config writes them at start (FCS_FUZZ_WRITE_SEEDS).
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
SENSOR, ESTIMATE, COMMAND, REFERENCE, TIME, STREAM, NAMES = range(7)
SPECIAL = {"zero": 0, "negzero": 1, "bound": 2, "negbound": 3, "past": 4, "negpast": 5, "inf": 6, "neginf": 7,
           "nan": 8, "max": 9, "denorm": 10, "negdenorm": 11}


def scaled(fraction):  # mode 1: scale * int16 / 16384
    return bytes([1]) + struct.pack("<h", int(fraction * 16384))


def special(name):  # mode 2
    return bytes([2, SPECIAL[name]])


def raw(x):  # mode 0: the double's bits
    return bytes([0]) + struct.pack("<d", x)


def sensor(values=None):
    values = values or [scaled(0.5)] * 15
    return bytes([SENSOR]) + b"".join(values)


def stream(seq_delta, stamp_delta, now_delta, check_age=True, accept=True):
    return (bytes([STREAM, 1]) + struct.pack("<b", seq_delta) + bytes([1]) + struct.pack("<h", stamp_delta) +
            bytes([1]) + struct.pack("<i", now_delta) + bytes([int(check_age), int(accept)]))


def stream_raw(seq, stamp, now, check_age=True, accept=True):
    return (bytes([STREAM, 0]) + struct.pack("<Q", seq) + bytes([0]) + struct.pack("<Q", stamp) + bytes([0]) +
            struct.pack("<q", now) + bytes([int(check_age), int(accept)]))


VALIDATION = {
    "sensor_valid": b"\0" + sensor(),
    "sensor_nan_alpha": b"\0" + sensor([special("nan")] + [scaled(0.5)] * 14),
    "sensor_at_bounds": b"\0" + sensor([special("bound"), special("negbound")] * 7 + [special("zero")]),
    "sensor_just_past": b"\0" + sensor([special("past")] + [scaled(0.1)] * 14),
    "sensor_fuzzed_config": b"\1" + b"".join(scaled(0.7) for _ in range(13)) + sensor(),
    "estimate_valid": b"\0" + bytes([ESTIMATE]) + scaled(0.2) * 17,
    "estimate_negative_P": b"\0" + bytes([ESTIMATE]) + scaled(0.2) * 5 + scaled(-0.1) + scaled(0.2) * 11,
    "command_limits": b"\0" + bytes([COMMAND]) + special("bound") + special("negbound") + special("past"),
    "reference_time": b"\0" + bytes([REFERENCE]) + scaled(0.3) * 4 + bytes([TIME]) + special("negzero"),
    "names": b"\0" + bytes([NAMES]) + struct.pack("<i", -1) + bytes([7]) + bytes([NAMES]) + struct.pack("<i", 99),
    "stream_in_order": b"\0" + stream_raw(1, 10**18, 10**18) + stream(1, 5000, 100) + stream(1, 5000, 100),
    "stream_duplicate": b"\0" + stream_raw(7, 10**18, 10**18) + stream(0, 0, 0),
    "stream_replay_and_restart": (b"\0" + stream_raw(50, 10**18, 10**18) + stream(-3, -100, 0) +
                                  stream(-49, 1000, 0) + stream(1, 10, 0)),
    "stream_future_and_old": (b"\0" + stream_raw(1, 10**18, 10**18 - 10**8) +
                              stream_raw(2, 10**18, 10**18 + 10**9, check_age=True)),
}

PLANT = """sample_period_s: {Ts}
rk4_substeps: {n}
uncertainty: {{CL: 0.3, CD: 0.3, CY: 0.3, Cl: 0.3, Cm: 0.3, Cn: 0.3}}
disturbance:
  d1_radps: {d1}
"""
CONFIG = {
    "plant_nan": (5, PLANT.format(Ts=".nan", n=1, d1="[0.03, 0.03, 0.03]")),
    "plant_inf": (5, PLANT.format(Ts=".inf", n=1, d1="[0.03, 0.03, 0.03]")),
    "plant_hex_int": (5, PLANT.format(Ts="0.005", n="0x10", d1="[0.03, 0.03, 0.03]")),
    "plant_huge_int": (5, PLANT.format(Ts="0.005", n="99999999999999999999", d1="[0.03, 0.03, 0.03]")),
    "plant_quoted": (5, PLANT.format(Ts='"0.005"', n=1, d1="[0.03, 0.03, 0.03]")),
    "plant_tagged": (5, PLANT.format(Ts="!!float 0.005", n="!!int 1", d1="[0.03, 0.03, 0.03]")),
    "plant_alias": (5, "base: &b [0.03, 0.03, 0.03]\n" + PLANT.format(Ts="0.005", n=1, d1="*b")),
    "plant_merge_key": (5, "sample_period_s: 0.005\n<<: {rk4_substeps: 1}\n"),
    "plant_duplicate_key": (5, PLANT.format(Ts="0.005", n=1, d1="[0.03, 0.03, 0.03]") + "rk4_substeps: 2\n"),
    "plant_complex_key": (5, "? [a, b]\n: 1\n"),
    "plant_deep_nesting": (5, "sample_period_s: " + "[" * 3000 + "]" * 3000 + "\n"),
    "plant_crlf_bom": (5, "\ufeff" + PLANT.format(Ts="0.005", n=1, d1="[0.03, 0.03, 0.03]").replace("\n", "\r\n")),
    "noise_seed_negative": (4, "seed: -1\n"),
    "scenario_many_steps": (7, "duration_s: 60\ntrim: {V_mps: 22, h_m: 100}\nsteps:\n" +
                            "".join("  - {t_s: %d, channel: phi, delta_deg: 1}\n" % i for i in range(40))),
    "scenario_step_after_end": (7, "duration_s: 1e-300\ntrim: {V_mps: 22, h_m: 100}\nsteps:\n"
                                   "  - {t_s: 5e-324, channel: beta, delta_deg: -180}\n"),
    "scenario_empty_doc": (7, "---\n...\n"),
}


def write(subdir, name, data):
    os.makedirs(os.path.join(HERE, subdir), exist_ok=True)
    with open(os.path.join(HERE, subdir, name), "wb") as f:
        f.write(data)


for name, data in VALIDATION.items():
    write("validation", name, data)
for name, (index, text) in CONFIG.items():
    write("config", name, bytes([index]) + text.encode("utf-8"))
