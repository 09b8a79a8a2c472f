"""The stages of ``chase reproduce``: each composes a domain's data and figures into the report.

The domain packages (aircraft, engine, control, sim) give the numbers and the figures; the
stages here choose what to run for the paper's pipeline, write it into the stage's folder and
word the paragraph of the index. Nothing in the domain packages imports :mod:`chase.report`.
"""

from __future__ import annotations

import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from chase import config
from chase.aircraft.model import AircraftModel
from chase.aircraft.performance import power_curve
from chase.batch.runner import Runner, Task, TaskResult
from chase.config import load_control
from chase.config.scenario import MODES
from chase.control.registry import LAWS as ALL_LAWS
from chase.control.response import PAPER_SAMPLE_TIME_S, filter_response
from chase.engine.model import EngineModel
from chase.engine.operating import engine_maps
from chase.errors import ChaseError
from chase.io import json_ready
from chase.laws import JUDGED, PAPER_BASELINE, PREDICTOR_LAWS, REFERENCE
from chase.prediction.budget import ROWS, BudgetModel, error_budget, evaluate_row, train_cell
from chase.prediction.data import NOW, TARGET, load_dataset
from chase.prediction.features import PAPER_INPUTS, rank_candidates
from chase.prediction.model import PowerPredictor
from chase.prediction.training import TrainingOptions, report_of
from chase.report.stage import StageResult
from chase.results import records
from chase.sim.platform import Platform
from chase.studies.comparison import compare, step_halving
from chase.studies.dataset import generate_dataset
from chase.studies.missions import MANOEUVRE_SHARE, SHED_SHARE, MissionEnvelope
from chase.studies.paper import (
    MISMATCH,
    against_paper,
    change_text,
    channel_table,
    metrics_by_mode,
    mismatch_study,
    noise_share_study,
    noise_study,
    paper_table_markdown,
)
from chase.studies.sweep import load_results, load_study, run_study
from chase.studies.tuning import save_tuned, tune, tuning_record
from chase.studies.verdict import halving_spread, verdict


def power_curve_stage(folder: Path, ctx: dict):
    """``chase reproduce`` stage: the X2 power curve at the paper mission's 3,000 m (Fig. 4)."""

    model = AircraftModel.load("x2")
    curve = power_curve(model, 3000.0, np.arange(0.0, 451.0, 10.0))
    files = [p.name for p in curve.save(folder)]
    df = curve.to_dataframe()
    i_min = int(df["hpa_kw"].idxmin())
    summary = {
        "hover_hpa_kw": round(float(df["hpa_kw"].iloc[0]), 1),
        "minimum_hpa_kw": round(float(df["hpa_kw"].iloc[i_min]), 1),
        "minimum_power_speed_kmh": float(df["speed_kmh"].iloc[i_min]),
        "hpa_450_kmh_kw": round(float(df["hpa_kw"].iloc[-1]), 1),
        "propeller_power_450_kmh_kw": round(float(df["power_propeller_kw"].iloc[-1]), 1),
    }
    text = (
        f"X2-like aircraft at 3,000 m, rotor speed on its schedule: demanded power "
        f"{summary['hover_hpa_kw']} kW in hover, a bucket of {summary['minimum_hpa_kw']} kW at "
        f"{summary['minimum_power_speed_kmh']:g} km/h, {summary['hpa_450_kmh_kw']} kW at "
        f"450 km/h (80 % rotor speed) of which the propeller takes "
        f"{summary['propeller_power_450_kmh_kw']} kW at its shaft."
    )
    return StageResult(summary=summary, files=files, text=text)


def engine_map_stage(folder: Path, ctx: dict):
    """The reproduce pipeline's "engine-map" stage: the shipped t800's maps and lines."""

    model = EngineModel.from_config("t800")
    maps = engine_maps(model)
    files = [p.name for p in maps.save(folder)]
    design = {k: round(v, 4) for k, v in model.design_summary().items()}
    summary = {"design_point": design, **maps.to_dict()}
    text = (
        f"The {model.name} engine sized to {design['power_kw']:.0f} kW at sea level static: "
        f"T4 {design['turbine_inlet_temperature_k']:.0f} K, SFC {design['sfc_kg_per_kwh']:.3f} "
        "kg/kWh. Compressor and turbine maps with the surge line and steady operating lines at "
        "sea level (Np 100 %) and 3,000 m (Np 80 %), and the power-turbine efficiency over the "
        "70-110 % speed range."
    )
    return StageResult(summary=summary, files=files, text=text)


def filter_response_stage(folder: Path, ctx: dict):
    """The ``filter-response`` stage of ``chase reproduce``: Fig. 11 at the paper's 25 ms."""

    result = filter_response(PAPER_SAMPLE_TIME_S)
    files = [p.name for p in result.save(folder)]
    summary = result.to_dict()
    c = summary["paper_claims"]
    ratios = summary["magnitude_ratio"]["high-order"]
    freqs = summary["frequencies_hz"]
    table = ", ".join(f"{f:g} Hz: {r:.3f}" for f, r in zip(freqs, ratios, strict=True))
    text = (
        "Magnitude and phase of the three Ṅg estimators at ΔT = 25 ms (paper Fig. 11). "
        f"High-order filter gain relative to the ideal differentiator: {table}. "
        f"Low-frequency gain {summary['low_frequency_gain']['high-order']:.4f} × the first "
        f"difference's; group delay {summary['group_delay_s']['high-order'] * 1e3:.0f} ms. "
        f"Below 3 Hz it departs from the central difference by at most "
        f"{c['max_deviation_from_central_within_3hz']:.3f} of the ideal gain; above 8 Hz its "
        f"gain stays below {c['max_ratio_above_8hz']:.3f}; at the paper's 19 rad/s pass-band "
        f"edge it is {c['ratio_at_19radps']:.3f}."
    )
    return StageResult(
        summary={
            "frequencies_hz": freqs,
            "magnitude_ratio": summary["magnitude_ratio"],
            "paper_claims": c,
        },
        files=files,
        text=text,
    )


