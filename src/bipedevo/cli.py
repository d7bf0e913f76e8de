"""The `bipedevo` command: thin sub-commands that parse into a config and call the library."""

from __future__ import annotations

import argparse
import json
import math
import os
import sqlite3
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bipedevo import config as config_mod
from bipedevo import provenance
from bipedevo.config import PRESETS, Config, ConfigError
from bipedevo.simulation.status import Status


class UsageError(Exception):
    """A command-line problem the user can fix; printed without a traceback."""


def _known_errors() -> tuple[type[BaseException], ...]:
    """Errors a user can cause (bad input, damaged or missing files, a full disk, a lost
    cluster): one line each, no traceback."""
    from bipedevo.evaluation.ray_evaluator import EvaluationError
    from bipedevo.genome import GenomeError
    from bipedevo.interop.render import RenderError
    from bipedevo.interop.schema import ExportError
    from bipedevo.interop.viewer import ViewerError
    from bipedevo.simulation.morphology import MorphologyError
    from bipedevo.store import StoreError

    return (
        ConfigError,
        GenomeError,
        MorphologyError,
        StoreError,
        ExportError,
        RenderError,
        ViewerError,
        EvaluationError,
        UsageError,
        OSError,
        sqlite3.Error,
    )


def _one_line(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.strerror:
        where = f" {exc.filename}" if exc.filename else ""
        return f"{exc.strerror}:{where}" if where else exc.strerror
    return " ".join(str(exc).split()) or type(exc).__name__


def _set_keys(args: argparse.Namespace) -> dict[str, Any]:
    """The --set KEY=VALUE assignments, merged in order."""
    out: dict[str, Any] = {}
    for assignment in getattr(args, "set", None) or []:
        out = config_mod.merge(out, config_mod.parse_override(assignment))
    return out


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    out = _set_keys(args)
    if getattr(args, "seed", None) is not None:
        out["seed"] = args.seed
    evaluator: dict[str, Any] = {}
    if getattr(args, "workers", None) is not None:
        evaluator["workers"] = args.workers
    if getattr(args, "evaluator", None) is not None:
        evaluator["kind"] = args.evaluator
    if getattr(args, "ray_address", None) is not None:
        evaluator["ray_address"] = args.ray_address
        evaluator.setdefault("kind", "ray")
    if evaluator:
        out = config_mod.merge(out, {"evaluator": evaluator})
    return out


def _config(args: argparse.Namespace, default_preset: str | None = None) -> Config:
    preset = args.preset
    if args.config is None and preset is None:
        preset = default_preset
    if args.config is None and preset is None:
        raise UsageError("give a config file or --preset NAME (presets: " + ", ".join(PRESETS) + ")")
    return config_mod.load(args.config, preset=preset, overrides=_overrides(args))


def _progress_mode(args: argparse.Namespace) -> str:
    return "quiet" if args.quiet else ("plain" if args.plain else "auto")


def cmd_run(args: argparse.Namespace) -> int:
    from bipedevo.progress import Progress
    from bipedevo.runner import run

    cfg = _config(args)
    name = args.preset or (Path(args.config).stem if args.config else "run")
    out = Path(args.out) if args.out else Path("runs") / f"{name}-seed{cfg.seed}"
    args.run_dir = out  # for the interruption hint
    summary = run(cfg, out, force=args.force, progress=Progress(_progress_mode(args), every=args.every))
    _print_outcome(out, summary, args.quiet)
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    from bipedevo.sweep import parse_seeds, sweep

    seeds = parse_seeds(args.seeds)
    cfg = _config(args)
    args.run_dir = args.out  # for the interruption hint
    result = sweep(cfg, seeds, args.out, force=args.force, every=args.every, quiet=args.quiet)
    if not args.quiet:
        _print_sweep(result)
    return 0


def _print_sweep(result: dict[str, Any]) -> None:
    from bipedevo.assess.run_summary import with_objective

    print(f"sweep {result['sweep']}: seeds {', '.join(map(str, result['seeds']))}")
    for row in result["table"]:
        if row["phase1_best_steps"] is None:
            print(f"  seed {row['seed']}: not finished")
            continue
        if row["distance"] is None:  # phase 1 only: its best robot
            print(
                f"  seed {row['seed']}: phase-1 best {row['phase1_best_steps']} steps, "
                f"{row['phase1_best_distance']:.3f} m ({row['phase1_best_status']} at "
                f"{row['phase1_best_time']:.2f} s); phase-1 walkers {row['phase1_walkers']}"
            )
            continue
        distance = with_objective(row.get("episode_distance", row["distance"]), row["distance"])
        print(
            f"  seed {row['seed']}: preferred {row['n_steps']} steps, {distance}, "
            f"f_eff {row['efficiency']:.3f}, f_mov {row['movability']:.3f}, "
            f"shank {row['shank_length']:.3f} m "
            f"({row['status']}); phase-1 walkers {row['phase1_walkers']}"
        )
    agg = result["aggregate"]
    if agg.get("distance"):
        d = agg["distance"]
        print(f"  median distance {d['median']:.3f} m (range {d['min']:.3f}-{d['max']:.3f})")
    n = len(result["seeds"])
    print(f"  seeds whose phase-1 best walks the whole episode: {agg['seeds_phase1_best_walking']} of {n}")
    print(f"  seeds whose preferred robot walks the whole episode: {agg['seeds_walking']} of {n}")
    from rich.console import Console

    from bipedevo.assess.summary_table import sweep_claims_table

    Console().print(sweep_claims_table(result))


def cmd_resume(args: argparse.Namespace) -> int:
    from bipedevo.progress import Progress
    from bipedevo.runner import resume
    from bipedevo.sweep import is_sweep, resume_sweep

    if is_sweep(args.dir):
        result = resume_sweep(args.dir, workers=args.workers, every=args.every, quiet=args.quiet)
        if not args.quiet:
            _print_sweep(result)
        return 0

    summary = resume(
        args.dir, progress=Progress(_progress_mode(args), every=args.every), workers=args.workers
    )
    _print_outcome(Path(args.dir), summary, args.quiet)
    return 0


def _ending(member: dict[str, Any]) -> str:
    """How a robot's episode ended, e.g. 'fell at 0.70 s': a preferred robot that falls at once
    is what phase 2 makes of a phase 1 that found no walker, and the user should see it."""
    return f"{Status[member['status'].upper()].ending} {member['sim_time']:.2f} s"


def _print_outcome(out: Path, summary: dict[str, Any], quiet: bool) -> None:
    if quiet:
        return
    pref = summary.get("preferred")
    best = summary.get("phase1_best")
    lines = [f"run directory: {out}"]
    if best:
        lines.append(
            f"phase 1 best: distance {best['distance']:.3f} m, {best['n_steps']} steps, "
            f"shank {best['shank_length']:.3f} m ({_ending(best)})"
        )
    if pref:
        from bipedevo.assess.run_summary import episode_distance, with_objective

        # a plan of several episodes selects on their combination: the robot's own episode first
        own = episode_distance(summary)
        distance = with_objective(pref["distance"] if own is None else own, pref["distance"])
        lines.append(
            f"preferred: f_efficiency {pref['efficiency']:.3f}, f_movability {pref['movability']:.4f}, "
            f"{pref['n_steps']} steps, distance {distance}, shank {pref['shank_length']:.3f} m "
            f"({_ending(pref)})"
        )
        checked = summary.get("validation")
        if checked:
            from bipedevo.store import individual_id

            found = {m["robot"]: m for m in checked["members"]}
            chosen = individual_id(pref)
            lines.append(
                f"  chosen by validation: robot {chosen}, walks {found[chosen]['walked']} of "
                f"{sum(checked['episodes'].values())} episodes "
                f"(the paper's rule, the best f_movability, chooses {checked['movability_choice']})"
            )
        rob = summary.get("robustness")
        if rob:
            lines.append(
                f"robustness of the preferred robot: score {rob['score']:.3f}, worst {rob['worst']:.3f} "
                f"({rob['worst_perturbation']}); `bipedevo robustness {out}` for the suite"
            )
        lines.append(
            f"final front: {len(summary.get('front', []))} distinct robots; see {out / 'summary.json'}"
        )
    print("\n".join(lines))


def cmd_info(args: argparse.Namespace) -> int:
    from bipedevo.evaluation.phenotype import Blueprint

    cfg = _config(args, default_preset="paper-nn")
    layout = Blueprint(cfg).layout.describe()
    if args.json:
        print(_json(layout, indent=2))
        return 0
    print(f"body model {cfg.body.model}, controller {cfg.controller.kind}, {layout['encoding']} code")
    print(f"{'field':<22}{'count':>6}{'bits':>6}{'total':>7}  {'low':>9} {'high':>9}  meaning")
    for f in layout["fields"]:
        print(
            f"{f['name']:<22}{f['count']:>6}{f['bits']:>6}{f['total_bits']:>7}  {f['low']:>9.4g} "
            f"{f['high']:>9.4g}  {f['doc']}"
        )
    print(f"total: {layout['total_bits']} bits")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from bipedevo.bench.rollout import bench

    if args.set and not args.loop:
        raise UsageError("bench --set applies to --loop only (the other benches have no config)")
    if args.loop:
        from bipedevo.bench.loop import bench_loop

        result: dict[str, Any] = bench_loop(
            args.preset or "quick",
            args.nsim,
            args.walkers,
            args.seconds,
            args.threads,
            args.repeats,
            overrides=_set_keys(args),
        )
    elif args.sweep:
        from bipedevo.bench.sweep import bench_sweep

        result = bench_sweep(
            seeds=args.seeds,
            phase1_generations=args.generations,
            phase2_generations=max(1, args.generations // 2),
            repeats=args.repeats,
            workers=args.threads,
        )
    elif args.evaluator == "ray":
        from bipedevo.evaluation.ray_evaluator import bench_evaluators

        result = bench_evaluators(
            args.controller,
            args.nsim,
            args.seconds,
            args.threads,
            args.repeats,
            args.ray_address or "",
        )
    else:
        if args.body != "A" and args.controller != "sinusoid":
            raise UsageError("bench --body applies to --controller sinusoid (the others run their own body)")
        result = bench(args.controller, args.nsim, args.seconds, args.threads, args.repeats, body=args.body)
    if args.json:
        print(_json(result))
    else:
        for k, v in result.items():
            print(f"{k:>24}: {v}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from bipedevo.report import write_report
    from bipedevo.sweep import is_sweep

    if is_sweep(args.dir):
        from bipedevo.report.sweep_page import write_sweep_report

        print(f"report: {write_sweep_report(args.dir, out=args.out, video=args.video)}")
        return 0
    path = write_report(
        args.dir,
        gif=not args.no_gif,
        individual=args.robot,
        out=args.out,
        video=args.video,
        robustness=not args.no_robustness,
    )
    print(f"report: {path}")
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    from bipedevo.interop.export import export

    folder = export(args.dir, args.out, individual=args.individual)
    print(f"exported to {folder}: robot.xml, controller.json")
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from bipedevo.interop.export import replay

    result = replay(args.folder)
    if args.json:
        print(_json(result, indent=2, sort_keys=True))
    else:
        for k in ("status", "distance", "efficiency", "movability", "n_steps", "sim_time"):
            print(f"{k:>12}: {result[k]}")
    if result.get("differs_from_expected"):
        print(
            "bipedevo: warning: the replay is not the episode the export recorded ("
            + "; ".join(result["differs_from_expected"])
            + "): robot.xml or controller.json was changed, or another bipedevo or MuJoCo replays it",
            file=sys.stderr,
        )
        return 1
    return 0


def cmd_gait(args: argparse.Namespace) -> int:
    from bipedevo.assess.gait_metrics import of_robot
    from bipedevo.interop.robot import load_robot

    gait = of_robot(load_robot(args.target, args.robot))
    if args.json:
        print(_json(gait, indent=2))
        return 0
    for key, value in gait.items():
        if key == "joint_ranges":
            for joint, r in value.items():
                print(f"{joint:>22}: {r['min_deg']:.1f} to {r['max_deg']:.1f} deg")
        else:
            print(f"{key:>22}: {value:.4g}" if isinstance(value, float) else f"{key:>22}: {value}")
    return 0


def cmd_robustness(args: argparse.Namespace) -> int:
    from bipedevo.assess.robustness import assess
    from bipedevo.interop.robot import load_robot

    result = assess(load_robot(args.target, args.robot), seed=args.seed)
    if args.json:
        print(_json(result, indent=2))
        return 0
    n = result["nominal"]
    print(
        f"nominal: {n['distance']:.3f} m, {n['steps']} steps, {n['status']} at {n['end_time']:.2f} s; "
        f"the feet drag (< 5 mm up) {n['foot_drag']:.0%} of their way"
    )
    for row in result["perturbations"]:
        print(
            f"{row['name']:>34}: distance {row['distance_kept']:6.1%}, steps {row['steps_kept']:6.1%}, "
            f"{row['status']} at {row['end_time']:.2f} s"
        )
    print(f"score (median distance kept): {result['score']:.3f}; worst: {result['worst']:.3f}")
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    from bipedevo.interop.render import render_video
    from bipedevo.interop.robot import load_robot

    path = render_video(load_robot(args.target, args.robot), args.out, args.fps, args.width, args.height)
    print(f"video: {path}")
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    from bipedevo.interop.robot import load_robot
    from bipedevo.interop.viewer import view

    view(load_robot(args.target, args.robot), speed=args.speed)
    return 0


def cmd_verify(args: argparse.Namespace) -> int:
    from bipedevo.store import RunStore
    from bipedevo.store.integrity import verify
    from bipedevo.sweep import is_sweep, seed_dir, sweep_seeds

    dirs = [seed_dir(args.dir, s) for s in sweep_seeds(args.dir)] if is_sweep(args.dir) else [args.dir]
    for d in dirs:
        store = RunStore(d, readonly=True)
        try:
            found = verify(store)
        finally:
            store.close()
        chain = "every row matches the digest chain" if found["chain"] else "no digest chain (an older run)"
        print(f"{d}: {found['generations']} generations, {chain}; database and checkpoint whole")
    return 0


def cmd_summary(args: argparse.Namespace) -> int:
    from bipedevo.assess.run_summary import summarize_run
    from bipedevo.assess.summary_table import print_summary
    from bipedevo.sweep import is_sweep, summarize_sweep

    sweep = is_sweep(args.dir)
    result = summarize_sweep(args.dir) if sweep else summarize_run(args.dir)
    if args.json:
        print(_json(result, indent=2))
    elif sweep:
        _print_sweep(result)
    else:
        print_summary(result)
    return 0


def _config_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", nargs="?", help="a TOML config file (laid over --preset if both are given)")
    p.add_argument("--preset", choices=PRESETS, help="a built-in config")
    p.add_argument("--seed", type=int, help="the one seed every random stream derives from")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override one setting, e.g. --set phase1.generations=50 (repeatable)",
    )


def _progress_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quiet", action="store_true", help="print nothing while running")
    p.add_argument("--plain", action="store_true", help="plain lines even on a terminal")
    p.add_argument("--every", type=int, default=1, help="plain output: one line every N generations")
    p.add_argument("--workers", type=int, help="simulation threads (0: every core)")


TARGET_HELP = "a run directory (its preferred robot), an export, or 'example' / 'example-b' (shipped walkers)"


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(
        prog="bipedevo",
        description="Co-evolve the body and the walking "
        "controller of a planar biped (Endo, Yamasaki, Maeno, Kitano).",
    )
    top.add_argument("--debug", action="store_true", help="show the traceback of an error")
    top.add_argument("--version", action="version", version=provenance.describe())
    sub = top.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="run the two-phase evolution into a run directory")
    _config_args(p)
    _progress_args(p)
    p.add_argument("--out", help="run directory (default runs/<preset>-seed<N>)")
    p.add_argument("--force", action="store_true", help="overwrite a run already in --out")
    p.add_argument("--evaluator", choices=("local", "ray"), help="where generations are simulated")
    p.add_argument("--ray-address", help="Ray cluster to join ('auto' or host:port); implies --evaluator ray")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("sweep", help="one run per seed into DIR/seed-<s>/, all seeds in one batch")
    _config_args(p)
    _progress_args(p)
    p.add_argument("--seeds", required=True, help="e.g. 0-4 or 0,2,7")
    p.add_argument("--out", required=True, help="the sweep's directory")
    p.add_argument("--force", action="store_true", help="overwrite a sweep already in --out")
    p.add_argument("--evaluator", choices=("local", "ray"), help="where generations are simulated")
    p.add_argument("--ray-address", help="Ray cluster to join ('auto' or host:port); implies --evaluator ray")
    p.set_defaults(func=cmd_sweep, every=10)

    p = sub.add_parser(
        "resume", help="continue an interrupted run or sweep from its last complete generation"
    )
    p.add_argument("dir")
    _progress_args(p)
    p.set_defaults(func=cmd_resume)

    p = sub.add_parser("info", help="print the chromosome layout of a config")
    _config_args(p)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("bench", help="rollout throughput against the engine alone, measured together")
    p.add_argument("--controller", choices=("sinusoid", "network", "oscillator"), default="network")
    p.add_argument(
        "--body", choices=("A", "B", "C"), default="A", help="the sinusoid's body: the cost of a step of each"
    )
    p.add_argument("--nsim", type=int, default=200)
    p.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per measurement")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--evaluator", choices=("local", "ray"), default="local")
    p.add_argument("--ray-address")
    p.add_argument("--json", action="store_true")
    p.add_argument(
        "--sweep", action="store_true", help="a sweep of quick seeds against the same runs in turn"
    )
    p.add_argument("--seeds", type=int, default=5, help="--sweep: how many seeds")
    p.add_argument("--generations", type=int, default=20, help="--sweep: phase-1 generations (phase 2: half)")
    p.add_argument(
        "--loop",
        action="store_true",
        help="the compiled episode loop against the NumPy loop and the engine alone (--seconds 5 is usual)",
    )
    p.add_argument("--preset", help="--loop: the preset whose controller and body to run (default quick)")
    p.add_argument(
        "--walkers",
        type=int,
        default=8,
        help="--loop: copies of the shipped walker (where it is a robot of the config)",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="--loop: override a setting of the preset (repeatable), e.g. --set sim.timestep=0.0005",
    )
    p.set_defaults(func=cmd_bench)

    p = sub.add_parser("report", help="figures, animation and an HTML page into DIR/report/")
    p.add_argument("dir")
    p.add_argument("--no-gif", action="store_true", help="skip the animation")
    p.add_argument("--no-robustness", action="store_true", help="skip the perturbation suite's figure")
    p.add_argument(
        "--robot",
        metavar="PHASE:GENERATION:IDX",
        help="show this individual's gait instead of the preferred solution's",
    )
    p.add_argument("--out", help="write into this folder instead of DIR/report/")
    p.add_argument("--video", action="store_true", help="add an MP4 drawn by MuJoCo's renderer")
    p.set_defaults(func=cmd_report)

    robot_help = "PHASE:GENERATION:IDX of a run's individual (default: the preferred robot)"
    p = sub.add_parser("render", help="an MP4 of a robot's episode (a run or an export folder)")
    p.add_argument("target", help="a run directory or an export folder")
    p.add_argument("--robot", metavar="PHASE:GENERATION:IDX", help=robot_help)
    p.add_argument("--out", required=True, help="the .mp4 file to write")
    p.add_argument("--fps", type=float, default=50.0, help="frames per simulated second")
    p.add_argument("--width", type=int, default=640)
    p.add_argument("--height", type=int, default=480)
    p.set_defaults(func=cmd_render)

    p = sub.add_parser("view", help="a robot live in MuJoCo's viewer (Backspace restarts)")
    p.add_argument("target", help="a run directory or an export folder")
    p.add_argument("--robot", metavar="PHASE:GENERATION:IDX", help=robot_help)
    p.add_argument("--speed", type=float, default=1.0, help="1.0 is real time")
    p.set_defaults(func=cmd_view)

    p = sub.add_parser("verify", help="check every row of a run (or a sweep's runs) against its digest chain")
    p.add_argument("dir")
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser("summary", help="a finished run's figures, set against the paper's claims")
    p.add_argument("dir")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_summary)

    p = sub.add_parser("export", help="write a robot as MJCF plus its controller as JSON")
    p.add_argument("dir")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--preferred", action="store_true", help="the preferred solution (default)")
    which.add_argument(
        "--robot",
        "--individual",
        dest="individual",
        metavar="PHASE:GENERATION:IDX",
        help="a row of the individuals table (--individual: the same)",
    )
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_export)

    p = sub.add_parser(
        "gait", help="a robot's gait in numbers: steps, period, speed, duty factor, ranges, CoT"
    )
    p.add_argument(
        "target",
        help="a run directory (its preferred robot), an export, or 'example' / 'example-b' (shipped walkers)",
    )
    p.add_argument("--robot", metavar="PHASE:GENERATION:IDX", help=robot_help)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_gait)

    p = sub.add_parser("robustness", help="a robot's episode under a fixed suite of perturbations")
    p.add_argument(
        "target",
        help="a run directory (its preferred robot), an export, or 'example' / 'example-b' (shipped walkers)",
    )
    p.add_argument("--robot", metavar="PHASE:GENERATION:IDX", help=robot_help)
    p.add_argument("--seed", type=int, default=0, help="of the sensor noise")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_robustness)

    p = sub.add_parser("replay", help="re-simulate an exported robot from its two files alone")
    p.add_argument("folder")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_replay)
    return top


