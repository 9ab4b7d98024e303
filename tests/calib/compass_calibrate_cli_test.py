#!/usr/bin/python3
"""End-to-end tests of the compass-calibrate binary: JSON keys exactly as documented, exit
statuses 0/2/3, error messages naming line and column, --skip-invalid counting, stdin, --plot.

Usage: compass_calibrate_cli_test.py <compass-calibrate binary> <tests/data/calib directory>
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

BIN = sys.argv[1] if len(sys.argv) > 1 else "compass-calibrate"
DATA = sys.argv[2] if len(sys.argv) > 2 else "tests/data/calib"

KEYS = ["method", "alpha_deg", "beta_deg", "sigma_alpha_deg", "sigma_beta_deg", "samples",
        "skipped_rows", "coverage_deg", "largest_gap_deg", "radius", "plane_offset",
        "residual_rms", "quality", "reasons", "normal", "iterations", "hard_iron",
        "deviation_deg", "accel_check_deg"]


def run(*args, stdin=None):
    p = subprocess.run([BIN, *args], input=stdin, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def data(name):
    return os.path.join(DATA, name)


class Output(unittest.TestCase):
    def test_keys_are_exactly_the_documented_ones_in_order(self):
        rc, out, err = run(data("example_swing.csv"))
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        self.assertEqual(list(j.keys()), KEYS)
        self.assertEqual(j["method"], "plane")
        self.assertEqual(j["quality"], "good")
        self.assertEqual(j["reasons"], [])
        self.assertEqual(j["samples"], 360)
        self.assertEqual(j["skipped_rows"], 0)
        self.assertEqual(len(j["normal"]), 3)
        self.assertEqual(len(j["iterations"]), 1)
        self.assertEqual(list(j["iterations"][0].keys()), ["alpha_deg", "beta_deg"])
        self.assertEqual(len(j["hard_iron"]), 3)
        self.assertEqual(list(j["deviation_deg"].keys()), ["A", "B", "C", "D", "E"])
        self.assertIsInstance(j["accel_check_deg"], dict)

    def test_values_match_the_example_swing(self):
        # make_examples.py: alpha 1.2, beta -2.1 deg, hard iron (3, -1.5), reference 1 deg off.
        j = json.loads(run(data("example_swing.csv"))[1])
        self.assertAlmostEqual(j["alpha_deg"], 1.2, delta=5 * j["sigma_alpha_deg"])
        self.assertAlmostEqual(j["beta_deg"], -2.1, delta=5 * j["sigma_beta_deg"])
        self.assertGreater(j["sigma_alpha_deg"], 0.0)
        self.assertLess(j["sigma_alpha_deg"], 0.05)
        self.assertAlmostEqual(j["coverage_deg"], 360.0, delta=1e-6)
        self.assertAlmostEqual(j["hard_iron"][0], 3.0, delta=0.1)
        self.assertAlmostEqual(j["hard_iron"][1], -1.5, delta=0.1)
        self.assertAlmostEqual(j["deviation_deg"]["A"], 1.0, delta=0.1)
        self.assertAlmostEqual(j["accel_check_deg"]["alpha_deg"], 1.2, delta=0.05)

    def test_stdin_gives_the_same_answer(self):
        with open(data("example_swing.csv")) as f:
            text = f.read()
        rc, out, _ = run("-", stdin=text)
        self.assertEqual(rc, 0)
        self.assertEqual(json.loads(out), json.loads(run(data("example_swing.csv"))[1]))

    def test_column_order_is_free(self):
        with open(data("example_swing.csv")) as f:
            lines = [l.rstrip("\n") for l in f if not l.startswith("#")]
        header = lines[0].split(",")
        order = list(reversed(range(len(header))))
        text = "\n".join(",".join(l.split(",")[i] for i in order) for l in lines) + "\n"
        j = json.loads(run("-", stdin=text)[1])
        self.assertAlmostEqual(j["alpha_deg"], json.loads(run(data("example_swing.csv"))[1])["alpha_deg"],
                               places=12)

    def test_paper_method_lists_its_iterations(self):
        rc, out, _ = run("--method", "paper", "--tolerance", "1e-9", data("example_swing.csv"))
        self.assertEqual(rc, 0)
        j = json.loads(out)
        self.assertEqual(j["method"], "paper")
        self.assertGreater(len(j["iterations"]), 2)
        self.assertAlmostEqual(sum(s["alpha_deg"] for s in j["iterations"]), j["alpha_deg"],
                               places=9)

    def test_paper_method_out_of_iterations_is_poor(self):
        rc, out, _ = run("--method", "paper", "--max-iterations", "1", data("example_swing.csv"))
        self.assertEqual(rc, 0)
        j = json.loads(out)
        self.assertEqual(j["quality"], "poor")
        self.assertIn("not_converged", j["reasons"])
        self.assertEqual(len(j["iterations"]), 1)


class ExitStatus(unittest.TestCase):
    def test_rejected_prints_json_and_exits_3(self):
        rc, out, _ = run(data("partial_arc_60deg.csv"))
        self.assertEqual(rc, 3)
        j = json.loads(out)
        self.assertEqual(list(j.keys()), KEYS)
        self.assertEqual(j["quality"], "rejected")
        self.assertIn("insufficient_coverage", j["reasons"])
        self.assertIsNone(j["hard_iron"])
        self.assertIsNone(j["deviation_deg"]["B"])
        self.assertIsNone(j["accel_check_deg"])

    def test_max_angle_rejects(self):
        rc, out, _ = run("--max-angle", "0.5", data("example_swing.csv"))
        self.assertEqual(rc, 3)
        self.assertIn("angles_out_of_range", json.loads(out)["reasons"])

    def test_usage_errors_exit_2(self):
        self.assertEqual(run("--method", "magic", data("example_swing.csv"))[0], 2)
        self.assertEqual(run()[0], 2)
        self.assertEqual(run("--max-iterations", "zero", data("example_swing.csv"))[0], 2)

    def test_missing_file_exits_2_with_the_reason(self):
        rc, out, err = run(data("no_such_file.csv"))
        self.assertEqual(rc, 2)
        self.assertEqual(out, "")
        self.assertIn("cannot open", err)
        self.assertIn("No such file", err)


class MalformedInput(unittest.TestCase):
    def check(self, name, *needles):
        rc, out, err = run(data(name))
        self.assertEqual(rc, 2, err)
        self.assertEqual(out, "")
        for n in needles:
            self.assertIn(n, err)

    def test_wrong_field_count_names_line_and_column(self):
        self.check("bad_field_count.csv", "line 4, column 3", "expected 3 fields", "found 2")

    def test_non_number_names_line_and_column(self):
        self.check("not_a_number.csv", "line 4, column 3", "'4x5.0'", "not a number")

    def test_non_finite_names_line_and_column(self):
        self.check("non_finite_value.csv", "line 3, column 1", "'inf'", "not finite")

    def test_missing_required_column(self):
        self.check("missing_column.csv", "line 1", "'mz'")

    def test_first_invalid_row_fails_without_skip_invalid(self):
        self.check("with_invalid_rows.csv", "line 20, column 3")

    def test_skip_invalid_skips_and_counts(self):
        rc, out, err = run("--skip-invalid", "-v", data("with_invalid_rows.csv"))
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        self.assertEqual(j["skipped_rows"], 3)
        self.assertEqual(j["samples"], 100)
        for needle in ("line 20, column 3", "line 41, column 2", "line 62, column 3"):
            self.assertIn(needle, err)

    def test_all_rows_invalid_is_bad_input(self):
        rc, out, err = run("--skip-invalid", "-", stdin="mx,my,mz\n1,2\nx,1,2\n")
        self.assertEqual(rc, 2)
        self.assertIn("no data rows", err)
        self.assertIn("2 rows", err)


class ExactMessages(unittest.TestCase):
    """The whole of stderr, byte for byte: the messages did not change when the reader was made
    fast (issue 12); these are the texts the earlier reader printed."""

    def check(self, args, expected, stdin=None, rc=2):
        got_rc, out, err = run(*args, stdin=stdin)
        self.assertEqual(got_rc, rc, err)
        if rc == 2:
            self.assertEqual(out, "")
        self.assertEqual(err, expected)

    def test_malformed_files(self):
        for name, message in (
                ("bad_field_count.csv", "line 4, column 3: expected 3 fields (as in the header), found 2"),
                ("not_a_number.csv", "line 4, column 3: 'mz' value '4x5.0' is not a number"),
                ("non_finite_value.csv", "line 3, column 1: 'mx' value 'inf' is not finite"),
                ("missing_column.csv", "line 1: header lacks the required column 'mz' (need mx, my, mz)"),
                ("with_invalid_rows.csv", "line 20, column 3: expected 3 fields (as in the header), found 2")):
            path = data(name)
            self.check([path], "compass-calibrate: %s: %s\n" % (path, message))

    def test_skipped_rows_listed_with_verbose(self):
        path = data("with_invalid_rows.csv")
        _, _, err = run("--skip-invalid", "-v", path)
        self.assertEqual(err.splitlines()[:3], [
            "compass-calibrate: %s: skipped line 20, column 3: expected 3 fields (as in the header), found 2" % path,
            "compass-calibrate: %s: skipped line 41, column 2: 'my' value 'abc' is not a number" % path,
            "compass-calibrate: %s: skipped line 62, column 3: 'mz' value 'nan' is not finite" % path])

    def test_stdin_crlf_and_no_header(self):
        self.check(["-"], "compass-calibrate: <stdin>: line 2, column 3: 'mz' value 'x' is not a number\n",
                   stdin="mx,my,mz\r\n1,2,x\r\n")
        self.check(["-"], "compass-calibrate: <stdin>: no header row (expected a line naming the "
                          "columns, e.g. 'mx,my,mz')\n", stdin="# nothing\n\n")
        self.check(["-"], "compass-calibrate: <stdin>: line 3, column 4: expected 3 fields (as in the "
                          "header), found 4\n", stdin="mx,my,mz\n1,2,3\n1,2,3,\n")

    def test_a_large_file_fails_on_its_bad_line(self):
        # Past the reader's first 1 MiB block, from a file and from a pipe.
        rows = "".join("%.4f,%.4f,%.4f\n" % (20 + i * 1e-4, -3 - i * 1e-4, 45.0) for i in range(60000))
        text = "mx,my,mz\n" + rows + "1,2,3x\n" + rows
        message = ": line 60002, column 3: 'mz' value '3x' is not a number\n"
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "big.csv")
            with open(path, "w") as f:
                f.write(text)
            self.check([path], "compass-calibrate: " + path + message)
        self.check(["-"], "compass-calibrate: <stdin>" + message, stdin=text)


class Plot(unittest.TestCase):
    def test_candump_log_is_detected_and_read(self):
        # The CSV's samples as CompassFieldRaw frames (0.01 uT, the wire's resolution) of node 0.
        j_csv = json.loads(run(data("example_swing.csv"))[1])
        with open(data("example_swing.csv")) as f:
            rows = [line.strip().split(",") for line in f if line.strip() and line[0] != "#"]
        head = rows[0]
        ix = [head.index(k) for k in ("mx", "my", "mz")]
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "swing.log")
            with open(path, "w") as f:
                for i, r in enumerate(rows[1:]):
                    raw = [round(float(r[k]) * 100) & 0xFFFF for k in ix]
                    data_hex = b"".join(v.to_bytes(2, "little") for v in raw).hex().upper()
                    f.write(f"({1000 + 0.1 * i:.6f}) can0 520#{data_hex}{i % 255:02X}FF\n")
                    f.write(f"({1000 + 0.1 * i:.6f}) can0 500#0000000000000000\n")
            rc, out, err = run("-v", path)
            self.assertEqual(rc, 0, err)
            self.assertIn(f"{len(rows) - 1} CompassFieldRaw samples of node 0", err)
            j = json.loads(out)
            self.assertEqual(j["samples"], j_csv["samples"])
            self.assertAlmostEqual(j["alpha_deg"], j_csv["alpha_deg"], delta=0.01)
            # Another node has no frames in this log.
            rc, _, err = run("--node-id", "1", path)
            self.assertEqual(rc, 2)
            self.assertIn("no CompassFieldRaw frames of node 1", err)

    def test_plot_is_well_formed_svg_with_the_panels(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "out.svg")
            rc, _, err = run("--plot", path, "--field-unit", "uT", data("example_swing.csv"))
            self.assertEqual(rc, 0, err)
            root = ET.parse(path).getroot()
            self.assertTrue(root.tag.endswith("svg"))
            text = " ".join(t.text or "" for t in root.iter() if t.tag.endswith("text"))
            for needle in ("Z against X", "Z against Y", "Components before compensation",
                           "Components after compensation", "Result", "good", "X (uT)",
                           "time (s)", "Against heading, before (sensor frame)",
                           "Against heading, after (body frame)",
                           "Body Y against X, ellipse",
                           "Deviation, residual", "heading (\u00b0)"):
                self.assertIn(needle, text)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
