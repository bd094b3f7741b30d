#!/usr/bin/env bash
# An interrupted run resumed from its checkpoint gives the same bytes as an uninterrupted one.
# usage: resume_identical.sh KINESCAPE WORKDIR
set -euo pipefail
K=$1
W=$2
rm -rf "$W" && mkdir -p "$W" && cd "$W"
args=(--lambda0 0 --kn0 0.01 --r1 3 --particles-per-cell 20 --target-error 0.0015 --threads 2)
"$K" run "${args[@]}" --progress never --out whole 2>/dev/null
# Interrupt the second run while it works; exit 4 = checkpoint written. A run that finished before
# the signal arrived proves nothing, so it counts as a failure.
# The signal goes in once the run reports progress (its handler is installed by then), however loaded the machine.
"$K" run "${args[@]}" --out split --progress always 2> split.log & pid=$!
for _ in $(seq 200); do grep -q "transient t = " split.log 2> /dev/null && break; sleep 0.05; done
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
if [ "$rc" -ne 4 ]; then echo "FAIL: first part exited $rc, expected 4 (interrupted)"; exit 1; fi
test -f split/checkpoint.bin
"$K" run "${args[@]}" --progress never --out split --resume 2>/dev/null
cmp whole/profile.dat split/profile.dat
cmp whole/batches.dat split/batches.dat
# batches.dat holds one row per batch that run.json counts.
test "$(grep -vc '^#' whole/batches.dat)" = "$(jq '.batches | floor' whole/run.json)"
diff <(grep -v wall_seconds whole/run.json) <(grep -v wall_seconds split/run.json)
test ! -e split/checkpoint.bin
echo "resumed run identical to the uninterrupted one"
