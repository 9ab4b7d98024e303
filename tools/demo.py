"""The compass-gateway demo (run by tools/demo inside tools/vcan-run): a simulated HMR3000 with a
known installation misalignment, hard iron and noise -> compass-gateway -> vcan0, and a CAN
client that commands a rotation calibration over CAN and shows, decoded with the shipped DBC
(canmatrix), the progress, the result against the injected truth, and the compensated heading
and field before and after. Everything it prints comes off the CAN bus.
"""

import argparse
import csv
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from cgw_client import GatewayClient, angle_diff_deg, mean, mean_angle_deg  # noqa: E402

ALPHA, BETA = 4.0, -2.5  # injected misalignment, degrees
HARD_IRON = (3.0, -2.0, 0.0)  # sensor frame, uT
NOISE = 0.05  # uT, 1 sigma per axis
H, V = 20.0, 45.0  # horizontal and vertical field, uT


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--dbc", required=True)
    args = ap.parse_args()

    work = tempfile.mkdtemp(prefix="cgw-demo-")
    link = os.path.join(work, "compass.tty")
    truth_path = os.path.join(work, "truth.csv")
    cal_file = os.path.join(work, "calibration.json")
    script = "hold 0 6; rotate 360 20; hold 100 60"
    sim_cmd = [os.path.join(args.bin, "compass-sim"), "--protocol", "hmr3000", "--sentences",
               "xdr", "--rate", "10", "--seed", "2026", "--alpha", str(ALPHA), "--beta",
               str(BETA), "--hard-iron", ",".join(map(str, HARD_IRON)), "--noise-uT", str(NOISE),
               "--horizontal", str(H), "--vertical", str(V), "--script", script,
               "--link", link, "--truth", truth_path]
    gw_cmd = [os.path.join(args.bin, "compass-gateway"), "--serial", link, "--protocol",
              "hmr3000", "--can", "vcan0", "--calibration-file", cal_file,
              "--iron-correction", "true", "--log-level", "warn"]
    print("== demo: simulator -> compass-gateway -> vcan0 -> this client (shipped DBC, canmatrix)")
    print(f"   injected: alpha {ALPHA:+.3f} deg, beta {BETA:+.3f} deg, hard iron {HARD_IRON} uT,"
          f" noise {NOISE} uT, H {H} uT, V {V} uT")
    print(f"   carrier motion: {script}")
    sim_log = open(os.path.join(work, "sim.log"), "w")
    sim = subprocess.Popen(sim_cmd, stdout=subprocess.PIPE, stderr=sim_log, text=True)
    print(f"   compass-sim on {sim.stdout.readline().strip()} (link {link})")
    t_start = time.monotonic()
    gw = subprocess.Popen(gw_cmd)
    client = GatewayClient("vcan0", args.dbc)
    rc = 1
    try:
        rc = run(client, truth_path, t_start)
    finally:
        client.close()
        gw.send_signal(signal.SIGTERM)
        gw.wait(10)
        sim.send_signal(signal.SIGTERM)
        sim.wait(5)
        sim_log.close()
        shutil.rmtree(work, ignore_errors=True)
    return rc


def show(label, frames, truth, t0, t1):
    fields = [f for f in frames if f.name == "CompassField" and f["FieldX"] is not None]
    heads = [f for f in frames if f.name == "CompassHeading" and f["Heading"] is not None]
    rows = [r for r in truth if t0 <= float(r["t_s"]) <= t1]
    tx = mean(float(r["field_body_x_uT"]) for r in rows)
    ty = mean(float(r["field_body_y_uT"]) for r in rows)
    tz = mean(float(r["field_body_z_uT"]) for r in rows)
    th = mean_angle_deg(float(r["heading_true_deg"]) for r in rows)
    fx, fy, fz = (mean(f[k] for f in fields) for k in ("FieldX", "FieldY", "FieldZ"))
    hd = mean_angle_deg(h["Heading"] for h in heads)
    comp = heads[-1].named.get("Compensated") if heads else "?"
    print(f"-- {label} (Compensated={comp}, {len(heads)} headings, {len(fields)} fields averaged)")
    print(f"   CompassHeading.Heading {hd:8.3f} deg   truth {th:8.3f}   error {angle_diff_deg(hd, th):+7.3f} deg")
    print(f"   CompassField  X {fx:8.3f}  Y {fy:8.3f}  Z {fz:8.3f} uT")
    print(f"   truth (body)  X {tx:8.3f}  Y {ty:8.3f}  Z {tz:8.3f} uT")
    print(f"   error         X {fx - tx:+8.3f}  Y {fy - ty:+8.3f}  Z {fz - tz:+8.3f} uT")
    return angle_diff_deg(hd, th)


