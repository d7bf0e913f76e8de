"""docs/results.md's model-C rows: per seed of a sweep, the phase-1 best and the preferred robot.

Run: python studies/tools/model_c_table.py SWEEP_DIR. Prints two markdown tables: whether each
seed's phase-1 best and preferred robot walk by issue 64's rule (at least 8 alternating steps,
the whole episode, at least 0.5 m forward, |dy| under 0.2 m), and the preferred robot's gait
(bipedevo gait's numbers) and evolved proportions against PINO's and ROBOTIS OP3's.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from bipedevo.assess import gait_metrics
from bipedevo.interop.robot import load_robot
from bipedevo.store import RunStore

OP3 = {"thigh_shank": 0.11015 / 0.110, "hip_width_leg": 0.07 / 0.22, "foot_length_leg": 0.127 / 0.22}


def walks(g: dict, forward: float) -> bool:
    return (
        g["steps"] >= 8 and g["status"] == "time_limit" and forward >= 0.5 and abs(g["lateral_drift_m"]) < 0.2
    )


def row_of(run: Path, individual: str | None) -> tuple[dict, dict, object]:
    robot = load_robot(run, individual)
    result = robot.rollout(trace=True)
    g = gait_metrics.of_robot(robot)
    forward = float(result.com_end[0] - result.com_start[0])
    return g, {"forward": forward}, robot


def main() -> None:
    sweep = Path(sys.argv[1])
    seeds = sorted(int(p.name.split("-")[1]) for p in sweep.glob("seed-*"))
    walk_rows, gait_rows = [], []
    for s in seeds:
        run = sweep / f"seed-{s}"
        store = RunStore(run, readonly=True)
        best = store.query(
            "SELECT phase, generation, idx FROM individuals WHERE phase = 1 "
            "ORDER BY distance DESC, generation, idx LIMIT 1"
        )[0]
        timing = json.loads((run / "timing.json").read_text())
        store.close()
        b, bx, _ = row_of(run, f"{best['phase']}:{best['generation']}:{best['idx']}")
        p, px, robot = row_of(run, None)
        m = robot.morph
        walk_rows.append(
            f"| {s} | {b['steps']}, {bx['forward']:+.2f} m, {b['lateral_drift_m']:+.2f} m, {b['status']} | "
            f"{'yes' if walks(b, bx['forward']) else 'no'} | {p['steps']}, {px['forward']:+.2f} m, "
            f"{p['lateral_drift_m']:+.2f} m, {p['status']} | {'yes' if walks(p, px['forward']) else 'no'} | "
            f"{timing['wall_seconds']:.0f} s |"
        )
        gait_rows.append(
            f"| {s} | {p['speed_m_s']:.3f} | {p['froude_number']:.4f} | {p['step_length_m']:.3f} | "
            f"{p['step_period_s']:.3f} | {p['lateral_sway_m']:.3f} | {p['cost_of_transport']:.2f} | "
            f"{p['peak_torque_n_m']:.2f} / {m.torque_limit:g} | {p['peak_joint_speed_rad_s']:.1f} / "
            f"{m.servo.no_load_speed if m.servo else float('nan'):g} | "
            f"{m.thigh_length / m.shank_length:.2f} | "
            f"{m.hip_width / m.leg_length:.2f} | {m.foot_length / m.leg_length:.2f} |"
        )
    print(
        "| seed | phase-1 best: steps, forward, sideways, ending | walks "
        "| preferred: steps, forward, sideways, ending | walks | wall time |"
    )
    print("| --- | --- | --- | --- | --- | --- |")
    print("\n".join(walk_rows))
    print()
    print(
        "| seed | speed (m/s) | Froude | step (m) | period (s) | sway (m) | CoT "
        "| peak torque / stall (N·m) | peak speed / no-load (rad/s) | thigh : shank "
        "| hip width / leg | foot / leg |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    print("\n".join(gait_rows))
    op3 = f"{OP3['thigh_shank']:.2f} | {OP3['hip_width_leg']:.2f} | {OP3['foot_length_leg']:.2f}"
    print(f"| ROBOTIS OP3 | | | | | | | 5 (forcerange) | | {op3} |")


if __name__ == "__main__":
    main()
