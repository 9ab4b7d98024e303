#!/usr/bin/env bash
# compass-decode --profile j1939 as users run it: golden input (65256, 61459, the native messages
# on their J1939 PGNs, DM1/DM2 single-frame and through BAM, requests, claims, foreign and
# malformed frames) and reviewed golden output in data/, from a file and from stdin;
# --gateway-address; every frame our C++ encoders write (j1939_emitter) decoded as its message;
# the J1939 DBC (--print-dbc = the shipped file, --check-dbc); options refused with a reason.
#
#   compass_decode_j1939_test.sh COMPASS_DECODE SOURCE_DIR J1939_EMITTER
set -uo pipefail
decode=$1 src=$2 emitter=$3
data=$src/tests/can/j1939/data
dbc=$src/dbc/compass_gateway_j1939.dbc
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

"$decode" --profile j1939 "$data/j1939_candump.log" >"$work/file.out" || bad "exit status $?"
if diff -u "$data/j1939_candump.decoded" "$work/file.out"; then ok "golden output"
else bad "output differs from data/j1939_candump.decoded"; fi
"$decode" --profile j1939 <"$data/j1939_candump.log" >"$work/stdin.out"
cmp -s "$work/file.out" "$work/stdin.out" && ok "stdin gives the same" || bad "stdin differs"

# The golden values of the unit tests, as the tool shows them.
grep -q '18FEE880#002DFFFFD761FFFF  VehicleDirectionSpeed pgn=65256 src=128 dst=255 prio=6  CompassBearing=90.0000000 deg' "$work/file.out" &&
  ok "bearing 90 deg = 00 2D" || bad "65256 golden frame"
grep -q 'packet 2/2, complete (10 bytes):  DM1 pgn=65226 src=128 .* DTC1 SPN=3318 FMI=2 OC=5  DTC2 SPN=516096 FMI=12 OC=1$' "$work/file.out" &&
  ok "BAM-reassembled DM1" || bad "BAM reassembly"

# Every frame of our encoders is decoded as the message it was encoded as, with no error value.
"$emitter" --log "$work/emitted.log" --expect "$work/emitted.json" || bad "emitter failed"
"$decode" --profile j1939 "$work/emitted.log" >"$work/emitted.out"
expected=$(grep -o '"message": "[A-Za-z]*"' "$work/emitted.json" | cut -d'"' -f4)
got=$(sed -E 's/^[^ ]+ [^ ]+ [^ ]+  ([A-Za-z]+) pgn=.*/\1/' "$work/emitted.out")
[ -n "$expected" ] && [ "$expected" = "$got" ] && ok "$(wc -l <"$work/emitted.log") emitted frames decoded as their messages" ||
  bad "emitted frames: $(diff <(echo "$expected") <(echo "$got") | head -5)"
# (Error is a name of the figures of merit and of PitchAndRollCompensated; not of a number.)
if grep -E 'malformed|unknown|reserved|out-of-range|(Bearing|Speed|Pitch|Altitude|Angle|Rate|Latency)=Error' \
  "$work/emitted.out"; then
  bad "an emitted frame decodes with an error"
else ok "no emitted frame decodes with an error"; fi

# --gateway-address: the native messages of another gateway, commands to it.
printf '%s\n' "(1.000000) can0 0CFF4081#3A3050FE69820211" "(1.001000) can0 18EF81F9#0601FFFF00000000" \
  "(1.002000) can0 0CFF4080#3A3050FE69820211" |
  "$decode" --profile j1939 --gateway-address 129 >"$work/gw129.out"
grep -q '0CFF4081#3A3050FE69820211  CompassHeading pgn=65344 src=129 ' "$work/gw129.out" &&
  grep -q 'GatewayCommand pgn=61184 src=249 dst=129 prio=6  Opcode=RequestStatus  Sequence=1  Argument=0' "$work/gw129.out" &&
  grep -q '0CFF4080#3A3050FE69820211  pgn=65344 src=128 dst=255 prio=3  proprietary B CompassHeading' "$work/gw129.out" &&
  ok "--gateway-address 129" || bad "--gateway-address: $(cat "$work/gw129.out")"

# The DBC.
"$decode" --profile j1939 --print-dbc >"$work/printed.dbc"
cmp -s "$work/printed.dbc" "$dbc" && ok "--print-dbc = shipped J1939 DBC" ||
  bad "--print-dbc differs from dbc/compass_gateway_j1939.dbc"
"$decode" --profile j1939 --check-dbc "$dbc" && ok "--check-dbc accepts the shipped DBC" ||
  bad "--check-dbc rejects the shipped DBC"
"$decode" --profile j1939 --print-dbc --gateway-address 16 --tool-address 32 >"$work/other.dbc"
grep -q "BO_ $((0x98FEE810)) VehicleDirectionSpeed: 8 CompassGateway" "$work/other.dbc" &&
  grep -q "BO_ $((0x98EF1020)) GatewayCommand: 8 ServiceTool" "$work/other.dbc" &&
  ok "--print-dbc for other addresses" || bad "--print-dbc options ignored"
sed 's/ SG_ CompassBearing : 0|16@1+ (0.0078125,0)/ SG_ CompassBearing : 0|16@1+ (0.01,0)/' "$dbc" >"$work/drifted.dbc"
cmp -s "$work/drifted.dbc" "$dbc" && bad "sed did not change the copy"
if "$decode" --profile j1939 --check-dbc "$work/drifted.dbc" 2>"$work/check.err"; then
  bad "--check-dbc accepted a DBC with a changed scale"
else
  grep -q 'CompassBearing : 0|16@1+ (0.01,0)' "$work/check.err" && grep -q 'j1939_catalog.hpp' "$work/check.err" &&
    grep -q -- '--profile j1939 --print-dbc' "$work/check.err" &&
    ok "--check-dbc names the drifted line and the regeneration command" ||
    bad "--check-dbc message: $(cat "$work/check.err")"
fi
for other in compass_gateway.dbc compass_gateway_nmea2000.dbc; do
  if "$decode" --profile j1939 --check-dbc "$src/dbc/$other" 2>/dev/null; then
    bad "--profile j1939 accepted $other"
  else ok "$other is not the J1939 DBC"; fi
done

# Options refused with a reason.
refused() {  # refused WHAT EXPECTED-TEXT ARGS...
  local what=$1 text=$2; shift 2
  if "$decode" "$@" </dev/null 2>"$work/err"; then bad "$what accepted"
  else grep -q -- "$text" "$work/err" && ok "$what refused" || bad "$what: $(cat "$work/err")"; fi
}
refused "--node-id" 'not used with --profile j1939' --profile j1939 --node-id 3
refused "--manufacturer-code" 'not used with --profile j1939' --profile j1939 --manufacturer-code 5
refused "--gateway-address 254" 'addresses must be 0..253' --profile j1939 --gateway-address 254
refused "equal addresses" 'different addresses' --profile j1939 --gateway-address 249
refused "--gateway-address without a profile" 'needs --profile nmea2000 or --profile j1939' --gateway-address 5
exit $fail