def margins_stage(folder: Path, ctx: dict):
    """The engine control's margins on the platform's own linearisation (SPEC C6): every law
    of the flown control definition at the rule's points and the paper mission's mode points,
    on the platform and on its torsional drivetrain's (``chase control margins``)."""
    from chase.studies.margins import RULED_LOOPS, margins_study, torsional_variant

    platform = _stage_platform(ctx)
    parts, summary, files = [], {}, []
    for label, plat in (("rigid", platform), ("torsional", torsional_variant(platform))):
        if plat is None:
            continue
        study = margins_study(plat, platform.control)
        files += [f"{label}/{p.name}" for p in study.save(folder / label)]
        rows = study.rows
        by_law = {}
        for r in rows:
            worst = max(r[f"{loop}_ms"] for loop in RULED_LOOPS)
            b = by_law.setdefault(r["law"], {"ms": 0.0, "point": "", "outer_hz": [], "pm": 180.0})
            if worst > b["ms"]:
                b["ms"], b["point"] = worst, r["point"]
            b["outer_hz"].append(r["outer_crossover_hz"])
            b["pm"] = min(b["pm"], r["outer_phase_margin_deg"], r["inner_phase_margin_deg"])
        summary[label] = {
            "meets_rule": study.meets_rule,
            "violations": [{"point": r["point"], "law": r["law"]} for r in study.violations()],
            "points": len({r["point"] for r in rows}),
            "seconds": round(study.seconds, 1),
            "laws": {
                law: {"largest_ms": b["ms"], "at": b["point"], "least_phase_margin_deg": b["pm"],
                      "outer_crossover_hz": [min(b["outer_hz"]), max(b["outer_hz"])]}
                for law, b in by_law.items()
            },
        }  # fmt: skip
        parts.append((label, summary[label]))
    text = (
        f"The loop's margins with {platform.control.name} on the platform's own linearisation, "
        "every law at the rule's points (the schedule's nodes and the grid halved between them) "
        "and the paper mission's mode points; the rule Ms ≤ 1.6 on the inner and the outer loop "
        "with the closed loop stable.\n\n"
        "| drivetrain | law | largest Ms | at | least phase margin [°] | outer crossover [Hz] |\n"
        "|---|---|---|---|---|---|\n"
        + "".join(
            f"| {label} | {law} | {b['largest_ms']:.3f} | {b['at']} | "
            f"{b['least_phase_margin_deg']:.0f} | {b['outer_crossover_hz'][0]:.2f}–"
            f"{b['outer_crossover_hz'][1]:.2f} |\n"
            for label, part in parts
            for law, b in part["laws"].items()
        )
        + "\n"
        + " ".join(
            f"{label}: the rule "
            + ("holds" if part["meets_rule"] else f"is broken at {len(part['violations'])} rows")
            + f" ({part['points']} points, {part['seconds']:.1f} s)."
            for label, part in parts
        )
    )
    return StageResult(summary=summary, files=files, text=text)


def engine_dynamics_stage(folder: Path, ctx: dict):
    """The engine's own dynamics against its class (SPEC E5): the gas generator's time
    constant and the acceleration under the control's schedules (``chase engine dynamics``)."""
    from chase.studies.engine_dynamics import CERTIFICATION_S, engine_dynamics_study

    platform = _stage_platform(ctx)
    study = engine_dynamics_study(platform, platform.control)
    files = [p.name for p in study.save(folder)]
    text = (
        "The gas generator's open-loop time constant (from the engine's slopes and flown after "
        "a 1 % fuel step, the power turbine held) at the trimmed demand, and the acceleration "
        "from 15 % to 95 % of the take-off power the engine has there under "
        f"{platform.control.name}'s schedules (the engine on a dynamometer; 14 CFR 33.73(b): "
        f"{CERTIFICATION_S:g} s).\n\n" + study.markdown()
    )
    return StageResult(summary=study.to_dict(), files=files, text=text)


