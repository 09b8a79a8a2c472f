"""The same scenario flown under several feedforward laws, compared per mode (paper §5, S1–S3)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import pandas as pd

from chase.errors import ChaseError
from chase.io import write_atomically
from chase.laws import PREDICTOR_LAWS, PROPOSED, REFERENCE
from chase.results import ResultMixin
from chase.sim.figures import mode_figure, window
from chase.sim.metrics import reduction_pct, settling_text
from chase.sim.platform import Platform
from chase.sim.results import SimulationResult

#: metrics compared in the table, with their reduction sense (smaller is better for all)
COMPARED = ("np_sag_pct", "np_overshoot_pct", "settling_time_s", "fuel_used_kg")


@dataclass
class Comparison(ResultMixin):
    """Runs of one scenario under several laws."""

    stem: ClassVar[str] = "metrics"

    runs: dict[str, SimulationResult]
    baseline: str

    def to_dataframe(self) -> pd.DataFrame:
        """One row per (mode, law): the metrics and their reduction relative to the baseline [%]."""
        rows = []
        base = {m.name: m for m in self.runs[self.baseline].metrics()}
        for law, result in self.runs.items():
            for m in result.metrics():
                row: dict[str, Any] = {"mode": m.name, "law": law}
                for key in COMPARED:
                    row[key] = getattr(m, key)
                    row[f"{key}_reduction_pct"] = reduction_pct(
                        getattr(m, key), getattr(base[m.name], key)
                    )
                row["limit_time_s"] = sum(m.limit_time_s.values())
                row["settling"] = settling_text(m)
                rows.append(row)
        return pd.DataFrame(rows)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: per law the per-mode metrics, the reductions and each run's speed."""
        table = self.to_dataframe()
        return {
            "scenario": next(iter(self.runs.values())).scenario,
            "baseline": self.baseline,
            "laws": list(self.runs),
            "table": table.to_dict(orient="records"),
            "real_time_factor": {k: r.real_time_factor for k, r in self.runs.items()},
        }

    def markdown(self) -> str:
        """The metrics table as markdown, reductions relative to the baseline."""
        return metrics_markdown(self.to_dataframe(), self.baseline)

    def plot(self, ax=None, mode: str | None = None):
        """Every law's run overlaid, in the manner of the paper's Figs. 12-14 (ten panels;
        ``ax``: 5 × 2 axes): the window of mode ``mode``, or the whole flight."""
        start, end, title = window(next(iter(self.runs.values())), mode)
        frames = {law: r.to_dataframe() for law, r in self.runs.items()}
        return mode_figure(frames, start, end, title, ax)

    def figure_files(self, stem: str) -> list[tuple[str, dict[str, Any]]]:
        """One figure per mode window flown: ``mode-<name>.png``."""
        return next(iter(self.runs.values())).figure_files(stem)

    def save_data(self, folder: Path, stem: str | None = None) -> list[Path]:
        """Every run's signals (``run-<law>.*``, without figures), the metrics table (CSV,
        JSON of :meth:`to_dict`) and the table as markdown."""
        folder = Path(folder)
        stem = stem or self.stem
        paths: list[Path] = []
        for law, result in self.runs.items():
            paths += result.save(folder, stem=f"run-{law}", figures=False)
        paths += super().save_data(folder, stem)
        md = self.markdown()
        paths.append(write_atomically(folder / f"{stem}.md", lambda p: p.write_text(md)))
        return paths


