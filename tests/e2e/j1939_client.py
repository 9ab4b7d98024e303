"""Helpers of the J1939 end-to-end tests (test_j1939_e2e.py): the scenario's processes (compass-sim,
compass-gateway --profile j1939, candump -L, can-utils' j1939acd as a competing ECU), a receiver on
the kernel's J1939 stack (a CAN_J1939 datagram socket: BAM reassembled by the kernel, as any J1939
ECU would get it), DM1/DM2 decoding per J1939-73, and canmatrix decoding with the SHIPPED
dbc/compass_gateway_j1939.dbc.

Run inside tools/vcan-run (vcan0, can-j1939 loaded) with Debian's /usr/bin/python3
(python3-canmatrix).
"""

import contextlib
import csv
import io
import logging
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import harness  # noqa: E402

logging.disable(logging.WARNING)  # canmatrix logs one warning per optional format it lacks
with contextlib.redirect_stderr(io.StringIO()):
    import canmatrix  # noqa: E402
    import canmatrix.formats  # noqa: E402
logging.disable(logging.NOTSET)

SOURCE_DIR = harness.SOURCE_DIR
J1939_DBC = os.path.join(SOURCE_DIR, "dbc", "compass_gateway_j1939.dbc")

GW_ADDRESS = 128
TOOL = 249
GLOBAL = 255
IDLE = 254

PGN_ACK = 59392
PGN_REQUEST = 59904
PGN_TP_DT = 60160
PGN_TP_CM = 60416
PGN_ADDRESS_CLAIM = 60928
PGN_PROP_A = 61184
PGN_SSI = 61459
PGN_DM1 = 65226
PGN_DM2 = 65227
PGN_VDS = 65256
PGN_COMPASS_HEADING = 0xFF40

SOL_CAN_J1939 = 100 + socket.CAN_J1939  # SOL_CAN_BASE + CAN_J1939 (not exported by Python)
SO_TIMESTAMP = getattr(socket, "SO_TIMESTAMP", 29)  # Linux asm-generic; SCM_TIMESTAMP is the same


# --- identifiers, candump -------------------------------------------------------------------

def parse_id(can_id):
    """(priority, pgn, source, destination) of a 29-bit J1939 CAN ID."""
    priority = (can_id >> 26) & 0x7
    dp = (can_id >> 24) & 0x3  # EDP and DP
    pf = (can_id >> 16) & 0xFF
    ps = (can_id >> 8) & 0xFF
    sa = can_id & 0xFF
    if pf < 240:  # PDU1: PS is the destination
        return priority, (dp << 16) | (pf << 8), sa, ps
    return priority, (dp << 16) | (pf << 8) | ps, sa, GLOBAL


def name_fields(name):
    """The J1939-81 NAME fields of a 64-bit NAME."""
    return {
        "identity_number": name & 0x1FFFFF,
        "manufacturer_code": (name >> 21) & 0x7FF,
        "ecu_instance": (name >> 32) & 0x7,
        "function_instance": (name >> 35) & 0x1F,
        "function": (name >> 40) & 0xFF,
        "vehicle_system": (name >> 49) & 0x7F,
        "vehicle_system_instance": (name >> 56) & 0xF,
        "industry_group": (name >> 60) & 0x7,
        "arbitrary_address_capable": bool(name >> 63),
    }


class Frame:
    """One candump -L line."""
    __slots__ = ("t", "can_id", "data", "line", "prio", "pgn", "sa", "da")

    def __init__(self, t, can_id, data, line):
        self.t, self.can_id, self.data, self.line = t, can_id, data, line
        self.prio, self.pgn, self.sa, self.da = parse_id(can_id)

    def __repr__(self):
        return self.line


def parse_candump(path):
    out = []
    with open(path) as f:
        for line in f:
            m = re.match(r"^\((\d+\.\d+)\)\s+\S+\s+([0-9A-Fa-f]{8})#([0-9A-Fa-f]*)\s*$", line)
            if m:
                out.append(Frame(float(m.group(1)), int(m.group(2), 16),
                                 bytes.fromhex(m.group(3)), line.rstrip("\n")))
    return out


class Candump:
    """`candump -L vcan0 > FILE` for the whole scenario."""

    def __init__(self, path):
        self.path = path
        self.out = open(path, "w")
        self.proc = subprocess.Popen(["candump", "-L", "vcan0"], stdout=self.out,
                                     stderr=subprocess.DEVNULL)
        time.sleep(0.3)  # bound before anything is sent

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if not self.out.closed:
            self.out.close()

    def frames(self):
        if not self.out.closed:
            self.out.flush()
        return parse_candump(self.path)


