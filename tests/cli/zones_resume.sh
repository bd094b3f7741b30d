#!/usr/bin/env bash
# A run with weight zones, interrupted while sampling (its zones placed and its copies made), resumes to the
# same bytes.
# usage: zones_resume.sh KINESCAPE WORKDIR
set -euo pipefail
K=$1
W=$2
rm -rf "$W" && mkdir -p "$W" && cd "$W"
# A short transient (a known bias, beside the point here) and a fixed number of batches.
gas=(--lambda0 6 --kn0 0.1 --r1 4 --min-transient 30 --target-error 1e-4 --min-batches 40 --max-batches 40
     --weight-zones 8 --threads 2 --progress never)
"$K" run "${gas[@]}" --out whole 2>/dev/null
test "$(jq .weight_zones_used whole/run.json)" = 8
"$K" run "${gas[@]/never/always}" --out split 2> split.log & pid=$!
for _ in $(seq 600); do grep -q "^sampling " split.log 2> /dev/null && break; sleep 0.05; done
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
if [ "$rc" -ne 4 ]; then echo "FAIL: first part exited $rc, expected 4 (interrupted)"; exit 1; fi
"$K" run "${gas[@]}" --out split --resume 2>/dev/null
cmp whole/profile.dat split/profile.dat
cmp whole/batches.dat split/batches.dat
diff <(grep -v wall_seconds whole/run.json) <(grep -v wall_seconds split/run.json)
echo "the resumed run with weight zones is identical to the uninterrupted one"
