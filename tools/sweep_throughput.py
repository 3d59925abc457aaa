#!/usr/bin/python3
"""Sweep throughput in cells per minute, measured in one run on one machine.

Usage: tools/sweep_throughput.py [--hil build/bin/hil] [--cells 6] [--out DIR]
                                 [--results docs/results/sweep_throughput.md]

Runs the same sweep (tests/hil/short_following.toml, --bus loopback, one
cell per sensor seed, --fresh --no-report) three times, one after the other:
  1. the local pool with -j 1 (one core),
  2. the local pool with -j 2,
  3. a Dask cluster of a scheduler and two one-thread workers on localhost
     (random free port; stopped at the end whatever happens),
and writes the wall time of each (from starting `hil sweep` to its exit)
and the ratios local pool / one core and Dask / local pool to --results,
with peak memory: each `hil sweep` and each Dask worker runs under GNU time
(`/usr/bin/time -f %M`, maximum resident set size of the process or of the
largest child it waited for, i.e. of the `hil run` cells it started), and
each worker's own peak (VmHWM in /proc/PID/status) is read before it stops.
Absolute times on a shared machine are noise; the ratios, measured in one
run, are the figures (docs/performance.md). Exit 1 when a sweep fails.
"""
import argparse
import datetime
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = "/usr/bin/python3"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


GNU_TIME = "/usr/bin/time"


def read_kib(path):
    """The number GNU time's -f %M wrote to path [KiB]."""
    with open(path) as f:
        return int(f.read().split()[-1])


def vm_hwm_kib(pid):
    """Peak resident set size of process pid so far (VmHWM) [KiB]."""
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    raise RuntimeError(f"no VmHWM for process {pid}")


def timed_sweep(hil, sweep, out, extra):
    """(seconds `hil sweep` took, its peak memory with its cells [KiB]);
    raises RuntimeError when it fails."""
    t0 = time.monotonic()
    with open(out + ".log", "w") as log:
        rc = subprocess.call([GNU_TIME, "-f", "%M", "-o", out + ".rss", hil, "sweep", sweep, "--bus", "loopback",
                              "--fresh", "--no-report", "--out", out] + extra, stdout=log, stderr=subprocess.STDOUT)
    seconds = time.monotonic() - t0
    if rc != 0:
        raise RuntimeError(f"hil sweep {' '.join(extra)} exited {rc}; see {out}.log (KEEP=1 keeps it)")
    return seconds, read_kib(out + ".rss")


class Cluster:
    """A dask scheduler and two workers on localhost, each in its own session."""

    def __init__(self, work):
        self.addr = f"tcp://127.0.0.1:{free_port()}"
        port = self.addr.rsplit(":", 1)[1]
        logs = [open(os.path.join(work, f"{n}.log"), "w") for n in ("scheduler", "worker1", "worker2")]
        self.procs = [subprocess.Popen(["dask", "scheduler", "--host", "127.0.0.1", "--port", port,
                                        "--no-dashboard"], stdout=logs[0], stderr=subprocess.STDOUT,
                                       start_new_session=True)]
        self.rss_files = [os.path.join(work, f"worker{i}.rss") for i in (1, 2)]
        for i in (1, 2):
            self.procs.append(subprocess.Popen(
                [GNU_TIME, "-f", "%M", "-o", self.rss_files[i - 1], "dask", "worker", self.addr, "--nthreads", "1",
                 "--no-nanny", "--no-dashboard", "--local-directory", os.path.join(work, f"w{i}")],
                stdout=logs[i], stderr=subprocess.STDOUT, start_new_session=True))
        code = f"from distributed import Client\nwith Client('{self.addr}', timeout=60) as c: c.wait_for_workers(2, timeout=60)"
        if subprocess.call([PY, "-c", code]) != 0:
            self.stop()
            raise RuntimeError(f"the two workers did not join {self.addr}")

    def worker_pids(self):
        """The dask worker processes (each the one child of its GNU time)."""
        pids = []
        for p in self.procs[1:]:
            with open(f"/proc/{p.pid}/task/{p.pid}/children") as f:
                pids += [int(c) for c in f.read().split()]
        return pids

    def worker_memory_kib(self):
        """Each worker's own peak (VmHWM) now, before stop()."""
        return [vm_hwm_kib(pid) for pid in self.worker_pids()]

    def stop(self):
        """SIGTERM to the workers themselves, whose GNU time then writes its
        figure and exits (up to 20 s), then to the scheduler; SIGKILL to
        whatever is left."""
        try:
            for pid in self.worker_pids():
                os.kill(pid, signal.SIGTERM)
        except OSError:
            pass
        for p in self.procs[1:]:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                pass
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()


