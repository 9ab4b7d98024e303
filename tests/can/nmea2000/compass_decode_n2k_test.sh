#!/usr/bin/env bash
# compass-decode --profile nmea2000 as users run it: golden input (standard PGNs, proprietary
# PGNs, fast packets whole / interleaved / with a lost frame, foreign and malformed frames) and
# reviewed golden output in data/, from a file and from stdin; --manufacturer-code; the NMEA 2000
# DBC (--print-dbc = the shipped file, --check-dbc); options refused with a reason.
#
#   compass_decode_n2k_test.sh COMPASS_DECODE SOURCE_DIR
set -uo pipefail
decode=$1 src=$2
data=$src/tests/can/nmea2000/data
dbc=$src/dbc/compass_gateway_nmea2000.dbc
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

"$decode" --profile nmea2000 "$data/n2k_candump.log" >"$work/file.out" || bad "exit status $?"
if diff -u "$data/n2k_candump.decoded" "$work/file.out"; then ok "golden output"
else bad "output differs from data/n2k_candump.decoded"; fi
"$decode" --profile nmea2000 <"$data/n2k_candump.log" >"$work/stdin.out"
cmp -s "$work/file.out" "$work/stdin.out" && ok "stdin gives the same" || bad "stdin differs"

# Another manufacturer code: our frames are foreign, the Airmar-coded frame (135) is decoded.
"$decode" --profile nmea2000 --manufacturer-code 135 "$data/n2k_candump.log" >"$work/135.out"
grep -q '18FF0523#FE9F51C55FD204C0  pgn=65285 src=35 dst=255 prio=6  proprietary, manufacturer 2046, industry 4: not a compass-gateway message' "$work/135.out" &&
  grep -q '18FF0587#87980102FFFFFFFF  CalibrationStatus pgn=65285 src=135 ' "$work/135.out" &&
  ok "--manufacturer-code 135" || bad "--manufacturer-code 135 did not switch the proprietary PGNs"
# The standard PGNs do not depend on it.
grep -q '09F11223#07393085FFA409FD  VesselHeading' "$work/135.out" && ok "standard PGNs unaffected" ||
  bad "standard PGNs changed with the manufacturer code"

# --gateway-address tells commands from acks on 61184.
echo "(1.000000) can0 18EF10F9#FE9F010178000000" |
  "$decode" --profile nmea2000 --gateway-address 16 >"$work/gw16.out"
grep -q 'CalibrationCommand pgn=61184 src=249 dst=16' "$work/gw16.out" && ok "--gateway-address 16" ||
  bad "--gateway-address: $(cat "$work/gw16.out")"

# The DBC.
"$decode" --profile nmea2000 --print-dbc >"$work/printed.dbc"
cmp -s "$work/printed.dbc" "$dbc" && ok "--print-dbc = shipped NMEA 2000 DBC" ||
  bad "--print-dbc differs from dbc/compass_gateway_nmea2000.dbc"
"$decode" --profile nmea2000 --check-dbc "$dbc" && ok "--check-dbc accepts the shipped DBC" ||
  bad "--check-dbc rejects the shipped DBC"
"$decode" --profile nmea2000 --print-dbc --gateway-address 16 --tool-address 128 \
  --manufacturer-code 1234 >"$work/other.dbc"
grep -q "BO_ $((0x89F11210)) VesselHeading: 8 CompassGateway" "$work/other.dbc" &&
  grep -q "BO_ $((0x98EF1080)) CalibrationCommand: 8 ServiceTool" "$work/other.dbc" &&
  grep -q 'SG_ ManufacturerCode : 0|11@1+ (1,0) \[1234|1234\]' "$work/other.dbc" &&
  ok "--print-dbc for other addresses and code" || bad "--print-dbc options ignored"
sed 's/ SG_ Heading : 8|16@1+ (0.0001,0)/ SG_ Heading : 8|16@1+ (0.001,0)/' "$dbc" >"$work/drifted.dbc"
cmp -s "$work/drifted.dbc" "$dbc" && bad "sed did not change the copy"
if "$decode" --profile nmea2000 --check-dbc "$work/drifted.dbc" 2>"$work/check.err"; then
  bad "--check-dbc accepted a DBC with a changed scale"
else
  grep -q 'Heading : 8|16@1+ (0.001,0)' "$work/check.err" && grep -q 'n2k_catalog.hpp' "$work/check.err" &&
    grep -q -- '--profile nmea2000 --print-dbc' "$work/check.err" &&
    ok "--check-dbc names the drifted line and the regeneration command" ||
    bad "--check-dbc message: $(cat "$work/check.err")"
fi
# The native DBC is not the NMEA 2000 one.
if "$decode" --profile nmea2000 --check-dbc "$src/dbc/compass_gateway.dbc" 2>/dev/null; then
  bad "--profile nmea2000 accepted the native DBC"
else ok "the native DBC is not the NMEA 2000 DBC"; fi

# Options refused with a reason.
if "$decode" --profile nmea2000 --node-id 3 </dev/null 2>"$work/e1"; then bad "--node-id accepted"
else grep -q 'not used with --profile nmea2000' "$work/e1" && ok "--node-id refused" || bad "$(cat "$work/e1")"; fi
if "$decode" --manufacturer-code 5 </dev/null 2>"$work/e2"; then bad "--manufacturer-code without profile"
else grep -q 'needs --profile nmea2000' "$work/e2" && ok "--manufacturer-code needs the profile" || bad "$(cat "$work/e2")"; fi
if "$decode" --profile nmea2000 --manufacturer-code 2047 </dev/null 2>"$work/e3"; then bad "code 2047 accepted"
else grep -q 'out of range' "$work/e3" && ok "--manufacturer-code 2047 refused" || bad "$(cat "$work/e3")"; fi
if "$decode" --profile canopen </dev/null 2>/dev/null; then bad "--profile canopen accepted"
else ok "unknown profile refused"; fi
exit $fail
