#!/usr/bin/env bash
# Third-party check of our codec: can_codec_emitter puts every native message on vcan0 (min, max,
# typical, not available) through our encoder and transport; candump -L records the bus; canmatrix
# decodes the log with the shipped DBC and compares every physical value with what the encoder was
# given. Then the same with 29-bit IDs of node 5 and the DBC compass-decode generates for them.
# Also prints the log decoded by canmatrix and by compass-decode (the excerpt in docs/can-protocol.md).
#
#   canmatrix_vcan_test.sh EMITTER COMPASS_DECODE SHIPPED_DBC
set -euo pipefail
emitter=$1 decoder=$2 dbc=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
dump=
trap '[ -n "$dump" ] && kill $dump 2>/dev/null; rm -rf "$work"' EXIT

record() {  # name, emitter args...
  local name=$1
  shift
  candump -L vcan0 >"$work/$name.log" &
  dump=$!
  for _ in $(seq 50); do  # wait until candump listens
    cansend vcan0 7FF#00
    grep -q ' vcan0 7FF#00' "$work/$name.log" && break
    sleep 0.1
  done
  "$emitter" --interface vcan0 --expect "$work/$name.json" "$@"
  sleep 0.3
  kill $dump
  wait $dump 2>/dev/null || true
  dump=
}

fail=0
record standard
echo "== candump -L decoded by canmatrix with $dbc"
/usr/bin/python3 "$here/canmatrix_compare.py" "$dbc" "$work/standard.log" "$work/standard.json" \
  --table || fail=1
echo "== the same log decoded by compass-decode"
grep -v '7FF#00' "$work/standard.log" | "$decoder" || fail=1

record extended --extended --node-id 5
"$decoder" --print-dbc --extended --node-id 5 >"$work/extended.dbc"
echo "== 29-bit identifiers, node 5, DBC from compass-decode --print-dbc --extended --node-id 5"
/usr/bin/python3 "$here/canmatrix_compare.py" "$work/extended.dbc" "$work/extended.log" \
  "$work/extended.json" || fail=1
exit $fail
