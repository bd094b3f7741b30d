#!/usr/bin/env bash
# Escape probes leave the gas as it is, and a run with probes interrupted while sampling resumes to the same bytes.
# usage: probes_resume.sh KINESCAPE WORKDIR
set -euo pipefail
K=$1
W=$2
rm -rf "$W" && mkdir -p "$W" && cd "$W"
# A short transient (a known bias, beside the point here) and a fixed number of batches.
gas=(--lambda0 6 --kn0 0.1 --r1 4 --min-transient 30 --target-error 1e-4 --min-batches 40 --max-batches 40
     --threads 2 --progress never)
"$K" run "${gas[@]}" --out plain 2>/dev/null
"$K" run "${gas[@]}" --escape-probes 16 --out whole 2>/dev/null
# The same gas: the profile byte for byte, and the real-escape column of the probes' batches is the plain run's Phi.
cmp plain/profile.dat whole/profile.dat
diff <(grep -v '^#' plain/batches.dat | cut -d' ' -f3) <(grep -v '^#' whole/batches.dat | cut -d' ' -f5)
test "$(jq -r .escape_estimator whole/run.json)" = probes
test "$(jq '.probe_launches > 0' whole/run.json)" = true
# Interrupted while sampling (exit 4 = checkpoint written), then resumed: the same bytes as the whole run.
"$K" run "${gas[@]/never/always}" --escape-probes 16 --out split 2> split.log & pid=$!
for _ in $(seq 600); do grep -q "^sampling " split.log 2> /dev/null && break; sleep 0.05; done
kill -INT "$pid"
set +e; wait "$pid"; rc=$?; set -e
if [ "$rc" -ne 4 ]; then echo "FAIL: first part exited $rc, expected 4 (interrupted)"; exit 1; fi
"$K" run "${gas[@]}" --escape-probes 16 --out split --resume 2>/dev/null
cmp whole/profile.dat split/profile.dat
cmp whole/batches.dat split/batches.dat
diff <(grep -v wall_seconds whole/run.json) <(grep -v wall_seconds split/run.json)
echo "probes leave the gas unchanged; the resumed run is identical to the uninterrupted one"