def dataset_stage(folder: Path, ctx: dict):
    """The demanded-power data sets, generated afresh (paper §3.1; SPEC P1): one over the
    envelope with sensor noise (the training set of the predictors), one in the paper's
    conditions without noise (row (a) of the error budget)."""

    samples = ctx.get("samples", 100_000)
    runs = {}
    for key, sub, kwargs in (
        ("envelope", "data", {"conditions": "envelope", "noise": True}),
        ("paper", "data-paper", {"conditions": "paper", "noise": False}),
    ):
        m = generate_dataset(folder / sub, samples=samples, seed=0, progress=False, **kwargs)
        runs[key] = m
    ctx["dataset"] = load_dataset(folder / "data")
    ctx["dataset_paper"] = load_dataset(folder / "data-paper")
    platform = Platform.load("x2-t800")
    capability = {}
    for cond in ("paper", "envelope"):
        env = MissionEnvelope.of_platform(platform, conditions=cond)
        capability[cond] = {
            "mass_kg": env.capability_mass_kg,
            "hottest_isa_offset_k": env.temperature_offset_k[1],
            "top_speed_kmh_by_altitude": dict(
                zip(env.grid_altitudes_m, env.limit_speeds_kmh, strict=True)
            ),
            "climb_rate_max_mps_at_3000m": {
                f"{v:g} km/h": round(env.climb_rate_max_mps(3000.0, v), 2)
                for v in (0.0, 100.0, 200.0, 300.0, 400.0, 450.0)
            },
            "acceleration_max_mps2_at_3000m": {
                f"{v:g} km/h": round(env.acceleration_max_mps2(3000.0, (v,)), 2)
                for v in (100.0, 200.0, 300.0, 400.0, 450.0)
            },
        }
    summary = {
        key: {
            "samples": m["samples_written"],
            "missions": m["missions"],
            "missions_ok": m["missions_ok"],
            "conditions": m["conditions"],
            "noise": m["noise"],
            "interval_s": m["interval_s"],
            "samples_per_mode": m["samples_per_mode"],
            "failed_missions": m["failed_missions"],
            "wall_s": round(m["run"]["wall_s"], 1),
            "where": m["run"]["where"],
            "data_hash": m["data_hash"],
        }
        for key, m in runs.items()
    }
    summary["capability"] = capability
    summary["manoeuvre_share_of_excess_power"] = MANOEUVRE_SHARE
    summary["shed_share_of_level_power"] = SHED_SHARE

    def line(key, what):
        m = runs[key]
        per_mode = ", ".join(f"{k} {v:,}" for k, v in m["samples_per_mode"].items())
        failed = m["failed_missions"]
        return (
            f"{what}: {m['samples_written']:,} samples ({m['interval_s']:g} s apart) from "
            f"{m['missions_ok']} of {m['missions']} random missions, flown closed loop "
            f"{'with' if m['noise'] else 'without'} sensor noise on {m['run']['where']} in "
            f"{m['run']['wall_s']:.0f} s; per mode: {per_mode}."
            + (
                " Failed missions (recorded, not used): "
                + "; ".join(f"seed {f['mission_seed']}: {f['reason']}" for f in failed)
                if failed
                else ""
            )
        )

    cap = capability["envelope"]["climb_rate_max_mps_at_3000m"]
    text = (
        line("envelope", "Over the envelope (ISA ±15 K, the aircraft's mass range)")
        + " "
        + line("paper", "In the paper's conditions (one ISA day, the design gross mass)")
        + " Every sample keeps each sensed parameter as sensed and without its noise. The "
        "missions' manoeuvres are bounded by the aircraft's own capability, at the heaviest "
        "mass on the hottest day: a climb or an acceleration may draw "
        f"{100 * MANOEUVRE_SHARE:.0f} % of the excess of the engine's available power over "
        f"the level-flight demand (climb rate ΔP/(m g), acceleration ΔP/(m V)), a descent or a "
        f"deceleration shed {100 * SHED_SHARE:.0f} % of the level-flight demand; at 3,000 m "
        "this allows climbs of " + ", ".join(f"{v} m/s at {k}" for k, v in cap.items()) + "."
    )
    files = ["data/manifest.json", "data-paper/manifest.json"]
    return StageResult(summary=summary, files=files, text=text)


def features_stage(folder: Path, ctx: dict):
    """Random-forest ranking of the candidate inputs by Eq. 27 (paper Fig. 7; SPEC P2)."""

    data = ctx["dataset"]
    ranking = replace(rank_candidates(data.table), source={"dataset_hash": data.hash})
    summary = ranking.to_dict()
    files = [p.name for p in ranking.save(folder)]
    ctx["selected_inputs"] = ranking.selected
    top6 = [ranking.candidates[i] for i in ranking.order if ranking.candidates[i] in
            ranking.selected][:6]  # fmt: skip
    engine = [n for n in (ranking.candidates[i] for i in ranking.order) if n in ranking.excluded]
    in_six = [n for n in PAPER_INPUTS if n in ranking.selected]
    out_six = [f"{n} ({ranking.why_not(n)})" for n in PAPER_INPUTS if n not in ranking.selected]
    added = [n for n in ranking.selected if n not in PAPER_INPUTS]
    first = ranking.candidates[ranking.order[0]]
    text = (
        f"Random forest of {ranking.n_trees} unpruned CART regression trees on bootstrap "
        f"samples, int(√{len(ranking.candidates)}) = {int(np.sqrt(len(ranking.candidates)))} "
        "candidates per split, importance S_i of Eq. 27 from each tree's own out-of-bag "
        "samples (scikit-learn's hold-out permutation importance beside it), on the sensed "
        f"(noisy) parameters. Ranked first: {first}. The engine's own response "
        f"({', '.join(engine)}) follows the power the engine delivers, so it is ranked but not "
        f"selected for a feedforward that must lead it; of the rest, {', '.join(top6)} lead. "
        f"Of the paper's six, {len(in_six)} are selected"
        + (f"; not selected: {', '.join(out_six)}" if out_six else "")
        + (f". The selection adds {', '.join(added)}." if added else ".")
        + "\n\n"
        + ranking.markdown()
    )
    return StageResult(summary=summary, files=files, text=text)


#: hidden neurons of the budget's larger network (one layer: its loop evaluation stays within
#: the real-time bound; benchmarks/bench_prediction.py measures it)
LARGER_HIDDEN = 25
#: the budget's networks train on every second training sample (250 ms apart; validation and
#: test sets whole), which halves the stage's time; `chase predictor train` uses every sample
BUDGET_TRAIN_STRIDE = 2


def _budget_task(payload: dict) -> TaskResult:
    """A Dask task: one network of the error budget."""
    result = train_cell(payload)
    return TaskResult(rows=pd.DataFrame(), cases=[{"key": payload["key"], "status": "ok",
                                                   "result": result}])  # fmt: skip


