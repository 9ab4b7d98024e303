#!/usr/bin/python3
"""Decodes a `candump -L` log with canmatrix and a DBC, and compares every frame's physical
values with what our encoder was given (the JSON written by can_codec_emitter).

    canmatrix_compare.py DBC LOG EXPECT.json [--table]

Checks: the DBC loads without warnings or errors; every expected frame is in the log, in order;
canmatrix finds the right message for its ID; every signal decodes to the given physical value
(within half a step), enumerations to the given VAL_ name, not-available values to the raw value
the DBC names "NotAvailable" (which is also its GenSigStartValue). With --table, prints each log
line and canmatrix's decoding of it.
"""
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from canmatrix_strict import load_dbc, not_available_raw as na_raw  # noqa: E402  (first: quiet import)
import canmatrix  # noqa: E402

LOG_LINE = re.compile(r"^\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]*)(\s+[RT])?$")


def fmt(signal, decoded):
    if decoded.raw_value == na_raw(signal):
        return "NotAvailable"
    if signal.values and int(decoded.raw_value) in {int(k) for k in signal.values}:
        return str(decoded.named_value)
    text = str(decoded.phys_value)
    return f"{text} {signal.unit}" if signal.unit else text


def main():
    dbc_path, log_path, expect_path = sys.argv[1:4]
    table = "--table" in sys.argv[4:]
    failures = []
    db, problems = load_dbc(dbc_path)
    failures += [f"DBC load: {p}" for p in problems]
    if not db.frames:
        failures.append("DBC load: no frames")

    frames = []
    with open(log_path) as log:
        for line in log:
            m = LOG_LINE.match(line.strip())
            if not m:
                continue
            ident = m.group(3)
            if ident == "7FF":  # the script's "is candump listening" probe
                continue
            frames.append((line.strip(), int(ident, 16), len(ident) == 8, bytes.fromhex(m.group(4))))
    with open(expect_path) as f:
        expected = json.load(f)

    if len(frames) != len(expected):
        failures.append(f"log has {len(frames)} frames, the emitter sent {len(expected)}")
    seen_cases = set()
    for (line, ident, extended, data), exp in zip(frames, expected):
        where = f"{exp['message']}/{exp['case']} ({line})"
        if not line.endswith(exp["frame"]):
            failures.append(f"{where}: expected frame {exp['frame']} at this position")
            continue
        frame = db.frame_by_id(canmatrix.ArbitrationId(ident, extended=extended))
        if frame is None or frame.name != exp["message"]:
            failures.append(f"{where}: canmatrix finds {frame.name if frame else 'no message'}")
            continue
        decoded = frame.decode(data)
        seen_cases.add((exp["message"], exp["case"]))
        if table:
            text = "  ".join(f"{s.name}={fmt(s, decoded[s.name])}" for s in frame.signals
                             if s.name in decoded)
            print(f"{line}  | canmatrix: {frame.name}  {text}")
        # A multiplexed frame carries its page's signals only: canmatrix must decode exactly the
        # signals the encoder wrote, no more (another page's bits read as values) and no fewer.
        if set(decoded) != set(exp["signals"]):
            failures.append(f"{where}: canmatrix decodes {sorted(decoded)}, the encoder wrote "
                            f"{sorted(exp['signals'])}")
        for name, given in exp["signals"].items():
            signal = frame.signal_by_name(name)
            if signal is None or name not in decoded:
                failures.append(f"{where}: signal {name} missing in the DBC")
                continue
            d = decoded[name]
            value = given["value"]
            if value is None:
                na = na_raw(signal)
                start = signal.attributes.get("GenSigStartValue")
                if na is None or d.raw_value != na:
                    failures.append(f"{where}: {name} raw {d.raw_value}, expected not-available {na}")
                if start is None or int(start) != na:
                    failures.append(f"{where}: {name} GenSigStartValue {start} is not the NA value")
                continue
            half_step = float(signal.factor) / 2 + 1e-9
            if abs(float(d.phys_value) - value) > half_step:
                failures.append(f"{where}: {name} = {d.phys_value}, encoder was given {value}")
            if "name" in given and d.named_value != given["name"]:
                failures.append(f"{where}: {name} named {d.named_value!r}, expected {given['name']!r}")

    messages = {m.name for m in db.frames}
    for message in sorted(messages):
        for case in ("min", "max", "typical", "na"):
            if (message, case) not in seen_cases:
                failures.append(f"{message}: case {case} was not checked")

    for f in failures:
        print("FAIL:", f)
    checked = sum(len(e["signals"]) for e in expected)
    print(f"canmatrix {canmatrix.__version__}: {len(frames)} frames, {checked} signal values, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
