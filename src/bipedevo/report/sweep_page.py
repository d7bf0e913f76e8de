"""`bipedevo report DIR` on a sweep: every seed's report, and one page with the seeds side by side."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from bipedevo.report.html import STYLE, _embed, _num

SHOWN = ("gait", "joints", "pareto", "morphology")


def _link(folder: Path, out: Path) -> str:
    return html.escape(f"{folder.relative_to(out).as_posix()}/report.html")


def sweep_page(result: dict[str, Any], folders: dict[int, Path], out: Path) -> str:
    """The sweep's table (each seed linked to its own report), its aggregate, the seeds' fronts
    on one plot and their distance and efficiency side by side, then each seed's figures in one
    row per figure."""
    seeds = result["seeds"]
    head = ("seed", "steps", "distance (m)", "f_eff", "f_mov", "shank (m)", "status", "phase-1 walkers")
    rows = "".join(
        "<tr>"
        + "".join(
            f'<td class="n">{_num(v)}</td>'
            for v in (
                r["seed"],
                r["n_steps"],
                r["distance"],
                r["efficiency"],
                r["movability"],
                r["shank_length"],
                r["status"],
                r["phase1_walkers"],
            )
        )
        + f'<td><a href="{_link(folders[r["seed"]], out)}">report</a></td>'
        + "</tr>"
        for r in result["table"]
    )
    agg = result["aggregate"]
    lines = [
        f"{k}: median {v['median']:.4g} (range {v['min']:.4g} to {v['max']:.4g})"
        for k, v in agg.items()
        if isinstance(v, dict)
    ]
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>bipedevo sweep</title>"
        f"<style>{STYLE} .seeds {{ display: grid; grid-template-columns: repeat({len(seeds)}, 1fr); "
        "gap: 6px; }</style></head><body>",
        f"<h1>bipedevo sweep {html.escape(str(result['sweep']))}</h1>",
        "<h2>Preferred robot of each seed</h2><table><tr>"
        + "".join(f"<th>{h}</th>" for h in head)
        + "<th></th></tr>"
        + rows
        + "</table>",
        f"<p>Seeds whose preferred robot walks (≥ 4 steps, the whole episode): {agg['seeds_walking']} of "
        f"{len(seeds)}.</p><ul>" + "".join(f"<li>{html.escape(line)}</li>" for line in lines) + "</ul>",
    ]
    for name, title in (("fronts", "The seeds' fronts"), ("per_seed", "Distance and efficiency per seed")):
        path = out / f"{name}.png"
        if path.exists():
            parts.append(f"<h2>{title}</h2>{_embed(path)}")
    for key in SHOWN:
        cells = []
        for s in seeds:
            path = folders[s] / f"{key}.png"
            cells.append(
                f"<div><p>seed {s}</p>{_embed(path)}</div>" if path.exists() else f"<div>seed {s}: –</div>"
            )
        parts.append(f"<h2>{html.escape(key)}</h2><div class='seeds'>{''.join(cells)}</div>")
    parts.append("</body></html>")
    return "".join(parts)


def write_sweep_report(directory: str | Path, out: str | Path | None = None, video: bool = False) -> Path:
    from bipedevo.report import data, figures, write_report
    from bipedevo.sweep import seed_dir, summarize_sweep

    result = summarize_sweep(directory)
    out = Path(out) if out is not None else Path(directory) / "report"
    folders = {s: out / f"seed-{s}" for s in result["seeds"]}
    for s, folder in folders.items():
        write_report(seed_dir(directory, s), gif=False, out=folder, video=video)
    runs = {s: data.load(seed_dir(directory, s)) for s in result["seeds"]}
    figures.sweep_fronts(runs, out / "fronts.png")
    figures.sweep_bars(result["table"], out / "per_seed.png")
    path = out / "index.html"
    path.write_text(sweep_page(result, folders, out), encoding="utf-8")
    return path
