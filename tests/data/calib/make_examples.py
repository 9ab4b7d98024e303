#!/usr/bin/python3
"""Regenerates the example swings of tests/data/calib (run with Debian's /usr/bin/python3).

Model and conventions: docs/conventions.md. A carrier turns about its own z axis; the body-frame
field is (H cos psi, -H sin psi, V) plus in-plane soft iron S and hard iron h, the mounting
m_s = Rx(beta) Ry(alpha) m_b, then Gaussian noise. Pitch/roll are the sensor's own tilt from a
noisy accelerometer on a level swing. Deterministic (fixed seeds): rerunning gives the same files.
"""
import math
import numpy as np

D = math.pi / 180.0


def mounting(alpha_deg, beta_deg):
    a, b = alpha_deg * D, beta_deg * D
    ry = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    rx = np.array([[1, 0, 0], [0, math.cos(b), math.sin(b)], [0, -math.sin(b), math.cos(b)]])
    return rx @ ry


def swing(n, span_deg, alpha, beta, h, v, hard, soft, noise, tilt_noise_deg, seed,
          ref_offset_deg=None, start_deg=0.0):
    rng = np.random.default_rng(seed)
    m = mounting(alpha, beta)
    rows = []
    for i in range(n):
        f = i / n if span_deg >= 360 else i / (n - 1)
        w = f + 0.06 * math.sin(2 * math.pi * f) * (1 - f) + 0.025 * math.sin(6 * math.pi * f)
        psi = (start_deg + span_deg * w) * D
        b = np.array([h * math.cos(psi), -h * math.sin(psi), v])
        b[:2] = soft @ b[:2]
        b = b + hard
        s = m @ b + noise * rng.standard_normal(3)
        down = m @ np.array([0.0, 0.0, 1.0])
        pitch = math.degrees(math.atan2(-down[0], math.hypot(down[1], down[2])))
        roll = math.degrees(math.atan2(down[1], down[2]))
        pitch += tilt_noise_deg * rng.standard_normal()
        roll += tilt_noise_deg * rng.standard_normal()
        row = {"t": i * 0.125, "mx": s[0], "my": s[1], "mz": s[2], "pitch": pitch, "roll": roll}
        if ref_offset_deg is not None:
            row["ref_heading"] = (psi / D + ref_offset_deg) % 360.0
        rows.append(row)
    return rows


def write(path, rows, columns, comment, extra=None):
    with open(path, "w") as out:
        for line in comment.strip().splitlines():
            out.write("# " + line + "\n")
        out.write(",".join(columns + (list(extra) if extra else [])) + "\n")
        for i, r in enumerate(rows):
            vals = ["%.4f" % r[c] for c in columns]
            if extra:
                vals += [extra[k](i) for k in extra]
            out.write(",".join(vals) + "\n")


soft = np.array([[1.03, 0.01], [0.01, 0.98]])
example = swing(360, 360.0, 1.2, -2.1, 20.0, 45.0, np.array([3.0, -1.5, 0.8]), soft, 0.05, 0.1,
                seed=7, ref_offset_deg=1.0)
write("example_swing.csv", example, ["t", "mx", "my", "mz", "pitch", "roll", "ref_heading"],
      """Example compass swing (synthetic, tests/data/calib/make_examples.py): 360 samples at 8 Hz,
field in microtesla (H 20, V 45), mounting alpha 1.2 deg, beta -2.1 deg, hard iron (3, -1.5, 0.8),
mild in-plane soft iron, noise 0.05 uT, uneven turn rate, reference heading 1.0 deg off (A).
The 'temp_c' column is not used: extra columns are ignored.""",
      extra={"temp_c": lambda i: "%.1f" % (21.0 + 0.01 * i)})

arc = swing(120, 60.0, 1.2, -2.1, 20.0, 45.0, np.zeros(3), np.eye(2), 0.05, 0.1, seed=8)
write("partial_arc_60deg.csv", arc, ["mx", "my", "mz"],
      "A 60-degree arc only: rejected with insufficient_coverage (exit status 3).")

good = swing(100, 360.0, 0.5, 0.5, 20.0, 45.0, np.zeros(3), np.eye(2), 0.05, 0.1, seed=9)
with open("with_invalid_rows.csv", "w") as out:
    out.write("# 100 good rows and 3 malformed ones (lines 20, 41 and 62), for --skip-invalid.\n")
    out.write("mx,my,mz\n")
    line = 3
    for i, r in enumerate(good):
        if line == 20:
            out.write("1.0,2.0\n")
            line += 1
        elif line == 41:
            out.write("1.0,abc,3.0\n")
            line += 1
        elif line == 62:
            out.write("1.0,2.0,nan\n")
            line += 1
        out.write("%.4f,%.4f,%.4f\n" % (r["mx"], r["my"], r["mz"]))
        line += 1
