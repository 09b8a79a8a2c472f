"""Every figure of the README's results, pinned: the record (docs/results.json) that `chase
docs` writes them from must be what the code computes now.

- The paper-mission table: every law flown again on the shipped platform; each sag and
  overshoot within 1 % of the record's (the flights are deterministic; the band allows for the
  last bits of another machine's libraries, while a change of any gain, map or model moves them
  by more).
- The verdict: recomputed from the committed flights (docs/verdict/<study>.parquet) with the same
  function, and equal to the record; a sample of those flights flown again from their study
  definition, each metric within 1 % of the committed value.
- The power curve's figures are pinned by tests/test_headline_figures.py.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
RECORD = ROOT / "docs" / "results.json"
TABLES = ROOT / "docs" / "verdict"

pytestmark = pytest.mark.skipif(not RECORD.is_file(), reason="needs the source tree")

#: relative band of a re-flown figure
REL = 0.01


def _stage(name: str) -> dict:
    record = json.loads(RECORD.read_text(encoding="utf-8"))
    stage = next((s for s in record["stages"] if s["name"] == name), None)
    assert stage is not None and stage["status"] == "done", f"the record has no {name} stage"
    return stage["summary"]


def test_the_record_is_of_the_shipped_gains():
    record = json.loads(RECORD.read_text(encoding="utf-8"))
    assert not record.get("retune"), "the README's record must be of the shipped tuned gains"
    assert record.get("full"), "the README's record must fly the whole held-out family"


@pytest.fixture(scope="module")
def paper_mission():
    from chase.sim import Platform

    modes = _stage("comparison")["nominal"]["modes"]
    laws = list(next(iter(modes.values()))["laws"])
    platform = Platform.load("x2-t800")
    flown = {law: platform.simulate("paper-mission", law=law).metrics() for law in laws}
    return modes, flown


def test_every_paper_mission_figure_flies_again(paper_mission):
    modes, flown = paper_mission
    checked = 0
    for law, metrics in flown.items():
        for m in metrics:
            recorded = modes[m.name]["laws"][law]
            for key, short in (("np_sag_pct", "sag"), ("np_overshoot_pct", "overshoot")):
                assert getattr(m, key) == pytest.approx(recorded[short], rel=REL), (
                    f"{law} {m.name} {short}"
                )
                checked += 1
    assert checked == 6 * len(flown)


def test_what_the_prediction_is_worth_flies_again():
    """Each law that reads the prediction with the true, the network's and the forecast
    demanded power, noiseless, each mode's sag within 1 % of the record."""
    from chase.prediction.model import PowerPredictor
    from chase.sim import Platform
    from chase.studies.comparison import compare_predictors

    summary = _stage("prediction-worth")
    flown = summary["flown"]
    forecast = PowerPredictor.load("x2-t800-forecast", platform="x2-t800")
    predictors = {"oracle": "oracle", "network": "x2-t800",
                  f"forecast {forecast.horizon_s:g} s": forecast}  # fmt: skip
    platform = Platform.load("x2-t800")
    checked = 0
    for law in summary["laws"]:
        comp = compare_predictors(platform, "paper-mission", predictors, law=law, noise=False)
        now = comp.to_dataframe().set_index(["mode", "law"])
        mine = [r for r in flown if r["law"] == law]
        assert len(mine) == len(now) == 12, law
        for r in mine:
            got = now.loc[(r["mode"], r["predictor"]), "np_sag_pct"]
            assert got == pytest.approx(r["np_sag_pct"], rel=REL), (law, r["mode"], r["predictor"])
            checked += 1
    assert checked == 12 * len(summary["laws"]) >= 24


def _verdicts():
    """(study label, its record, the study, the committed flights, {judged law: its verdict
    recomputed})."""
    from chase.studies.sweep import load_study
    from chase.studies.verdict import verdict

    summary = _stage("verdict")
    out = []
    for label, st in summary["studies"].items():
        table = pd.read_parquet(TABLES / f"{label}.parquet")
        study = load_study(st["study"])
        judged = {}
        for law, against in summary["judged"].items():
            baselines = tuple(b for b in against if b in st["laws"])
            judged[law] = verdict(table, law, baselines, study.spec.modes)
        out.append((label, st, study, table, judged))
    return out


def test_every_verdict_figure_is_computed_from_the_committed_flights():
    keys = ("cells", "met", "mean_change_pct", "worst_high_pct", "claim_holds")
    for label, st, _study, table, judged in _verdicts():
        assert len(table) == st["cases"], label
        assert judged.keys() == st["judged"].keys() and len(judged) >= 2, label
        for law, v in judged.items():
            record = st["judged"][law]
            recorded = {(r["baseline"], r["metric"], r["mode"]): r for r in record["verdict"]}
            now = {(r["baseline"], r["metric"], r["mode"]): r for r in v.summary()}
            assert recorded.keys() == now.keys(), (label, law)
            for k, r in now.items():
                for key in keys:
                    assert r[key] == pytest.approx(recorded[k][key], rel=1e-9, abs=1e-12), (
                        label, law, k,
                    )  # fmt: skip
            recorded_none = {(r["law"], r["metric"], r["mode"]): r
                             for r in record["against_none"]}  # fmt: skip
            for r in v.against_none():
                k = (r["law"], r["metric"], r["mode"])
                assert r["median_pct"] == pytest.approx(recorded_none[k]["median_pct"], rel=1e-9)


def test_a_sample_of_the_committed_flights_flies_again():
    from chase.studies.sweep import fly_case

    for label, _st, study, table, _v in _verdicts():
        rows = table.set_index("case")
        laws = ("power-prediction", "power-prediction-consistent", "torque-error")
        picked = [next(c for c in study.cases if c.values["law"] == law) for law in laws]
        for plan in picked:
            row = fly_case(study.spec, {"case": plan.case, "values": plan.values})
            assert row["status"] == "ok", (label, plan.case, row["reason"])
            for mode in study.spec.modes:
                for key in ("np_sag_pct", "np_overshoot_pct"):
                    col = f"{mode}.{key}"
                    assert row[col] == pytest.approx(rows.loc[plan.case, col], rel=REL), (
                        label,
                        plan.case,
                        col,
                    )


def test_the_channel_table_flies_again():
    """The double feedforwards' channels the README and validation state (the fuel kept, 0.75
    for Eq. 33; the inner loop's error; the sags, the consistent law's fuel channel off among
    them): flown again, each within 1 % of the record."""
    from chase.sim import Platform
    from chase.studies.comparison import compare
    from chase.studies.paper import channel_table

    recorded = _stage("comparison")["channels"]
    laws = list(dict.fromkeys(r["law"] for r in recorded))
    platform = Platform.load("x2-t800")
    comp = compare(platform, "paper-mission", laws)
    now = channel_table(platform, "paper-mission", comp).set_index(["law", "variant"])
    assert len(now) == len(recorded) >= 5
    kept = {}
    for r in recorded:
        got = now.loc[(r["law"], r["variant"])]
        for key in ("fuel_kept", "inner_error_rms_pctps", "low-speed", "transition", "high-speed"):
            if r[key] is None:
                assert pd.isna(got[key]), (r["law"], r["variant"], key)
                continue
            assert got[key] == pytest.approx(r[key], rel=REL), (r["law"], r["variant"], key)
        kept[r["law"]] = r["fuel_kept"]
    assert kept["power-prediction"] == pytest.approx(0.75, abs=0.005)  # the README's figure