def _on_workers(workers: int | None):
    """A mapper for :func:`error_budget`: the trainings on a local Dask cluster, the biggest
    first; results in the order asked."""

    def mapper(payloads: list[dict]) -> list[dict]:
        tasks = [Task(f"net-{i}", {**p, "key": f"net-{i}"}) for i, p in enumerate(payloads)]
        size = {t.key: len(t.payload["inputs"]) * TrainingOptions(**t.payload["options"]).hidden
                for t in tasks}  # fmt: skip
        # the biggest first; a worker keeps one data set loaded, so those of one set together
        tasks.sort(key=lambda t: (t.payload["folder"], -size[t.key]))
        out = {}
        with Runner(workers=workers) as runner:
            for task, result in runner.map(_budget_task, tasks):
                case = result.cases[0]
                if case.get("status") != "ok":
                    raise ChaseError(f"training {task.key} failed: {case.get('reason')}")
                out[task.key] = case["result"]
        return [out[f"net-{i}"] for i in range(len(payloads))]

    return mapper


def predictor_stage(folder: Path, ctx: dict):
    """The error budget of the predictor (paper §3.2, Fig. 9; SPEC P3): the paper's six, the
    forest's selection and a larger network, each trained afresh for each condition; the
    networks of the full envelope with noise written as model files with their Fig. 9 and
    learning curves; the shipped model on the same test missions; the share of the paper
    mission outside each network's training envelope."""

    env, paper = ctx["dataset"], ctx["dataset_paper"]
    selected = tuple(ctx["selected_inputs"])
    quick = TrainingOptions(train_stride=BUDGET_TRAIN_STRIDE)
    models = [
        BudgetModel("paper's six", tuple(PAPER_INPUTS), quick),
        BudgetModel("forest's selection", selected, quick),
        BudgetModel(
            "forest's selection, larger",
            selected,
            TrainingOptions(hidden=LARGER_HIDDEN, train_stride=BUDGET_TRAIN_STRIDE),
        ),
    ]
    t0 = time.perf_counter()
    budget = error_budget(
        {"paper": paper, "envelope": env}, models, mapper=_on_workers(ctx.get("workers"))
    )
    (folder / "error-budget.json").write_text(
        json.dumps(json_ready(budget.to_dict()), indent=1, allow_nan=False)
    )
    (folder / "error-budget.md").write_text(budget.markdown())
    files = ["error-budget.json", "error-budget.md"]
    platform = Platform.load("x2-t800")
    run = platform.simulate("paper-mission")
    flown = run.sensed_dataframe()
    summary: dict = {
        "budget_seconds": round(budget.seconds, 1),
        "networks": {},
        "paper_mission_power": _paper_mission_power(platform, run.to_dataframe(), env),
    }
    row_c = next(r for r in ROWS if r.key == "c")
    for m in models:
        entry = next(e for e in budget.entries if e["network"] == m.name and e["row"] == "c")
        model = budget.models[(m.name, "c")]
        slug = m.name.replace("'s", "").replace(", ", "-").replace(" ", "-")
        r = report_of(model, env, True, m.options, entry["convergence"],
                      budget.histories[(m.name, "c")])  # fmt: skip
        model.save(folder / f"model-{slug}.json")
        r.save_figure(folder / f"fig9-{slug}.png", title=m.name)
        r.save_figure(folder / f"learning-{slug}.png", title=f"{m.name}, row (c)",
                      learning_curve=True)  # fmt: skip
        files += [f"model-{slug}.json", f"fig9-{slug}.png", f"learning-{slug}.png"]
        summary["networks"][m.name] = {
            "structure": model.structure,
            "inputs": model.inputs,
            "convergence": entry["convergence"],
            "paper_mission": _paper_mission_envelope(model, flown),
        }
    shipped = PowerPredictor.load("x2-t800", platform="x2-t800")
    by_conditions = {"paper": paper, "envelope": env}
    summary["shipped"] = {
        "structure": shipped.structure,
        "inputs": shipped.inputs,
        **{f"row_{r.key}": evaluate_row(shipped, by_conditions[r.dataset], r, 0) for r in ROWS},
        "paper_mission": _paper_mission_envelope(shipped, flown),
    }
    summary["forecast"] = _forecast_rows(shipped, env, row_c)
    summary["budget"] = budget.to_dict()
    summary["seconds"] = round(time.perf_counter() - t0, 1)
    sc = summary["shipped"]
    hp = sc["row_c"]["high_power"]
    fc = summary["forecast"]
    outside = "; ".join(
        f"{name} {100 * v['paper_mission']['outside_share']:.1f} %"
        for name, v in summary["networks"].items()
    )
    pw = summary["paper_mission_power"]
    text = (
        "Each network trained afresh for each row (split by mission 70/15/15 %, "
        f"{models[0].options.solver} on Eq. 29's squared error over one training sample in "
        f"{BUDGET_TRAIN_STRIDE}, early stopping on the validation missions), "
        "tested on the test missions; relative errors over the samples "
        f"whose demanded power is at least 25 % of the engine's {env.rated_power_kw:.0f} kW "
        "rating and over all samples. Paper: every test error below 1.4 %, most within "
        "0.6 %. Data sets: "
        + "; ".join(
            f"{k} {v['samples']:,} samples, seed {v['seed']}, {v['missions']} missions"
            for k, v in budget.datasets.items()
        )
        + f"; {budget.seconds:.0f} s for the {len(budget.entries) * 3 // 4} trainings.\n\n"
        + budget.markdown()
        + f"\nThe shipped model ({shipped.structure}, {', '.join(shipped.inputs)}) on row (c)'s "
        f"test samples above 25 % of the rating: {hp['max_abs_error_pct']:.2f} % at most, 99th "
        f"percentile {hp['p99_abs_error_pct']:.2f} %, {100 * hp['within_max_share']:.1f} % "
        f"within ±1.4 %; on each row: "
        + "; ".join(
            f"({r.key}) {sc[f'row_{r.key}']['high_power'].get('max_abs_error_pct', 0.0):.2f} % "
            f"at most, {100 * sc[f'row_{r.key}']['high_power'].get('within_max_share', 0.0):.1f} "
            "% within ±1.4 %"
            for r in ROWS
        )
        + f". The forecasting model ({fc['structure']}, {fc['horizon_s']:g} s ahead, "
        f"{', '.join(fc['inputs'])}) on row (c)'s test samples: RMSE "
        f"{fc['ahead']['all']['rmse_kw']:.1f} kW against the demanded power {fc['horizon_s']:g} s "
        f"ahead (the shipped model: {fc['shipped_ahead']['all']['rmse_kw']:.1f} kW), "
        f"{fc['now']['all']['rmse_kw']:.1f} kW against the demanded power now (the shipped "
        f"model: {sc['row_c']['all']['rmse_kw']:.1f} kW). "
        f"Share of the paper mission's samples outside the training envelope "
        f"(the loop's flag hpa_p_out_of_envelope): {outside}; shipped "
        f"{100 * sc['paper_mission']['outside_share']:.1f} %. The flag looks at each input "
        "alone; in power, "
        f"{100 * pw['above_manoeuvre_bound_share']:.1f} % of the paper mission's samples "
        "demand more than the data set's missions may draw at the same altitude and speed "
        f"(level flight plus {100 * MANOEUVRE_SHARE:.0f} % of the excess), and "
        f"{100 * pw['above_dataset_maximum_share']:.1f} % more than the data set's largest "
        f"demand ({pw['dataset_maximum_kw']:.0f} kW; the mission's peak "
        f"{pw['paper_mission_maximum_kw']:.0f} kW).\n"
    )
    return StageResult(summary=summary, files=sorted(files), text=text)


