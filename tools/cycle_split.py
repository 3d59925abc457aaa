#!/usr/bin/python3
"""A lockstep cycle split into its compute and its communication, against the
bare round trip of the same cycle's frames, measured in one run.

Usage: tools/cycle_split.py [--bus loopback|vcan ...] [--label TEXT]
                            [--scenario PATH] [--build build]
                            [--results docs/results/cycle_split.md]

For each --bus (default: loopback), one after the other:
1. the bare cycle (build/bin/bench_socketcan, BM_BareLockstepCycleLoopback or
   BM_BareLockstepCycleVcan, listener 0 and 1): the Pagilla cell's ten
   frames of one lockstep cycle between two threads with no computation;
2. one `hil run SCENARIO --bus BUS --no-report` (default
   tests/hil/short_following.toml), whose summary.json holds the run's
   cycle_timing (hil/runner/cycle_timing.hpp): wall per cycle (the
   controller's SYNC to SYNC), the plant's physics and the law per cycle,
   and the communication = wall - physics - law;
3. the bare cycle again; its figure is the mean of both.
The ratio communication / bare (goal: within 2x) and wall / bare are of the
same run on the same machine. Over vcan run it in the VM, where one boot
runs everything, with the host's load average passed in:
  HIL_HOST_LOADAVG="$(cut -d' ' -f1-3 /proc/loadavg)" tools/vcan-vm --ifaces vcan0 --
  /usr/bin/python3 tools/cycle_split.py --bus vcan --bus loopback

Writes --results (markdown): every run's row is kept (the before and after
of a change, labelled with --label and the git commit), the newest run's
details are replaced. The file is written by this script, never by hand.
Exit 1 when a run or a benchmark fails.
"""
import argparse
import datetime
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = {"loopback": "BM_BareLockstepCycleLoopback", "vcan": "BM_BareLockstepCycleVcan"}
ROWS_BEGIN, ROWS_END = "<!-- runs: kept by tools/cycle_split.py -->", "<!-- end of runs -->"
COLUMNS = ["date (UTC)", "label", "commit", "machine", "bus", "load avg", "cycles", "wall / cycle [us]",
           "physics [us]", "law [us]", "communication [us]", "bare cycle [us]", "bare + listener [us]",
           "communication / bare", "wall / bare", "run CPU / cycle [us]", "communication CPU [us]",
           "bare CPU [us]", "communication CPU / bare CPU"]


def machine():
    """'VM (TCG)' inside tools/vcan-vm's QEMU guest, else 'native'."""
    try:
        with open("/proc/cpuinfo") as f:
            return "VM (TCG)" if "QEMU" in f.read() else "native"
    except OSError:
        return "native"


def load_average():
    """This machine's load average; in the VM also the host's, when the caller
    passed it as HIL_HOST_LOADAVG (tools/vcan-vm passes HIL_* variables)."""
    here = "{:.2f} {:.2f} {:.2f}".format(*os.getloadavg())
    host = os.environ.get("HIL_HOST_LOADAVG", "").strip()
    return f"{here} (host {host})" if host and machine() != "native" else here


