"""The paper's pipeline end to end, stage by stage, into one report folder.

Each :class:`Stage` either has a ``run`` function, which writes its files into its own subfolder
and returns a :class:`StageResult`, or has ``run = None`` because it is not built yet; such a
stage is reported as not built, never faked. The report folder is written under a temporary name
and put in place only when every built stage has finished.
"""

from __future__ import annotations

import html
import json
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from chase import __version__, config
from chase.io import atomic_directory, json_ready
from chase.report.stage import Stage, StageResult
from chase.report.stages import (
    FAMILY_PART,
    comparison_stage,
    dataset_stage,
    engine_dynamics_stage,
    engine_map_stage,
    features_stage,
    filter_response_stage,
    margins_stage,
    power_curve_stage,
    prediction_worth_stage,
    predictor_stage,
    tuning_stage,
    verdict_stage,
)


def _definitions(folder: Path, ctx: dict) -> StageResult:
    """Validate every shipped definition and write its resolved form."""
    files, counts = [], {}
    for kind in config.KINDS:
        names = config.shipped(kind)
        counts[kind] = names
        for name in names:
            obj = config.load(kind, name, config.SCHEMAS[kind])
            path = folder / f"{kind}-{name}.json"
            path.write_text(json.dumps(obj.model_dump(mode="json"), indent=2))
            files.append(path.name)
    text = "All shipped definitions validate: " + "; ".join(
        f"{k}: {', '.join(v)}" for k, v in counts.items()
    )
    return StageResult(summary={"shipped": counts}, files=files, text=text)


def stages(retune: bool = False) -> list[Stage]:
    """The pipeline in order (paper §2 → §5)."""

    return [
        Stage("definitions", "Shipped aircraft, engine and scenario definitions", _definitions),
        Stage(
            "power-curve",
            "Aircraft power required vs forward speed (paper Fig. 4)",
            power_curve_stage,
        ),
        Stage(
            "engine-map", "Engine component maps with operating and surge lines", engine_map_stage
        ),
        Stage(
            "engine-dynamics",
            "The engine's own dynamics: the gas generator's time constant, the acceleration "
            "under the control's schedules (14 CFR 33.73)",
            engine_dynamics_stage,
        ),
        Stage(
            "filter-response",
            "Ng-dot estimator frequency responses (paper Fig. 11)",
            filter_response_stage,
        ),
        Stage("dataset", "Demanded-power data set (paper §3.1)", dataset_stage),
        Stage(
            "features",
            "Random-forest ranking of the candidate inputs (paper Eq. 27, Fig. 7)",
            features_stage,
        ),
        Stage(
            "predictor",
            "The demanded-power network and its test error (paper Fig. 9)",
            predictor_stage,
        ),
        *(
            [
                Stage(
                    "tuning",
                    "Gains tuned on the training manoeuvres (chase study tune)",
                    tuning_stage,
                )
            ]
            if retune
            else []
        ),
        Stage(
            "margins",
            "The engine control's margins on the platform's own linearisation (Ms <= 1.6 on both "
            "loops), every law, rigid and torsional drivetrain",
            margins_stage,
        ),
        Stage(
            "comparison",
            "Double power-prediction feedforward against the baselines on the paper's mission "
            "(Figs. 12-14, metrics, noise, mismatch)",
            comparison_stage,
        ),
        Stage(
            "prediction-worth",
            "What the prediction is worth: oracle, network, forecast and no feedforward flown; "
            "the paper mission and the held-out family against the training envelope",
            prediction_worth_stage,
        ),
        Stage(
            "verdict",
            "The paper's claim with error bars: the proposed law against the baselines on the "
            "paper mission and a held-out family, with noise seeds",
            verdict_stage,
        ),
    ]


