#!/usr/bin/env bash
# `kinescape sweep`: replicas merged by the combine rule, finished replicas reused on a second call, and --
# where the build has MPI and mpirun exists -- the same merged bytes from 2 ranks as from the serial sweep.
# usage: sweep_merge.sh KINESCAPE PROFILE WORKDIR
set -euo pipefail
K=$1
P=$2
W=$3
rm -rf "$W" && mkdir -p "$W/serial" "$W/mpi"
(cd "$W/serial" && "$K" sweep --profile "$P" --out sweep 2> sweep.log)
# The merge is the rule: free@1's two replicas, recombined here from their run.json files.
python3 - "$W/serial/sweep" <<'PY'
import json, math, sys
d = sys.argv[1]
runs = [json.load(open(f"{d}/free@1.{k}/run.json")) for k in (1, 2)]
v = [r["phi_over_phi00"] for r in runs]; e = [r["phi_over_phi00_err"] for r in runs]
mean = sum(v) / 2
err = max(math.sqrt(sum((x - mean) ** 2 for x in v) / 1 / 2), sum(e) / 2 / math.sqrt(2))
case = next(c for c in json.load(open(f"{d}/sweep.json"))["cases"] if c["name"] == "free@1")
assert abs(case["phi_over_phi00"] - mean) <= 1e-12 * mean, (case, mean)
assert abs(case["phi_over_phi00_err"] - err) <= 1e-9 * err, (case, err)
assert [r["seed"] for r in case["replicas"]] == [1, 2]
print("merge rule reproduced:", mean, "+-", err)
PY
# A second call reuses every finished replica and rewrites the same merged bytes.
cp "$W/serial/sweep/sweep.json" "$W/first.json"
(cd "$W/serial" && "$K" sweep --profile "$P" --out sweep 2> again.log)
test "$(grep -c ': reused' "$W/serial/again.log")" = 5
cmp "$W/first.json" "$W/serial/sweep/sweep.json"
# One job-array element: task 4 (the case `zero`) alone, nothing merged; its run equals the full sweep's.
mkdir -p "$W/task" && (cd "$W/task" && "$K" sweep --profile "$P" --out sweep --task 4 2> task.log)
test ! -e "$W/task/sweep/sweep.json" && test ! -e "$W/task/sweep/free@1.1"
cmp "$W/serial/sweep/zero/profile.dat" "$W/task/sweep/zero/profile.dat"
if "$K" sweep --help | grep -q "mpirun" && command -v mpirun > /dev/null && ldd "$K" | grep -q libmpi; then
  (cd "$W/mpi" && mpirun --oversubscribe --allow-run-as-root -np 2 "$K" sweep --profile "$P" --out sweep 2> sweep.log)
  cmp "$W/serial/sweep/sweep.json" "$W/mpi/sweep/sweep.json"
  cmp "$W/serial/sweep/sweep.dat" "$W/mpi/sweep/sweep.dat"
  echo "2 MPI ranks: merged output identical to the serial sweep"
else
  echo "this build has no MPI: the serial sweep only"
fi
