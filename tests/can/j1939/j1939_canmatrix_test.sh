#!/usr/bin/env bash
# The shipped J1939 DBC loads in canmatrix without a word, canmatrix takes its messages as J1939
# parameter groups (PGN, source, destination, priority, SPNs), their layouts agree with
# canmatrix's own J1939 database, and canmatrix decodes every payload our encoders produce
# (j1939_emitter's log) to the values we gave -- by identifier, and by PGN from another source.
#
#   j1939_canmatrix_test.sh J1939_EMITTER SOURCE_DIR
set -euo pipefail
emitter=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$emitter" --log "$work/j1939.log" --expect "$work/expect.json"
/usr/bin/python3 "$src/tests/can/j1939/j1939_canmatrix_check.py" \
  "$src/dbc/compass_gateway_j1939.dbc" "$work/expect.json"
