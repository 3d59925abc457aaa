#!/usr/bin/env python3
"""Plots of the five-bar model figures written by `hil lift-band` / `hil workspace`.

    plot_fivebar.py lift-band DIR/lift_band.csv DIR/lift_band.png
    plot_fivebar.py workspace DIR/workspace.csv DIR/workspace.png

Exit 3 when matplotlib is missing (the runner warns and keeps the CSV),
2 on bad arguments.
"""
import csv
import sys


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def lift_band(rows, png, plt):
    lift = [float(r["lift_n"]) for r in rows]
    t1 = [float(r["peak_tau1_nm"]) for r in rows]
    t2 = [float(r["peak_tau2_nm"]) for r in rows]
    ok = [r["within"] == "1" for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(lift, t1, label="motor 1: peak |τ1|")
    ax.plot(lift, t2, label="motor 2: peak |τ2|")
    band = [x for x, w in zip(lift, ok) if w]
    if band:
        ax.axvspan(min(band), max(band), color="tab:green", alpha=0.15,
                   label=f"lift band {min(band):.1f}..{max(band):.1f} N")
    ax.set_xlabel("balancer lift F_b [N]")
    ax.set_ylabel("peak |torque| along the path [N·m]")
    ax.set_title("Five-bar characteristic graph (Uddin & Nasu Fig. 7), from the model")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def workspace(rows, png, plt):
    force_cols = [c for c in rows[0].keys() if c.startswith("holds_") and c.endswith("n")]
    fig, ax = plt.subplots(figsize=(7, 6))
    x = [float(r["x_m"]) for r in rows]
    y = [float(r["y_m"]) for r in rows]
    ax.scatter(x, y, s=2, color="0.8", label="reachable (q1 0..180°, q2 180..360°)")
    sel = [r for r in rows if r["holds"] == "1"]
    ax.scatter([float(r["x_m"]) for r in sel], [float(r["y_m"]) for r in sel], s=3, color="tab:blue",
               label="held within the limits")
    for c, col in zip(force_cols, ["tab:orange", "tab:red", "tab:purple"]):
        sel = [r for r in rows if r[c] == "1"]
        ax.scatter([float(r["x_m"]) for r in sel], [float(r["y_m"]) for r in sel], s=3, color=col,
                   label=f"holds {c[len('holds_'):-1]} N along the wall normal")
    ax.set_aspect("equal")
    ax.set_xlabel("x W [m]")
    ax.set_ylabel("y W [m] (up)")
    ax.set_title("Five-bar workspace and force workspaces (Uddin & Nasu Fig. 5)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, markerscale=4)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main(argv):
    if len(argv) != 4 or argv[1] not in ("lift-band", "workspace"):
        print(__doc__, file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed", file=sys.stderr)
        return 3
    rows = read(argv[2])
    if not rows:
        print(f"{argv[2]}: no rows", file=sys.stderr)
        return 2
    (lift_band if argv[1] == "lift-band" else workspace)(rows, argv[3], plt)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