def _forecast_rows(shipped: PowerPredictor, env, row) -> dict:
    """The shipped forecasting model on ``row``'s test samples of ``env`` against the demanded
    power its horizon ahead and now, and the shipped (nowcasting) model against the demanded
    power that far ahead, on the same samples."""
    forecast = PowerPredictor.load("x2-t800-forecast", platform="x2-t800")
    ahead = env.ahead(forecast.horizon_s)
    now = replace(ahead, table=ahead.table.assign(**{TARGET: ahead.table[NOW]}))
    return {
        "structure": forecast.structure,
        "inputs": forecast.inputs,
        "horizon_s": forecast.horizon_s,
        "ahead": evaluate_row(forecast, ahead, row, 0),
        "now": evaluate_row(forecast, now, row, 0),
        "shipped_ahead": evaluate_row(shipped, ahead, row, 0),
    }


def _paper_mission_power(platform, flown: pd.DataFrame, data) -> dict:
    """How much of the paper mission demands more power than the data set's missions could:
    the share of its samples above the missions' manoeuvre bound at their own altitude and
    speed (the level-flight power plus the manoeuvre share of the excess, at the data set's
    most demanding condition), and above the largest demanded power of the data set."""
    env = MissionEnvelope.of_platform(platform, conditions=data.manifest["conditions"])
    hpa = flown["hpa_kw"].to_numpy()
    bound = np.array(
        [env.manoeuvre_power_bound_w(h, v) / 1e3
         for h, v in zip(flown["altitude_m"], flown["speed_kmh"], strict=True)]
    )  # fmt: skip
    top = float(data.table["hpa_kw"].max())
    return {
        "above_manoeuvre_bound_share": float(np.mean(hpa > bound)),
        "above_dataset_maximum_share": float(np.mean(hpa > top)),
        "dataset_maximum_kw": top,
        "paper_mission_maximum_kw": float(hpa.max()),
    }


def _paper_mission_envelope(model: PowerPredictor, sensed: pd.DataFrame) -> dict:
    """Share of the paper mission's samples (flown without feedforward) with an input outside
    ``model``'s training envelope — what the loop's flag hpa_p_out_of_envelope counts — and
    each input's own share."""
    x = sensed[model.inputs].to_numpy(dtype=float)
    out = (x < model.x_low) | (x > model.x_high)
    return {
        "outside_share": float(np.mean(out.any(axis=1))),
        "by_input": {n: float(np.mean(out[:, i])) for i, n in enumerate(model.inputs)},
    }


def tuning_stage(folder: Path, ctx: dict):
    """`chase study tune` afresh: the cascade once, then every law, on the training manoeuvres."""

    t0 = time.perf_counter()
    tuned, results = tune("x2-t800", load_control("t800-fadec-design"))
    seconds = time.perf_counter() - t0
    record = tuning_record(results, "chase reproduce --retune", seconds)
    path = save_tuned(folder / "t800-fadec.toml", config.resolve("control", "t800-fadec-design"),
                      tuned, record)  # fmt: skip
    ctx["control"] = load_control(path)
    keep = ("block", "start_cost", "cost", "evaluations")
    summary = {
        "seconds": round(seconds, 1),
        "blocks": [
            {**{k: r.to_dict()[k] for k in keep}, "seconds": round(r.seconds, 1)} for r in results
        ],
    }
    rows = "\n".join(
        f"| {b['block']} | {b['start_cost']:.4f} | {b['cost']:.4f} | {b['evaluations']} | "
        f"{b['seconds']:.0f} |"
        for b in summary["blocks"]
    )
    text = (
        f"The cascade and each law's gains tuned afresh in {seconds:.0f} s on the training "
        "manoeuvres (never the paper mission); the comparison below flies these gains.\n\n"
        "| block | cost at start | tuned cost | evaluations | seconds |\n|---|---|---|---|---|\n"
        + rows
        + "\n"
    )
    return StageResult(summary=summary, files=["t800-fadec.toml"], text=text)


