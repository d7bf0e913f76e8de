"""The paper's figures from a run: Pareto front (Fig. 6), gait (Fig. 7, 11), joint angles
(Fig. 8, 12), link length against performance, the progress of both phases, and the
robot's robustness under the perturbation suite."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from bipedevo.report.data import Robot, RunData

DPI = 110


def _legend_under(fig: Figure, axes: Sequence[Axes], ncol: int = 4) -> None:
    """One legend for the axes given, under the figure: inside the axes it covers the data."""
    seen: dict[str, Any] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(label, handle)
    fig.legend(
        list(seen.values()),
        list(seen),
        fontsize=7,
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=min(ncol, len(seen)),
        frameon=False,
    )


def _save(fig: Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")  # a legend beside the axes kept in
    plt.close(fig)
    return path


def pareto(run: RunData, path: Path) -> Path:
    """f_efficiency against f_movability at the last generation; front and preferred marked."""
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for i, (g, objs) in enumerate(sorted(run.phase2_history.items())):
        ax.scatter(objs[:, 0], objs[:, 1], s=8, color="0.6", alpha=0.15 + 0.15 * i, label=f"generation {g}")
    rows = run.final_phase2
    eff = np.array([r["efficiency"] for r in rows])
    mov = np.array([r["movability"] for r in rows])
    front = np.array([r["rank"] == 0 for r in rows])
    ax.scatter(eff[~front], mov[~front], s=14, color="tab:blue", label="final population")
    order = np.argsort(eff[front])
    ax.plot(eff[front][order], mov[front][order], "o-", color="tab:red", ms=5, label="Pareto front")
    pref = (run.summary or {}).get("preferred")
    if pref:
        ax.scatter(
            [pref["efficiency"]],
            [pref["movability"]],
            marker="*",
            s=260,
            color="gold",
            edgecolor="k",
            zorder=5,
            label="preferred (validated)"
            if (run.summary or {}).get("validation")
            else "preferred (best $f_{movability}$)",
        )
    ax.set_xlabel("$f_{efficiency}$ (eq. 5), better →")
    ax.set_ylabel("$f_{movability}$ (eq. 6), better →")
    last = max(r["generation"] for r in run.generations if r["phase"] == 2)
    ax.set_title(f"Phase 2, generation {last}: Pareto optimal solutions")
    # beside the axes: inside them the legend sits on the front and on the preferred star
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def _draw_stick(ax: Axes, pts: np.ndarray, color: object, lw: float = 1.6, alpha: float = 1.0) -> None:
    left, right = pts[[0, 1, 2]], pts[[2, 3, 4]]
    ax.plot(left[:, 0], left[:, 1], "-", color=color, lw=lw, alpha=alpha)
    ax.plot(right[:, 0], right[:, 1], "--", color=color, lw=lw, alpha=alpha)
    if len(pts) > 5:  # model B's upper body
        ax.plot(pts[[2, 5], 0], pts[[2, 5], 1], "-", color=color, lw=lw + 1, alpha=alpha)


def gait_title(robot: Robot) -> str:
    """The strip's title, from the episode drawn: under a plan of several episodes the record's
    distance is their combined f_distance, not this episode's."""
    res = robot.result
    return (
        f"{robot.label}: {len(res.step_lengths[0])} steps, {float(res.distance[0]):.3f} m in "
        f"{float(res.end_time[0]):.2f} s (shank {robot.row['shank_length']:.3f} m); "
        "solid = left leg, colour = time"
    )


