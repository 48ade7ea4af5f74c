"""Monte Carlo benchmark: per-case distributions (run by `cmglab run` / `sweep` / `merge`).

Arguments: DIR cases condition_threshold
  DIR        folder with runs.csv and summary.csv; writes DIR/monte_carlo.png
  cases      comma-separated case names, in the order of the experiment file
  threshold  the condition-number threshold of summary.condition_threshold
Box plots (median, quartiles, whiskers at 1.5 IQR, outliers as dots) of max torque error,
min sigma3 and max |rate| per case, and the fraction of runs whose condition number exceeded the
threshold with its bootstrap confidence interval.
"""
import csv
import sys

from plot_common import plt, split


def main(out, cases, threshold):
    with open(f"{out}/runs.csv") as f:
        runs = list(csv.DictReader(f))
    with open(f"{out}/summary.csv") as f:
        summary = {r["case"]: r for r in csv.DictReader(f)}
    metrics = [
        ("max_torque_error", "max torque error", True),
        ("min_sigma3", "min $\\sigma_3$", False),
        ("max_rate_norm", "max $\\|\\dot\\gamma\\|$ [rad/s]", True),
    ]
    fig, axes = plt.subplots(4, 1, figsize=(max(8, 0.8 * len(cases) + 2), 13), sharex=True)
    for ax, (key, label, log) in zip(axes, metrics):
        data = [[float(r[key]) for r in runs if r["case"] == c] for c in cases]
        if log:
            # Log axes cannot show zeros; floor them at the smallest positive value.
            positive = [v for d in data for v in d if v > 0]
            floor = min(positive) if positive else 1.0
            data = [[max(v, floor) for v in d] for d in data]
        ax.boxplot(data, flierprops={"markersize": 2, "alpha": 0.5})
        if log:
            ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    ax = axes[3]
    frac = [float(summary[c]["condition_exceeded_fraction"]) for c in cases]
    lo = [float(summary[c]["condition_exceeded_ci_lo"]) for c in cases]
    hi = [float(summary[c]["condition_exceeded_ci_hi"]) for c in cases]
    x = range(1, len(cases) + 1)
    ax.bar(x, frac, color="C1", alpha=0.7)
    ax.errorbar(x, frac, yerr=[[f - a for f, a in zip(frac, lo)], [b - f for f, b in zip(frac, hi)]],
                fmt="none", ecolor="k", capsize=3)
    ax.set_ylabel(f"fraction of runs\nwith $\\kappa$ > {threshold}")
    ax.set_ylim(0, 1)
    ax.grid(True, alpha=0.3)
    ax.set_xticks(list(x))
    ax.set_xticklabels(cases, rotation=45, ha="right")
    fig.suptitle(f"Monte Carlo benchmark: {len(runs) // max(1, len(cases))} runs per case")
    fig.tight_layout()
    fig.savefig(f"{out}/monte_carlo.png", dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1], split(sys.argv[2]), sys.argv[3])