SEED_THREAD = "seed-"  # the name of a sweep's seed threads begins so (bipedevo/sweep.py)


def _finite(value: Any) -> Any:
    """value with every non-finite float as None: a figure that is undefined (one step has no
    period, a robot that did not move no speed) is null in JSON, never NaN, which JSON lacks."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _json(value: Any, **options: Any) -> str:
    """A command's --json output: valid JSON always (_finite)."""
    return json.dumps(_finite(value), allow_nan=False, **options)


def _run_directory(args: argparse.Namespace) -> str | None:
    """The run or sweep directory a run, sweep or resume command writes (None for the others)."""
    if args.func not in (cmd_run, cmd_sweep, cmd_resume):
        return None
    where = getattr(args, "run_dir", None) or getattr(args, "out", None) or getattr(args, "dir", None)
    return str(where) if where else None


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        code = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, inside the handler, not at exit
        return code
    except BrokenPipeError:
        # the reader went away (`bipedevo summary --json | head`): say so once, print no more
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        print("bipedevo: error: output pipe closed before the output was complete", file=sys.stderr)
        return 1
    except _known_errors() as exc:
        if args.debug:
            raise
        from bipedevo.evaluation.ray_evaluator import EvaluationError

        where = _run_directory(args)
        hint = (
            f"; `bipedevo resume {where}` continues it" if isinstance(exc, EvaluationError) and where else ""
        )
        print(f"bipedevo: error: {_one_line(exc)}{hint}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        where = _run_directory(args)  # None where nothing of a run's was being written
        hint = f"; `bipedevo resume {where}` continues from the last complete generation" if where else ""
        print(f"bipedevo: interrupted{hint}", file=sys.stderr)
        if any(t.name.startswith(SEED_THREAD) and t.is_alive() for t in threading.enumerate()):
            # a sweep's seeds run in threads, inside MuJoCo and compiled code: the interpreter's
            # shutdown beneath them can crash. Every seed's store is whole at each generation
            # (as after a kill), so the process ends here
            sys.stderr.flush()
            os._exit(130)
        return 130


if __name__ == "__main__":
    sys.exit(main())
