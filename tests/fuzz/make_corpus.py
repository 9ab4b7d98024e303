#!/usr/bin/python3
"""Regenerates the seed corpus of every fuzz target, tests/fuzz/corpus/<target>/, from the
repo's golden data (run from anywhere; the corpus is committed, tools/fuzz-all only reads it).

  serial lines   tests/data/serial/*.golden, hostile_lines.tsv, logs/*.nmea (real device lines
                 from gpsd and signalk-server logs), one line per seed; whole files for the framer
  CAN frames     tests/data/can (golden frames, candump logs), the NMEA 2000 and J1939 candump
                 logs of tests/can/*/data, and frames of every message of the three DBCs
                 (all-zero, all-ones and a pattern payload), in the binary records of
                 tests/fuzz/fuzz_support.hpp (14 bytes: time step, can_id LE, len, 8 data bytes)
  candump text   the same logs as text, whole and line by line
  files          tests/data/gateway/*.json, tests/data/calib/*.csv, the example configuration and
                 the configuration example of docs/configuration.md

Seed names say where a seed comes from. Files already in a corpus folder that this script does
not write are kept: those are regression inputs (crashes found, named after the bug).

  tests/fuzz/make_corpus.py [--build-dir build-fuzz]

With a fuzz build present, it also asks fuzz_calibration_file for a calibration file written by
the code itself (CGW_FUZZ_WRITE_SEED); without one, the committed seed of that name stays.
"""
import argparse
import os
import re
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CORPUS = os.path.join(HERE, "corpus")
GENERATED_MARK = "seed-"  # every seed this script writes starts with it

CAN_EFF_FLAG = 0x80000000
CAN_RTR_FLAG = 0x40000000
CAN_ERR_FLAG = 0x20000000
TIME_STEP_S = 0.004  # fuzz_support.hpp: time since the previous frame in 4 ms steps


def read(path):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read()


def text_lines(path):
    return read(path).decode("latin-1").splitlines()


