#!/usr/bin/env bash
# The shipped NMEA 2000 DBC loads in canmatrix without a word, and canmatrix decodes every
# single frame our encoders produce for its messages (n2k_emitter's log) to the values we gave.
#
#   n2k_canmatrix_test.sh N2K_EMITTER SOURCE_DIR
set -euo pipefail
emitter=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$emitter" --log "$work/n2k.log" --expect "$work/expect.json"
/usr/bin/python3 "$src/tests/can/nmea2000/n2k_canmatrix_check.py" \
  "$src/dbc/compass_gateway_nmea2000.dbc" "$work/expect.json"