def read_truth(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run(c, truth_path, t_start):
    first = c.wait_for(lambda d: d.name == "CompassHeading" and d["Heading"] is not None, 15)
    if first is None:
        print("demo: no CompassHeading from the gateway", file=sys.stderr)
        return 1
    print(f"-- first frame decoded: {first.name} {first.values} {first.named}")
    t0 = time.monotonic() - t_start
    before = c.collect(2.0, {"CompassHeading", "CompassField"})
    t1 = time.monotonic() - t_start

    print("-- StartCalibration (timeout 90 s) ->", c.command("StartCalibration", 90))
    last = None
    while True:
        d = c.receive(1.0)
        if d is None or d.name != "CalibrationStatus":
            continue
        state = d.named["State"]
        if state == "Collecting" and (last is None or d["CoverageDeg"] >= last + 30.0):
            last = d["CoverageDeg"]
            print(f"   CalibrationStatus {state:10s} Progress {d['Progress']:5.1f} %  "
                  f"CoverageDeg {d['CoverageDeg']:5.1f}  Samples {int(d['Samples'])}")
        if state in ("Ready", "Failed"):
            print(f"   CalibrationStatus {state}  Reason {d.named.get('Reason')}")
            break
    r = c.wait_for(lambda d: d.name == "CalibrationResult" and d["Alpha"] is not None, 5)
    if r is None or r.named["Quality"] == "Rejected":
        print("demo: calibration failed", file=sys.stderr)
        return 1
    print(f"-- CalibrationResult: Alpha {r['Alpha']:+.4f} deg (sigma {r['SigmaAlpha']:.4f}),"
          f" Beta {r['Beta']:+.4f} deg (sigma {r['SigmaBeta']:.4f}), Quality {r.named['Quality']},"
          f" Active {r.named['Active']}")
    print(f"   injected truth: Alpha {ALPHA:+.4f}, Beta {BETA:+.4f}; error "
          f"{r['Alpha'] - ALPHA:+.4f} / {r['Beta'] - BETA:+.4f} deg "
          f"({abs(r['Alpha'] - ALPHA) / r['SigmaAlpha']:.1f} / "
          f"{abs(r['Beta'] - BETA) / r['SigmaBeta']:.1f} sigma)")
    print("-- CommitCalibration ->", c.command("CommitCalibration"))
    done = c.wait_for(lambda d: d.name == "CalibrationStatus" and d.named["State"] == "Committed", 5)
    print(f"   CalibrationStatus {done.named['State'] if done else '?'}")

    while time.monotonic() - t_start < 29.0:  # the carrier now holds at 100 deg
        c.receive(0.2)
    t2 = time.monotonic() - t_start
    after = c.collect(3.0, {"CompassHeading", "CompassField"})
    t3 = time.monotonic() - t_start
    truth = read_truth(truth_path)
    e0 = show("before calibration (carrier at 0 deg)", before, truth, t0, t1)
    e1 = show("after commit (carrier at 100 deg; in-plane iron correction on)", after, truth, t2, t3)
    print("   (Z keeps the hard-iron component along the rotation axis: a swing cannot tell it"
          " from the vertical field; docs/calibration.md)")
    health = c.wait_for(lambda d: d.name == "GatewayHealth", 3)
    if health:
        print(f"-- GatewayHealth {health.values} {health.named}")
    ok = abs(e1) < 0.5 and abs(r["Alpha"] - ALPHA) < 0.05 and abs(r["Beta"] - BETA) < 0.05
    print(f"== demo {'passed' if ok else 'FAILED'}: heading error {e0:+.2f} -> {e1:+.3f} deg")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
