#!/bin/sh
# tools/report.py on a real short run of the elastic-joint cell
# (hil/scenarios/elastic_ic.toml over the in-process bus, shortened to a
# 40 mm pass that cuts the bead's first flank and crests):
#  1. report.py --strict exits 0: every plot had its data;
#  2. each of the cell's plots and the generic ones that apply is a PNG
#     and is listed in index.html with its caption; the generic plots the
#     cell replaces are not drawn;
#  3. without profile.csv, --strict fails naming the plots that lost it.
# Usage: report_elastic_test.sh PATH/TO/hil SOURCE_DIR
set -u
hil=$1
src=$2
. "$src/tests/lib.sh"
make_work report_elastic_test

run="$work/run"
"$hil" run "$src/hil/scenarios/elastic_ic.toml" --bus loopback --out "$run" --no-report --no-progress \
  --set 'robot.start_tool_m=[0.14, 0.0]' --set 'trajectory.path_start_m=[0.14, 0.0]' \
  --set 'trajectory.path_end_m=[0.18, 0.0]' --set trajectory.hold_s=0.2 > "$work/hil.log" 2>&1 ||
  { cat "$work/hil.log"; fail "hil run of the short elastic pass failed"; }

/usr/bin/python3 "$src/tools/report.py" "$run" --strict > "$work/report.log" 2>&1 ||
  { cat "$work/report.log"; fail "report.py --strict failed on the elastic run"; }

plots="tool_path.png remaining_height.png cutting_forces.png rotor_error.png elastic_torques.png
normal_error.png tangential_error.png fft.png"
for p in $plots; do
  [ -s "$run/$p" ] || fail "$p was not drawn"
  [ "$(head -c 4 "$run/$p" | od -An -tx1 | tr -d ' \n')" = "89504e47" ] || fail "$p is not a PNG"
  grep -q "<img src=\"$p\"" "$run/index.html" || fail "index.html does not list $p"
  grep -q "<b>$p</b>: [A-Z][^<]*</figcaption>" "$run/index.html" || fail "index.html has no caption for $p"
done
for p in profile.png torques.png normal_force.png estimates.png balancer.png; do
  [ ! -e "$run/$p" ] || fail "$p is drawn for the elastic cell (it has its own)"
done
[ "$(grep -c '<figure>' "$run/index.html")" -eq 8 ] || fail "index.html lists other than the 8 plots"

rm "$run/profile.csv"
if /usr/bin/python3 "$src/tools/report.py" "$run" --strict > "$work/strict.log" 2>&1; then
  fail "report.py --strict passed without profile.csv"
fi
grep -q "tool_path.png: no data" "$work/strict.log" || { cat "$work/strict.log"; fail "the missing data is not named"; }
grep -q "remaining_height.png: no data" "$work/strict.log" || fail "remaining_height.png's missing data is not named"
echo "report_elastic_test: 8 plots drawn and listed; --strict fails without profile.csv"