def _stage_platform(ctx: dict) -> Platform:
    """The shipped platform, with the control definition tuned in an earlier stage if any."""
    platform = Platform.load("x2-t800")
    if "control" not in ctx:
        return platform
    return Platform.from_config(
        platform.config, aircraft=platform.aircraft, engine=platform.engine,
        control=ctx["control"],
    )  # fmt: skip


def comparison_stage(folder: Path, ctx: dict):
    """The paper's result: every law on its mission beside its figures, with noise and a model
    mismatch on the paper's four laws (paper §5, Figs. 12-14; SPEC S1-S3)."""

    platform = _stage_platform(ctx)
    origin = (
        "the gains tuned in the stage above"
        if "control" in ctx
        else "the shipped tuned control definition t800-fadec"
    )
    # every law of the law table flown nominally; noise and mismatch on the paper's four
    comp = compare(platform, "paper-mission", list(ALL_LAWS), baseline=PAPER_BASELINE)
    files = [p.name for p in comp.save(folder)]
    nominal = against_paper(metrics_by_mode(comp))
    noise = noise_study(platform, "paper-mission")
    noisy = noise.to_dataframe()
    files += [p.name for p in noise.save(folder)]
    share = noise_share_study(platform, "paper-mission", clean=metrics_by_mode(comp), noisy=noise)
    channels = channel_table(platform, "paper-mission", comp)
    mismatch = {}
    for label, (runs, failed) in mismatch_study(platform, "paper-mission").items():
        verdict = against_paper(metrics_by_mode(runs)) if runs.runs else {"modes": {}}
        mismatch[label] = {"verdict": verdict, "failures": failed}
    summary = {
        "control": origin,
        "nominal": nominal,
        "noise": noise.to_dict()["summary"],
        "noise_failures": noise.failures,
        "np_noise_share": records(share),
        "channels": records(channels),
        "mismatch": {"factors": MISMATCH, "cases": mismatch},
    }
    noise_rows = "\n".join(
        f"| {r.mode} | {r.law} | {r.np_sag_pct_mean:.3f} ± {r.np_sag_pct_std:.3f} | "
        f"{change_text(r.np_sag_pct_vs_torque_error_pct)} | {r.np_overshoot_pct_mean:.3f} ± "
        f"{r.np_overshoot_pct_std:.3f} | {change_text(r.np_overshoot_pct_vs_torque_error_pct)} |"
        for r in noisy.sort_values(["mode", "law"], key=_mode_order).itertuples()
    )
    goals = ", ".join(f"{k}: {'yes' if v else 'no'}" for k, v in nominal["goals"].items())
    text = (
        f"The paper's mission (3,000 m, 0-450 km/h) under every law of the law table with "
        f"{origin} ({', '.join(ALL_LAWS)}); changes against the {PAPER_BASELINE} feedforward "
        "(the paper's reference; −x % is a reduction), the paper's beside the proposed law. "
        f"Goals: {goals}.\n\n"
        + paper_table_markdown(nominal)
        + "\nWith sensor noise on (5 seeds, the same noise for every law; mean ± standard "
        f"deviation, change of the mean against {PAPER_BASELINE}):\n\n"
        f"| mode | law | Np sag [%] | vs {PAPER_BASELINE} | Np overshoot [%] | "
        f"vs {PAPER_BASELINE} |\n"
        "|---|---|---|---|---|---|\n"
        + noise_rows
        + "\n\n"
        + _failures_text(noise.failures)
        + "How much of the noise's growth of the sag the Np pick-up's noise alone makes (the "
        "same seeds, every other sensor noiseless; share = (Np alone − noiseless) / (every "
        "sensor − noiseless)):\n\n"
        "| mode | law | noiseless sag [%] | every sensor [%] | Np noise alone [%] | share |\n"
        "|---|---|---|---|---|---|\n"
        + "".join(
            f"| {r.mode} | {r.law} | {r.noiseless_sag_pct:.3f} | {r.noisy_sag_pct:.3f} | "
            f"{r.np_noise_sag_pct:.3f} | "
            + (
                "–"
                if r.np_noise_share is None or r.np_noise_share != r.np_noise_share
                else f"{100 * r.np_noise_share:.0f} %"
            )
            + " |\n"
            for r in share.itertuples()
        )
        + "\n"
        + "The double feedforwards' channels: the share of the fuel feedforward the fuel "
        "flow keeps (least squares of its change from the flight without feedforward on the "
        "feedforward; 1: all of it stays), the RMS of the inner loop's error (Ṅg demand − "
        "estimate) over the mission and the sags [%]; the consistent law also with its fuel "
        "share 0 (its Ṅg channel alone, its tuned gains).\n\n"
        "| law | variant | fuel kept | inner-loop error [%/s] | "
        + " | ".join(f"{m} sag" for m in MODES)
        + " |\n"
        "|---|---|---|---|"
        + "---|" * len(MODES)
        + "\n"
        + "".join(
            f"| {r['law']} | {r['variant']} | "
            + ("–" if r["fuel_kept"] is None else f"{r['fuel_kept']:+.2f}")
            + f" | {r['inner_error_rms_pctps']:.3f} | "
            + " | ".join(f"{r[m]:.3f}" for m in MODES)
            + " |\n"
            for r in records(channels)
        )
        + "\n"
        + "With a model mismatch the predictor and the gains were not made for: all three "
        f"factors (gross weight ×{MISMATCH['gross_weight_factor']}, fuselage drag area "
        f"×{MISMATCH['drag_area_factor']}, compressor and turbine efficiencies "
        f"×{MISMATCH['efficiency_factor']}) and each alone.\n\n"
        + "".join(
            f"*{label}*\n\n"
            + (paper_table_markdown(case["verdict"]) if case["verdict"]["modes"] else "")
            + _failures_text(case["failures"])
            + "\n"
            for label, case in mismatch.items()
        )
    )
    return StageResult(summary=summary, files=files, text=text)


