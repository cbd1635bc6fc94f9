"""Figures like the paper's (Figs. 2-8) and one for the pHRI application, from saved logs only.

Every figure reads ``<out>/<condition>/<run id>.npz`` (sim.log.Log.load_npz) and nothing
else; a figure whose logs are missing is skipped (and logged). Rendering is matplotlib's Agg
through the object API (no pyplot state), inside the "default" style so a user's matplotlibrc
cannot change the pixels, and PNGs are saved without the "Software" metadata: the same logs
give byte-identical files.

Files (``<out>/figures/``): fig2_condition1.png, fig3_condition1_exp.png,
fig4_condition2a.png, fig4_condition2a_exp.png, fig5_condition2b.png, fig6_condition2b_exp.png,
fig7_condition3.png, fig8_condition3_exp.png, fig9_phri.png, fig9_phri_exp.png.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.metrics import hand_anchor, true_tip_force

__all__ = ["FIGURES", "make_all", "save_png"]

_log = logging.getLogger(__name__)

DESIRED = {"color": "tab:red", "lw": 1.4, "ls": "-"}
ACTUAL = {"color": "tab:green", "lw": 1.4, "ls": "--"}
AXES = "xyz"
AXIS_COLORS = ("tab:blue", "tab:orange", "tab:purple")
DPI = 110


def _load(out: Path, condition: str, run_id: str) -> Any:
    from sim.log import Log

    path = out / condition / f"{run_id}.npz"
    if not path.exists():
        raise FileNotFoundError(path)
    return Log.load_npz(path)


def save_png(fig: Any, path: Path) -> Path:
    """Save a Figure as a byte-stable PNG (no software/version metadata)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png", dpi=DPI, metadata={"Software": None})
    return path


def _new(rows: int, cols: int, size: tuple[float, float]) -> tuple[Any, np.ndarray]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = np.atleast_2d(np.asarray(fig.subplots(rows, cols, squeeze=False)))
    return fig, axes


def _xy(ax: Any, log: Any, title: str) -> None:
    ax.plot(log.x_d[:, 0] * 1e3, log.x_d[:, 1] * 1e3, label="desired", **DESIRED)
    ax.plot(log.x_true[:, 0] * 1e3, log.x_true[:, 1] * 1e3, label="actual", **ACTUAL)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title, fontsize=9)
    ax.grid(True, lw=0.3)


def _time_xyz(ax: Any, log: Any, title: str, shade: Sequence[float] | None = None) -> None:
    for i in range(3):
        ax.plot(log.t, log.x_d[:, i] * 1e3, color=AXIS_COLORS[i], lw=1.2, ls="-",
                label=f"{AXES[i]}_d")
        ax.plot(log.t, log.x_true[:, i] * 1e3, color=AXIS_COLORS[i], lw=1.2, ls="--",
                label=f"{AXES[i]}")
    if shade is not None:
        ax.axvspan(shade[0], shade[1], color="0.85", zorder=0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position [mm]")
    ax.set_title(title, fontsize=9)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, ncol=3)


def _forces(ax: Any, log: Any, title: str, axes: Sequence[int] = (0, 1, 2),
            mark: float | None = None) -> None:
    f_true = true_tip_force(log)
    for i in axes:
        ax.plot(log.t, f_true[:, i] * 1e3, color=AXIS_COLORS[i], lw=1.2, ls="-",
                label=f"F_{AXES[i]} true")
        ax.plot(log.t, log.f_hat[:, i] * 1e3, color=AXIS_COLORS[i], lw=1.2, ls="--",
                label=f"F_{AXES[i]} NDOB")
    if mark is not None:
        ax.axvline(mark, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tip force [mN]")
    ax.set_title(title, fontsize=9)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, ncol=2)


# --------------------------------------------------------------------------------------
# The figures
# --------------------------------------------------------------------------------------

_CASE_TITLES = {
    "00": "Case-00: payload OFF, NDOB OFF",
    "01": "Case-01: payload OFF, NDOB ON",
    "10": "Case-10: disturbance ON, NDOB OFF",
    "11": "Case-11: disturbance ON, NDOB ON",
}


def _suffix(variant: str) -> str:
    return "" if variant == "" else f"-{variant}"


def fig_condition1(out: Path, variant: str = "") -> Any:
    logs = {c: _load(out, "condition1", c + _suffix(variant)) for c in ("00", "01", "10", "11")}
    fig, axes = _new(2, 2, (8.0, 7.4))
    for ax, (c, log) in zip(axes.ravel(), logs.items(), strict=True):
        _xy(ax, log, _CASE_TITLES[c])
    axes[0, 0].legend(fontsize=7)
    kind = "experiment-like model error" if variant else "simulation"
    fig.suptitle(f"Condition 1: circle tracking with a 22 g payload ({kind})", fontsize=10)
    return fig


def _fig_condition2(out: Path, condition: str, variant: str, title: str) -> Any:
    l10 = _load(out, condition, "10" + _suffix(variant))
    l11 = _load(out, condition, "11" + _suffix(variant))
    steps = [t for t, _ in l11.scenario.payload if t > 0]
    mark = steps[0] if steps else None
    fig, axes = _new(2, 2, (10.0, 7.4))
    _xy(axes[0, 0], l10, "(a) " + _CASE_TITLES["10"])
    _xy(axes[0, 1], l11, "(b) " + _CASE_TITLES["11"])
    axes[0, 0].legend(fontsize=7)
    _time_xyz(axes[1, 0], l11, "(c) Case-11 tracking")
    if mark is not None:
        axes[1, 0].axvline(mark, color="0.5", lw=0.8, ls=":")
    force_axes = (1,) if steps else (0, 1, 2)
    _forces(axes[1, 1], l11, "(d) Case-11: NDOB estimate vs true tip force (incl. weight)",
            force_axes, mark)
    kind = "experiment-like model error" if variant else "simulation"
    fig.suptitle(f"{title} ({kind})", fontsize=10)
    return fig