def gait(robot: Robot, path: Path, frames: int = 14) -> Path:
    """A stick-figure strip of the walk: postures at even time intervals, where they were."""
    pts = robot.points
    picks = np.unique(np.linspace(0, len(pts) - 1, frames).round().astype(int))
    # the axes are drawn to scale: a figure of the strip's own proportions, or a long walk's
    # strip floats in a tall figure with its legend far below it
    drawn = pts[picks]
    span_x = max(float(np.ptp(drawn[..., 0])), 0.05)
    span_z = max(float(drawn[..., 1].max()), 0.0) - min(float(drawn[..., 1].min()), 0.0)
    fig, ax = plt.subplots(figsize=(10, 1.2 + float(np.clip(9.0 * span_z / span_x, 0.6, 6.0))))
    cmap = plt.get_cmap("viridis")
    for j, k in enumerate(picks):
        _draw_stick(ax, pts[k], cmap(j / max(1, len(picks) - 1)))
    td = robot.result.touchdowns[0]
    for foot, marker in ((0, "^"), (1, "v")):
        sel = td[:, 1] == foot
        ax.scatter(
            td[sel, 2],
            np.zeros(sel.sum()),
            marker=marker,
            s=25,
            color="k",
            label=("left" if foot == 0 else "right") + " touchdown",
        )
    ax.axhline(0, color="0.4", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(gait_title(robot))
    _legend_under(fig, [ax])
    return _save(fig, path)


def joints(robot: Robot, path: Path) -> Path:
    """Each joint angle over time, with each foot's floor contact beneath."""
    tr = robot.result.trace
    assert tr is not None
    steps = len(robot.points)
    t = tr.time[:steps]
    model_joints = robot.result.joints
    qadr = robot.joint_columns
    fig, (ax, cx) = plt.subplots(2, 1, figsize=(8, 4.5), sharex=True, gridspec_kw={"height_ratios": [4, 1]})
    colours = plt.get_cmap("tab20" if len(model_joints) > 10 else "tab10")  # model C's 12 apart
    for j, name in enumerate(model_joints):
        ax.plot(t, np.degrees(tr.qpos[0, :steps, qadr[j]]), label=name, color=colours(j))
    ax.set_ylabel("angle (deg)")
    _legend_under(fig, [ax], ncol=6)
    ax.grid(alpha=0.3)
    ax.set_title(f"{robot.label}: joint angles")
    contact = tr.foot_contact[0, :steps]
    for foot, name in enumerate(("left", "right")):
        cx.fill_between(t, foot, foot + 0.8 * contact[:, foot], step="post", color=f"C{foot + 5}")
        cx.text(t[0], foot + 0.3, f" {name} foot", fontsize=7, va="center")
    cx.set_yticks([])
    cx.set_xlabel("time (s)")
    return _save(fig, path)


def morphology(run: RunData, path: Path) -> Path:
    """Link length against performance over every evaluated individual; the front highlighted."""
    ind = run.individuals
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for phase, color in ((1, "tab:blue"), (2, "tab:orange")):
        sel = ind["phase"] == phase
        axes[0].scatter(
            ind["shank_length"][sel],
            ind["distance"][sel],
            s=3,
            alpha=0.25,
            color=color,
            rasterized=True,
            label=f"phase {phase}",
        )
    p2 = ind["phase"] == 2
    axes[1].scatter(
        ind["shank_length"][p2],
        ind["efficiency"][p2],
        s=3,
        alpha=0.25,
        color="tab:orange",
        rasterized=True,
        label="phase 2",
    )
    front = [r for r in run.final_phase2 if r["rank"] == 0]
    if front:
        s = [r["shank_length"] for r in front]
        axes[0].scatter(
            s, [r["distance"] for r in front], s=30, color="tab:red", edgecolor="k", label="final front"
        )
        axes[1].scatter(
            s, [r["efficiency"] for r in front], s=30, color="tab:red", edgecolor="k", label="final front"
        )
    pref = (run.summary or {}).get("preferred")
    if pref:
        for ax, key in ((axes[0], "distance"), (axes[1], "efficiency")):
            ax.scatter(
                [pref["shank_length"]],
                [pref[key]],
                marker="*",
                s=220,
                color="gold",
                edgecolor="k",
                zorder=5,
                label="preferred",
            )
    leg = run.config.body.dimensions.leg_length
    for ax, ylabel in ((axes[0], "distance $l_g$ (m), better →"), (axes[1], "$f_{efficiency}$, better →")):
        ax.set_xlabel(f"shank (lower limb) length (m); thigh = {leg} m − shank")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    _legend_under(fig, list(axes))
    axes[0].set_title("link length and walking distance")
    axes[1].set_title("link length and energy efficiency (phase 2)")
    return _save(fig, path)


def progress(run: RunData, path: Path) -> Path:
    """Best and mean objectives per generation for both phases, and phase 2's hypervolume."""
    g1 = [r for r in run.generations if r["phase"] == 1]
    g2 = [r for r in run.generations if r["phase"] == 2]
    panels = 1 + (2 if g2 else 0)
    fig, axes = plt.subplots(1, panels, figsize=(4.2 * panels, 3.6), squeeze=False)
    ax = axes[0, 0]
    x = [r["generation"] for r in g1]
    # colours of their own: one legend under the figure names phase 2's lines too
    ax.plot(x, [r["best_distance"] for r in g1], color="tab:purple", label="best $f_{distance}$")
    ax.plot(x, [r["mean_distance"] for r in g1], color="tab:gray", label="mean $f_{distance}$")
    ax.set_title("phase 1: $f_{distance}$")
    ax.set_xlabel("generation")
    if g2:
        x2 = [r["generation"] for r in g2]
        ax = axes[0, 1]
        for key, label in (("efficiency", "$f_{efficiency}$"), ("movability", "$f_{movability}$")):
            # the best of each objective alone: a robot that stands still has the best f_efficiency
            (line,) = ax.plot(x2, [r[f"best_{key}"] for r in g2], label=f"best {label}, any robot")
            ax.plot(x2, [r[f"mean_{key}"] for r in g2], "--", color=line.get_color(), label=f"mean {label}")
        ax.set_title("phase 2: each objective's best and mean")
        ax.set_xlabel("generation")
        ax = axes[0, 2]
        ax.plot(x2, [r["hypervolume"] for r in g2], color="tab:green")
        ax.set_title("phase 2: hypervolume, reference (0, 0)")
        ax.set_xlabel("generation")
    for a in axes[0]:
        a.grid(alpha=0.3)
    _legend_under(fig, list(axes[0]), ncol=6)
    return _save(fig, path)


def robustness(result: dict[str, Any], path: Path) -> Path:
    """Distance and steps kept under each perturbation of the suite (bipedevo.assess.robustness)."""
    rows = result["perturbations"]
    names = [r["name"] for r in rows]
    y = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(7.5, 0.28 * len(rows) + 1.2))
    ax.barh(y - 0.2, [r["distance_kept"] for r in rows], height=0.4, label="distance kept")
    ax.barh(y + 0.2, [r["steps_kept"] for r in rows], height=0.4, label="steps kept", alpha=0.7)
    ax.set_yticks(y, names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 1.05)
    ax.axvline(result["score"], color="k", lw=1, ls="--", label=f"score {result['score']:.2f} (median)")
    n = result["nominal"]
    ax.set_title(f"robustness: nominal {n['distance']:.2f} m, {n['steps']} steps", fontsize=9)
    _legend_under(fig, [ax])
    ax.grid(alpha=0.3, axis="x")
    return _save(fig, path)


