"""Training the demanded-power network: split by mission, early stopping, learning curves, and
accuracy bars a broken trainer misses."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from chase.errors import ChaseError
from chase.prediction.features import PAPER_INPUTS
from chase.prediction.training import (
    TrainingOptions,
    _subset,
    split_missions,
    train_network,
    train_predictor,
)

#: small data sets the accuracy tests retrain on (24 missions of 500 samples each)
SMALL = {"samples": 12_000, "seed": 11}
#: inputs of the envelope test: the forest's selection on a 100,000-sample envelope data set
SELECTION = [
    "propeller_pitch_deg", "collective_deg", "lateral_cyclic_deg", "forward_speed_cubed_m3ps3",
    "rotor_speed_pct", "outside_air_temperature_k", "altitude_m", "longitudinal_cyclic_deg",
    "pitch_deg", "climb_rate_mps",
]  # fmt: skip


def _small(tmp_path_factory, name, **kwargs):
    from chase.prediction.data import load_dataset
    from chase.studies.dataset import generate_dataset

    folder = tmp_path_factory.mktemp(name) / "data"
    generate_dataset(folder, **SMALL, workers=0, progress=False, **kwargs)
    return load_dataset(folder)


@pytest.fixture(scope="module")
def paper_dataset(tmp_path_factory):
    """Noiseless, one ISA day, the design gross weight."""
    return _small(tmp_path_factory, "paper", noise=False, conditions="paper")


@pytest.fixture(scope="module")
def envelope_dataset(tmp_path_factory):
    """ISA ±15 K, the weight range, sensor noise on."""
    return _small(tmp_path_factory, "envelope")


def _linear_rmse(data, report, inputs, noise):
    """RMSE [kW] of a linear regression on the same split, over the test samples inside the
    network's training envelope."""
    from sklearn.linear_model import LinearRegression

    cols = data.input_columns(inputs, noise)
    train = _subset(data.table, report.split["train"])
    test = _subset(data.table, report.split["test"])
    inside = ~report.model.outside_envelope(test[cols].to_numpy(dtype=float))
    lin = LinearRegression().fit(train[cols], train["hpa_kw"])
    err = lin.predict(test[cols][inside]) - test["hpa_kw"].to_numpy()[inside]
    return float(np.sqrt(np.mean(err**2)))


def test_split_is_by_mission_and_covers_every_mission(small_dataset):
    t = small_dataset.table
    split = split_missions(t, seed=0)
    sets = [set(v) for v in split.values()]
    assert all(sets) and not (sets[0] & sets[1] or sets[0] & sets[2] or sets[1] & sets[2])
    assert set().union(*sets) == set(t["mission"].unique())


def test_early_stopping_keeps_the_best_validation_epoch_and_says_it_stopped(small_dataset):
    t = small_dataset.table
    split = split_missions(t, seed=0)
    train, val = (t[t["mission"].isin(split[k])] for k in ("train", "validation"))
    opts = TrainingOptions(max_epochs=400, patience=5, seed=1)
    result, (x_lo, x_hi, y_lo, y_hi) = train_network(train, val, list(PAPER_INPUTS), opts)
    rmse_v = [h[2] for h in result.history]
    assert result.best_epoch == int(np.argmin(rmse_v)) + 1
    assert result.stopped_early and result.epochs == result.best_epoch + 5 < 400
    x = val[list(PAPER_INPUTS)].to_numpy()
    xn = (x - 0.5 * (x_hi + x_lo)) / (0.5 * (x_hi - x_lo))
    yn = (val["hpa_kw"].to_numpy() - 0.5 * (y_hi + y_lo)) / (0.5 * (y_hi - y_lo))
    from chase.prediction.network import forward

    got = np.sqrt(np.mean((forward(result.layout, result.theta, xn) - yn) ** 2))
    assert got == pytest.approx(min(rmse_v), rel=1e-9)


def test_the_6_15_1_learns_a_noiseless_paper_data_set(paper_dataset):
    """On 24 noiseless missions in the paper's conditions the 6-15-1 beats a linear regression
    on the same split by a factor of three in RMSE and puts at least 60 % of the test samples
    within ±1.4 % (measured: 69 % with the shipped gains flying the missions, 92 % with the
    former loop's). A trainer that stops
    after its first epoch, or one that trains on shuffled targets, misses both."""
    report = train_predictor(paper_dataset, list(PAPER_INPUTS), compare=False, noise=False)
    assert report.model.structure == "6-15-1"
    o = report.test["overall"]
    linear = _linear_rmse(paper_dataset, report, PAPER_INPUTS, False)
    assert o["rmse_kw"] < linear / 3.0
    assert o["within_max_share"] >= 0.60
    c = report.convergence
    assert not c["reached_cap"] and c["best_epoch"] > 1
    assert report.model.training["convergence"] == c


