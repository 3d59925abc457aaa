#!/usr/bin/env python3
"""The stability map written by `hil gains --map` (elastic-joint cell, Barasuol et al.).

    plot_gains.py DIR/gain_map.csv DIR/gain_map.png

The CSV's first two columns are the swept gains (their keys as headers);
each cell is stable when every eigenvalue of A (Eq. 30-31) over the feed
directions and the closed forms of Eq. 37-38 have negative real parts.
Drawn: the stable region, the largest real part's zero contour, and the
borders where Eq. 37 (x axis) and Eq. 38 (y axis) stop holding.

Exit 3 when matplotlib is missing (the runner warns and keeps the CSV),
2 on bad arguments.
"""
import csv
import sys


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.colors import ListedColormap
    except ImportError:
        print("matplotlib is not installed", file=sys.stderr)
        return 3
    with open(argv[1], newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        rows = [r for r in reader if r]
    if not header or not rows:
        print(f"{argv[1]}: no rows", file=sys.stderr)
        return 2
    xkey, ykey = header[0], header[1]
    col = {name: i for i, name in enumerate(header)}
    xs = sorted({float(r[0]) for r in rows})
    ys = sorted({float(r[1]) for r in rows})
    xi = {v: i for i, v in enumerate(xs)}
    yi = {v: j for j, v in enumerate(ys)}

    def grid(name, conv=float):
        g = [[0.0] * len(xs) for _ in ys]
        for r in rows:
            g[yi[float(r[1])]][xi[float(r[0])]] = conv(r[col[name]])
        return g

    stable = grid("stable")
    eq37 = grid("eq37_ok")
    eq38 = grid("eq38_ok")
    re = grid("max_real_part_1_s")
    n_stable = sum(int(v) for row in stable for v in row)
    fig, ax = plt.subplots(figsize=(7, 5.5))
    ax.pcolormesh(xs, ys, stable, shading="nearest", cmap=ListedColormap(["#f4c7c3", "#b7e1cd"]), vmin=0, vmax=1)
    if len(xs) > 1 and len(ys) > 1:
        ax.contour(xs, ys, re, levels=[0.0], colors="k", linewidths=1.5)
        ax.contour(xs, ys, eq37, levels=[0.5], colors="tab:blue", linestyles="--", linewidths=1.2)
        ax.contour(xs, ys, eq38, levels=[0.5], colors="tab:orange", linestyles=":", linewidths=1.5)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    ax.legend(handles=[Patch(color="#b7e1cd", label=f"stable ({n_stable} of {len(rows)} cells)"),
                       Patch(color="#f4c7c3", label="unstable"),
                       Line2D([], [], color="k", label="max Re(λ) = 0 (A, all β)"),
                       Line2D([], [], color="tab:blue", ls="--", label="Eq. 37 border (x)"),
                       Line2D([], [], color="tab:orange", ls=":", label="Eq. 38 border (y)")],
              fontsize=8, loc="best")
    ax.set_xlabel(xkey)
    ax.set_ylabel(ykey)
    ax.set_title("Gain preconditions at the worst cutting depth (Barasuol et al. Eq. 30-38)")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
