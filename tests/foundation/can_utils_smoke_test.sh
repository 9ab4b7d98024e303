#!/usr/bin/env bash
# can-utils as real clients inside the runner: candump -L records what cansend puts on vcan0 and
# vcan1 (standard, extended, remote and zero-length frames), and only on the interface used. Then
# the Python clients' raw socket (tools/socketcan.py) against them: socketcan_py_check.py.
set -euo pipefail
log=$(mktemp); log1=$(mktemp)
trap 'kill $dump0 $dump1 2>/dev/null || true; rm -f "$log" "$log1"' EXIT

candump -L vcan0 >"$log" & dump0=$!
candump -L vcan1 >"$log1" & dump1=$!
# candump needs a moment to bind; a probe frame tells us when it listens.
for _ in $(seq 50); do
  cansend vcan0 7FF#00; cansend vcan1 7FF#00
  if grep -q ' vcan0 7FF#00' "$log" && grep -q ' vcan1 7FF#00' "$log1"; then break; fi
  sleep 0.1
done

cansend vcan0 123#DEADBEEF
cansend vcan0 18FF4023#0102030405060708
cansend vcan0 456#R
cansend vcan0 001#
cansend vcan1 321#CAFE
here=$(cd "$(dirname "$0")" && pwd)
py_fail=0
/usr/bin/python3 "$here/socketcan_py_check.py" "$here/../../tools" || py_fail=1
sleep 0.5
kill $dump0 $dump1; wait $dump0 $dump1 2>/dev/null || true

fail=0
expect() {  # file pattern
  if grep -Eq "$2" "$1"; then echo "ok: $2"; else echo "FAIL: missing $2 in $1"; fail=1; fi
}
expect "$log" '^\([0-9]+\.[0-9]{6}\) vcan0 123#DEADBEEF$'
expect "$log" '^\([0-9]+\.[0-9]{6}\) vcan0 18FF4023#0102030405060708$'
expect "$log" '^\([0-9]+\.[0-9]{6}\) vcan0 456#R$'
expect "$log" '^\([0-9]+\.[0-9]{6}\) vcan0 001#$'
expect "$log1" '^\([0-9]+\.[0-9]{6}\) vcan1 321#CAFE$'
if grep -q '321#CAFE' "$log"; then echo "FAIL: vcan1 frame seen on vcan0"; fail=1; fi
# What tools/socketcan.py sent, as candump saw it.
expect "$log" '^\([0-9]+\.[0-9]{6}\) vcan0 2B6#01020304$'
expect "$log" '^\([0-9]+\.[0-9]{6}\) vcan0 18FF4023#0807060504030201$'
expect "$log" '^\([0-9]+\.[0-9]{6}\) vcan0 18EF23F9#R8$'
[ "$py_fail" -eq 0 ] || { echo "FAIL: socketcan_py_check.py"; fail=1; }
exit $fail
