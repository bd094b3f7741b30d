#!/usr/bin/env bash
# `kinescape table build` interrupted in the middle of a point keeps that point's checkpoint, and the same
# command resumes it: the point and the table come out as from an uninterrupted build.
# usage: table_resume.sh KINESCAPE WORKDIR
set -euo pipefail
K=$1
W=$2
rm -rf "$W" && mkdir -p "$W" && cd "$W"
args=(--lambda0 0 --kn0 0.01 --r1 3 --particles-per-cell 20 --target-error 0.0015 --threads 2)
"$K" table build "${args[@]}" --dir whole > /dev/null 2>&1
# The signal goes in once the point's run has started (its handler is installed right after it names itself).
"$K" table build "${args[@]}" --dir split > split.out 2> split.log & pid=$!
for _ in $(seq 400); do grep -q "kinescape run: lambda0 = " split.log 2> /dev/null && break; sleep 0.05; done
sleep 0.5
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
if [ "$rc" -ne 4 ]; then echo "FAIL: the interrupted build exited $rc, expected 4 (interrupted)"; exit 1; fi
grep -q "interrupted: .* keeps the 0 points before this one" split.out
test -f split/runs/l0_k0.01/checkpoint.bin
"$K" table build "${args[@]}" --dir split > /dev/null 2> resume.log
grep -q "resumed from its checkpoint" resume.log
point=runs/l0_k0.01
cmp whole/$point/profile.dat split/$point/profile.dat
diff <(grep -v wall_seconds whole/$point/run.json) <(grep -v wall_seconds split/$point/run.json)
diff <(grep -v '^#' whole/table.dat) <(grep -v '^#' split/table.dat)
test ! -e split/$point/checkpoint.bin
echo "resumed table point identical to the uninterrupted one"
