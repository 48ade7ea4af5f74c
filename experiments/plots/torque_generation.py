"""Figs. 3-4 of the paper and an all-case comparison (run by `cmglab run`).

Arguments: DIR fig3_cases fig4_cases all_cases (comma-separated case names).
Every curve is the per-row peak (peak_torque_error, peak_condition_number: the maxima over the
steps each series row stands for), so a plotted peak is the peak summary.csv reports.
"""
import sys

from plot_common import case_rows, overlay, plt, read, save, split


def panel_figure(out, cases, name, title):
    def draw(case, left, right):
        d = read(f"{out}/series_{case}.csv")
        left.plot(d["t"], d["peak_torque_error"], linewidth=0.8)
        left.set_ylabel(f"{case}\ntorque error (peak)")
        right.plot(d["t"], d["peak_condition_number"], linewidth=0.8, color="C1")
        right.set_ylabel("condition number")
        right.set_yscale("log")

    case_rows(f"{out}/{name}", cases, title, 2.2, draw)


def comparison(out, cases):
    overlay(f"{out}/fig_all_cases.png", [(c, read(f"{out}/series_{c}.csv")) for c in cases],
            ("peak_torque_error", "torque error (peak per row)"),
            ("peak_condition_number", "condition number (peak per row)"),
            "Torque generation: all cases")


def backends_figure(out, cases):
    """fig_backends.png: per index V1-V3, the analytic law (eq. 7, exact Hessian: lee-Vk-exact, or
    lee-Vk where the paper's mode is exact) against eq. (8) solved by each solver back-end
    (lee-Vk-ceres, -ipopt, -nlopt): torque error and condition number."""
    rows = []
    for v in ["V1", "V2", "V3"]:
        solved = [c for c in (f"lee-{v}-{b}" for b in ["ceres", "ipopt", "nlopt"]) if c in cases]
        ref = next((c for c in (f"lee-{v}-exact", f"lee-{v}") if c in cases), None)
        if solved:
            rows.append((v, ref, solved))
    if not rows:
        return
    fig, axes = plt.subplots(len(rows), 2, figsize=(12, 2.8 * len(rows)), squeeze=False, sharex=True)
    for row, (v, ref, solved) in enumerate(rows):
        for i, case in enumerate(([ref] if ref else []) + solved):
            d = read(f"{out}/series_{case}.csv")
            analytic = case == ref
            style = "-" if analytic else ["--", "-.", ":"][i % 3]
            label = f"{case} (analytic)" if analytic else case
            width = 1.2 if analytic else 0.8
            axes[row][0].plot(d["t"], d["peak_torque_error"], style, linewidth=width, label=label)
            axes[row][1].plot(d["t"], d["peak_condition_number"], style, linewidth=width, label=label)
        axes[row][0].set_ylabel(f"{v}\ntorque error")
        axes[row][1].set_ylabel("condition number")
        for ax in axes[row]:
            ax.set_yscale("log")
            ax.grid(True, alpha=0.3)
        axes[row][0].legend(fontsize=7)
    axes[-1][0].set_xlabel("t [s]")
    axes[-1][1].set_xlabel("t [s]")
    save(fig, f"{out}/fig_backends.png",
         "Analytic eq. (7) vs eq. (8) solved by each back-end (problem full, exact Hessian)")


if __name__ == "__main__":
    out, fig3, fig4, everything = sys.argv[1], split(sys.argv[2]), split(sys.argv[3]), split(sys.argv[4])
    panel_figure(out, fig3, "fig3_torque_generation.png", "Fig. 3: torque error and condition number")
    panel_figure(out, fig4, "fig4_limited.png", "Fig. 4: limited indices (eq. 22, Th = 0.1)")
    if everything:
        comparison(out, everything)
    backends_figure(out, everything)
