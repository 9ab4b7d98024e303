#!/usr/bin/python3
"""Writes a synthetic compass swing as compass-calibrate CSV, for benchmarks of the tool
(docs/PERFORMANCE.md, "compass-calibrate"). Same model and columns as the committed example
swing (tests/data/calib/make_examples.py): a full turn at 8 Hz, field in microtesla (H 20, V 45),
mounting alpha 1.2, beta -2.1 deg, hard iron (3, -1.5, 0.8), mild in-plane soft iron, noise
0.05 uT, pitch/roll with 0.1 deg noise, a reference heading 1 deg off, an unused temp_c column.
Only the standard library (Debian's python3 has no numpy here); fixed seed, so the same N gives
the same file byte for byte.

Usage: compass-calibrate-gen.py ROWS [OUT.csv]   (stdout without OUT)
"""
import math
import random
import sys

D = math.pi / 180.0


def mat_vec(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def mounting(alpha_deg, beta_deg):
    a, b = alpha_deg * D, beta_deg * D
    ry = [[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]]
    rx = [[1, 0, 0], [0, math.cos(b), math.sin(b)], [0, -math.sin(b), math.cos(b)]]
    return [[sum(rx[i][k] * ry[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def main():
    n = int(sys.argv[1])
    out = open(sys.argv[2], "w") if len(sys.argv) > 2 else sys.stdout
    rng = random.Random(7)
    m = mounting(1.2, -2.1)
    soft = [[1.03, 0.01], [0.01, 0.98]]
    hard = [3.0, -1.5, 0.8]
    down = mat_vec(m, [0.0, 0.0, 1.0])
    pitch0 = math.degrees(math.atan2(-down[0], math.hypot(down[1], down[2])))
    roll0 = math.degrees(math.atan2(down[1], down[2]))
    out.write("# Synthetic swing from tools/bench/compass-calibrate-gen.py, %d rows\n" % n)
    out.write("t,mx,my,mz,pitch,roll,ref_heading,temp_c\n")
    lines = []
    for i in range(n):
        f = i / n
        w = f + 0.06 * math.sin(2 * math.pi * f) * (1 - f) + 0.025 * math.sin(6 * math.pi * f)
        psi = 360.0 * w * D
        bx, by = 20.0 * math.cos(psi), -20.0 * math.sin(psi)
        b = [soft[0][0] * bx + soft[0][1] * by + hard[0],
             soft[1][0] * bx + soft[1][1] * by + hard[1], 45.0 + hard[2]]
        s = [x + 0.05 * rng.gauss(0.0, 1.0) for x in mat_vec(m, b)]
        pitch = pitch0 + 0.1 * rng.gauss(0.0, 1.0)
        roll = roll0 + 0.1 * rng.gauss(0.0, 1.0)
        ref = (psi / D + 1.0) % 360.0
        lines.append("%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.1f\n"
                     % (i * 0.125, s[0], s[1], s[2], pitch, roll, ref, 21.0 + 1e-4 * i))
    out.write("".join(lines))
    out.close()


if __name__ == "__main__":
    main()
