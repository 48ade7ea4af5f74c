"""Figs. 5-6 of the paper and companions for the spacecraft-control experiment (run by `cmglab run`).

Arguments: DIR fig5_initial fig6_initial figure_cases all_cases initials (comma-separated lists).
Writes, in DIR:
  fig5_<fig5_initial>.png, fig6_<fig6_initial>.png  condition number and |rate| over time, no null
                                                     motion against V1, V2, V3 (the paper's style)
  fig_all_<initial>.png                              every case
  fig_tracking_<initial>.png                         omega against omega_e (first figure case)
  rho_sweep.png                                      the rho sweep (if rho_sweep.csv exists)
"""
import csv
import os
import sys

from plot_common import case_rows, overlay, plt, read, save, split


def label(case):
    return "no null motion (pinv)" if case == "pinv" else case


def paper_figure(out, initial, cases, name, title):
    """One row per case as the paper's panels: condition number (left), |rate| (right)."""
    def draw(case, left, right):
        d = read(f"{out}/series_{initial}_{case}.csv")
        left.plot(d["t"], d["condition_number"], linewidth=0.9)
        left.set_ylabel(f"{label(case)}\ncondition number", fontsize=8)
        left.set_yscale("log")
        right.plot(d["t"], d["rate_norm"], linewidth=0.9, color="C1")
        right.set_ylabel("|gimbal rate| [rad/s]", fontsize=8)
        right.set_yscale("log")

    case_rows(f"{out}/{name}", cases, title, 2.1, draw, sharey="col")


def all_cases(out, initial, cases):
    overlay(f"{out}/fig_all_{initial}.png",
            [(c, read(f"{out}/series_{initial}_{c}.csv")) for c in cases],
            ("condition_number", "condition number"), ("rate_norm", "|gimbal rate| [rad/s]"),
            f"Spacecraft control from {initial}: all cases")


def tracking(out, initial, case):
    d = read(f"{out}/series_{initial}_{case}.csv")
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(d["t"], d[f"omega{i + 1}"], linewidth=0.9, label=f"omega{i + 1}")
        ax.plot(d["t"], d[f"omega_e{i + 1}"], "--", linewidth=0.9, label=f"omega_e{i + 1}")
        ax.set_ylabel("rad/s")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("t [s]")
    save(fig, f"{out}/fig_tracking_{initial}.png",
         f"Rate tracking from {initial} ({case}; the same for every torque-exact law)")


def rho_sweep(out):
    path = f"{out}/rho_sweep.csv"
    if not os.path.exists(path):
        return
    with open(path) as f:
        rows = list(csv.DictReader(f))
    indices = sorted({r["index"] for r in rows})
    initials = sorted({r["initial"] for r in rows})
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    for i, index in enumerate(indices):
        for j, initial in enumerate(initials):
            sel = [r for r in rows if r["index"] == index and r["initial"] == initial]
            rho = [float(r["rho"]) for r in sel]
            style = ["-", "--", ":"][j % 3]
            ax1.plot(rho, [float(r["mean_condition_number"]) for r in sel], style, marker="o",
                     markersize=3, color=f"C{i}", label=f"{index} {initial}")
            ax2.plot(rho, [float(r["max_rate_norm"]) for r in sel], style, marker="o",
                     markersize=3, color=f"C{i}", label=f"{index} {initial}")
            for r in sel:
                if r["chosen"] == "yes":
                    ax1.plot(float(r["rho"]), float(r["mean_condition_number"]), "k*",
                             markersize=9)
    for ax in (ax1, ax2):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("rho")
        ax.grid(True, alpha=0.3)
    ax1.set_ylabel("time-mean condition number (* chosen)")
    ax2.set_ylabel("max |gimbal rate| [rad/s]")
    ax2.legend(fontsize=6, ncol=2)
    save(fig, f"{out}/rho_sweep.png", "rho sweep of eq. (7)")


if __name__ == "__main__":
    out, fig5, fig6 = sys.argv[1], sys.argv[2], sys.argv[3]
    figure, everything, initials = split(sys.argv[4]), split(sys.argv[5]), split(sys.argv[6])
    paper_figure(out, fig5, figure, f"fig5_{fig5}.png",
                 f"Fig. 5: control simulation from {fig5}")
    paper_figure(out, fig6, figure, f"fig6_{fig6}.png",
                 f"Fig. 6: control simulation from {fig6}")
    for initial in initials:
        if everything:
            all_cases(out, initial, everything)
            tracking(out, initial, (figure or everything)[0])
    rho_sweep(out)