def safe(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


class Corpus:
    def __init__(self, target):
        self.dir = os.path.join(CORPUS, target)
        os.makedirs(self.dir, exist_ok=True)
        self.written = set()
        self.contents = set()

    def add(self, name, data):
        if isinstance(data, str):
            data = data.encode("latin-1")
        if data in self.contents:
            return  # the same seed from another source
        self.contents.add(data)
        fname = GENERATED_MARK + safe(name)
        assert fname not in self.written, fname
        self.written.add(fname)
        with open(os.path.join(self.dir, fname), "wb") as f:
            f.write(data)

    def prune(self):
        """Removes seeds of an earlier run that this run did not write (regression inputs stay)."""
        for fname in os.listdir(self.dir):
            if fname.startswith(GENERATED_MARK) and fname not in self.written:
                os.remove(os.path.join(self.dir, fname))


# ---- serial lines --------------------------------------------------------------------------

def golden_lines(path):
    """The lines of a .golden file (<line> TAB <expectation>), comments and @ directives left out."""
    out = []
    for n, line in enumerate(text_lines(path), 1):
        if not line or line.startswith("#") or line.startswith("@"):
            continue
        out.append((n, line.split("\t", 1)[0]))
    return out


def unescape_hostile(s):
    """hostile_lines.tsv escapes: \\\\ \\xHH \\t \\r \\n \\R{N,c}."""
    out = bytearray()
    i = 0
    while i < len(s):
        c = s[i]
        if c != "\\":
            out += c.encode("latin-1")
            i += 1
            continue
        nxt = s[i + 1]
        if nxt == "\\":
            out += b"\\"
            i += 2
        elif nxt == "x":
            out.append(int(s[i + 2:i + 4], 16))
            i += 4
        elif nxt in "trn":
            out += {"t": b"\t", "r": b"\r", "n": b"\n"}[nxt]
            i += 2
        elif nxt == "R":
            m = re.match(r"\\R\{(\d+),(.)\}", s[i:])
            out += m.group(2).encode("latin-1") * int(m.group(1))
            i += m.end()
        else:
            raise ValueError("unknown escape in hostile_lines.tsv: " + s[i:i + 2])
    return bytes(out)


def hostile_lines():
    out = []
    for line in text_lines("tests/data/serial/hostile_lines.tsv"):
        if not line or line.startswith("#"):
            continue
        cols = line.split("\t")
        out.append((cols[0], unescape_hostile(cols[5] if len(cols) > 5 else "")))
    return out


def log_lines(name):
    """Every line of a captured log, its # comment lines included (a real stream has none, but
    they are lines the parsers must refuse)."""
    return [(n, l) for n, l in enumerate(text_lines("tests/data/serial/logs/" + name), 1) if l]


SERIAL_LOGS = sorted(os.listdir(os.path.join(ROOT, "tests/data/serial/logs")))


def serial_line_seeds(target, goldens, with_logs):
    c = Corpus(target)
    for g in goldens:
        stem = os.path.basename(g).replace(".golden", "")
        for n, line in golden_lines(g):
            c.add(f"{stem}-{n:03d}", line)
    if with_logs:
        for log in SERIAL_LOGS:
            for n, line in log_lines(log):
                c.add(f"log-{log.replace('.nmea', '')}-{n:03d}", line)
    for name, line in hostile_lines():
        c.add(f"hostile-{name}", line)
    c.prune()


def framer_seeds():
    c = Corpus("fuzz_line_framer")
    for g in sorted(f for f in os.listdir(os.path.join(ROOT, "tests/data/serial"))
                    if f.endswith(".golden")):
        lines = [l for _, l in golden_lines("tests/data/serial/" + g)]
        stem = g.replace(".golden", "")
        c.add(f"{stem}-crlf", "".join(l + "\r\n" for l in lines))
        c.add(f"{stem}-lf", "".join(l + "\n" for l in lines))
    for log in SERIAL_LOGS:
        data = read("tests/data/serial/logs/" + log).replace(b"\r\n", b"\n")
        c.add(f"log-{log.replace('.nmea', '')}", data.replace(b"\n", b"\r\n"))
    c.add("hostile-all", b"".join(l + b"\r\n" for _, l in hostile_lines()))
    c.add("hostile-unterminated", b"".join(l for _, l in hostile_lines()))
    c.prune()


# ---- CAN frames -----------------------------------------------------------------------------

def parse_log_frame(token):
    """candump -L "ID#DATA" (also "ID#R", error frames) -> (can_id, data)."""
    ident, _, data = token.partition("#")
    can_id = int(ident, 16)
    if len(ident) == 8:
        can_id = can_id & (0x1FFFFFFF | CAN_ERR_FLAG) if can_id & CAN_ERR_FLAG else can_id | CAN_EFF_FLAG
    if data.startswith("#"):
        return None  # CAN FD: not a classic frame record
    if data[:1] in ("R", "r"):
        return can_id | CAN_RTR_FLAG, bytes(int(data[1:] or "0"))
    data = data.split("_")[0].replace(".", "")
    return can_id, bytes.fromhex(data)


def candump_log_frames(path):
    """(timestamp, can_id, data) of every frame line of a candump -L log."""
    out = []
    for line in text_lines(path):
        m = re.match(r"\s*\((\d+\.\d+)\)\s+\S+\s+(\S+#\S*)", line)
        if not m:
            continue
        f = parse_log_frame(m.group(2))
        if f:
            out.append((float(m.group(1)), f[0], f[1]))
    return out


def candump_default_frames(path):
    out = []
    for line in text_lines(path):
        m = re.match(r"\s*(?:\([^)]*\))?\s*\S+\s+(?:[RT]X\s+\S+\s+\S+\s+)?([0-9A-Fa-f]{3,8})\s+"
                     r"\[(\d+)\]\s+((?:[0-9A-Fa-f]{2}\s*)*)", line)
        if not m:
            continue
        can_id = int(m.group(1), 16)
        if len(m.group(1)) == 8:
            can_id |= CAN_EFF_FLAG
        out.append((0.0, can_id, bytes.fromhex(m.group(3).replace(" ", ""))))
    return out


def record(can_id, data, dt_s=0.0):
    steps = max(0, min(255, round(dt_s / TIME_STEP_S)))
    return struct.pack("<BIB", steps, can_id, len(data)) + data[:8].ljust(8, b"\0")


def stream(frames):
    out, last = b"", None
    for t, can_id, data in frames:
        out += record(can_id, data, 0.0 if last is None else t - last)
        last = t
    return out


def dbc_frames(path):
    """One frame per BO_ of a DBC: its ID (bit 31 = extended) and DLC, three payloads."""
    out = []
    for line in text_lines(path):
        m = re.match(r"BO_ (\d+) (\w+): (\d+)", line)
        if not m:
            continue
        raw, name, dlc = int(m.group(1)), m.group(2), int(m.group(3))
        can_id = (raw & 0x1FFFFFFF) | CAN_EFF_FLAG if raw & 0x80000000 else raw
        for label, byte in (("00", 0x00), ("ff", 0xFF), ("55", 0x55)):
            out.append((name + "-" + label, can_id, bytes([byte]) * dlc))
    return out


def frame_seeds(target, logs, dbc, extra=()):
    c = Corpus(target)
    for label, frames in logs:
        c.add(f"{label}-stream", stream(frames))
        for i, (_, can_id, data) in enumerate(frames, 1):
            c.add(f"{label}-{i:03d}", record(can_id, data))
    for name, can_id, data in dbc_frames(dbc):
        c.add(f"dbc-{name}", record(can_id, data))
    for name, data in extra:
        c.add(name, data)
    c.prune()


def native_logs():
    golden = []
    for line in text_lines("tests/data/can/golden_frames.txt"):
        if line and not line.startswith("#"):
            f = parse_log_frame(line.split()[0])
            golden.append((0.0, f[0], f[1]))
    return [("golden", golden),
            ("candump-log-mixed", candump_log_frames("tests/data/can/candump_log_mixed.log")),
            ("candump-default-mixed",
             candump_default_frames("tests/data/can/candump_default_mixed.txt"))]


N2K_LOG = "tests/can/nmea2000/data/n2k_candump.log"
J1939_LOG = "tests/can/j1939/data/j1939_candump.log"


def j1939_groups(frames):
    """(pgn, source, destination, payload) of single frames and of BAM transfers reassembled."""
    out, bam = [], {}
    for _, can_id, data in frames:
        if not can_id & CAN_EFF_FLAG or can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG):
            continue
        raw = can_id & 0x1FFFFFFF
        pf, ps, src = (raw >> 16) & 0xFF, (raw >> 8) & 0xFF, raw & 0xFF
        page = (raw >> 24) & 0x3
        pgn, dst = ((page << 16 | pf << 8), ps) if pf < 240 else ((page << 16 | pf << 8 | ps), 255)
        if pgn == 0xEC00 and dst == 255 and len(data) == 8 and data[0] == 32:
            size = data[1] | data[2] << 8
            bam[src] = [data[5] | data[6] << 8 | (data[7] & 3) << 16, size, b""]
            continue
        if pgn == 0xEB00 and dst == 255 and src in bam and len(data) == 8:
            bam[src][2] += data[1:]
            if len(bam[src][2]) >= bam[src][1]:
                p, size, payload = bam.pop(src)
                out.append((p, src, 255, payload[:size]))
            continue
        out.append((pgn, src, dst, data))
    return out


