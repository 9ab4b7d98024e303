#!/usr/bin/python3
"""claimant.py: a test node that claims addresses on a SocketCAN bus (vcan in our tests).

It speaks the address claim of SAE J1939-81 / ISO 11783-5 as NMEA 2000 uses it: PGN 60928
(ISO Address Claim, priority 6, to global, the 64-bit NAME little-endian) and PGN 59904 (ISO
Request, 3 data bytes = the requested PGN little-endian). The profiles' vcan tests use it to put
other nodes on the bus: to occupy addresses, to contest the gateway's address with a lower or a
higher NAME, and to check that the gateway answers requests.

    claimant.py --iface vcan0 --name 0xHEX [--address N] [--occupy FIRST-LAST]
                [--duration S] [--log FILE] [--on-loss cannot-claim|release] [--request]

  --name      the NAME (a 64-bit number, e.g. 0xC0788C00FFC03039); it is used as is for --address
  --address   claim this one address with --name
  --occupy    claim every address FIRST..LAST, each with its own NAME: --name plus the address
              number in the identity field (bits 0-20). Pass a base below the gateway's NAME to
              make them all win against it, above to make them all lose.
  --duration  exit after S seconds (default 10); SIGTERM and SIGINT end it early, just as cleanly
  --log       JSON lines to FILE instead of stdout
  --on-loss   what a NAME that lost its address does: send a cannot-claim (from 254, as a node
              that cannot pick another address must; the default) or fall silent (release)
  --request   after the claims, send one Request for 60928 to global (from the first address
              held, or from 254 when none)

It claims at start without waiting the 250 ms (it sends no data, so there is nothing to wait
for), then obeys the contest rules for each address it holds: a claim for it with a lower NAME
takes it (the helper logs "lost" and acts per --on-loss), one with a higher NAME gets a defending
claim. A Request for 60928 to global is answered with a claim per address held and, under
--on-loss cannot-claim, a cannot-claim per NAME that lost; a request to one of its addresses with
that address's claim. Claims with our own NAME are ignored (an echo cannot win or lose).

Every line of the log is one JSON object: {"t": CLOCK_MONOTONIC seconds (comparable between
processes on one machine), "dir": "rx"|"tx"|"state", "kind": "claim"|"cannot_claim"|"request"|
"lost"|"start"|"exit", "sa", "da", "name" ("0x%016X"), "why" (tx: start|defend|request|loss)}.
"exit" carries "held": {address: name} at the end. Exit status 0; 2 on bad arguments; 1 when the
CAN socket fails.
"""
import argparse
import json
import select
import signal
import socket
import struct
import sys
import time

PGN_REQUEST = 59904  # 0xEA00
PGN_ADDRESS_CLAIM = 60928  # 0xEE00
NULL_ADDRESS = 254
GLOBAL_ADDRESS = 255
PRIORITY = 6
IDENTITY_MASK = (1 << 21) - 1

CAN_FRAME = struct.Struct("=IB3x8s")  # struct can_frame: can_id, len, pad, res0, res1, data[8]
# The PF byte and the data page, with EFF and RTR, as the kernel filter compares them.
FILTER_MASK = socket.CAN_EFF_FLAG | socket.CAN_RTR_FLAG | 0x03FF0000


def can_id(pf, ps, sa):
    return socket.CAN_EFF_FLAG | (PRIORITY << 26) | (pf << 16) | (ps << 8) | sa