def claims_of(frames, name):
    """[(t, source)] of the 60928 frames carrying NAME `name`."""
    return [(f.t, f.sa) for f in frames
            if f.pgn == PGN_ADDRESS_CLAIM and len(f.data) == 8
            and int.from_bytes(f.data, "little") == name]


def cansend(frame):
    subprocess.run(["cansend", "vcan0", frame], check=True, timeout=10)


def request_frame(pgn, source=TOOL, destination=GLOBAL):
    """cansend text of a 59904 request for `pgn` (priority 6)."""
    return f"18EA{destination:02X}{source:02X}#" + pgn.to_bytes(3, "little").hex().upper()


def bursts(frames, gap=0.02):
    """Frames grouped into bursts: consecutive frames less than `gap` s apart."""
    out = []
    for f in frames:
        if out and f.t - out[-1][-1].t < gap:
            out[-1].append(f)
        else:
            out.append([f])
    return out


# --- the simulator's truth, followed while it is written ----------------------------------------

class TruthTail(threading.Thread):
    """Follows the simulator's truth CSV and notes when each row appeared (CLOCK_REALTIME, the
    clock of candump's timestamps). The simulator writes row i at origin + t_s (its clock is
    paced), so origin = min(seen - t_s) up to the smallest write-to-read delay (a few ms)."""

    def __init__(self, path):
        super().__init__(daemon=True)
        self.path = path
        self.rows = []  # (seen, dict)
        self._done = threading.Event()
        self.start()

    def run(self):
        header, pending = None, ""
        while not os.path.exists(self.path):
            time.sleep(0.002)
        with open(self.path) as f:
            while True:
                chunk = f.read()
                now = time.time()
                if chunk:
                    pending += chunk
                    *lines, pending = pending.split("\n")
                    for values in csv.reader(lines):
                        if header is None:
                            header = values
                            continue
                        self.rows.append((now, dict(zip(header, values))))
                elif self._done.is_set():
                    return
                else:
                    time.sleep(0.002)

    def stop(self):
        self._done.set()
        self.join(5)

    def table(self):
        """[(realtime, t_s, row)], the realtime of each row reconstructed from its t_s."""
        rows = list(self.rows)
        origin = min(seen - float(r["t_s"]) for seen, r in rows)
        return [(origin + float(r["t_s"]), float(r["t_s"]), r) for _, r in rows]

    def sim_time(self):
        return float(self.rows[-1][1]["t_s"]) if self.rows else -1.0

    def wait_sim_time(self, t, timeout=30.0):
        deadline = time.monotonic() + timeout
        while self.sim_time() < t:
            if time.monotonic() > deadline:
                raise AssertionError(f"simulated time did not reach {t} s")
            time.sleep(0.02)


def xdr_values(line):
    """(pitch_deg, roll_deg, (mx, my, mz) uT) of the HMR3000 XDR sentence `line`."""
    body = line.strip().lstrip("$").split("*")[0].split(",")
    vals = {}
    for q in range(1, len(body) - 3, 4):
        vals[body[q + 3]] = body[q + 1]
    mg = [float(vals[k]) for k in ("MAGX", "MAGY", "MAGZ")]
    return float(vals["PITCH"]), float(vals["ROLL"]), tuple(v * 0.1 for v in mg)


def tilt_compensated_heading_deg(pitch_deg, roll_deg, m):
    """The heading the gateway computes (calib/attitude.cpp) from a sensor field m (body = sensor,
    no misalignment) and the compass's own pitch/roll: the field rotated to the local level."""
    import math
    p, r = math.radians(pitch_deg), math.radians(roll_deg)
    d = (-math.sin(p), math.cos(p) * math.sin(r), math.cos(p) * math.cos(r))
    n = math.sqrt(sum(x * x for x in d))
    d = tuple(x / n for x in d)
    dot = sum(a * b for a, b in zip(m, d))
    east = d[1] * m[2] - d[2] * m[1]
    north = m[0] - dot * d[0]
    return math.degrees(math.atan2(east, north)) % 360.0


# --- DBC (canmatrix) ----------------------------------------------------------------------------

