#!/bin/bash
# Whole-process timing of compass-calibrate on a 100k-row swing (docs/PERFORMANCE.md,
# "compass-calibrate"; issue 12 asks for at most 120 ms). Generates the input once with
# compass-calibrate-gen.py, checks that the tool prints its JSON and exits 0, then runs it RUNS
# times and prints the median and minimum of wall, user, sys and user+sys. The medians of CPU
# times are the figures to quote on a shared machine: wall time there includes waiting for a core.
# With perf installed it also prints `perf stat -r RUNS` (mean ± spread, task-clock, page faults).
#
# Usage: tools/bench/compass-calibrate-100k.sh [BINARY [ROWS [RUNS [EXTRA ARGS...]]]]
#   BINARY  default build/bin/compass-calibrate; ROWS default 100000; RUNS default 10.
#   EXTRA ARGS are passed to compass-calibrate, e.g. --method paper.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
bin="${1:-build/bin/compass-calibrate}"
rows="${2:-100000}"
runs="${3:-10}"
shift $(($# < 3 ? $# : 3))
extra=("$@")

data_dir="${TMPDIR:-/tmp}/compass-calibrate-bench"
mkdir -p "$data_dir"
input="$data_dir/swing-$rows.csv"
if [[ ! -s "$input" ]]; then
  /usr/bin/python3 "$here/compass-calibrate-gen.py" "$rows" "$input.tmp"
  mv "$input.tmp" "$input"
fi
echo "input: $input ($(wc -c <"$input") bytes, $rows rows)"
echo "binary: $bin ${extra[*]}"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"

# One checked run first (also warms the page cache): the JSON must parse and report every row.
"$bin" "${extra[@]}" "$input" | /usr/bin/python3 -c '
import json, sys
j = json.load(sys.stdin)
assert j["samples"] == int(sys.argv[1]), j["samples"]
print("check: %d samples, quality %s" % (j["samples"], j["quality"]))' "$rows"

# rusage of each child from wait4: microsecond user and sys times, unlike /usr/bin/time's 10 ms.
/usr/bin/python3 - "$runs" "$bin" "${extra[@]}" "$input" <<'EOF'
import os, statistics, subprocess, sys, time
runs, cmd = int(sys.argv[1]), sys.argv[2:]
wall, user, sys_, cpu = [], [], [], []
for _ in range(runs):
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    wall.append((time.perf_counter() - t0) * 1e3)
    if status != 0:
        sys.exit("run failed: status %d" % status)
    user.append(ru.ru_utime * 1e3)
    sys_.append(ru.ru_stime * 1e3)
    cpu.append((ru.ru_utime + ru.ru_stime) * 1e3)
print("%d runs        median     min (ms)" % runs)
for name, v in (("wall", wall), ("user", user), ("sys", sys_), ("user+sys", cpu)):
    print("%-12s %8.1f %8.1f" % (name, statistics.median(v), min(v)))
EOF

if command -v perf >/dev/null; then
  perf stat -r "$runs" -e task-clock,page-faults "$bin" "${extra[@]}" "$input" 2>&1 >/dev/null |
    grep -E 'task-clock|page-faults|elapsed|user|sys'
fi