def mib(kib):
    return kib / 1024.0


def write_results(path, cells, runs, memory, cmd, load):
    t = {k: v[0] for k, v in runs.items()}
    per_min = {k: cells / v * 60.0 for k, v in t.items()}
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    text = f"""# Sweep throughput (written by tools/sweep_throughput.py)

Measured {date} on {os.cpu_count()} cores (load average {load[0]:.1f} before, {os.getloadavg()[0]:.1f} after:
other work shared the machine), in one run: `{cmd}`. {cells} cells of
tests/hil/short_following.toml (one per sensor seed, 6 s lockstep task at 4 ms, --bus loopback,
--fresh --no-report), the same sweep three times one after the other. Wall time from starting
`hil sweep` to its exit, start-up and results included.

| where | wall time [s] | cells per minute |
|---|---|---|
| local pool, -j 1 (one core) | {t['one']:.1f} | {per_min['one']:.2f} |
| local pool, -j 2 | {t['pool']:.1f} | {per_min['pool']:.2f} |
| Dask, scheduler + 2 one-thread workers on localhost | {t['dask']:.1f} | {per_min['dask']:.2f} |

- local pool (-j 2) against one core: **{per_min['pool'] / per_min['one']:.2f}x** the cells per minute
- Dask (2 workers) against the local pool (-j 2): **{per_min['dask'] / per_min['pool']:.2f}x**

Peak memory (maximum resident set size, GNU time `%M`, of the process or the largest child it waited for):

| process | peak memory [MiB] |
|---|---|
| `hil sweep -j 1` with its cells | {mib(runs['one'][1]):.1f} |
| `hil sweep -j 2` with its cells | {mib(runs['pool'][1]):.1f} |
| `hil sweep --scheduler` with its Python Dask client (tools/dask_sweep.py) | {mib(runs['dask'][1]):.1f} |
| Dask worker 1 with the cells it ran / its own peak (VmHWM) | {mib(memory['workers_time'][0]):.1f} / {mib(memory['workers_own'][0]):.1f} |
| Dask worker 2 with the cells it ran / its own peak (VmHWM) | {mib(memory['workers_time'][1]):.1f} / {mib(memory['workers_own'][1]):.1f} |
"""
    with open(path, "w") as f:
        f.write(text)
    print(text)


def main():
    parser = argparse.ArgumentParser(description="Sweep throughput: local pool vs one core vs a 2-worker Dask cluster.")
    parser.add_argument("--hil", default=os.path.join(SRC, "build", "bin", "hil"), help="the hil program")
    parser.add_argument("--cells", type=int, default=6, help="cells in the sweep (sensor seeds 1..N)")
    parser.add_argument("--results", default=os.path.join(SRC, "docs", "results", "sweep_throughput.md"),
                        help="where to write the figures (markdown)")
    args = parser.parse_args()
    if args.cells < 2:
        parser.error("--cells must be at least 2 (two at once)")
    work = tempfile.mkdtemp(prefix="sweep_throughput.")
    cluster = None
    load = os.getloadavg()
    try:
        shutil.copy(os.path.join(SRC, "tests", "hil", "short_following.toml"), os.path.join(work, "base.toml"))
        sweep = os.path.join(work, "sweep.toml")
        with open(sweep, "w") as f:
            seeds = ", ".join(str(i + 1) for i in range(args.cells))
            f.write(f'[sweep]\nbase = "base.toml"\nmetrics = ["cycles"]\n[grid]\n"devices.sensor_seed" = [{seeds}]\n')
        t = {"one": timed_sweep(args.hil, sweep, os.path.join(work, "one"), ["-j", "1"]),
             "pool": timed_sweep(args.hil, sweep, os.path.join(work, "pool"), ["-j", "2"])}
        cluster = Cluster(work)
        t["dask"] = timed_sweep(args.hil, sweep, os.path.join(work, "dask"), ["--scheduler", cluster.addr])
        memory = {"workers_own": cluster.worker_memory_kib()}
        cluster.stop()
        memory["workers_time"] = [read_kib(f) for f in cluster.rss_files]
        cluster = None
        write_results(args.results, args.cells, t, memory, "tools/sweep_throughput.py " + " ".join(sys.argv[1:]),
                      load)
        return 0
    except RuntimeError as exc:
        print(f"sweep_throughput: {exc}", file=sys.stderr)
        return 1
    finally:
        if cluster:
            cluster.stop()
        if not os.environ.get("KEEP"):
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