def j1939_payload_seeds():
    c = Corpus("fuzz_j1939_payload")
    frames = candump_log_frames(J1939_LOG) + [(0.0, i, d) for _, i, d in dbc_frames(
        "dbc/compass_gateway_j1939.dbc")]
    for i, (pgn, src, dst, payload) in enumerate(j1939_groups(frames), 1):
        c.add(f"j1939-{i:03d}-pgn{pgn}", struct.pack("<I", pgn)[:3] + bytes([src, dst]) + payload)
    # DM1 with many DTCs, as the kernel's stack delivers it after the transport protocol.
    dtcs = b"".join(struct.pack("<HBB", 3318 + k, (k % 32), k % 127) for k in range(40))
    c.add("dm1-40-dtcs", struct.pack("<I", 65226)[:3] + bytes([128, 255, 0x04, 0xFF]) + dtcs)
    c.prune()


# ---- text -----------------------------------------------------------------------------------

def candump_text_seeds():
    c = Corpus("fuzz_candump_line")
    for path in ("tests/data/can/candump_log_mixed.log", "tests/data/can/candump_default_mixed.txt",
                 N2K_LOG, J1939_LOG):
        stem = os.path.basename(path).rsplit(".", 1)[0]
        c.add(stem, read(path))
        for n, line in enumerate(text_lines(path), 1):
            c.add(f"{stem}-{n:03d}", line)
    c.prune()


