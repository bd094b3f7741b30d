#!/usr/bin/env bash
# A run killed outright (SIGKILL: no handler runs, only the periodic checkpoint survives) and resumed, three
# times over, ends with the same bytes as an uninterrupted run. (This case's transient is ~0.2 s of its ~8 s,
# so the kills land in the sampling; the checkpoint holds the phase, the batches and the open window.)
# usage: crash_resume_loop.sh KINESCAPE WORKDIR
set -euo pipefail
K=$1
W=$2
rm -rf "$W" && mkdir -p "$W" && cd "$W"
args=(--lambda0 0 --kn0 0.01 --r1 3 --particles-per-cell 20 --target-error 0.0015 --threads 2)
"$K" run "${args[@]}" --progress never --out whole 2>/dev/null
# A checkpoint every 0.1 s of wall time, so each kill loses at most that much work.
crash=(--checkpoint-minutes 0.00167 --progress always)
kills=0
resume=()
for round in 1 2 3; do
  "$K" run "${args[@]}" "${crash[@]}" "${resume[@]}" --out split 2> "split$round.log" & pid=$!
  # Kill once this round has written a checkpoint of its own (newer than the round's log), mid-run.
  for _ in $(seq 400); do
    [ split/checkpoint.bin -nt "split$round.log" ] && grep -q " t = " "split$round.log" && break
    sleep 0.05
  done
  sleep 0.3
  if kill -KILL "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
  wait "$pid" || true
  test -f split/checkpoint.bin
  resume=(--resume)
done
# Every kill must have hit a live run, and the last one must have reached the sampling, or the test
# proves less than it says.
test "$kills" = 3
grep -q "sampling" split3.log
"$K" run "${args[@]}" --progress never --out split --resume 2>/dev/null
cmp whole/profile.dat split/profile.dat
cmp whole/batches.dat split/batches.dat
diff <(grep -v wall_seconds whole/run.json) <(grep -v wall_seconds split/run.json)
test ! -e split/checkpoint.bin
echo "run killed 3 times and resumed: identical to the uninterrupted one"
