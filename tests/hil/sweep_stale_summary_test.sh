#!/bin/sh
# `hil sweep` end to end over the in-process bus: two cells of
# tests/hil/short_following.toml, one that runs and one whose scenario is
# refused (controller.law = "bogus"). The refused cell's folder holds a
# summary.json from an earlier sweep: the results must not show its
# figures (a cell's old summary is removed before it runs), the failed
# cell's row names its error, and the sweep exits 1.
# Usage: sweep_stale_summary_test.sh PATH/TO/hil SOURCE_DIR
set -u
hil=$1
src=$2
. "$src/tests/lib.sh"
make_work sweep_stale_test

cp "$src/tests/hil/short_following.toml" "$work/base.toml"
cat > "$work/sweep.toml" <<'TOML'
[sweep]
base = "base.toml"
jobs = 2
metrics = ["peak_normal_force_n", "cycles"]
[grid]
"controller.law" = ["transition", "bogus"]
TOML
mkdir -p "$work/out/law-_bogus_"
printf '{\n  "peak_normal_force_n": 98765.4321,\n  "cycles": 4242\n}\n' > "$work/out/law-_bogus_/summary.json"

"$hil" sweep "$work/sweep.toml" --bus loopback --out "$work/out" > "$work/sweep.log" 2>&1
rc=$?
[ "$rc" -eq 1 ] || { cat "$work/sweep.log"; fail "expected exit 1 (one failed cell), got $rc"; }
results="$work/out/results.md"
[ -s "$results" ] || fail "no results.md"
grep -q "98765" "$results" && { cat "$results"; fail "the failed cell shows the stale summary's figures"; }
grep -q "4242" "$results" && { cat "$results"; fail "the failed cell shows the stale summary's cycles"; }
grep '"bogus"' "$results" | grep -q "failed" || { cat "$results"; fail "the bogus cell is not marked failed"; }
grep '"bogus"' "$results" | grep -q "law" || { cat "$results"; fail "the bogus cell's error does not name the key"; }
grep '"transition"' "$results" | grep -q "| ok |" || { cat "$results"; fail "the transition cell did not run"; }
echo "ok: the stale summary was not reported"
