#!/bin/sh
# A run's and a sweep's index.html rendered in headless Chromium (Debian's
# chromium, tools/install-deps): a two-cell sweep of
# tests/hil/short_following.toml over the in-process bus (one cell refused),
# then for the sweep's page and the cell's page, `chromium --headless
# --dump-dom` with its console on stderr. Fails on
#   - any console message (the pages have no script: any is an error),
#   - an <img> whose file is missing or not a PNG, an <a> whose file is
#     missing (every link is relative: no http),
#   - a quoted string or raw JSON ({ or [) in a table cell,
#   - a summary table without units, a sweep page without a link to the
#     cell's report or without its mean-and-spread table.
# Usage: report_html_test.sh PATH/TO/hil SOURCE_DIR
set -u
hil=$1
src=$2
py=/usr/bin/python3
. "$src/tests/lib.sh"
make_work report_html_test
browser=$(command -v chromium || command -v chromium-headless-shell) ||
  fail "no chromium: tools/install-deps installs Debian's chromium"

cp "$src/tests/hil/short_following.toml" "$work/base.toml"
cat > "$work/sweep.toml" <<'TOML'
[sweep]
base = "base.toml"
jobs = 2
metrics = ["peak_normal_force_n", "force_mean_n", "max_abs_torque_nm", "cycles"]
replicates = ["controller.law"]  # one grid point of both cells: the page's statistics table
[grid]
"controller.law" = ["transition", "bogus"]
TOML
"$hil" sweep "$work/sweep.toml" --bus loopback --out "$work/out" > "$work/sweep.log" 2>&1
[ $? -eq 1 ] || { cat "$work/sweep.log"; fail "expected exit 1 (the bogus cell fails)"; }
[ -s "$work/out/index.html" ] || { cat "$work/sweep.log" "$work/out/report.log"; fail "no sweep index.html"; }
cell="$work/out/law-_transition_"
[ -s "$cell/index.html" ] || { cat "$cell/report.log"; fail "no index.html for the cell"; }

# Renders $1 (an index.html), writes $1.dom and $1.console.
render() {
  profile="$work/profile"
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$profile" \
    --enable-logging=stderr --v=0 --dump-dom "file://$1" > "$1.dom" 2> "$1.err" ||
    { tail -n 20 "$1.err"; fail "chromium could not render $1"; }
  grep ":CONSOLE" "$1.err" > "$1.console"
  [ -s "$1.dom" ] || fail "chromium dumped no DOM for $1"
}
render "$work/out/index.html"
render "$cell/index.html"

$py - "$work/out/index.html" "$cell/index.html" <<'PY' || fail "the pages have errors (above)"
import html.parser, os, re, sys

class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs, self.links, self.cells, self.cell, self.headers = [], [], [], None, []
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img": self.imgs.append(a.get("src", ""))
        if tag == "a": self.links.append(a.get("href", ""))
        if tag in ("td", "th"): self.cell = ""
    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None:
            (self.headers if tag == "th" else self.cells).append(self.cell.strip())
            self.cell = None
    def handle_data(self, data):
        if self.cell is not None: self.cell += data

errors = []
pages = {}
for index in sys.argv[1:]:
    with open(index + ".console") as f:
        errors += [f"{index}: console: {line.strip()}" for line in f]
    p = Page()
    with open(index + ".dom") as f:
        p.feed(f.read())
    pages[index] = p
    base = os.path.dirname(index)
    for src in p.imgs:
        path = os.path.join(base, src)
        if not os.path.exists(path):
            errors.append(f"{index}: missing image {src}")
        else:
            with open(path, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    errors.append(f"{index}: {src} is not a PNG")
    for href in p.links:
        if re.match(r"[a-z]+:", href):
            errors.append(f"{index}: a link leaves the folder: {href}")
        elif not os.path.exists(os.path.join(base, href.split("#")[0])):
            errors.append(f"{index}: broken link {href}")
    for c in p.cells:
        if re.search(r'^".*"$|[{}]|^\[', c):
            errors.append(f"{index}: a table cell shows raw text: {c!r}")
sweep, run = pages[sys.argv[1]], pages[sys.argv[2]]
if not any(h.endswith("law-_transition_/index.html") for h in sweep.links):
    errors.append("the sweep page does not link the transition cell's report")
if "transition" not in sweep.cells or "bogus" not in sweep.cells:
    errors.append("the sweep page's results do not show both laws unquoted")
if not any(h.startswith("force mean") and "mean ± sd" in h for h in sweep.headers):
    errors.append("the sweep page has no mean-and-spread table")
if "unit" not in run.headers or "N" not in run.cells or "mm" not in run.cells:
    errors.append("the run's summary table has no unit column with N and mm")
if not run.imgs:
    errors.append("the run's page shows no plot")
for e in errors:
    print("report_html_test:", e)
sys.exit(1 if errors else 0)
PY
echo "ok: the sweep's and the run's pages render with every image and link and no console message"
