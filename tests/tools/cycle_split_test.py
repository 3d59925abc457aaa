#!/usr/bin/python3
"""tools/cycle_split.py on the in-process bus, briefly (no timed assertion):
  1. one invocation writes the table with its columns and one loopback row
     whose ratios are its own columns' quotients (communication / bare,
     wall / bare) and whose communication is wall - physics - law;
  2. a second invocation keeps the first row (the before of a change) and
     adds its own, with its label;
  3. --bus vcan where there is no vcan0 fails naming the benchmark's error,
     and leaves the table as it was.
Usage: cycle_split_test.py BUILD_DIR SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile

BUILD, SRC = sys.argv[1], sys.argv[2]
SCRIPT = os.path.join(SRC, "tools", "cycle_split.py")
COLUMNS = ["bus", "load avg", "cycles", "wall / cycle [us]", "physics [us]", "law [us]", "communication [us]",
           "bare cycle [us]", "communication / bare", "wall / bare"]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def cycle_split(results, *args):
    p = subprocess.run(["/usr/bin/python3", SCRIPT, "--build", BUILD, "--results", results,
                        "--bench-min-time", "0.05"] + list(args), capture_output=True, text=True, timeout=240)
    text = open(results).read() if os.path.exists(results) else None
    return p, text


def rows(text):
    lines = [l for l in text.splitlines() if l.startswith("| ") or l.startswith("|---")]
    table = [[c.strip() for c in l.strip("|").split("|")] for l in lines if not l.startswith("|---")]
    return table[0], [dict(zip(table[0], r)) for r in table[1:]]


def check_row(row):
    f = {k: float(row[k]) for k in COLUMNS[3:]}
    check(row["bus"] == "loopback", f"bus {row['bus']!r}")
    check(int(row["cycles"]) > 1000, f"{row['cycles']} cycles: not the 6 s task at 4 ms")
    comm = f["wall / cycle [us]"] - f["physics [us]"] - f["law [us]"]
    check(abs(comm - f["communication [us]"]) < 0.2, f"communication {f['communication [us]']} != wall - physics - law {comm}")
    check(abs(f["communication [us]"] / f["bare cycle [us]"] - f["communication / bare"]) < 0.02 * f["communication / bare"] + 0.01,
          f"ratio {f['communication / bare']} is not communication / bare")
    check(abs(f["wall / cycle [us]"] / f["bare cycle [us]"] - f["wall / bare"]) < 0.02 * f["wall / bare"] + 0.01,
          f"ratio {f['wall / bare']} is not wall / bare")
    check(f["bare cycle [us]"] > 0 and f["physics [us]"] > 0, f"non-positive figures in {row}")


def main():
    with tempfile.TemporaryDirectory() as work:
        results = os.path.join(work, "cycle_split.md")
        p, text = cycle_split(results, "--bus", "loopback", "--label", "first")
        check(p.returncode == 0, f"first invocation exited {p.returncode}: {p.stderr}")
        if text is None:
            check(False, "no results file")
        else:
            header, table = rows(text)
            for c in COLUMNS:
                check(c in header, f"column {c!r} missing from {header}")
            check(len(table) == 1, f"expected one row, got {len(table)}")
            if table:
                check_row(table[0])
            p, text = cycle_split(results, "--label", "second")
            check(p.returncode == 0, f"second invocation exited {p.returncode}: {p.stderr}")
            _, table = rows(text)
            check([r["label"] for r in table] == ["first", "second"], f"labels {[r['label'] for r in table]}")
            if not os.path.exists("/sys/class/net/vcan0"):
                before = open(results).read()
                p, _ = cycle_split(results, "--bus", "vcan")
                check(p.returncode == 1, f"--bus vcan without vcan0 exited {p.returncode}")
                check("vcan0" in p.stderr, f"the error does not name vcan0: {p.stderr[-500:]}")
                check(open(results).read() == before, "a failed invocation changed the table")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
