#!/usr/bin/env bash
# canboatjs (the third-party NMEA 2000 decoder, tools/n2k) decodes every PGN our encoders
# produce, fast packets included, to the values we gave them: n2k_emitter writes a candump -L
# log and what it encoded, tools/n2k/decode-candump.js decodes the log, the comparer checks.
#
#   n2k_canboatjs_test.sh N2K_EMITTER SOURCE_DIR
set -euo pipefail
emitter=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ ! -d "$src/tools/n2k/node_modules/@canboat/canboatjs" ]; then
  echo "FAIL: tools/n2k/node_modules is missing: run tools/install-deps (npm ci in tools/n2k)"
  exit 1
fi
"$emitter" --log "$work/n2k.log" --expect "$work/expect.json"
node "$src/tools/n2k/decode-candump.js" "$work/n2k.log" >"$work/decoded.jsonl"
# The same through stdin.
node "$src/tools/n2k/decode-candump.js" <"$work/n2k.log" >"$work/stdin.jsonl"
cmp -s "$work/decoded.jsonl" "$work/stdin.jsonl" || { echo "FAIL: stdin and file differ"; exit 1; }
/usr/bin/python3 "$src/tests/can/nmea2000/n2k_canboatjs_compare.py" "$work/expect.json" \
  "$work/decoded.jsonl" "${CGW_N2K_TABLE:-}"
