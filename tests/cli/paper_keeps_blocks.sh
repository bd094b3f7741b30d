#!/usr/bin/env bash
# `make paper` (scripts/paper) where a block's outputs are missing (a fresh clone has no figure outputs): the
# committed text of the block stays, stderr names the command that makes the outputs, the rest is untouched.
set -euo pipefail
root=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
cat > "$work/report.md" <<'MD'
intro
<!-- generated: claims no-such-figure quick -->
| claim | measured | expected (2 sigma) | verdict |
| X.1 | 1 ± 0.1 | 1 +- 10% | PASS |
<!-- end generated -->
outro
MD
cp "$work/report.md" "$work/expected.md"
"$root/scripts/paper" "$work/report.md" claims 2> "$work/stderr"
cmp "$work/report.md" "$work/expected.md" || { echo "FAIL: the block was rewritten"; diff "$work/expected.md" "$work/report.md"; exit 1; }
grep -q "kept the committed 'claims no-such-figure quick' block.*make no-such-figure PROFILE=quick" "$work/stderr" ||
  { echo "FAIL: no note on stderr"; cat "$work/stderr"; exit 1; }
echo "PASS: a block without outputs keeps its text"
