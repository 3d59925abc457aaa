#!/usr/bin/python3
"""Plots and index.html for one `hil run` output folder.

Usage: tools/report.py DIR

Reads DIR/summary.json, DIR/controller.csv (one row per control cycle),
DIR/truth.csv (plant ground truth) and DIR/profile.csv (finished profile),
writes DIR/*.png and DIR/index.html (open it from the folder, no server).
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PHASE_COLOURS = {"free": "#ffffff", "transition": "#ffe0b3", "constrained": "#d6ecff",
                 "leave": "#eeeeee", "done": "#eeeeee",
                 # the five-bar law's phases (docs/fivebar_control.md)
                 "approach": "#ffe0b3", "hybrid": "#d6ecff", "saturation_stop": "#ffb3b3"}
CONSTRAINED = ("constrained", "hybrid")


def load_csv(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        header = f.readline().strip().split(",")
        if not f.readline().strip():
            return None  # header only: nothing to plot
    data = np.genfromtxt(path, delimiter=",", skip_header=1, dtype=None, encoding="utf-8",
                         names=header)
    if data.size == 0:
        return None
    return np.atleast_1d(data)


def shade_phases(ax, ctl):
    if ctl is None or "phase" not in ctl.dtype.names:
        return
    t, ph = ctl["t_s"], ctl["phase"]
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or ph[i] != ph[start]:
            ax.axvspan(t[start], t[i - 1], color=PHASE_COLOURS.get(str(ph[start]), "#f4f4f4"),
                       alpha=0.6, lw=0, zorder=0)
            start = i


def has(d, *cols):
    return d is not None and all(c in d.dtype.names for c in cols)


def figure(name, title, out, draw):
    fig, ax = plt.subplots(figsize=(8, 3.6), dpi=100)
    try:
        draw(ax)
    except Exception as exc:  # a missing column must not lose the other plots
        ax.text(0.5, 0.5, f"no data: {exc}", ha="center", transform=ax.transAxes)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path)
    plt.close(fig)
    return name


def scenario_number(out, section, key):
    """A number from DIR/scenario.toml (the run's copy), or None."""
    path = os.path.join(out, "scenario.toml")
    try:
        import tomllib
        with open(path, "rb") as f:
            return float(tomllib.load(f)[section][key])
    except Exception:  # no file, no key, or Python < 3.11
        return None


def fivebar_plots(out, summary, ctl, truth, plots):
    """Uddin & Nasu's figures for a five-bar run (truth has lift_x_n, lift_y_n)."""
    def position(ax):
        shade_phases(ax, ctl)
        for col, ref, c in (("x_m", "xd_m", "C0"), ("y_m", "yd_m", "C1")):
            ax.plot(ctl["t_s"], 1e3 * ctl[col], lw=0.9, color=c, label=col[0])
            ax.plot(ctl["t_s"], 1e3 * ctl[ref], lw=0.8, color=c, ls="--", label=f"{col[0]} desired")
        ax.set_xlabel("t [s]"); ax.set_ylabel("end point [mm]"); ax.legend(fontsize=8)
    plots.append(figure("position.png", "End-point position and path (cf. Uddin & Nasu Figs. 5, 9)", out,
                        position))

    def balancer(ax):
        shade_phases(ax, ctl)
        ax.plot(truth["t_s"], truth["lift_x_n"], lw=0.8, label="balancer force x")
        ax.plot(truth["t_s"], truth["lift_y_n"], lw=0.8, label="balancer force y (lift)")
        m_e = scenario_number(out, "robot", "end_mass_kg")
        if m_e is not None:
            ax.axhline(m_e * 9.81, color="k", ls="--", lw=0.8, label=f"grinder weight m_e g ({m_e:g} kg)")
        lift = scenario_number(out, "controller", "lift_force_n")
        if lift is not None:
            ax.axhline(lift, color="C3", ls=":", lw=0.8, label=f"controller's F_b ({lift:g} N)")
        ax.set_xlabel("t [s]"); ax.set_ylabel("force at the end point [N]"); ax.legend(fontsize=8)
    plots.append(figure("balancer.png", "Spring balancer's force against gravity (cf. Uddin & Nasu Fig. 8)",
                        out, balancer))


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    summary_path = os.path.join(out, "summary.json")
    if not os.path.exists(summary_path):
        print(f"report: {summary_path} not found: run `build/bin/hil run SCENARIO --out {out}` first",
              file=sys.stderr)
        return 1
    with open(summary_path) as f:
        summary = json.load(f)
    ctl = load_csv(os.path.join(out, "controller.csv"))
    truth = load_csv(os.path.join(out, "truth.csv"))
    prof = load_csv(os.path.join(out, "profile.csv"))
    f_nd = summary.get("f_nd_n")
    plots = []

    def force(ax):
        shade_phases(ax, ctl)
        ax.plot(ctl["t_s"], ctl["f_n_n"], lw=0.8, label="measured f_n")
        if has(truth, "t_s", "contact_normal_force_n"):
            ax.plot(truth["t_s"], truth["contact_normal_force_n"], lw=0.6, alpha=0.7,
                    label="true contact force")
        if f_nd:
            ax.axhline(f_nd, color="k", ls="--", lw=0.8, label="f_nd")
        ax.set_xlabel("t [s]"); ax.set_ylabel("normal force [N]"); ax.legend(fontsize=8)
    plots.append(figure("normal_force.png", "Normal force (cf. Pagilla & Yu Figs. 4-5, 8-11)", out, force))

    def nerr(ax):
        shade_phases(ax, ctl)
        ax.plot(ctl["t_s"], 1e3 * ctl["e_n_m"], lw=0.8)
        ax.set_xlabel("t [s]"); ax.set_ylabel("normal position error [mm]")
    plots.append(figure("normal_error.png", "Normal position error", out, nerr))

    def terr(ax):
        shade_phases(ax, ctl)
        ax.plot(ctl["t_s"], 1e3 * ctl["e_t_m"], lw=0.8)
        ax.set_xlabel("t [s]"); ax.set_ylabel("tangential position error [mm]")
    plots.append(figure("tangential_error.png", "Tangential position error", out, terr))

    def torques(ax):
        shade_phases(ax, ctl)
        limits = summary.get("torque_limit_nm", [245.0, 40.0])
        for j, c in enumerate(("C0", "C1")):
            ax.plot(ctl["t_s"], ctl[f"tau{j + 1}_nm"], lw=0.8, color=c, label=f"joint {j + 1}")
            ax.axhline(limits[j], color=c, ls=":", lw=0.8)
            ax.axhline(-limits[j], color=c, ls=":", lw=0.8)
        ax.set_xlabel("t [s]"); ax.set_ylabel("torque [N m]"); ax.legend(fontsize=8)
    plots.append(figure("torques.png", "Joint torques (dotted: motor limits)", out, torques))

    fivebar = has(truth, "t_s", "lift_x_n", "lift_y_n")
    if fivebar:
        fivebar_plots(out, summary, ctl, truth, plots)

    def estimates(ax):
        shade_phases(ax, ctl)
        for name in ("p1_hat", "p2_hat", "p3_hat", "xi_hat"):
            ax.plot(ctl["t_s"], ctl[name], lw=0.9, label=name)
        ax.set_xlabel("t [s]"); ax.set_ylabel("estimate"); ax.legend(fontsize=8)
    if has(ctl, "p1_hat", "p2_hat", "p3_hat", "xi_hat"):  # the Pagilla law's estimates only
        plots.append(figure("estimates.png", "Parameter estimates p_hat [kg m^2] and xi_hat", out, estimates))

    def profile(ax):
        ax.plot(1e3 * prof["x_m"], 1e3 * prof["initial_height_m"], label="before")
        ax.plot(1e3 * prof["x_m"], 1e3 * prof["final_height_m"], label="after")
        ax.set_xlabel("x along edge [mm]"); ax.set_ylabel("allowance height [mm]"); ax.legend(fontsize=8)
    if not fivebar or prof is not None:
        plots.append(figure("profile.png", "Burr / chamfer profile", out, profile))

    def fft(ax):
        mask = np.isin(ctl["phase"], CONSTRAINED)
        t = ctl["t_s"][mask]
        if len(t) < 16:
            raise ValueError("too short a constrained phase")
        dt = float(np.median(np.diff(t)))
        for col, label in (("f_n_n", "f_n"), ("f_t_n", "f_t")):
            x = ctl[col][mask] - np.mean(ctl[col][mask])
            spec = np.abs(np.fft.rfft(x * np.hanning(len(x)))) * 2 / len(x)
            ax.semilogy(np.fft.rfftfreq(len(x), dt), spec + 1e-9, lw=0.8, label=label)
        ax.set_xlim(0, min(50, 0.5 / dt)); ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("amplitude [N]"); ax.legend(fontsize=8)
    plots.append(figure("fft.png", "Spectrum of f_n and f_t, constrained phase (cf. Figs. 12-13)", out, fft))

    rows = "\n".join(
        f"<tr><td>{html.escape(str(k))}</td><td>{html.escape(json.dumps(v))}</td></tr>"
        for k, v in summary.items())
    imgs = "\n".join(f'<figure><img src="{p}" alt="{p}"><figcaption>{p}</figcaption></figure>'
                     for p in plots)
    title = html.escape(str(summary.get("scenario", os.path.basename(os.path.abspath(out)))))
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write(f"""<!doctype html><html><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1100px}}table{{border-collapse:collapse}}
td{{border:1px solid #ccc;padding:2px 8px;font-family:monospace}}img{{max-width:100%}}</style></head>
<body><h1>HIL run: {title}</h1><h2>Summary</h2><table>{rows}</table>
<p>Files: <a href="summary.json">summary.json</a>, <a href="controller.csv">controller.csv</a>,
<a href="truth.csv">truth.csv</a>, <a href="bus.log">bus.log</a> (candump -l format)</p>
<h2>Plots</h2>{imgs}</body></html>
""")
    print(f"report: {os.path.join(out, 'index.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
