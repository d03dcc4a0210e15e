"""PNG figures of the studies (matplotlib, Agg backend: no screen needed), written atomically."""

import io
from pathlib import Path

import numpy as np

from reduction.export import write_bytes_atomic

__all__ = ["convergence_figure", "save_figure"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(figure, path):
    """Write a matplotlib figure as PNG to ``path`` atomically and close it."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=120, bbox_inches="tight")
    _pyplot().close(figure)
    write_bytes_atomic(path, buffer.getvalue())


def convergence_figure(result, path):
    """RMS and Sperling at the body centre against the mode count, one line per speed."""
    plt = _pyplot()
    panels = 3 if result.get("mesh") else 2
    figure, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 4.2))
    counts = result["n_modes"]
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(result["speeds_kmh"])))
    for ax, key, title in ((axes[0], "rms_centre_mps2", "RMS acceleration, centre (m/s²)"),
                           (axes[1], "sperling_centre", "Sperling index, centre")):
        plain, residual = np.array(result[key]), np.array(result[key + "_residual"])
        for k, speed in enumerate(result["speeds_kmh"]):
            ax.plot(counts, plain[:, k], "-o", ms=3, color=colours[k], label=f"{speed:g} km/h")
            ax.plot(counts, residual[:, k], "--", color=colours[k])
        ax.axvline(result["converged_n_modes"], color="k", lw=0.8)
        ax.axvline(result["converged_n_modes_residual"], color="k", lw=0.8, ls="--")
        ax.set_xlabel("elastic modes kept")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, title="solid: modes only\ndashed: + residual modes",
                   title_fontsize=8)
    mesh = result.get("mesh")
    if mesh:
        ax = axes[2]
        table = np.array(mesh["frequencies_hz"], float)
        finest = table[-1]  # the meshes run coarse to fine
        for j, label in enumerate(mesh["labels"]):
            error = np.abs(table[:-1, j] / finest[j] - 1.0)
            ax.loglog(mesh["values"][:-1], np.where(error > 0, error, np.nan), "-o", ms=3,
                      label=label)
        ax.set_xlabel(mesh["parameter"])
        ax.set_title("frequency change against the finest mesh")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    figure.suptitle(f"How many modes? {result['model']} carbody, "
                    f"{Path(result['source']).name}",
                    fontsize=10)
    save_figure(figure, path)
