#!/usr/bin/env bash
# compass-decode as users run it: both candump formats from a file and from stdin (golden input
# and reviewed golden output in tests/data/can/), node and frame-format options, --print-dbc
# against the shipped file, and --check-dbc failing with the regeneration command.
#
#   compass_decode_cli_test.sh COMPASS_DECODE SOURCE_DIR
set -uo pipefail
decode=$1 src=$2
data=$src/tests/data/can
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

for input in candump_log_mixed.log candump_default_mixed.txt; do
  expected=$data/${input%.*}.decoded
  "$decode" "$data/$input" >"$work/file.out" 2>"$work/err" || bad "$input: exit status $?"
  if diff -u "$expected" "$work/file.out"; then ok "$input decoded as in ${expected##*/}"
  else bad "$input: output differs from ${expected##*/}"; fi
  "$decode" <"$data/$input" >"$work/stdin.out" || bad "$input via stdin: exit status $?"
  cmp -s "$work/file.out" "$work/stdin.out" && ok "$input: stdin gives the same" ||
    bad "$input: stdin output differs from file output"
  "$decode" - <"$data/$input" >"$work/dash.out"
  cmp -s "$work/file.out" "$work/dash.out" && ok "$input: '-' is stdin" ||
    bad "$input: '-' output differs"
done

# --node-id restricts decoding to one gateway; the others' frames stay raw.
"$decode" --node-id 3 "$data/candump_log_mixed.log" >"$work/node3.out"
grep -q '503#FFFFFFBFFF3F5805  CompassHeading node=3  Heading=NotAvailable' "$work/node3.out" &&
  grep -q '500#39306A7F69020211  unknown ID$' "$work/node3.out" && ok "--node-id 3" ||
  bad "--node-id 3 did not restrict decoding"

# 29-bit identifiers: 18FF4023 is CompassHeading of node 0x23 under --extended.
echo "(1.000000) can0 18FF4023#39306A7F69020211" | "$decode" --extended >"$work/ext.out"
grep -q 'CompassHeading node=35  Heading=123.45 deg' "$work/ext.out" && ok "--extended" ||
  bad "--extended: $(cat "$work/ext.out")"
echo "(1.000000) can0 18FF4023#39306A7F69020211" | "$decode" >"$work/std.out"
grep -q 'unknown ID$' "$work/std.out" && ok "an extended frame is unknown without --extended" ||
  bad "extended frame decoded as standard"
echo "(1.000000) can0 605#39306A7F69020211" | "$decode" --base-id 0x600 >"$work/base.out"
grep -q 'CompassHeading node=5' "$work/base.out" && ok "--base-id 0x600" || bad "--base-id"

# 29-bit command pair (J1939 Proprietary A 0xEF00): commands from any sender to the node, acks
# back to it, at any priority. Decoding every node, the gateways are learned from their broadcast
# messages; before any, a pair frame is named as either.
printf '%s\n' "(1.000000) can0 18EF05F9#0601FFFF00000000" "(1.001000) can0 18FF4023#39306A7F69020211" \
  "(1.002000) can0 18EF23F9#0601FFFF00000000" "(1.003000) can0 18EFF923#060100FFFFFFFFFF" \
  "(1.004000) can0 0CEF2322#0702FFFF1EFBFFFF" "(1.005000) can0 18EF2223#070200FFFFFFFFFF" |
  "$decode" --extended >"$work/pair.out"
grep -q '18EF05F9#0601FFFF00000000  Proprietary A from 249 to 5: GatewayCommand to node 5 or GatewayCommandAck of node 249' "$work/pair.out" &&
  grep -q '18EF23F9#0601FFFF00000000  GatewayCommand node=35 from=249  Opcode=RequestStatus  Sequence=1  Argument=0$' "$work/pair.out" &&
  grep -q '18EFF923#060100FFFFFFFFFF  GatewayCommandAck node=35 to=249  Opcode=RequestStatus  Sequence=1  Result=Ok$' "$work/pair.out" &&
  grep -q '0CEF2322#0702FFFF1EFBFFFF  GatewayCommand node=35 from=34  Opcode=SetDeclination' "$work/pair.out" &&
  grep -q '18EF2223#070200FFFFFFFFFF  GatewayCommandAck node=35 to=34 ' "$work/pair.out" &&
  ok "--extended: commands from any sender, acks to it" || bad "--extended pair: $(cat "$work/pair.out")"
