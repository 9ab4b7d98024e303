#!/usr/bin/python3
"""Smoke test of claimant.py against itself on vcan0 (run under tools/vcan-run).

    claimant_vcan_test.py CLAIMANT_PY

A holds 100 (NAME base) and occupies 10-12 (base+10..12). B claims 100 with a lower NAME: A
loses 100 and sends a cannot-claim. C claims 12 with a higher NAME: A defends, C loses and sends
a cannot-claim. D holds 200 and sends a global Request for 60928: A answers with 10, 11, 12 and
its cannot-claim, B with 100, C with its cannot-claim. candump -L records the bus, so the frames
themselves (identifiers, little-endian NAMEs) are checked independently of the helper's own log.
"""
import json
import shutil
import os
import subprocess
import sys
import tempfile
import time

CLAIMANT = sys.argv[1]
IFACE = "vcan0"
BASE = 0xC0788C00FFC04000  # A; the others differ in the identity field only
NAME_B = BASE - 0x100  # lower than A's 100: wins
NAME_C = BASE + 0x100  # higher than A's 12 (BASE + 12): loses
NAME_D = BASE + 0x200

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def read_log(path):
    if not os.path.exists(path):
        return []
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.endswith("\n")]


def wait_for(what, predicate, timeout=15.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    check(False, "timed out waiting for " + what)
    return False


def has(log, **fields):
    return any(all(e.get(k) == v for k, v in fields.items()) for e in log)


def hexname(n):
    return "0x%016X" % n


def main():
    work = tempfile.mkdtemp(prefix="claimant-test-")
    logs = {k: os.path.join(work, k + ".jsonl") for k in "abcd"}
    dump_path = os.path.join(work, "bus.log")
    procs = []

    def start(key, *args):
        p = subprocess.Popen(["/usr/bin/python3", CLAIMANT, "--iface", IFACE, "--duration", "60",
                              "--log", logs[key], *args])
        procs.append((key, p))
        return p

    dump = subprocess.Popen(["candump", "-L", IFACE], stdout=open(dump_path, "w"))
    try:
        # candump is listening once it has seen a frame of ours.
        for _ in range(100):
            subprocess.run(["cansend", IFACE, "7FF#00"], check=True)
            time.sleep(0.05)
            with open(dump_path) as f:
                if "7FF#00" in f.read():
                    break

        a = start("a", "--name", hex(BASE), "--address", "100", "--occupy", "10-12")
        wait_for("A's start claims", lambda: sum(
            1 for e in read_log(logs["a"]) if e["kind"] == "claim" and e["dir"] == "tx") == 4)

        start("b", "--name", hex(NAME_B), "--address", "100")
        wait_for("A to lose 100 to B", lambda: has(read_log(logs["a"]), kind="lost", sa=100))
        wait_for("B to see A's cannot-claim",
                 lambda: has(read_log(logs["b"]), dir="rx", kind="cannot_claim",
                             name=hexname(BASE)))

        start("c", "--name", hex(NAME_C), "--address", "12")
        wait_for("A to defend 12", lambda: has(read_log(logs["a"]), dir="tx", kind="claim", sa=12,
                                               why="defend"))
        wait_for("C to lose 12", lambda: has(read_log(logs["c"]), kind="lost", sa=12))

        start("d", "--name", hex(NAME_D), "--address", "200", "--request")
        expected_answers = [("claim", 10, BASE + 10), ("claim", 11, BASE + 11),
                            ("claim", 12, BASE + 12), ("claim", 100, NAME_B),
                            ("cannot_claim", 254, BASE), ("cannot_claim", 254, NAME_C)]

        def answered():
            d = [e for e in read_log(logs["d"]) if e["dir"] == "rx"]
            return all(has(d, kind=k, sa=sa, name=hexname(n)) for k, sa, n in expected_answers)

        wait_for("answers to D's request", answered)
        time.sleep(0.3)  # let candump write the last frames
    finally:
        for _, p in procs:
            if p.poll() is None:
                p.terminate()
        for _, p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        dump.terminate()
        dump.wait()

    for key, p in procs:
        check(p.returncode == 0, "%s exited with %s" % (key.upper(), p.returncode))

    la, lb, lc, ld = (read_log(logs[k]) for k in "abcd")
    for key, log in zip("abcd", (la, lb, lc, ld)):
        times = [e["t"] for e in log]
        check(times == sorted(times), key + ": timestamps are monotonic")
        check(log and log[-1]["kind"] == "exit", key + ": the log ends with exit")
    exit_held = lambda log: log[-1].get("held") if log else None
    check(exit_held(la) == {"10": hexname(BASE + 10), "11": hexname(BASE + 11),
                            "12": hexname(BASE + 12)}, "A ends with 10, 11, 12")
    check(exit_held(lb) == {"100": hexname(NAME_B)}, "B ends with 100")
    check(exit_held(lc) == {}, "C ends with nothing")
    check(has(la, dir="rx", kind="claim", sa=100, name=hexname(NAME_B)), "A saw B's claim")
    check(has(la, dir="tx", kind="cannot_claim", sa=254, name=hexname(BASE), why="loss"),
          "A sent a cannot-claim for the NAME that lost")
    check(has(lc, dir="rx", kind="claim", sa=12, name=hexname(BASE + 12)),
          "C saw A's defending claim")
    check(not has(lb, dir="tx", why="defend"), "B never had to defend")
    check(has(ld, dir="tx", kind="request", sa=200, da=255, pgn=60928), "D sent the request")

    with open(dump_path) as f:
        bus = f.read()
    le = lambda n: n.to_bytes(8, "little").hex().upper()
    for frame, what in [
        ("18EEFF64#" + le(BASE), "A's claim of 100 (priority 6, PGN 60928 to global, SA 0x64)"),
        ("18EEFF0A#" + le(BASE + 10), "A's claim of 10 with NAME base + 10"),
        ("18EEFF64#" + le(NAME_B), "B's claim of 100"),
        ("18EEFFFE#" + le(BASE), "A's cannot-claim (SA 254)"),
        ("18EEFF0C#" + le(NAME_C), "C's claim of 12"),
        ("18EEFFFE#" + le(NAME_C), "C's cannot-claim"),
        ("18EAFFC8#00EE00", "D's request for 60928 (PGN 59904 to global, SA 200)"),
    ]:
        check((" %s %s" % (IFACE, frame)) in bus, "on the bus: " + what)
    if failures:
        print("candump -L:\n" + bus)
        print("logs kept in " + work)
    else:
        shutil.rmtree(work)
    print("%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