def _mode_order(column):
    """Sort key: modes in flight order, laws in the comparison's order."""

    order = {n: i for i, n in enumerate((*MODES, *ALL_LAWS))}
    return column.map(order)


def _failures_text(failures: list[dict]) -> str:
    if not failures:
        return ""
    return (
        "Runs that stopped (not in the table): "
        + "; ".join(
            (f"seed {f['seed']}, " if "seed" in f else "") + f"{f['law']}: {f['reason']}"
            for f in failures
        )
        + ".\n\n"
    )


#: the verdict's studies: the paper mission's cells and the held-out family's
VERDICT_STUDIES = (("paper-mission", "paper-mission-verdict"), ("family", "paper-family"))
#: the part of the held-out family a default `chase reproduce` flies (`--full`: the whole): the
#: first six of its twenty missions with the first five of its ten noise seeds, in the verdict
#: and in the envelope shares; the paper mission keeps its ten seeds. Assumption: a part that
#: keeps every law and every mode and keeps the whole run within a few minutes on two cores;
#: its intervals are wider (four degrees of freedom instead of nine)
FAMILY_PART = {"mission_seed": 6, "noise_seed": 5}


def _seeds(study) -> int:
    """The noise seeds each case of a study is flown with."""
    return next(len(f.values) for f in study.spec.factors if f.path == "noise_seed")


def _flown_words(studies: dict, take: dict[str, int] | None) -> str:
    """What the verdict flew (its studies by label), for its paragraph."""
    family = studies["family"]
    n_missions = len(family.spec.family["seeds"])
    words = (
        f"the paper mission with {_seeds(studies['paper-mission'])} seeds, and "
        + ("the whole" if take is None else "a part of the")
        + f" held-out family: {n_missions} missions with {_seeds(family)} noise seeds each"
    )
    if take is None:
        return words
    return (
        words + ", its first (`chase reproduce --full` flies the whole, as docs/results.md); "
        "the intervals are wider for the fewer seeds"
    )