def commit():
    try:
        out = subprocess.run(["git", "-c", "safe.directory=*", "-C", SRC, "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
        dirty = subprocess.run(["git", "-c", "safe.directory=*", "-C", SRC, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return (out.stdout.strip() or "?") + ("+" if dirty else "")
    except OSError:
        return "?"


def bare_cycle_us(bench, bus, min_time_s):
    """{listener: (real time, process CPU time) per cycle [us]} of the bare-cycle benchmark; raises on failure."""
    cmd = [bench, f"--benchmark_filter=^{BENCH[bus]}/", "--benchmark_format=json",
           f"--benchmark_min_time={min_time_s:g}"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({run.returncode}):\n{run.stderr[-2000:]}")
    result = {}
    for b in json.loads(run.stdout)["benchmarks"]:
        if b.get("error_occurred"):
            raise RuntimeError(f"{b['name']}: {b.get('error_message')}")
        if b.get("time_unit") != "us":
            raise RuntimeError(f"{b['name']}: time unit {b.get('time_unit')}, expected us")
        result[int(b["name"].split("listener:")[1].split("/")[0])] = (float(b["real_time"]), float(b["cpu_time"]))
    if set(result) != {0, 1}:
        raise RuntimeError(f"{' '.join(cmd)}: expected listener:0 and listener:1, got {sorted(result)}")
    return result


def hil_run(hil, scenario, bus, out):
    """The cycle_timing object of one `hil run`'s summary.json; raises on failure."""
    cmd = [hil, "run", scenario, "--bus", bus, "--out", out, "--no-report", "--no-progress"]
    if bus == "vcan":
        cmd += ["--can", "vcan0"]
    used = os.times()
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({run.returncode}):\n{run.stderr[-2000:]}")
    done = os.times()  # the run's CPU time: hil and every process it waited for (plant, controller)
    cpu_s = (done.children_user - used.children_user) + (done.children_system - used.children_system)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    timing = summary.get("cycle_timing")
    if not timing or timing.get("communication_per_cycle_us") is None:
        raise RuntimeError(f"{out}/summary.json has no complete cycle_timing: {timing}")
    timing["cpu_per_cycle_us"] = cpu_s * 1e6 / timing["cycles_timed"]
    return timing, cmd


def measure(args, bus, tmp):
    """One bus: bare, run, bare; returns the row's values and the details."""
    started = datetime.datetime.now(datetime.timezone.utc)
    load = load_average()
    before = bare_cycle_us(args.bench, bus, args.bench_min_time)
    timing, cmd = hil_run(args.hil, args.scenario, bus, os.path.join(tmp, bus))
    after = bare_cycle_us(args.bench, bus, args.bench_min_time)
    bare = {k: (before[k][0] + after[k][0]) / 2 for k in (0, 1)}
    bare_cpu = (before[0][1] + after[0][1]) / 2
    comm = timing["communication_per_cycle_us"]
    comm_cpu = timing["cpu_per_cycle_us"] - timing["plant_physics_per_cycle_us"] - timing["law_per_cycle_us"]
    row = [started.strftime("%Y-%m-%d %H:%M"), args.label, commit(), machine(), bus, load,
           str(timing["cycles_timed"]), f"{timing['wall_per_cycle_us']:.1f}",
           f"{timing['plant_physics_per_cycle_us']:.1f}", f"{timing['law_per_cycle_us']:.1f}", f"{comm:.1f}",
           f"{bare[0]:.1f}", f"{bare[1]:.1f}", f"{comm / bare[0]:.2f}", f"{timing['wall_per_cycle_us'] / bare[0]:.2f}",
           f"{timing['cpu_per_cycle_us']:.1f}", f"{comm_cpu:.1f}", f"{bare_cpu:.1f}", f"{comm_cpu / bare_cpu:.2f}"]
    details = [f"- `{bus}`: bare cycle {before[0][0]:.1f} us before the run, {after[0][0]:.1f} us after "
               f"(with the listener {before[1][0]:.1f} / {after[1][0]:.1f} us); `hil run` "
               f"SYNC to RPDO written {timing['sync_to_rpdo_us']:.1f} us of the "
               f"{timing['wall_per_cycle_us']:.1f} us cycle; command `{' '.join(os.path.relpath(c, SRC) if c.startswith(SRC) else c for c in cmd)}`"]
    return row, details


def kept_rows(path):
    """The run rows of an existing results file (markdown table lines)."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        text = f.read()
    if ROWS_BEGIN not in text or ROWS_END not in text:
        return []
    body = text.split(ROWS_BEGIN, 1)[1].split(ROWS_END, 1)[0]
    return [line for line in body.splitlines() if line.startswith("| ") and not line.startswith("| date")]


def write_results(path, rows, details, args):
    lines = ["# A lockstep cycle: compute and communication",
             "",
             "Written by `tools/cycle_split.py` (docs/performance.md, \"A lockstep cycle: compute and",
             "communication\"); never edited by hand. Each row is one `hil run` of",
             f"`{os.path.relpath(args.scenario, SRC)}` and the bare cycle of the same frames",
             "(`bench_socketcan` BM_BareLockstepCycle*, the mean of a run just before and just after it),",
             "in one invocation of the script on one machine. communication = wall - physics - law per",
             "cycle (summary.json's cycle_timing); bare = the ten frames of the cycle between two threads",
             "with no computation; bare + listener adds a third endpoint drained by a thread (the recorder",
             "without its file). The machine is shared with other builds: the load average is at the start",
             "of the row; compare ratios within a row, not absolute times across rows. The CPU columns are",
             "less hurt by the load: run CPU = the user + system time of the whole `hil run` (plant,",
             "controller, recorder, bring-up and files included) per cycle, communication CPU = run CPU -",
             "physics - law, bare CPU = the benchmark process's CPU time per cycle (both threads).",
             "",
             ROWS_BEGIN,
             "| " + " | ".join(COLUMNS) + " |",
             "|" + "---|" * len(COLUMNS)]
    lines += rows
    lines += [ROWS_END, "", "## The newest invocation", ""] + details + [""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--bus", action="append", choices=sorted(BENCH), help="bus to measure (repeatable; default loopback)")
    p.add_argument("--label", default="", help="what this run measures, e.g. 'before' or the change (kept in its row)")
    p.add_argument("--scenario", default=os.path.join(SRC, "tests/hil/short_following.toml"), help="lockstep scenario")
    p.add_argument("--build", default=os.path.join(SRC, "build"), help="build folder (bin/hil, bin/bench_socketcan)")
    p.add_argument("--bench-min-time", type=float, default=1.0,
                   help="seconds each bare-cycle benchmark runs at least (--benchmark_min_time)")
    p.add_argument("--results", default=os.path.join(SRC, "docs/results/cycle_split.md"), help="markdown to write")
    args = p.parse_args()
    args.hil = os.path.join(args.build, "bin", "hil")
    args.bench = os.path.join(args.build, "bin", "bench_socketcan")
    for exe in (args.hil, args.bench):
        if not os.access(exe, os.X_OK):
            sys.exit(f"{exe} is not built: cmake --build {args.build} --target hil bench_socketcan")
    if "|" in args.label:
        sys.exit("--label must not contain '|' (it goes into a markdown table)")
    tmp = tempfile.mkdtemp(prefix="cycle_split_")
    rows, details = kept_rows(args.results), []
    try:
        for bus in args.bus or ["loopback"]:
            row, d = measure(args, bus, tmp)
            rows.append("| " + " | ".join(row) + " |")
            details += d
            print(rows[-1], flush=True)
    except RuntimeError as e:
        print(f"cycle_split: {e}\n(the run's folder is kept: {tmp})", file=sys.stderr)
        return 1
    write_results(args.results, rows, details, args)
    shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
