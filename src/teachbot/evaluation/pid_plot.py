"""The step plot of ``evaluate pid`` (default ``docs/images/pid_step.png``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_pid(curves: dict[str, tuple[np.ndarray, np.ndarray]], path: Path) -> Path:
    """Two panels, seed 001's gains and the tuned ones, of the unit steps in ``curves``.

    Parameters
    ----------
    curves : dict
        Label -> (t, y); labels starting ``seed`` or ``tuned`` pick the panel.
    path : Path
        The PNG written (its folder is made).

    Returns
    -------
    Path
        ``path``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110, sharey=True)
    panels = {axes[0]: ("seed 001 gains Kp=5.8, Ki=0.041, Kd=4.98", "seed"),
              axes[1]: ("tuned by ITAE under |u| <= limit", "tuned")}
    for ax, (title, prefix) in panels.items():
        for label, (t, y) in curves.items():
            # The continuous-units loops ring near Nyquist and would hide the rest.
            if not label.startswith(prefix) or "continuous units" in label:
                continue
            keep = t <= 0.4
            ax.plot(t[keep], y[keep], label=label,
                    drawstyle="default" if "ideal" in label else "steps-post")
        ax.axhspan(0.98, 1.02, color="green", alpha=0.12, lw=0)
        ax.axvline(0.08, color="grey", lw=0.8, ls="--")
        ax.set_xlabel("time (s)")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=8, loc="lower right")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("servo position, unit step on 400/(s²+50s)")
    axes[0].set_ylim(0, 1.4)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