def compare(
    platform: Platform,
    scenario,
    laws: list[str] | None = None,
    baseline: str | None = None,
    estimator: str | None = None,
    *,
    controllers: list[str] | None = None,
    **options,
) -> Comparison:
    """Fly ``scenario`` once per law in ``laws`` (``controllers``: their former name, kept for
    one release); ``baseline`` defaults to the first. ``options`` go to
    :meth:`Platform.simulate` (noise, noise_seed, ...)."""
    laws = list(controllers if laws is None and controllers is not None else laws or [])
    if not laws:
        raise ChaseError("give at least one law to compare")
    if len(set(laws)) != len(laws):
        raise ChaseError(f"laws are listed twice: {laws}")
    baseline = laws[0] if baseline is None else baseline
    if baseline not in laws:
        raise ChaseError(f"baseline {baseline!r} is not among the laws {laws}")
    runs = {c: platform.simulate(scenario, c, estimator, **options) for c in laws}
    return Comparison(runs, baseline)


def compare_predictors(
    platform: Platform,
    scenario,
    predictors: dict[str, Any],
    law: str = PROPOSED,
    reference=None,
    **options,
) -> Comparison:
    """Fly ``scenario`` without feedforward (the reference law, the baseline) and under the law
    ``law`` (a law that reads the demanded-power prediction; default the paper's proposed law)
    with each of ``predictors`` (label → what :meth:`Platform.simulate` takes as
    ``predictor``: a model, a shipped model's name, a path or ``"oracle"``), compared per mode;
    ``options`` go to :meth:`Platform.simulate`. ``reference``: the baseline's flight with the
    same options, if already flown (another law's comparison)."""
    if not predictors:
        raise ChaseError("give at least one predictor to compare")
    if law not in PREDICTOR_LAWS:
        raise ChaseError(f"law {law!r} reads no prediction: allowed {', '.join(PREDICTOR_LAWS)}")
    if REFERENCE in predictors:
        raise ChaseError(f"{REFERENCE!r} is the baseline; name the predictors otherwise")
    if reference is not None and reference.law != REFERENCE:
        raise ChaseError(f"the reference flight must be of {REFERENCE!r}, not {reference.law!r}")
    if reference is None:
        reference = platform.simulate(scenario, REFERENCE, **options)
    runs = {REFERENCE: reference}
    for label, predictor in predictors.items():
        runs[label] = platform.simulate(scenario, law, predictor=predictor, **options)
    return Comparison(runs, REFERENCE)


def metrics_markdown(table: pd.DataFrame, baseline: str) -> str:
    """The metrics table as markdown, reductions relative to ``baseline``."""
    lines = [
        f"| mode | law | Np sag [%] | reduction vs {baseline} | Np overshoot [%] | "
        f"reduction vs {baseline} | settling [s] | fuel [kg] | limit time [s] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in table.itertuples():
        lines.append(
            f"| {r.mode} | {r.law} | {r.np_sag_pct:.3f} | "
            f"{r.np_sag_pct_reduction_pct:+.1f} % | {r.np_overshoot_pct:.3f} | "
            f"{r.np_overshoot_pct_reduction_pct:+.1f} % | {r.settling} | "
            f"{r.fuel_used_kg:.2f} | {r.limit_time_s:.2f} |"
        )
    return "\n".join(lines) + "\n"


def step_halving(
    platform: Platform, scenario, laws: list[str] | tuple[str, ...], **options
) -> pd.DataFrame:
    """Each law flown at the platform's plant step and at half of it, the rest alike (the same
    noise draws: they are taken per control sample): one row per (law, mode, metric) with the
    two values, for the numerical spread of every figure a verdict uses. ``options`` go to
    :meth:`Platform.simulate`."""
    step = platform.config.integration.plant_step_s
    rows = []
    for law in laws:
        full, half = (
            platform.simulate(scenario, law, plant_step_s=h, **options).metrics()
            for h in (step, step / 2.0)
        )
        for a, b in zip(full, half, strict=True):
            for metric in ("np_sag_pct", "np_overshoot_pct"):
                rows.append({"law": law, "mode": a.name, "metric": metric,
                             "value": float(getattr(a, metric)),
                             "value_half_step": float(getattr(b, metric))})  # fmt: skip
    return pd.DataFrame(rows, columns=["law", "mode", "metric", "value", "value_half_step"])