printf '%s\n' "(1.000000) can0 18EF05F9#0601FFFF00000000" "(1.001000) can0 18EFF905#060100FFFFFFFFFF" \
  "(1.002000) can0 18EF06F9#0601FFFF00000000" | "$decode" --extended --node-id 5 >"$work/pair5.out"
grep -q '18EF05F9#0601FFFF00000000  GatewayCommand node=5 from=249 ' "$work/pair5.out" &&
  grep -q '18EFF905#060100FFFFFFFFFF  GatewayCommandAck node=5 to=249 ' "$work/pair5.out" &&
  grep -q '18EF06F9#0601FFFF00000000  unknown ID$' "$work/pair5.out" &&
  ok "--extended --node-id 5: the pair of node 5 only" || bad "--node-id pair: $(cat "$work/pair5.out")"
"$decode" --print-dbc --extended --node-id 5 --tool-address 34 >"$work/ext5.dbc"
grep -q "BO_ $((0x98EF0522)) GatewayCommand: 8 ServiceTool" "$work/ext5.dbc" &&
  grep -q "BO_ $((0x98EF2205)) GatewayCommandAck: 8 CompassGateway" "$work/ext5.dbc" &&
  ok "--print-dbc --extended --tool-address 34" || bad "--tool-address ignored in the DBC"
if "$decode" --tool-address 34 </dev/null 2>"$work/errtool"; then bad "--tool-address without --extended accepted"
else grep -q 'needs --extended' "$work/errtool" && ok "--tool-address needs --extended" || bad "$(cat "$work/errtool")"; fi

# GatewayCounters and GatewayDrops: cumulative, all ones is a count (no not-available value).
printf '%s\n' "(1.000000) can0 580#00A24A0411000000" "(1.001000) can0 590#FFFF0000FFFFFEFF" |
  "$decode" >"$work/counters.out"
grep -q '580#00A24A0411000000  GatewayCounters node=0  SerialLinesAccepted=72000000  SerialLinesRejected=17$' "$work/counters.out" &&
  grep -q '590#FFFF0000FFFFFEFF  GatewayDrops node=0  CanRxDroppedKernel=65535  CommandsDroppedBudget=0  CanFramesDropped=65535  CommandsRejected=65534$' "$work/counters.out" &&
  ok "GatewayCounters and GatewayDrops" || bad "counters: $(cat "$work/counters.out")"

# The DBC from the binary is the shipped DBC; --check-dbc agrees, and fails on a drifted copy.
"$decode" --print-dbc >"$work/printed.dbc"
cmp -s "$work/printed.dbc" "$src/dbc/compass_gateway.dbc" && ok "--print-dbc = shipped DBC" ||
  bad "--print-dbc differs from dbc/compass_gateway.dbc"
"$decode" --check-dbc "$src/dbc/compass_gateway.dbc" && ok "--check-dbc accepts the shipped DBC" ||
  bad "--check-dbc rejects the shipped DBC"
sed 's/ SG_ FieldX : 0|16@1- (0.01,0)/ SG_ FieldX : 0|16@1- (0.02,0)/' \
  "$src/dbc/compass_gateway.dbc" >"$work/drifted.dbc"
cmp -s "$work/drifted.dbc" "$src/dbc/compass_gateway.dbc" && bad "sed did not change the copy"
if "$decode" --check-dbc "$work/drifted.dbc" 2>"$work/check.err"; then
  bad "--check-dbc accepted a DBC with a changed scale"
else
  grep -q 'FieldX : 0|16@1- (0.02,0)' "$work/check.err" && grep -q 'dbc-regenerate' "$work/check.err" &&
    ok "--check-dbc names the drifted line and the regeneration command" ||
    bad "--check-dbc message: $(cat "$work/check.err")"
fi


# Bad options are refused with a reason.
if "$decode" --node-id 16 </dev/null 2>"$work/err16"; then bad "--node-id 16 accepted"
else grep -q 'node id 16' "$work/err16" && ok "--node-id 16 refused" || bad "$(cat "$work/err16")"; fi
if "$decode" --base-id 0x510 </dev/null 2>/dev/null; then bad "unaligned --base-id accepted"
else ok "unaligned --base-id refused"; fi
if "$decode" --base-id 0x580 </dev/null 2>"$work/err580"; then bad "--base-id 0x580 (8-slot alignment) accepted"
else grep -q 'multiple of 0x100' "$work/err580" && ok "--base-id 0x580 refused (16 slots)" || bad "$(cat "$work/err580")"; fi
if "$decode" "$work/missing.log" 2>/dev/null; then bad "missing file accepted"; else ok "missing file refused"; fi
exit $fail
