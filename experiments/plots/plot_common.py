"""Helpers shared by the experiments' plotting scripts (imported from the script's folder)."""
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)


def read(path):
    """A CSV file as {column: [float, ...]}."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def split(s):
    """A comma-separated command-line list; empty items dropped."""
    return [c for c in s.split(",") if c]


def save(fig, path, title):
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def overlay(path, series, top, bottom, title):
    """Every (label, data) of `series` on two log-scale axes over t: column `top` above `bottom`,
    each given as (column, y label). Ten lines per style, then the next style."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(11, 8), sharex=True)
    for i, (name, d) in enumerate(series):
        style = ["-", "--", "-.", ":"][(i // 10) % 4]
        ax1.plot(d["t"], d[top[0]], style, linewidth=0.7, label=name)
        ax2.plot(d["t"], d[bottom[0]], style, linewidth=0.7, label=name)
    for ax, (_, ylabel) in ((ax1, top), (ax2, bottom)):
        ax.set_yscale("log")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    ax2.set_xlabel("t [s]")
    ax1.legend(fontsize=7, ncol=4)
    save(fig, path, title)


def case_rows(path, cases, title, row_height, draw, **subplots):
    """One row of two panels over t per case (nothing for no case): draw(case, left, right) plots
    the row's axes; the panels get a grid and the last row the t label. `subplots`: extra
    arguments of plt.subplots (e.g. sharey="col")."""
    if not cases:
        return
    fig, axes = plt.subplots(len(cases), 2, figsize=(10, row_height * len(cases)), squeeze=False,
                             sharex=True, **subplots)
    for row, case in enumerate(cases):
        draw(case, axes[row][0], axes[row][1])
        for ax in axes[row]:
            ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    save(fig, path, title)
