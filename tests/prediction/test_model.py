"""The predictor's model file and its compiled evaluation (SPEC P3-P4)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from chase import sensors as M
from chase.errors import ChaseError
from chase.prediction.model import PowerPredictor
from chase.signals import from_named_units
from chase.sim.predictor import hidden_size, no_predictor, pack_predictor, predict_power
from chase.units import KW

INPUTS = ["forward_speed_cubed_m3ps3", "propeller_pitch_deg", "collective_deg", "altitude_m"]


def _model(seed=0, hidden=7, platform="x2-t800"):
    rng = np.random.default_rng(seed)
    n = len(INPUTS)
    return PowerPredictor(
        inputs=INPUTS,
        x_low=np.array([0.0, -5.0, 0.0, 0.0]),
        x_high=np.array([2.0e6, 60.0, 15.0, 4000.0]),
        y_low=150.0,
        y_high=1300.0,
        w1=rng.normal(size=(hidden, n)),
        b1=rng.normal(size=hidden),
        w2=rng.normal(size=hidden),
        b2=0.1,
        platform=platform,
        dataset_hash="test",
    )


def _sensed_rows(n, seed=1):
    """Sensed vectors in the units of the sensed names (the model's units)."""
    rng = np.random.default_rng(seed)
    rows = np.zeros((n, M.N_SENSED))
    rows[:, M.NAMES.index("forward_speed_cubed_m3ps3")] = rng.uniform(0.0, 2.0e6, n)
    rows[:, M.NAMES.index("propeller_pitch_deg")] = rng.uniform(-5.0, 60.0, n)
    rows[:, M.NAMES.index("collective_deg")] = rng.uniform(0.0, 15.0, n)
    rows[:, M.NAMES.index("altitude_m")] = rng.uniform(0.0, 4000.0, n)
    return rows


def _on_the_bus(rows):
    """The same vectors in the bus's units, which the compiled evaluation reads."""
    return np.ascontiguousarray(from_named_units(rows, "sensed"))


def test_compiled_evaluation_equals_the_python_network_to_round_off():
    m = _model()
    q = pack_predictor(m)
    rows = _sensed_rows(500)
    python = m.predict(rows[:, [M.NAMES.index(n) for n in INPUTS]])
    hidden = np.zeros(hidden_size(q))
    compiled = np.array([predict_power(q, r, hidden)[0] for r in _on_the_bus(rows)]) / KW
    assert np.max(np.abs(compiled - python)) < 1e-9 * np.max(np.abs(python))


def _two_layer(seed=0, hidden=(6, 5)):
    rng = np.random.default_rng(seed)
    m = _model(seed, hidden=hidden[0])
    m.w_h2 = rng.normal(size=(hidden[1], hidden[0]))
    m.b_h2 = rng.normal(size=hidden[1])
    m.w2 = rng.normal(size=hidden[1])
    m.__post_init__()
    return m


def test_a_two_layer_network_evaluates_the_same_compiled_and_in_python():
    m = _two_layer()
    assert m.structure == "4-6-5-1" and m.n_hidden2 == 5
    q = pack_predictor(m)
    rows = _sensed_rows(300)
    python = m.predict(rows[:, [M.NAMES.index(n) for n in INPUTS]])
    # the second layer by hand: tanh(W_h2 tanh(W1 x_n + b1) + b_h2)
    xc, xh, yc, yh = m._centre_half()
    xn = (rows[:, [M.NAMES.index(n) for n in INPUTS]] - xc) / xh
    h2 = np.tanh(np.tanh(xn @ m.w1.T + m.b1) @ m.w_h2.T + m.b_h2)
    assert np.allclose(python, (h2 @ m.w2 + m.b2) * yh + yc, rtol=1e-12)
    hidden = np.zeros(hidden_size(q))
    compiled = np.array([predict_power(q, r, hidden)[0] for r in _on_the_bus(rows)]) / KW
    assert np.max(np.abs(compiled - python)) < 1e-9 * np.max(np.abs(python))


def test_a_two_layer_model_file_round_trips_and_a_format_1_file_still_reads(tmp_path):
    m = _two_layer()
    back = PowerPredictor.load(m.save(tmp_path / "two.json"))
    assert back.structure == m.structure
    assert np.array_equal(pack_predictor(back), pack_predictor(m))
    one = _model()
    d = one.to_dict()
    d["format"] = 1
    from chase.prediction.model import _checksum

    d["checksum"] = _checksum(d)
    (tmp_path / "old.json").write_text(json.dumps(d))
    assert PowerPredictor.load(tmp_path / "old.json").structure == "4-7-1"
    assert PowerPredictor.load(tmp_path / "old.json").horizon_s == 0.0
    d["format"] = 4
    d["checksum"] = _checksum(d)
    (tmp_path / "new.json").write_text(json.dumps(d))
    with pytest.raises(ChaseError, match="format 4; this CHASE reads formats 1, 2, 3"):
        PowerPredictor.load(tmp_path / "new.json")


def test_normalisation_maps_the_training_range_to_plus_minus_one():
    # a network whose output is its first hidden unit's pre-activation read back at its ends
    m = _model(hidden=1)
    m.w1[:] = 0.0
    m.w1[0, 0] = 1.0
    m.b1[:] = 0.0
    m.w2[:] = 1.0
    m.b2 = 0.0
    lo = m.predict(np.array([[0.0, 0.0, 0.0, 0.0]]))[0]
    hi = m.predict(np.array([[2.0e6, 0.0, 0.0, 0.0]]))[0]
    centre, half = 0.5 * (1300.0 + 150.0), 0.5 * (1300.0 - 150.0)
    assert lo == pytest.approx(centre + half * np.tanh(-1.0), rel=1e-12)
    assert hi == pytest.approx(centre + half * np.tanh(1.0), rel=1e-12)


def test_envelope_flag_marks_inputs_outside_the_training_range():
    m = _model()
    q = pack_predictor(m)
    row = _sensed_rows(1)[0]
    assert predict_power(q, _on_the_bus(row), np.zeros(hidden_size(q)))[1] == 0.0
    row[M.NAMES.index("altitude_m")] = 4000.5
    assert predict_power(q, _on_the_bus(row), np.zeros(hidden_size(q)))[1] == 1.0
    assert m.outside_envelope(row[[M.NAMES.index(n) for n in INPUTS]])[0]


def test_no_predictor_predicts_zero_and_never_flags():
    assert predict_power(no_predictor(), _on_the_bus(_sensed_rows(1))[0], np.zeros(1)) == (0.0, 0.0)


def test_model_file_round_trips(tmp_path):
    m = _model()
    path = m.save(tmp_path / "m.json")
    back = PowerPredictor.load(path, platform="x2-t800")
    assert back.inputs == m.inputs
    assert np.array_equal(pack_predictor(back), pack_predictor(m))


def test_a_hand_edited_model_file_is_refused(tmp_path):
    path = _model().save(tmp_path / "m.json")
    d = json.loads(path.read_text())
    d["weights"]["b2"] = 0.2
    path.write_text(json.dumps(d))
    with pytest.raises(ChaseError, match="checksum"):
        PowerPredictor.load(path)


def test_a_model_for_another_platform_is_refused(tmp_path):
    path = _model(platform="other").save(tmp_path / "m.json")
    with pytest.raises(ChaseError, match="trained for platform 'other'"):
        PowerPredictor.load(path, platform="x2-t800")


@pytest.mark.parametrize("text", ["{not json", "[1, 2]", '{"kind": "something"}'])
def test_a_file_that_is_no_model_is_refused(tmp_path, text):
    path = tmp_path / "m.json"
    path.write_text(text)
    with pytest.raises(ChaseError, match="model file"):
        PowerPredictor.load(path)


def test_unknown_inputs_and_inconsistent_shapes_are_refused():
    with pytest.raises(ChaseError, match="not sensed parameters"):
        PowerPredictor(**{**_model().__dict__, "inputs": ["airspeed_furlongs"] * 4})
    bad = _model().__dict__.copy()
    bad["w1"] = np.zeros((7, 3))
    with pytest.raises(ChaseError, match="shape"):
        PowerPredictor(**bad)


def test_the_shipped_model_belongs_to_its_platform_and_evaluates_in_the_loop(paper_mission_run):
    from chase.sim import Platform

    platform = Platform.load("x2-t800")
    model = platform.predictor
    assert model.platform == "x2-t800"
    result = paper_mission_run
    sensed = result.sensed_dataframe()
    python = model.predict(sensed[model.inputs].to_numpy())
    recorded = result.to_dataframe()["hpa_p_kw"].to_numpy()
    assert np.max(np.abs(recorded - python)) < 1e-9 * np.max(python)


@pytest.fixture(scope="module")
def paper_mission_run():
    from chase.sim import Platform

    return Platform.load("x2-t800").simulate("paper-mission")
