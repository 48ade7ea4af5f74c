"""Fig. 2 of the paper from DIR/series.csv: V1-V5 over t (run by `cmglab run`)."""
import sys

from plot_common import plt, read


def main(out):
    d = read(f"{out}/series.csv")
    t = d["t"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for k, style in (("V1", "-"), ("V2", "--"), ("V3", "-.")):
        ax1.plot(t, d[k], style, label=k, linewidth=1)
    ax1.set_yscale("symlog", linthresh=1.0)
    ax1.set_ylabel("infinite indices")
    ax1.legend()
    ax1.grid(True, alpha=0.3)
    for k, style in (("V4", "-"), ("V5", "--")):
        ax2.plot(t, d[k], style, label=k, linewidth=1)
    ax2.set_ylabel("finite indices")
    ax2.set_xlabel("t")
    ax2.legend()
    ax2.grid(True, alpha=0.3)
    fig.suptitle("Singularity indices along gamma = t (1, sqrt5, sqrt7, sqrt11)")
    fig.tight_layout()
    fig.savefig(f"{out}/fig2_indices.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