def sweep_fronts(runs: dict[int, RunData], path: Path) -> Path:
    """Every seed's final Pareto front on one plot, each seed's preferred robot a star in its
    colour: how far the seeds' answers lie apart."""
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    colours = plt.get_cmap("tab10")
    for k, (seed, run) in enumerate(sorted(runs.items())):
        front = [r for r in run.final_phase2 if r["rank"] == 0]
        if not front:
            continue
        eff = np.array([r["efficiency"] for r in front])
        mov = np.array([r["movability"] for r in front])
        order = np.argsort(eff)
        colour = colours(k % 10)
        ax.plot(eff[order], mov[order], "o-", color=colour, ms=4, alpha=0.8, label=f"seed {seed}")
        pref = (run.summary or {}).get("preferred")
        if pref:
            ax.scatter(
                [pref["efficiency"]],
                [pref["movability"]],
                marker="*",
                s=220,
                color=colour,
                edgecolor="k",
                zorder=5,
            )
    ax.set_xlabel("$f_{efficiency}$ (eq. 5), better →")
    ax.set_ylabel("$f_{movability}$ (eq. 6), better →")
    ax.set_title("Each seed's final Pareto front; its preferred robot a star")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def sweep_bars(table: list[dict[str, Any]], path: Path) -> Path:
    """Each seed's preferred robot: its distance and its f_efficiency, side by side."""
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.2))
    seeds = [str(r["seed"]) for r in table]
    for ax, key, label in (
        (axes[0], "distance", "distance $l_g$ (m), better ↑"),
        (axes[1], "efficiency", "$f_{efficiency}$, better ↑"),
    ):
        values = [float(r[key]) if r.get(key) is not None else 0.0 for r in table]
        walks = [r.get("status") == "time_limit" for r in table]
        ax.bar(seeds, values, color=["tab:green" if w else "tab:gray" for w in walks])
        ax.set_xlabel("seed")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_title("preferred robot (green: ran the whole episode)", fontsize=9)
    return _save(fig, path)
