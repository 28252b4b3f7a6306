"""Shared by plot_baked_motion.py and plot_dynamic_rebake.py: the labels, grid and the
mean-displacement backdrop (a second axis) of one scene's per-frame error panel."""


def decorate_motion_axes(ax, d, legend_fontsize):
    ax.set_xlabel("frame")
    ax.set_ylabel("transmittance MAE vs exact (same frame)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    twin = ax.twinx()
    twin.fill_between(d["frame"], [1e3 * m for m in d["mean_displacement_m"]], color="#ff7f0e", alpha=0.12, lw=0)
    twin.set_ylabel("mean hair displacement from rest (mm)", color="#c05000", fontsize=8)
    twin.set_ylim(bottom=0)
    twin.tick_params(axis="y", labelsize=7, colors="#c05000")
    ax.set_zorder(twin.get_zorder() + 1)  # the error lines above the backdrop
    ax.patch.set_visible(False)
    ax.legend(fontsize=legend_fontsize, loc="lower right")