class Claimant:
    def __init__(self, sock, held, on_loss, log):
        self.sock = sock
        self.held = dict(held)  # address -> NAME
        self.own_names = set(held.values())
        self.lost = []  # NAMEs that lost their address, in order
        self.on_loss = on_loss
        self.log_file = log

    def log(self, **entry):
        line = {"t": time.monotonic()}
        line.update(entry)
        if "name" in line:
            line["name"] = "0x%016X" % line["name"]
        self.log_file.write(json.dumps(line) + "\n")
        self.log_file.flush()

    def send(self, cid, data):
        frame = CAN_FRAME.pack(cid, len(data), data.ljust(8, b"\0"))
        deadline = time.monotonic() + 1.0
        while True:
            try:
                self.sock.send(frame)
                return
            except OSError as e:  # ENOBUFS: the queue is full for a moment; retry a while
                if e.errno != 105 or time.monotonic() > deadline:
                    raise
                time.sleep(0.001)

    def send_claim(self, sa, name, why):
        self.send(can_id(0xEE, GLOBAL_ADDRESS, sa), name.to_bytes(8, "little"))
        kind = "cannot_claim" if sa == NULL_ADDRESS else "claim"
        self.log(dir="tx", kind=kind, sa=sa, da=GLOBAL_ADDRESS, name=name, why=why)

    def send_request(self, da):
        sa = min(self.held) if self.held else NULL_ADDRESS
        self.send(can_id(0xEA, da, sa), PGN_ADDRESS_CLAIM.to_bytes(3, "little"))
        self.log(dir="tx", kind="request", sa=sa, da=da, pgn=PGN_ADDRESS_CLAIM)

    def start(self):
        self.log(dir="state", kind="start", held={str(a): "0x%016X" % n for a, n in self.held.items()})
        for address in sorted(self.held):
            self.send_claim(address, self.held[address], "start")

    def on_frame(self, cid, data):
        if not cid & socket.CAN_EFF_FLAG:
            return
        pf, ps, sa = (cid >> 16) & 0xFF, (cid >> 8) & 0xFF, cid & 0xFF
        if pf == 0xEE and len(data) >= 8:
            self.on_claim(sa, ps, int.from_bytes(data[:8], "little"))
        elif pf == 0xEA and len(data) >= 3:
            pgn = int.from_bytes(data[:3], "little")
            self.log(dir="rx", kind="request", sa=sa, da=ps, pgn=pgn)
            if pgn == PGN_ADDRESS_CLAIM:
                self.on_request(ps)

    def on_claim(self, sa, da, name):
        kind = "cannot_claim" if sa == NULL_ADDRESS else "claim"
        self.log(dir="rx", kind=kind, sa=sa, da=da, name=name)
        mine = self.held.get(sa)
        if mine is None or name == mine or name in self.own_names:
            return
        if name < mine:  # a lower NAME has the higher priority: it takes the address
            del self.held[sa]
            self.lost.append(mine)
            self.log(dir="state", kind="lost", sa=sa, name=mine)
            if self.on_loss == "cannot-claim":
                self.send_claim(NULL_ADDRESS, mine, "loss")
        else:
            self.send_claim(sa, mine, "defend")

    def on_request(self, da):
        if da == GLOBAL_ADDRESS:
            for address in sorted(self.held):
                self.send_claim(address, self.held[address], "request")
            if self.on_loss == "cannot-claim":
                for name in self.lost:
                    self.send_claim(NULL_ADDRESS, name, "request")
        elif da in self.held:
            self.send_claim(da, self.held[da], "request")

    def run(self, duration, request):
        stop = []
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, lambda *_: stop.append(True))
        deadline = time.monotonic() + duration
        self.start()
        if request:
            self.send_request(GLOBAL_ADDRESS)
        while not stop:
            left = deadline - time.monotonic()
            if left <= 0:
                break
            try:
                ready, _, _ = select.select([self.sock], [], [], min(left, 0.2))
            except InterruptedError:
                continue
            if ready:
                raw = self.sock.recv(CAN_FRAME.size)
                cid, length, data = CAN_FRAME.unpack(raw)
                self.on_frame(cid, data[: min(length, 8)])
        self.log(dir="state", kind="exit",
                 held={str(a): "0x%016X" % n for a, n in sorted(self.held.items())})


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--iface", required=True)
    p.add_argument("--name", required=True, type=lambda s: int(s, 0))
    p.add_argument("--address", type=int)
    p.add_argument("--occupy", help="FIRST-LAST")
    p.add_argument("--duration", type=float, default=10.0)
    p.add_argument("--log")
    p.add_argument("--on-loss", choices=["cannot-claim", "release"], default="cannot-claim")
    p.add_argument("--request", action="store_true")
    a = p.parse_args(argv)
    if not 0 <= a.name < 1 << 64:
        p.error("--name must fit 64 bits")
    held = {}
    if a.address is not None:
        if not 0 <= a.address <= 253:
            p.error("--address must be 0..253")
        held[a.address] = a.name
    if a.occupy:
        try:
            first, last = (int(x) for x in a.occupy.split("-"))
        except ValueError:
            p.error("--occupy must be FIRST-LAST")
        if not 0 <= first <= last <= 253:
            p.error("--occupy needs 0 <= FIRST <= LAST <= 253")
        if (a.name & IDENTITY_MASK) + last > IDENTITY_MASK:
            p.error("--occupy: the identity field of --name plus %d overflows 21 bits" % last)
        for address in range(first, last + 1):
            if address in held:
                p.error("address %d given twice" % address)
            held[address] = a.name + address
    if not held:
        p.error("give --address and/or --occupy")
    if len(set(held.values())) != len(held):
        p.error("two addresses would claim with the same NAME")
    if a.duration <= 0:
        p.error("--duration must be positive")
    return a, held


def main(argv):
    a, held = parse_args(argv)
    log = open(a.log, "a", encoding="utf-8") if a.log else sys.stdout
    try:
        sock = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        sock.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER,
                        struct.pack("=IIII",
                                    socket.CAN_EFF_FLAG | (0xEE << 16), FILTER_MASK,
                                    socket.CAN_EFF_FLAG | (0xEA << 16), FILTER_MASK))
        sock.bind((a.iface,))
    except OSError as e:
        print("claimant.py: %s: %s" % (a.iface, e), file=sys.stderr)
        return 1
    try:
        Claimant(sock, held, a.on_loss, log).run(a.duration, a.request)
    except OSError as e:
        print("claimant.py: %s: %s" % (a.iface, e), file=sys.stderr)
        return 1
    finally:
        sock.close()
        if log is not sys.stdout:
            log.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