class J1939Dbc:
    """The shipped J1939 DBC in canmatrix. decode() finds the message the way canmatrix does for
    a J1939 database (exact identifier, else by PGN), by_name() decodes with a named message."""

    def __init__(self, path=J1939_DBC):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            self.db = canmatrix.formats.loadp_flat(path)
        assert self.db.contains_j1939, "canmatrix does not see a J1939 database"

    @staticmethod
    def _values(decoded):
        values, named = {}, {}
        for sig_name, d in decoded.items():
            raw = int(d.raw_value)
            label = d.signal.values.get(raw) if d.signal.values else None
            if label == "NotAvailable":
                values[sig_name] = None
                continue
            values[sig_name] = float(d.phys_value)
            if label is not None:
                named[sig_name] = label
        return values, named

    def frame_for(self, can_id):
        arb = canmatrix.ArbitrationId(can_id, extended=True)
        f = self.db.frame_by_id(arb)
        if f is None:
            f = self.db.frame_by_pgn(arb.pgn)
        return f

    def decode(self, can_id, data):
        """(message name, values, named) or None."""
        f = self.frame_for(can_id)
        if f is None or len(data) != f.size:
            return None
        arb = canmatrix.ArbitrationId(can_id, extended=True)
        values, named = self._values(self.db.decode(arb, bytes(data)))
        return f.name, values, named

    def by_name(self, name, data):
        f = self.db.frame_by_name(name)
        return self._values(f.decode(bytes(data)))

    def encode(self, name, raw):
        """Payload of message `name` with the raw signal values `raw`, unused bits 1."""
        f = self.db.frame_by_name(name)
        word = (1 << (8 * f.size)) - 1
        for s in f.signals:
            if s.name in raw:
                mask = ((1 << s.size) - 1) << s.start_bit
                word = (word & ~mask) | ((int(raw[s.name]) << s.start_bit) & mask)
        return word.to_bytes(f.size, "little")


# --- DM1 / DM2 (J1939-73) -----------------------------------------------------------------------

LAMP_STATES = {0: "off", 1: "on", 2: "reserved", 3: "n/a"}


def decode_dm(payload):
    """{'lamps': {mil, red_stop, amber_warning, protect}, 'flash': byte, 'dtcs': [(spn, fmi, oc,
    cm)]} of a DM1/DM2 payload; the "no fault" DTC (SPN 0 or 524287) is left out."""
    b = bytes(payload)
    if len(b) < 6 or (len(b) != 8 and (len(b) - 2) % 4 != 0):
        raise ValueError(f"DM payload of {len(b)} bytes")
    lamps = {"mil": LAMP_STATES[(b[0] >> 6) & 3], "red_stop": LAMP_STATES[(b[0] >> 4) & 3],
             "amber_warning": LAMP_STATES[(b[0] >> 2) & 3], "protect": LAMP_STATES[b[0] & 3]}
    slots = 1 if len(b) == 8 else (len(b) - 2) // 4
    dtcs = []
    for i in range(slots):
        d = b[2 + 4 * i:6 + 4 * i]
        spn = d[0] | (d[1] << 8) | ((d[2] >> 5) << 16)
        if spn in (0, 524287):
            continue
        dtcs.append((spn, d[2] & 0x1F, d[3] & 0x7F, d[3] >> 7))
    return {"lamps": lamps, "flash": b[1], "dtcs": dtcs}


# --- a J1939 ECU on the kernel stack --------------------------------------------------------------

class J1939Socket:
    """A CAN_J1939 datagram socket bound to vcan0 at a static address (no NAME), receiving every
    PG addressed to it and every broadcast (SO_BROADCAST) in a thread, with the kernel's receive
    timestamp (SO_TIMESTAMP, CLOCK_REALTIME like candump). Multi-packet PGs (BAM, RTS/CTS) arrive
    reassembled by the kernel."""

    def __init__(self, address=TOOL, iface="vcan0"):
        self.address = address
        self.iface = iface
        self.sock = socket.socket(socket.PF_CAN, socket.SOCK_DGRAM, socket.CAN_J1939)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
        self.sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMP, 1)
        self.sock.bind((iface, socket.J1939_NO_NAME, socket.J1939_NO_PGN, address))
        self.sock.settimeout(0.2)
        self.messages = []  # dicts: t, pgn, sa, da, prio, data
        self._lock = threading.Lock()
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._done.is_set():
            try:
                data, anc, _, addr = self.sock.recvmsg(4096, 512)
            except socket.timeout:
                continue
            except OSError:
                if self._done.is_set():
                    return
                raise
            t, da, prio = time.time(), GLOBAL, None
            for level, kind, value in anc:
                if level == socket.SOL_SOCKET and kind == SO_TIMESTAMP:
                    sec, usec = struct.unpack("@ll", value[:struct.calcsize("@ll")])
                    t = sec + usec * 1e-6
                elif level == SOL_CAN_J1939 and kind == socket.SCM_J1939_DEST_ADDR:
                    da = value[0]
                elif level == SOL_CAN_J1939 and kind == socket.SCM_J1939_PRIO:
                    prio = value[0]
            _, _, pgn, sa = addr
            with self._lock:
                self.messages.append({"t": t, "pgn": pgn, "sa": sa, "da": da, "prio": prio,
                                      "data": bytes(data)})

    def received(self, pgn=None, sa=None, after=0.0):
        with self._lock:
            return [m for m in self.messages if (pgn is None or m["pgn"] == pgn)
                    and (sa is None or m["sa"] == sa) and m["t"] > after]

    def wait(self, predicate, timeout, after=0.0):
        """The first received message (t > after) for which predicate(m) holds, or None."""
        deadline = time.monotonic() + timeout
        seen = 0
        while True:
            with self._lock:
                msgs = self.messages[seen:]
                seen = len(self.messages)
            for m in msgs:
                if m["t"] > after and predicate(m):
                    return m
            if time.monotonic() > deadline:
                return None
            time.sleep(0.02)

    def send(self, pgn, data, destination=GLOBAL, priority=None):
        if priority is not None:
            self.sock.setsockopt(SOL_CAN_J1939, socket.SO_J1939_SEND_PRIO, priority)
        self.sock.sendto(bytes(data), (self.iface, socket.J1939_NO_NAME, pgn, destination))

    def request(self, pgn, destination=GLOBAL):
        self.send(PGN_REQUEST, pgn.to_bytes(3, "little"), destination)

    def close(self):
        self._done.set()
        self._thread.join(2)
        self.sock.close()