def file_seeds(target, paths):
    c = Corpus(target)
    for path in paths:
        c.add(os.path.basename(path), read(path))
    return c


def toml_blocks(path):
    return re.findall(r"```toml\n(.*?)```", read(path).decode(), re.S)


def config_seeds():
    c = file_seeds("fuzz_config_file", ["gateway/compass-gateway.example.toml"])
    for i, block in enumerate(toml_blocks("docs/configuration.md"), 1):
        c.add(f"configuration.md-{i}.toml", block)
    c.prune()


def calibration_file_seeds(build_dir):
    gateway = "tests/data/gateway"
    c = file_seeds("fuzz_calibration_file", sorted(
        os.path.join(gateway, f) for f in os.listdir(os.path.join(ROOT, gateway))
        if f.endswith(".json")))
    written = GENERATED_MARK + "written_by_encode_calibration.json"
    target = os.path.join(build_dir, "tests/fuzz/fuzz_calibration_file")
    path = os.path.join(c.dir, written)
    if os.access(target, os.X_OK):
        with tempfile.TemporaryDirectory() as empty:  # no inputs: it only writes the seed
            subprocess.run([target, "-runs=0", empty], check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, env=dict(os.environ, CGW_FUZZ_WRITE_SEED=path))
    elif not os.path.exists(path):
        print(f"make_corpus: no {target}: the seed written by the code is missing", file=sys.stderr)
    if os.path.exists(path):
        c.written.add(written)
    c.prune()


def csv_seeds():
    calib = "tests/data/calib"
    c = file_seeds("fuzz_calibration_csv", sorted(
        os.path.join(calib, f) for f in os.listdir(os.path.join(ROOT, calib)) if f.endswith(".csv")))
    c.prune()


def sim_seeds():
    c = Corpus("fuzz_compass_sim_input")
    # compass-sim's scripts (tests/serial/compass_sim_test.cpp, tools/demo.py) and the commands
    # a host sends (HMR3300 *H/*M/*Q/*S, HMR3000 '#' commands and queries).
    for i, s in enumerate(["hold 30 2; rotate 360 36; hold 0 5", "tilt 10 -5\nwait 1; rotate -90 3",
                           " ; ;hold 1 1;", "rotate 360 72; hold 0 2", "tilt 95 0"], 1):
        c.add(f"motion-{i}", s)
    for i, s in enumerate(["*H", "*M", "*Q", "*S", "*X\r\n*S\r\n*Q", "#FA0.3=0*27",
                           "#FA0.3=1*26", "$PTNT,HPR*78", "$TNHCQ,HDG*27", "$TNHCQ,XDR*22", "$TNHCQ,HDT*34", "$PTNT,CCD*76"], 1):
        c.add(f"command-{i}", s)
    c.prune()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build-fuzz"))
    args = ap.parse_args()

    serial = "tests/data/serial/"
    serial_line_seeds("fuzz_hmr3300_line", [serial + "hmr3300.golden"], with_logs=False)
    serial_line_seeds("fuzz_os5000_line", [serial + "os5000.golden"], with_logs=False)
    serial_line_seeds("fuzz_nmea_line", [serial + "nmea.golden", serial + "hmr3000.golden"],
                      with_logs=True)
    framer_seeds()

    frame_seeds("fuzz_native_can_frame", native_logs(), "dbc/compass_gateway.dbc")
    n2k = [("n2k-candump", candump_log_frames(N2K_LOG))]
    frame_seeds("fuzz_n2k_frame", n2k, "dbc/compass_gateway_nmea2000.dbc")
    frame_seeds("fuzz_n2k_fast_packet", n2k, "dbc/compass_gateway_nmea2000.dbc")
    j1939 = [("j1939-candump", candump_log_frames(J1939_LOG))]
    frame_seeds("fuzz_j1939_frames", j1939, "dbc/compass_gateway_j1939.dbc")
    j1939_payload_seeds()
    candump_text_seeds()

    calibration_file_seeds(args.build_dir)
    csv_seeds()
    config_seeds()
    sim_seeds()
    total = sum(len(os.listdir(os.path.join(CORPUS, d))) for d in os.listdir(CORPUS))
    print(f"make_corpus: {total} files in {len(os.listdir(CORPUS))} corpus folders")


if __name__ == "__main__":
    main()