def verdict_stage(folder: Path, ctx: dict):
    """The claims with error bars (paper §5 and Conclusions): each judged law of the law table
    (:data:`chase.laws.JUDGED`: the paper's proposed law, the consistent double feedforward)
    against each law it is judged against, in every (mission, mode) cell of the paper mission
    and of the held-out family, ten noise seeds each, met where the 95 % interval clears the
    paper's margin; and each law against no feedforward."""
    control = ctx.get("control")
    summary: dict = {"judged": {k: list(v) for k, v in JUDGED.items()}, "studies": {}}
    files: list[str] = []
    parts = []
    take = ctx.get("family_take")
    summary["family_part"] = take
    loaded = {}
    for label, name in VERDICT_STUDIES:
        study = loaded[label] = load_study(
            name, control=control, take=None if label != "family" else take
        )
        out = folder / label
        manifest = run_study(study, out, workers=ctx.get("workers"), progress=False)
        table, _ = load_results(out)
        laws = tuple(study.spec.factors[[f.path for f in study.spec.factors].index("law")].values)
        flights = None
        if study.spec.family is None:  # one scenario: its step-halving spread, flown once
            scenario = config.ScenarioConfig.model_validate(study.spec.definitions["scenario"])
            flights = step_halving(_stage_platform(ctx), scenario, laws, noise=False)
        entry = {
            "study": name,
            "laws": list(laws),
            "cases": manifest["cases"],
            "cases_failed": manifest["cases_failed"],
            "failed_cases": manifest["failed_cases"][:20],
            "wall_s": manifest["run"]["wall_s"],
            "judged": {},
        }
        for law, against in JUDGED.items():
            baselines = tuple(b for b in against if b in laws)
            if law not in laws or not baselines:
                continue
            halving = None if flights is None else halving_spread(flights, law, baselines)
            v = verdict(table, law, baselines, study.spec.modes, title=f"{label}, {law}: ",
                        halving=halving)  # fmt: skip
            files += [f"{label}/{p.name}" for p in v.save(folder / label / "verdict", stem=law)]
            entry["judged"][law] = {
                "verdict": v.to_dict()["summary"],
                "against_none": v.against_none(),
                "step_halving": v.to_dict()["step_halving"],
            }
            parts.append((label, law, v))
        files += [f"{label}/results.parquet", f"{label}/manifest.json"]
        summary["studies"][label] = entry
    text = (
        "Each judged law against each law it is judged against (the law table's "
        "`judged_against`) in every (mission, mode) cell, over its sensor-noise seeds: the mean "
        "relative change of the Np sag and overshoot and its 95 % Student-t interval; a cell "
        "meets the paper's claim (sag −25.3 %, overshoot −17.5 % in every mode) only when its "
        "whole interval lies below the margin, and the claim holds for a mode when at least "
        f"80 % of its cells meet it. Flown: {_flown_words(loaded, take)}."
        "\n\n"
        "The step spread is how far the paper mission's change moves when the plant step is "
        "halved (one noiseless flight of each law at each step) [percentage points].\n\n"
        "| cells | law | against | metric | mode | met | mean change | worst interval end | "
        "holds | step spread |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    for label, law, v in parts:
        for r in v.summary():
            mean = "–" if r["mean_change_pct"] is None else f"{r['mean_change_pct']:+.1f} %"
            worst = "–" if r["worst_high_pct"] is None else f"{r['worst_high_pct']:+.1f} %"
            spread = "–" if r["step_spread_pts"] is None else f"{r['step_spread_pts']:.1f}"
            text += (
                f"| {label} | {law} | {r['baseline']} | {r['metric'].replace('_pct', '')} | "
                f"{r['mode']} | {r['met']}/{r['cells']} | {mean} | {worst} | "
                f"{'yes' if r['claim_holds'] else 'no'} | {spread} |\n"
            )
    text += "\n" + "".join(
        f"{label}: {e['cases']} flights ({e['cases_failed']} stopped) in {e['wall_s']:.0f} s. "
        for label, e in summary["studies"].items()
    )
    return StageResult(summary=summary, files=files, text=text)


#: the noise seeds the predictors are flown with beside the noiseless flight (as the
#: comparison's noise study: a few draws of the platform's sensor noise)
WORTH_NOISE_SEEDS = (1, 2, 3)


def prediction_worth_stage(folder: Path, ctx: dict):
    """What the prediction is worth: the paper mission flown without feedforward and under each
    judged law that reads the prediction (the paper's proposed law, the consistent double
    feedforward) with the true demanded power (oracle), the shipped network and the shipped
    forecasting network, noiseless and with a few noise seeds; and how much of the paper
    mission and of the held-out family lies outside each shipped model's training envelope
    (:mod:`chase.studies.envelope`)."""
    from chase.studies.comparison import compare_predictors
    from chase.studies.envelope import envelope_markdown, envelope_report, family_sensed

    platform = _stage_platform(ctx)
    network = PowerPredictor.load("x2-t800", platform="x2-t800")
    forecast = PowerPredictor.load("x2-t800-forecast", platform="x2-t800")
    predictors = {"oracle": "oracle", "network": network,
                  f"forecast {forecast.horizon_s:g} s": forecast}  # fmt: skip
    laws = [law for law in JUDGED if law in PREDICTOR_LAWS]
    t0 = time.perf_counter()
    seeds = list(ctx.get("worth_noise_seeds", WORTH_NOISE_SEEDS))
    tables, noisy, paper = [], [], None
    flown: dict = {}  # the flight without feedforward of each noise seed, flown once
    for law in laws:
        comp = compare_predictors(platform, "paper-mission", predictors, law=law, noise=False,
                                  reference=flown.get(None))  # fmt: skip
        flown[None] = comp.runs[REFERENCE]
        files_law = [p.name for p in comp.save(folder, stem=f"predictors-{law}")]
        tables.append(comp.to_dataframe().rename(columns={"law": "predictor"}).assign(law=law))
        for seed in seeds:
            c = compare_predictors(platform, "paper-mission", predictors, law=law, noise=True,
                                   noise_seed=seed, reference=flown.get(seed))  # fmt: skip
            flown[seed] = c.runs[REFERENCE]
            noisy.append(c.to_dataframe().rename(columns={"law": "predictor"})
                         .assign(law=law, noise_seed=seed))  # fmt: skip
        if paper is None:
            paper = comp.runs[REFERENCE].sensed_dataframe()
            files = files_law
        else:
            files += files_law
    table = pd.concat(tables, ignore_index=True)
    spread = (
        pd.concat(noisy).groupby(["mode", "law", "predictor"], sort=False)["np_sag_pct"]
        .agg(["mean", "std"]).reset_index()
        if noisy else None
    )  # fmt: skip
    take = ctx.get("family_take")
    family = family_sensed(platform, ctx.get("family_study", "paper-family"), take=take)
    envelope = envelope_report({"x2-t800": network, "x2-t800-forecast": forecast}, paper, family)
    (folder / "envelope.md").write_text(envelope_markdown(envelope))
    files.append("envelope.md")
    summary = {
        "laws": laws,
        "flown": table.to_dict(orient="records"),
        "noisy_sag": None if spread is None else spread.to_dict(orient="records"),
        "noise_seeds": seeds,
        "envelope": envelope,
        "seconds": round(time.perf_counter() - t0, 1),
    }
    rows = []
    for r in table.itertuples():
        if r.predictor == REFERENCE and r.law != laws[0]:
            continue  # the flight without feedforward, once
        s = "" if spread is None else spread[(spread["mode"] == r.mode) & (spread["law"] == r.law)
                                             & (spread["predictor"] == r.predictor)]  # fmt: skip
        noisy_text = f"{s['mean'].iloc[0]:.3f} ± {s['std'].iloc[0]:.3f}" if len(s) else "–"
        law = "–" if r.predictor == REFERENCE else r.law
        rows.append(
            f"| {r.mode} | {law} | {r.predictor} | {r.np_sag_pct:.3f} | "
            f"{-r.np_sag_pct_reduction_pct:+.1f} % | {r.np_overshoot_pct:.3f} | {noisy_text} |"
        )
    text = (
        f"The laws that read the prediction ({', '.join(laws)}) flown on the paper mission with "
        "the true demanded power (oracle: the bound of a perfect prediction), the shipped "
        f"network ({network.structure}) and the shipped forecasting network "
        f"({forecast.structure}, the demanded power {forecast.horizon_s:g} s ahead), beside no "
        "feedforward; noiseless, and the sag's mean ± standard deviation over noise seeds "
        f"{seeds}.\n\n"
        "| mode | law | predictor | Np sag [%] | change vs none | Np overshoot [%] | "
        "noisy sag [%] |\n"
        "|---|---|---|---|---|---|---|\n" + "\n".join(rows) + "\n\n"
        "Share of the samples outside each model's training envelope (an input beyond its "
        "training minimum or maximum, the loop's flag hpa_p_out_of_envelope), flown without "
        f"feedforward and noise: the paper mission and the {len(family)} missions of the "
        "held-out family (paper-family"
        + ("" if take is None else f"; its first {len(family)}, `--full` flies all")
        + ").\n\n"
        + envelope_markdown(envelope)
    )
    return StageResult(summary=summary, files=files, text=text)