def reproduce(
    out_dir: Path,
    progress: Callable[[str], None] | None = None,
    *,
    full: bool = False,
    retune: bool = False,
    samples: int = 100_000,
) -> dict[str, Any]:
    """Run every stage into ``out_dir``; returns the run's summary (also saved). With ``full``
    the verdict and what the prediction is worth fly the whole held-out family, else its part
    :data:`~chase.report.stages.FAMILY_PART` (said in the report); with ``retune`` the gains are
    tuned afresh (chase study tune) before the comparison, else the shipped tuned control
    definition is flown. ``samples``: size of the data set."""
    out_dir = Path(out_dir)
    say = progress or (lambda _msg: None)
    record: dict[str, Any] = {
        "chase_version": __version__,
        "created": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "full": full,
        "retune": retune,
        "samples": samples,
        "stages": [],
    }
    ctx: dict[str, Any] = {"samples": samples, "family_take": None if full else FAMILY_PART}
    t_all = time.perf_counter()
    with atomic_directory(out_dir) as tmp:
        for stage in stages(retune):
            entry: dict[str, Any] = {"name": stage.name, "title": stage.title}
            if stage.run is None:
                entry["status"] = "not built yet"
                say(f"{stage.name}: not built yet")
            else:
                say(f"{stage.name}: running")
                folder = tmp / stage.name
                folder.mkdir()
                t0 = time.perf_counter()
                result = stage.run(folder, ctx)
                entry.update(
                    status="done",
                    seconds=round(time.perf_counter() - t0, 3),
                    summary=result.summary,
                    files=[f"{stage.name}/{f}" for f in result.files],
                    text=result.text,
                )
                say(f"{stage.name}: done in {entry['seconds']:.1f} s")
            record["stages"].append(entry)
        record["seconds"] = round(time.perf_counter() - t_all, 1)
        (tmp / "summary.json").write_text(json.dumps(json_ready(record), indent=2, allow_nan=False))
        (tmp / "index.md").write_text(_index(record))
        (tmp / "index.html").write_text(_index_html(record))
    return record


def _took(stage: dict[str, Any]) -> str:
    """A stage's time for the index [s], or a dash."""
    return f"{stage['seconds']:.0f}" if "seconds" in stage else "–"


def _index(record: dict[str, Any]) -> str:
    lines = [
        "# CHASE reproduction report",
        "",
        f"CHASE {record['chase_version']}. Stages of the paper's pipeline, in order"
        + (f", {record['seconds']:.0f} s in all." if "seconds" in record else "."),
        "",
        "| stage | status | time [s] | what |",
        "|---|---|---|---|",
    ]
    for s in record["stages"]:
        lines.append(f"| {s['name']} | {s['status']} | {_took(s)} | {s['title']} |")
    for s in record["stages"]:
        if s["status"] != "done":
            continue
        lines += ["", f"## {s['title']}", "", s.get("text", "")]
        for f in s.get("files", []):
            lines.append(f"- [{f}]({f})")
    return "\n".join(lines) + "\n"


def _index_html(record: dict[str, Any]) -> str:
    """The index as a self-contained HTML page: figures shown, tables as preformatted text."""
    esc = html.escape
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>CHASE reproduction report"
        "</title><style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px}"
        "img{max-width:100%}pre{background:#f6f6f6;padding:6px;overflow-x:auto}</style>"
        "</head><body>",
        "<h1>CHASE reproduction report</h1>",
        f"<p>CHASE {esc(record['chase_version'])}. Stages of the paper's pipeline, in order"
        + (f", {record['seconds']:.0f} s in all.</p>" if "seconds" in record else ".</p>"),
        "<table><tr><th>stage</th><th>status</th><th>time [s]</th><th>what</th></tr>",
    ]
    for s in record["stages"]:
        parts.append(
            f"<tr><td>{esc(s['name'])}</td><td>{esc(s['status'])}</td><td>{_took(s)}</td>"
            f"<td>{esc(s['title'])}</td></tr>"
        )
    parts.append("</table>")
    for s in record["stages"]:
        if s["status"] != "done":
            continue
        parts.append(f"<h2>{esc(s['title'])}</h2>")
        for block in s.get("text", "").split("\n\n"):
            tag = "pre" if block.lstrip().startswith("|") else "p"
            parts.append(f"<{tag}>{esc(block)}</{tag}>")
        for f in s.get("files", []):
            if f.endswith(".png"):
                parts.append(f"<p><img src='{esc(f)}' alt='{esc(f)}'></p>")
        links = [f for f in s.get("files", []) if not f.endswith(".png")]
        if links:
            parts.append(
                "<p>Files: " + ", ".join(f"<a href='{esc(f)}'>{esc(f)}</a>" for f in links) + "</p>"
            )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
