#!/usr/bin/env bash
# The vcan runner must be honest: it passes CMD's exit status through, streams stdout and stderr
# separately, carries the working directory and environment, gives each parallel run its own
# interfaces, and leaves no UML process behind after a timeout.
set -uo pipefail
run=${1:?usage: vcan_runner_test.sh path/to/vcan-run}
fail=0
check() {  # description, then a command that must succeed
  local what=$1; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$run" -- sh -c 'exit 7'; rc=$?
check "exit status 7 passes through (got $rc)" test "$rc" -eq 7

"$run" -- true; rc=$?
check "exit status 0 passes through (got $rc)" test "$rc" -eq 0

(cd "$tmp" && CGW_RUNNER_PROBE='a b$c' "$run" --ifaces 3 -- \
  sh -c 'echo "out:$PWD:$CGW_RUNNER_PROBE"; echo "err:$(ip -br link | grep -c "^vcan")" >&2; \
         for i in 0 1 2; do cat /sys/class/net/vcan$i/operstate; done' \
  >"$tmp/out" 2>"$tmp/err"); rc=$?
check "3 interfaces run exits 0" test "$rc" -eq 0
check "stdout streamed, cwd and environment carried" grep -qx "out:$tmp:a b\$c" "$tmp/out"
check "stderr streamed separately, 3 vcan interfaces" grep -qx "err:3" "$tmp/err"
check "vcan interfaces are up" test "$(grep -c -E '^(up|unknown)$' "$tmp/out")" -eq 3

"$run" -- sh -c 'test -e /nonexistent-path'; rc=$?
check "a failing command fails the runner (got $rc)" test "$rc" -ne 0

"$run" --ifaces 0 -- true 2>/dev/null; rc=$?
check "bad arguments are an error, not a pass (got $rc)" test "$rc" -eq 125

# Parallel runs: each sees only its own vcan0 (a frame sent in one is not seen in the other).
probe='candump -L -T 2500 vcan0 > "$0" & sleep 0.7; cansend vcan0 "$1"; wait;
       grep -q "$1" "$0" && ! grep -v "$1" "$0" | grep -q vcan0'
"$run" -- sh -c "$probe" "$tmp/a.log" "111#AA" & p1=$!
"$run" -- sh -c "$probe" "$tmp/b.log" "222#BB" & p2=$!
wait $p1; rc1=$?; wait $p2; rc2=$?
check "two runners in parallel both pass, isolated (rc $rc1 $rc2)" test "$rc1" -eq 0 -a "$rc2" -eq 0

start=$(date +%s)
"$run" --timeout 3 -- sleep 60 2>"$tmp/timeout.err"; rc=$?
elapsed=$(($(date +%s) - start))
check "a hanging command times out with 124 (got $rc, ${elapsed}s)" test "$rc" -eq 124
check "the timeout is reported clearly" grep -q "did not finish within 3 s" "$tmp/timeout.err"
umid=$(grep -o 'vcan-run-[0-9]*-[A-Za-z0-9]*' "$tmp/timeout.err" | head -n1)
sleep 1
# "[v]" keeps pgrep from matching its own command line.
no_uml_left() { [ -n "$umid" ] && ! pgrep -f "umid=[v]${umid#v}" >/dev/null; }
check "no process of UML instance '$umid' is left" no_uml_left

if [ "$("$run" --probe)" = uml ]; then
  # A missing UML binary must be a clear failure, never a pass.
  PATH=/nonexistent "$(command -v bash)" "$run" --mode uml -- true 2>"$tmp/nouml.err"; rc=$?
  check "missing linux.uml is an error 125 (got $rc)" test "$rc" -eq 125
  check "missing linux.uml is explained" grep -q "linux.uml not found" "$tmp/nouml.err"
fi

[ $fail -eq 0 ] && echo "vcan_runner_test: all checks passed"
exit $fail
