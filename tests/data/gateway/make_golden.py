#!/usr/bin/python3
"""Writes the golden calibration files of tests/data/gateway/ (run from anywhere).

An implementation of the calibration file format (docs/deployment.md) independent of the C++
one: the checksum is zlib's CRC-32 of the payload dumped with sorted keys, no blanks and ASCII
escapes. The C++ tests load these files, so they check the documented format, not just a round
trip through our own encoder. Each file is named after what it catches.
"""
import copy
import json
import os
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))

VALID_PAYLOAD = {
    "protocol": "hmr3300",
    "sensor": "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A10K1234-if00-port0",
    "committed_at": "2024-05-17T09:30:00Z",
    "method": "plane",
    "alpha_deg": 1.25,
    "beta_deg": -2.5,
    "sigma_alpha_deg": 0.0125,
    "sigma_beta_deg": 0.015625,
    "quality": "poor",
    "reasons": ["insufficient_coverage"],
    "samples": 288,
    "coverage_deg": 290.5,
    "in_plane_iron": {
        "hard_iron_body_xy_uT": [3.5, -1.75],
        "soft_iron_correction": [[1.015625, 0.03125], [0.03125, 0.984375]],
        "semi_major_uT": 20.5,
        "semi_minor_uT": 19.25,
        "major_axis_angle_deg": 30.0,
        "residual_rms_uT": 0.125,
        "refinement_iterations": 4,
    },
    "written_by": "compass-gateway 0.1.0",
}


# What a gateway that runs the integrity monitors adds: the swing's field geometry. The files
# above are what older gateways wrote (no "swing"): they must still load, without it.
SWING = {
    "circle_centre_sensor_uT": [0.75, -1.5, 42.25],
    "radius_uT": 19.875,
    "plane_offset_uT": 42.25,
    "noise_sigma_uT": 0.0625,
}


def canonical(payload):
    return json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def document(payload, version=1, checksum=None):
    crc = zlib.crc32(canonical(payload).encode("ascii")) & 0xFFFFFFFF
    return {
        "format": "compass-gateway-calibration",
        "format_version": version,
        "checksum": checksum if checksum is not None else "crc32:%08x" % crc,
        "payload": payload,
    }


def write(name, text):
    with open(os.path.join(HERE, name), "w", encoding="ascii") as f:
        f.write(text)


def text_of(doc):
    return json.dumps(doc, indent=2, ensure_ascii=True) + "\n"


def main():
    valid = text_of(document(VALID_PAYLOAD))
    write("calibration_valid_v1.json", valid)

    no_iron = copy.deepcopy(VALID_PAYLOAD)
    no_iron.update(in_plane_iron=None, quality="good", reasons=[], coverage_deg=360.0)
    write("calibration_valid_without_iron.json", text_of(document(no_iron)))

    with_swing = copy.deepcopy(VALID_PAYLOAD)
    with_swing["swing"] = SWING
    write("calibration_valid_with_swing.json", text_of(document(with_swing)))
    adopted = copy.deepcopy(with_swing)
    adopted["source"] = "mount_monitor"
    write("calibration_valid_from_monitor.json", text_of(document(adopted)))
    bad_source = copy.deepcopy(with_swing)
    bad_source["source"] = "guesswork"
    write("calibration_bad_source.json", text_of(document(bad_source)))
    no_radius = copy.deepcopy(with_swing)
    no_radius["swing"]["radius_uT"] = 0.0
    write("calibration_swing_without_radius.json", text_of(document(no_radius)))

    # Damage of the kind a torn write or a bad SD card produces.
    write("calibration_truncated.json", valid[: len(valid) // 2])
    write("calibration_empty.json", "")
    pos = valid.index('"alpha_deg": 1.25') + len('"alpha_deg": 1.2')
    flipped = valid[:pos] + chr(ord(valid[pos]) ^ 0x01) + valid[pos + 1:]  # 1.25 -> 1.24
    write("calibration_bit_flipped.json", flipped)
    write("calibration_wrong_checksum.json",
          text_of(document(VALID_PAYLOAD, checksum="crc32:00000000")))

    # Valid files that must still not be applied.
    other = copy.deepcopy(VALID_PAYLOAD)
    other["sensor"] = "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_B20K9876-if00-port0"
    write("calibration_other_sensor.json", text_of(document(other)))
    other_protocol = copy.deepcopy(VALID_PAYLOAD)
    other_protocol["protocol"] = "os5000"
    write("calibration_other_protocol.json", text_of(document(other_protocol)))
    write("calibration_future_version.json", text_of(document(VALID_PAYLOAD, version=2)))
    rejected = copy.deepcopy(VALID_PAYLOAD)
    rejected["quality"] = "rejected"
    write("calibration_rejected_quality.json", text_of(document(rejected)))
    absurd = copy.deepcopy(VALID_PAYLOAD)
    absurd["alpha_deg"] = 500.0
    write("calibration_angle_out_of_range.json", text_of(document(absurd)))
    missing = copy.deepcopy(VALID_PAYLOAD)
    del missing["beta_deg"]
    write("calibration_missing_beta.json", text_of(document(missing)))
    write("calibration_not_ours.json", text_of({"alpha": 1.25, "beta": -2.5}))
    write("calibration_json_array.json", "[1, 2, 3]\n")


if __name__ == "__main__":
    main()