def fig_condition2a(out: Path, variant: str = "") -> Any:
    return _fig_condition2(out, "condition2a", variant,
                           "Condition 2: sinusoidal tip force of eq. 13")


def fig_condition2b(out: Path, variant: str = "") -> Any:
    return _fig_condition2(out, "condition2b", variant,
                           "Condition 2: 22 g payload + 23 g added at 5.5 s")


def fig_condition3(out: Path, variant: str = "") -> Any:
    l10 = _load(out, "condition3", "10" + _suffix(variant))
    l11 = _load(out, "condition3", "11" + _suffix(variant))
    f = l10.scenario.force
    fig, axes = _new(1, 2, (10.0, 4.2))
    _time_xyz(axes[0, 0], l10, "(a) " + _CASE_TITLES["10"], (f.t_on, f.t_off))
    _time_xyz(axes[0, 1], l11, "(b) " + _CASE_TITLES["11"], (f.t_on, f.t_off))
    kind = "experiment-like model error" if variant else "simulation"
    fig.suptitle("Condition 3: set-point regulation, 22 g payload, 2 N half-sine along +y "
                 f"in the shaded 1 s ({kind})", fontsize=10)
    return fig


def fig_phri(out: Path, variant: str = "") -> Any:
    names = [("explicit", "explicit switch (paper)"), ("auto", "automatic detector"),
             ("online", "NDOB online throughout")]
    logs = [(_load(out, "phri", n + _suffix(variant)), title) for n, title in names]
    fig, axes = _new(3, len(logs), (12.0, 8.0))
    for j, (log, title) in enumerate(logs):
        anchor = hand_anchor(log.scenario, np.asarray(log.t))
        ax = axes[0, j]
        for i in range(3):
            ax.plot(log.t, log.x_true[:, i] * 1e3, color=AXIS_COLORS[i], lw=1.2,
                    label=f"tip {AXES[i]}")
            ax.plot(log.t, anchor[:, i] * 1e3, color=AXIS_COLORS[i], lw=1.0, ls=":",
                    label=f"hand {AXES[i]}")
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("position [mm]")
        ax.grid(True, lw=0.3)
        if j == 0:
            ax.legend(fontsize=7, ncol=2)
        ax = axes[1, j]
        ax.plot(log.t, np.linalg.norm(log.f_ext, axis=1), color="k", lw=1.2,
                label="|hand force|")
        ax.plot(log.t, np.linalg.norm(log.f_hat - true_tip_force(log), axis=1),
                color="tab:red", lw=1.0, ls="--", label="|f_hat - f_true|")
        ax.set_ylabel("force [N]")
        ax.grid(True, lw=0.3)
        if j == 0:
            ax.legend(fontsize=7)
        ax = axes[2, j]
        ax.step(log.t, log.ndob_mode, where="post", color="tab:blue", lw=1.2)
        faulted = np.asarray(log.status) == 2
        if faulted.any():
            ax.axvspan(float(log.t[faulted][0]), float(log.t[-1]), color="tab:red",
                       alpha=0.15, label="fault latched")
            ax.legend(fontsize=7)
        ax.set_yticks([0, 1, 2], ["OFF", "ONLINE", "OFFLINE"])
        ax.set_xlabel("t [s]")
        ax.grid(True, lw=0.3)
    kind = "experiment-like model error" if variant else "simulation"
    fig.suptitle("pHRI: the hand moves the scope (dotted: hand anchor) and lets go at "
                 f"6 s; K = 0, D = 7.5 ({kind})", fontsize=10)
    return fig


#: file name -> (builder, variant)
FIGURES: dict[str, tuple[Callable[..., Any], str]] = {
    "fig2_condition1.png": (fig_condition1, ""),
    "fig3_condition1_exp.png": (fig_condition1, "exp"),
    "fig4_condition2a.png": (fig_condition2a, ""),
    "fig4_condition2a_exp.png": (fig_condition2a, "exp"),
    "fig5_condition2b.png": (fig_condition2b, ""),
    "fig6_condition2b_exp.png": (fig_condition2b, "exp"),
    "fig7_condition3.png": (fig_condition3, ""),
    "fig8_condition3_exp.png": (fig_condition3, "exp"),
    "fig9_phri.png": (fig_phri, ""),
    "fig9_phri_exp.png": (fig_phri, "exp"),
}


def make_all(out: str | Path, names: Sequence[str] | None = None) -> list[Path]:
    """Render the figures whose logs exist under ``out``; returns the files written."""
    try:
        from matplotlib import style
    except ImportError as exc:  # a declared dependency (pyproject.toml): say so plainly
        raise ImportError("the figures need matplotlib (pip install matplotlib, or "
                          "reinstall the project with its dependencies)") from exc

    out = Path(out)
    written: list[Path] = []
    with style.context("default"):
        for name, (builder, variant) in FIGURES.items():
            if names is not None and name not in names:
                continue
            try:
                fig = builder(out, variant)
            except FileNotFoundError as exc:
                _log.info("skipping %s: missing %s", name, exc)
                continue
            written.append(save_png(fig, out / "figures" / name))
    return written
