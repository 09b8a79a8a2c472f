"""Demanded-power predictor: one compiled evaluation (the shipped network, the shipped forecasting
network and networks of other sizes, one or two hidden layers), its share of the loop, the data
set's speed and its scaling from one worker to two."""

from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from _timing import Figure
from chase.signals import from_named_units
from chase.sim.predictor import hidden_size, pack_predictor, predict_power

#: network sizes timed beside the shipped one: (inputs, first hidden layer, second or 0)
SIZES = ((6, 15, 0), (10, 15, 0), (10, 25, 0), (10, 40, 0), (10, 60, 0), (10, 15, 15),
         (10, 20, 20))  # fmt: skip


@numba.njit  # no cache: numba's cache would not see a change of predict_power
def _evaluate_many(q, rows, out):
    """Evaluate the packed predictor on every row (the loop's call, repeated)."""
    hidden = np.zeros(hidden_size(q))
    for k in range(rows.shape[0]):
        out[k] = predict_power(q, rows[k], hidden)[0]


def _size_figure(rows: np.ndarray, size: tuple[int, ...]) -> Figure:
    """One compiled evaluation of a random network of ``size`` on the paper mission's rows."""
    from chase.prediction.model import PowerPredictor
    from chase.sensors import CANDIDATES

    n, m, m2 = (*size, 0)[:3]
    rng = np.random.default_rng(0)
    inputs = list(CANDIDATES[:n])
    lo, hi = rows[:, :n].min(axis=0) - 1.0, rows[:, :n].max(axis=0) + 1.0
    extra = {"w_h2": rng.normal(size=(m2, m)), "b_h2": rng.normal(size=m2)} if m2 else {}
    model = PowerPredictor(
        inputs=inputs, x_low=lo, x_high=hi, y_low=0.0, y_high=1000.0,
        w1=rng.normal(size=(m, n)) * 0.3, b1=rng.normal(size=m),
        w2=rng.normal(size=m2 or m), b2=0.0, platform="x2-t800", dataset_hash="", **extra,
    )  # fmt: skip
    q = pack_predictor(model)
    out = np.zeros(rows.shape[0])
    _evaluate_many(q, rows[:10], out[:10])
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        _evaluate_many(q, rows, out)
        best = min(best, (time.perf_counter() - t0) / rows.shape[0])
    return Figure(f"network {model.structure}: one compiled evaluation", best * 1e6, "µs")


def _dataset_seconds(workers: int, samples: int) -> tuple[float, int]:
    from chase.studies.dataset import generate_dataset

    folder = Path(tempfile.mkdtemp()) / "data"
    try:
        t0 = time.perf_counter()
        m = generate_dataset(folder, samples=samples, seed=7, workers=workers, progress=False)
        return time.perf_counter() - t0, m["missions"]
    finally:
        shutil.rmtree(folder.parent, ignore_errors=True)


def _model_figure(model, rows: np.ndarray, what: str) -> Figure:
    """One compiled evaluation of ``model`` on the paper mission's rows (best of five)."""
    q = pack_predictor(model)
    out = np.zeros(rows.shape[0])
    _evaluate_many(q, rows[:10], out[:10])
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        _evaluate_many(q, rows, out)
        best = min(best, (time.perf_counter() - t0) / rows.shape[0])
    return Figure(f"{what} {model.structure}: one compiled evaluation", best * 1e6, "µs",
                  "in an njit loop")  # fmt: skip


def run() -> list[Figure]:
    from chase.prediction.model import PowerPredictor
    from chase.sim import Platform

    platform = Platform.load("x2-t800")
    result = platform.simulate("paper-mission")
    rows = np.ascontiguousarray(from_named_units(result.sensed, "sensed"))  # the bus's units
    forecast = PowerPredictor.load("x2-t800-forecast", platform="x2-t800")
    figures = [
        _model_figure(platform.predictor, rows, "predictor"),
        _model_figure(forecast, rows, f"forecasting predictor ({forecast.horizon_s:g} s)"),
    ]
    figures += [_size_figure(rows, size) for size in SIZES]
    # the loop with and without the predictor (the same law, no feedforward)
    for label, pred in (("with the predictor", platform.predictor), ("without", None)):
        prepared = platform.prepare("paper-mission", predictor=pred)
        platform.run(prepared)
        best_rtf = max(platform.run(prepared).real_time_factor for _ in range(3))
        figures.append(Figure(f"paper mission {label}: real-time factor", best_rtf, "x"))
    samples = 100_000
    two, missions = _dataset_seconds(2, samples)
    figures.append(
        Figure(
            f"data set of {samples:,} samples, 2 workers (cluster start-up included)",
            two,
            "s",
            f"{missions} missions",
        )
    )
    one, _ = _dataset_seconds(1, samples // 4)
    figures.append(Figure(f"data set of {samples // 4:,} samples, 1 worker", one, "s"))
    half, _ = _dataset_seconds(2, samples // 4)
    figures.append(Figure(f"data set of {samples // 4:,} samples, 2 workers", half, "s"))
    figures.append(
        Figure("data set scaling efficiency 1 -> 2 workers", one / (2 * half) * 100, "%")
    )
    return figures
