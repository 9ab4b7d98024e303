"""The Python clients' raw SocketCAN socket (tools/socketcan.py) against can-utils, inside the
vcan runner: what cansend puts on vcan0 arrives with its identifier, flags, DLC and a kernel
timestamp; what the socket sends, candump records (the caller checks its log); the socket does
not see its own frames; recv() honours its timeout.

  socketcan_py_check.py TOOLS_DIR
"""

import subprocess
import sys
import time

sys.path.insert(0, sys.argv[1])
from socketcan import CanSocket, Frame  # noqa: E402

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


rx, tx = CanSocket("vcan0"), CanSocket("vcan0")
t0 = time.time()
for frame in ("1A5#C0FFEE", "18EF23F9#0001020304050607", "7FF#R8", "000#"):
    subprocess.run(["cansend", "vcan0", frame], check=True)
got = [rx.recv(2.0) for _ in range(4)]
check(all(g is not None for g in got), f"four cansend frames received: {got}")
if all(g is not None for g in got):
    a, b, c, d = got
    check((a.arbitration_id, a.is_extended_id, a.data, a.dlc) == (0x1A5, False, b"\xC0\xFF\xEE", 3),
          f"standard frame: {a}")
    check((b.arbitration_id, b.is_extended_id, b.data) == (0x18EF23F9, True, bytes(range(8))),
          f"extended frame: {b}")
    check(c.is_remote_frame and c.dlc == 8 and c.data == b"" and not c.is_extended_id,
          f"remote frame with DLC 8: {c} dlc {c.dlc}")
    check((d.arbitration_id, d.data, d.dlc, d.is_remote_frame) == (0, b"", 0, False),
          f"zero-length frame: {d}")
    check(all(t0 - 0.01 <= g.timestamp <= time.time() for g in got),
          f"kernel timestamps within the run: {[g.timestamp - t0 for g in got]}")

while tx.recv(0.0) is not None:  # the cansend frames reached tx too
    pass
tx.send(Frame(0x2B6, data=b"\x01\x02\x03\x04"))
tx.send(Frame(0x18FF4023, is_extended_id=True, data=bytes([8, 7, 6, 5, 4, 3, 2, 1])))
tx.send(Frame(0x18EF23F9, is_extended_id=True, is_remote_frame=True, dlc=8))
seen = [rx.recv(2.0) for _ in range(3)]
check([(f.arbitration_id, f.is_remote_frame) for f in seen if f] ==
      [(0x2B6, False), (0x18FF4023, False), (0x18EF23F9, True)], f"another socket sees them: {seen}")
check(tx.recv(0.0) is None, "the sender does not see its own frames")
start = time.monotonic()
check(rx.recv(0.3) is None and 0.25 <= time.monotonic() - start < 2.0, "recv(0.3) times out")
rx.close()
tx.close()
sys.exit(1 if failures else 0)