def test_retraining_on_a_small_envelope_data_set_beats_a_linear_regression(
    envelope_dataset, tmp_path
):
    """With sensor noise, ISA ±15 K and the weight range, the forest's selection of inputs in
    an n-15-1 beats a linear regression on the same split by a factor of two in RMSE
    (measured: 20 kW against 62 kW)."""
    report = train_predictor(envelope_dataset, SELECTION, compare=False)
    linear = _linear_rmse(envelope_dataset, report, SELECTION, True)
    assert report.test["overall"]["rmse_kw"] < 0.5 * linear
    # the saved model predicts what the trained network predicted
    path = report.model.save(tmp_path / "m.json")
    from chase.prediction.model import PowerPredictor

    back = PowerPredictor.load(path, platform="x2-t800")
    test = _subset(envelope_dataset.table, report.split["test"])
    e = (back.predict_table(test) - test["hpa_kw"].to_numpy()) / test["hpa_kw"].to_numpy() * 100
    assert np.allclose(e, report.test_errors_pct, atol=1e-9)


def test_the_learning_curves_and_the_solver_record_go_with_the_model(small_dataset, tmp_path):
    opts = TrainingOptions(solver="lbfgs", max_epochs=40, patience=40)
    report = train_predictor(small_dataset, list(PAPER_INPUTS), opts, compare=False)
    c = report.convergence
    assert c["solver"] == "lbfgs" and c["max_epochs"] == 40 and len(report.history) == 40
    assert c["reached_cap"] and not c["stopped_early"]
    assert [h[0] for h in report.history] == list(range(1, 41))
    assert all(np.isfinite(h[1]) and np.isfinite(h[2]) for h in report.history)
    assert report.model.training["options"]["solver"] == "lbfgs"
    report.save_figure(tmp_path / "lc.png", learning_curve=True)
    assert (tmp_path / "lc.png").stat().st_size > 10_000


def test_a_second_hidden_layer_is_trained_and_evaluated_in_the_loop(small_dataset):
    from chase.signals import from_named_units
    from chase.sim.predictor import hidden_size, pack_predictor, predict_power
    from chase.units import KW

    opts = TrainingOptions(hidden=6, hidden2=4, max_epochs=10)
    report = train_predictor(small_dataset, list(PAPER_INPUTS), opts, compare=False)
    model = report.model
    assert model.structure == "6-6-4-1"
    t = small_dataset.table.iloc[:50]
    q = pack_predictor(model)
    rows = from_named_units(t[list(_sensed())].to_numpy())  # the loop reads the bus's units
    compiled = np.array([predict_power(q, row, np.zeros(hidden_size(q)))[0] for row in rows]) / KW
    assert np.allclose(compiled, model.predict_table(t), rtol=1e-12, atol=1e-9)


def _sensed():
    from chase.sensors import NAMES

    return NAMES


def test_missing_inputs_and_bad_options_are_named(small_dataset):
    with pytest.raises(ChaseError, match="lacks the input columns"):
        train_predictor(small_dataset, ["collective_deg", "rotor_rpm"])
    with pytest.raises(ChaseError, match="solver 'sgd': allowed lbfgs, lm, mbgd, adam"):
        TrainingOptions(solver="sgd")
    with pytest.raises(ChaseError, match="patience = 0"):
        TrainingOptions(patience=0)


def test_the_relative_weighting_is_the_inverse_square_of_the_power_above_its_floor():
    from chase.prediction.training import sample_weights

    y = np.array([100.0, 291.25, 500.0, 1000.0])
    w = sample_weights(y, TrainingOptions(weighting="relative"), rated_power_kw=1165.0)
    assert np.allclose(w, 1.0 / np.array([291.25, 291.25, 500.0, 1000.0]) ** 2, rtol=1e-14)
    w = sample_weights(y, TrainingOptions(weighting="relative", weight_floor_share=0.5), 1165.0)
    assert np.allclose(w[:3], 1.0 / 582.5**2) and w[3] == pytest.approx(1e-6)
    assert sample_weights(y, TrainingOptions(), 1165.0) is None
    with pytest.raises(ChaseError, match="needs the engine's rating"):
        sample_weights(y, TrainingOptions(weighting="relative"), None)
    with pytest.raises(ChaseError, match="weighting 'square': allowed none, relative"):
        TrainingOptions(weighting="square")
    with pytest.raises(ChaseError, match=r"weight_floor_share = 0\.0"):
        TrainingOptions(weight_floor_share=0.0)