# --- the scenario --------------------------------------------------------------------------------

FIELD = ["--horizontal", "20", "--vertical", "45"]  # uT


def sim_args(script, noise_uT=0.01, rate=10, extra=()):
    return (["--protocol", "hmr3000", "--sentences", "xdr", "--rate", str(rate), "--seed", "7",
             "--alpha", "0", "--beta", "0", "--noise-uT", str(noise_uT), "--start-on-open",
             "--script", script] + FIELD + list(extra))


class J1939Env:
    """One scenario's processes and files; everything is torn down by close()."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="cgw-e2e-j1939-")
        self.calibration_file = os.path.join(self.dir, "cal.json")
        self.address_file = os.path.join(self.dir, "j1939.address")
        self.sims, self.gateways, self.dumps, self.tails, self.acds, self.sockets = \
            [], [], [], [], [], []

    def candump(self, name="candump"):
        d = Candump(os.path.join(self.dir, f"{name}.log"))
        self.dumps.append(d)
        return d

    def sim(self, args, name="sim", tail=False):
        s = harness.Sim(self.dir, args, name)
        self.sims.append(s)
        if tail:
            t = TruthTail(s.truth)
            self.tails.append(t)
            return s, t
        return s

    def gateway(self, serial_link, args=(), name="gateway"):
        g = harness.Gateway(self.dir, serial_link,
                            ["--profile", "j1939", "--protocol", "hmr3000",
                             "--j1939-identity-number", "99",
                             "--calibration-file", self.calibration_file] + list(args), name)
        self.gateways.append(g)
        return g

    def j1939acd(self, name, ranges, cache="acd.cache", log="j1939acd"):
        """can-utils' address-claim daemon for NAME `name` (int) on vcan0."""
        out = open(os.path.join(self.dir, f"{log}.log"), "w")
        p = subprocess.Popen(["j1939acd", "-v", "-r", ranges, "-c",
                              os.path.join(self.dir, cache), f"{name:016X}", "vcan0"],
                             stdout=out, stderr=subprocess.STDOUT)
        out.close()  # the child has its own descriptor
        self.acds.append(p)
        return p

    @staticmethod
    def stop_process(p, sig=signal.SIGTERM):
        if p.poll() is None:
            p.send_signal(sig)
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def socket(self, address=TOOL):
        s = J1939Socket(address)
        self.sockets.append(s)
        return s

    def close(self, keep_on_failure=False):
        for s in self.sims:  # a SIGSTOPped simulator would not see SIGTERM
            if s.proc.poll() is None:
                s.proc.send_signal(signal.SIGCONT)
        for g in self.gateways:
            g.stop()
        for p in self.acds:
            self.stop_process(p)
        for s in self.sims:
            s.stop()
            if s.proc.stdout:
                s.proc.stdout.close()
        for t in self.tails:
            t.stop()
        for d in self.dumps:
            d.stop()
        for s in self.sockets:
            s.close()
        if keep_on_failure:
            print(f"(kept {self.dir} for inspection)")
            for g in self.gateways:
                print(f"--- {g.logpath} (tail)")
                with open(g.logpath) as f:
                    print("".join(f.readlines()[-40:]))
        else:
            shutil.rmtree(self.dir, ignore_errors=True)


def gateway_name(gw, timeout=10.0):
    """The NAME the gateway prints in its start-up line."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        m = re.search(r"NAME ([0-9A-F]{16})", gw.log_text())
        if m:
            return int(m.group(1), 16)
        time.sleep(0.05)
    raise AssertionError("no NAME in the gateway's start-up log")


def wait_log(gw, text, timeout):
    deadline = time.monotonic() + timeout
    while text not in gw.log_text():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True
