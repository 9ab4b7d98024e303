#!/usr/bin/python3
"""The shipped DBC loads in Debian's python3-canmatrix without a warning or error, and holds the
protocol's messages and signals with the names the protocol requires.

    canmatrix_load_check.py dbc/compass_gateway.dbc
"""
import contextlib
import io
import logging
import sys

# Importing canmatrix.formats logs one warning per optional format whose Python module Debian does
# not ship (arxml, xlsx, ...): about the installation, not about our DBC, so not shown. Warnings
# while the DBC loads are collected below and fail the check.
logging.disable(logging.WARNING)
import canmatrix.formats  # noqa: E402
logging.disable(logging.NOTSET)

REQUIRED = {
    "CompassHeading": ["Heading", "Pitch", "Roll", "HeadingReference", "Compensated",
                       "LevelAssumed", "SensorState", "Counter"],
    "CompassField": ["FieldX", "FieldY", "FieldZ"],
    "CompassFieldRaw": ["RawFieldX", "RawFieldY", "RawFieldZ"],
    "CalibrationStatus": ["State", "Progress", "CoverageDeg", "Samples", "Reason"],
    "CalibrationResult": ["Alpha", "Beta", "SigmaAlpha", "SigmaBeta", "Quality", "Active"],
    "GatewayCommand": ["Opcode", "Sequence", "Argument"],
    "GatewayCommandAck": ["Opcode", "Sequence", "Result"],
    "GatewayHealth": ["Uptime", "SensorState", "BusState", "CalibrationFile",
                      "SerialLinesAccepted", "SerialLinesRejected", "CanFramesDropped",
                      "CommandsRejected"],
}
CYCLE_MS = {"CompassHeading": 100, "CompassField": 100, "CompassFieldRaw": 100,
            "CalibrationStatus": 5000, "GatewayHealth": 1000, "GatewayCommand": 0,
            "GatewayCommandAck": 0, "CalibrationResult": 0}


class Collect(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.records = []

    def emit(self, record):
        self.records.append(record)


def main():
    path = sys.argv[1]
    collect = Collect()
    root = logging.getLogger()
    root.addHandler(collect)
    root.setLevel(logging.WARNING)
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):  # canmatrix prints "error with line no" here
        db = canmatrix.formats.loadp_flat(path)
    root.removeHandler(collect)

    failures = [f"canmatrix logged {r.levelname}: {r.getMessage()}" for r in collect.records]
    if printed.getvalue():
        failures.append(f"canmatrix printed: {printed.getvalue().strip()}")
    names = {f.name: f for f in db.frames}
    if set(names) != set(REQUIRED):
        failures.append(f"messages {sorted(names)} != {sorted(REQUIRED)}")
    for message, signals in REQUIRED.items():
        frame = names.get(message)
        if frame is None:
            continue
        have = {s.name for s in frame.signals}
        for s in signals:
            if s not in have:
                failures.append(f"{message}.{s} missing")
        if frame.cycle_time != CYCLE_MS[message]:
            failures.append(f"{message}: cycle time {frame.cycle_time}, expected {CYCLE_MS[message]}")
        if frame.size != 8 or frame.arbitration_id.extended:
            failures.append(f"{message}: size {frame.size}, extended {frame.arbitration_id.extended}")
        for s in frame.signals:
            if not s.comment:
                failures.append(f"{message}.{s.name}: no comment")
            elif "Not available: raw" not in s.comment:
                failures.append(f"{message}.{s.name}: comment does not give the not-available value")
            na = [int(k) for k, v in s.values.items() if v == "NotAvailable"]
            if len(na) != 1:
                failures.append(f"{message}.{s.name}: no NotAvailable VAL_ entry")
            if not s.is_little_endian:
                failures.append(f"{message}.{s.name}: not little-endian")
    heading = names.get("CompassHeading")
    if heading is not None:
        ref = heading.signal_by_name("HeadingReference")
        if ref is not None and (ref.values.get(0) != "Magnetic" or ref.values.get(1) != "True"):
            failures.append(f"HeadingReference VAL_ {ref.values}")

    for f in failures:
        print("FAIL:", f)
    print(f"{path}: {len(db.frames)} messages, "
          f"{sum(len(f.signals) for f in db.frames)} signals, {len(failures)} problems")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