def test_the_relative_weighting_trains_on_the_weighted_loss(small_dataset):
    """train_network with the relative weighting is the solver on the samples' weights: the
    same network as fit() given 1/max(HPA, 25 % of the rating)², and another than the
    unweighted one; its validation RMSE is the weighted one."""
    from chase.prediction.network import fit, forward

    t = small_dataset.table
    split = split_missions(t, seed=0)
    train, val = (t[t["mission"].isin(split[k])] for k in ("train", "validation"))
    cols = list(PAPER_INPUTS)
    opts = TrainingOptions(max_epochs=15, patience=15, weighting="relative")
    rated = small_dataset.rated_power_kw
    got, (x_lo, x_hi, y_lo, y_hi) = train_network(train, val, cols, opts, rated_power_kw=rated)

    def norm(a, lo, hi):
        return (a - 0.5 * (hi + lo)) / (0.5 * (hi - lo))

    y, yv = train["hpa_kw"].to_numpy(), val["hpa_kw"].to_numpy()
    floor = 0.25 * rated
    want = fit(
        norm(train[cols].to_numpy(), x_lo, x_hi), norm(y, y_lo, y_hi),
        norm(val[cols].to_numpy(), x_lo, x_hi), norm(yv, y_lo, y_hi), (15,), solver="lm",
        max_epochs=15, patience=15, weights=1.0 / np.maximum(y, floor) ** 2,
        validation_weights=1.0 / np.maximum(yv, floor) ** 2,
    )  # fmt: skip
    assert np.array_equal(got.theta, want.theta)
    plain, _ = train_network(train, val, cols, TrainingOptions(max_epochs=15, patience=15))
    assert not np.allclose(got.theta, plain.theta)
    wv = 1.0 / np.maximum(yv, floor) ** 2
    r = forward(got.layout, got.theta, norm(val[cols].to_numpy(), x_lo, x_hi)) - norm(
        yv, y_lo, y_hi
    )
    assert got.history[got.best_epoch - 1][2] == pytest.approx(
        np.sqrt(np.sum(wv * r * r) / np.sum(wv)), rel=1e-9
    )
    with pytest.raises(ChaseError, match="needs the engine's rating"):
        train_network(train, val, cols, opts)


#: what the copies of a data set's missions add to their seeds (above any 32-bit mission seed)
BY = 2**33


def _copies(data, copies=4, shared=True):
    """A data set of ``copies`` copies of a data set's missions, each copy's missions
    renumbered and (but for the first copy's with ``shared``, the same flights as the data
    set's) given other mission seeds, so that they count as other flights."""
    from chase.prediction.data import Dataset

    n = int(data.table["mission"].max()) + 1
    parts = []
    for k in range(copies):
        t = data.table.copy()
        t["mission"] = t["mission"] + k * n
        if k or not shared:
            t["mission_seed"] = t["mission_seed"] + (k + 1) * BY
        parts.append(t)
    return Dataset(pd.concat(parts, ignore_index=True), dict(data.manifest), data.folder)


def test_more_missions_leave_out_the_shared_ones_and_split_the_others(small_dataset):
    from chase.prediction.training import MORE_SPLIT, more_missions

    t = small_dataset.table
    more = _copies(small_dataset).table
    train, val, counts = more_missions(t, [more], seed=0)
    n = t["mission"].nunique()
    (c,) = counts
    assert c["missions"] == 4 * n and c["left_out_shared"] == n
    assert c["train"] + c["validation"] == 3 * n
    # the validation share per mode as MORE_SPLIT asks, rounded (some missions of each mode)
    first = more.groupby("mission")[["mission_seed", "mode"]].first()
    kept = first[first["mission_seed"] >= BY]
    want_val = sum(round(MORE_SPLIT[1] * (kept["mode"] == m).sum()) for m in kept["mode"].unique())
    assert c["validation"] == want_val >= 2
    assert train["mission"].nunique() == c["train"] and val["mission"].nunique() == want_val
    ids_t, ids_v = set(train["mission"]), set(val["mission"])
    assert not (ids_t & ids_v) and min(ids_t | ids_v) > t["mission"].max()
    assert set(train["mission_seed"]) | set(val["mission_seed"]) == set(kept["mission_seed"])
    assert len(train) + len(val) == 3 * len(t)
    # a second further table of the same flights: every mission left out
    train2, val2, counts2 = more_missions(t, [more, more], seed=0)
    assert counts2[1]["left_out_shared"] == 4 * n and len(train2) == len(train)
    again = more_missions(t, [more], seed=0)
    assert again[0].equals(train) and again[1].equals(val)
    other = more_missions(t, [more], seed=1)
    assert not set(other[1]["mission"]) == ids_v


def test_more_data_trains_on_more_missions_and_tests_on_the_first_data_sets(small_dataset):
    """Further missions add to the training and validation sets only: the test samples are
    the first data set's test missions, every mission seed trained on is recorded."""
    more = _copies(small_dataset, copies=1, shared=False)
    opts = TrainingOptions(max_epochs=5, patience=5)
    base = train_predictor(small_dataset, list(PAPER_INPUTS), opts, compare=False)
    report = train_predictor(small_dataset, list(PAPER_INPUTS), opts, compare=False, more=[more])
    assert report.test["overall"]["samples"] == base.test["overall"]["samples"]
    assert {k: list(v) for k, v in report.split.items()} == {
        k: list(v) for k, v in base.split.items()
    }
    t = report.model.training
    seeds = set(small_dataset.table["mission_seed"].astype(int))
    assert set(t["mission_seeds"]) == seeds | {s + BY for s in seeds}
    n = small_dataset.table["mission"].nunique()
    (c,) = t["more_data"]["datasets"]
    assert c["missions"] == n and c["left_out_shared"] == 0 and c["train"] + c["validation"] == n
    assert sum(t["more_data"]["samples"].values()) == len(small_dataset.table)
    assert not np.array_equal(report.model.w1, base.model.w1)
