#!/usr/bin/python3
"""Compares canboatjs's decoding of n2k_emitter's log (tools/n2k/decode-candump.js output, JSON
lines) with what the emitter encoded (its JSON).

    n2k_canboatjs_compare.py EXPECT.json DECODED.jsonl

Checks: no line is undecoded; one decoded PGN per expected PGN, in order, with the same PGN,
source, destination and priority; every expected field decodes to the given value (numbers
within half a resolution step, angles modulo 2 pi; lookups and strings exactly; null = canboatjs
must leave the field out, i.e. not available); canboatjs decodes no field we did not expect.
Prints one line per PGN: the case and what canboatjs said.

canboatjs 3.20 reads the repeating fields of a fast packet (126464's PGN list) to the end of the
buffer it assembled -- the last frame's 0xFF padding and 7 zero bytes beyond -- instead of
stopping at the packet's declared length, so a list may end with extra entries {"pgn": 0} or
{"pgn": 65535} made of padding. Those are accepted (and noted) after the expected entries.
"""
import json
import math
import sys


def check_value(where, key, exp, got, failures):
    if exp is None:
        if got is not None:
            failures.append(f"{where}: {key} = {got!r}, expected not available (left out)")
        return
    if isinstance(exp, list):
        if not isinstance(got, list) or len(got) < len(exp):
            failures.append(f"{where}: {key} = {got!r}, expected {len(exp)} entries")
            return
        extra = got[len(exp):]
        if any(e not in ({"pgn": 0}, {"pgn": 65535}) for e in extra):
            failures.append(f"{where}: {key} has unexpected entries {extra!r}")
        elif extra:
            print(f"  note: canboatjs read {len(extra)} entries of padding after the packet's "
                  f"declared length: {extra}")
        for i, (e, g) in enumerate(zip(exp, got)):
            check_fields(f"{where} {key}[{i}]", e, g, failures)
        return
    if "text" in exp:
        if got != exp["text"]:
            failures.append(f"{where}: {key} = {got!r}, expected {exp['text']!r}")
        return
    if not isinstance(got, (int, float)):
        failures.append(f"{where}: {key} = {got!r}, expected the number {exp['value']}")
        return
    diff = abs(float(got) - exp["value"])
    if exp.get("angle"):
        diff = abs(math.remainder(float(got) - exp["value"], 2 * math.pi))
    if diff > exp["tol"]:
        failures.append(f"{where}: {key} = {got}, expected {exp['value']} (+-{exp['tol']:.3g})")


def check_fields(where, expected, fields, failures):
    for key, exp in expected.items():
        check_value(where, key, exp, fields.get(key), failures)
    for key in fields:
        if key not in expected:
            failures.append(f"{where}: unexpected field {key} = {fields[key]!r}")


def main():
    with open(sys.argv[1]) as f:
        expected = json.load(f)
    decoded, undecoded = [], []
    with open(sys.argv[2]) as f:
        for line in f:
            obj = json.loads(line)
            (undecoded if "undecoded" in obj else decoded).append(obj)
    failures = [f"canboatjs did not decode: {u['undecoded']}" for u in undecoded]
    if len(decoded) != len(expected):
        failures.append(f"canboatjs decoded {len(decoded)} PGNs, the emitter wrote {len(expected)}")
    values = 0
    for exp, got in zip(expected, decoded):
        where = f"{exp['case']} (pgn {exp['pgn']}, {len(exp['lines'])} frame(s))"
        print(f"{exp['case']:40s} {got.get('id', '?')}: {json.dumps(got.get('fields'))}")
        for key in ("pgn", "src", "dst", "prio"):
            if got.get(key) != exp[key]:
                failures.append(f"{where}: {key} = {got.get(key)}, expected {exp[key]}")
        check_fields(where, exp["canboat"], got.get("fields", {}), failures)
        values += len(exp["canboat"])
    for f in failures:
        print("FAIL:", f)
    frames = sum(len(e["lines"]) for e in expected)
    print(f"canboatjs: {len(expected)} PGNs in {frames} frames, {values} field values checked, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
