"""How much of a flown mission lies outside a predictor's training envelope.

The training envelope of a model is each input's training minimum and maximum
(:attr:`chase.prediction.model.PowerPredictor.x_low`, ``x_high``); a sample lies outside when
any input does — what the loop's flag ``hpa_p_out_of_envelope`` counts. The missions are flown
as the controller sees them, without feedforward and without sensor noise (the envelope's edges
are those of noisy training data, so noise would only widen the share by its own spread): the
paper mission and the held-out family of a study with a ``[family]`` section
(:mod:`chase.studies.family`, the shipped ``paper-family``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from chase.config.study import FamilyConfig
from chase.laws import REFERENCE
from chase.studies.family import family_mission


def outside_share(model, sensed: pd.DataFrame) -> dict:
    """Share of the rows of ``sensed`` (sensed-parameter columns) with an input outside
    ``model``'s training envelope, and each input's own share, below and above."""
    x = sensed[model.inputs].to_numpy(dtype=float)
    below, above = x < model.x_low, x > model.x_high
    out = below | above
    return {
        "samples": int(x.shape[0]),
        "outside_share": float(np.mean(out.any(axis=1))) if len(x) else 0.0,
        "by_input": {
            n: {"below": float(np.mean(below[:, i])), "above": float(np.mean(above[:, i]))}
            for i, n in enumerate(model.inputs)
            if out[:, i].any()
        },
    }


def family_sensed(
    platform, study: str = "paper-family", take: dict[str, int] | None = None
) -> dict[int, pd.DataFrame]:
    """The sensed parameters of every mission of ``study``'s family (by seed), flown without
    feedforward and without noise; ``take``: a part of the study (:func:`load_study`)."""
    from chase.studies.sweep import load_study

    spec = load_study(study, take=take).spec
    if spec.family is None:
        from chase.errors import ChaseError

        raise ChaseError(f"study {study!r} has no [family] section: no held-out missions")
    family = FamilyConfig.model_validate(spec.family)
    out = {}
    for seed in family.seeds:
        scenario = family_mission(platform, family, int(seed))
        run = platform.simulate(scenario, law=REFERENCE, noise=False)
        out[int(seed)] = run.sensed_dataframe()
    return out


def envelope_report(models: dict, paper: pd.DataFrame, family: dict[int, pd.DataFrame]) -> dict:
    """For each model (by name): the share of the paper mission's samples outside its training
    envelope, and of the family's samples (all missions together, and the range over missions)."""
    everything = pd.concat(list(family.values()), ignore_index=True) if family else None
    report = {}
    for name, model in models.items():
        per_mission = {s: outside_share(model, d)["outside_share"] for s, d in family.items()}
        report[name] = {
            "inputs": list(model.inputs),
            "paper_mission": outside_share(model, paper),
            "family": outside_share(model, everything) if everything is not None else None,
            "family_missions": len(family),
            "family_share_by_mission": per_mission,
            "family_missions_with_any_outside": int(sum(v > 0 for v in per_mission.values())),
        }
    return report


def envelope_markdown(report: dict) -> str:
    """The envelope report as a table: share outside, paper mission and family, per model."""
    lines = [
        "| model | paper mission outside | held-out family outside | family missions with any "
        "| inputs most often outside (family) |",
        "|---|---|---|---|---|",
    ]
    for name, r in report.items():
        fam = r["family"] or {"outside_share": 0.0, "by_input": {}}
        worst = sorted(fam["by_input"].items(), key=lambda kv: -(kv[1]["below"] + kv[1]["above"]))
        names = (
            ", ".join(f"{n} ({100 * (v['below'] + v['above']):.1f} %)" for n, v in worst[:3])
            or "none"
        )
        lines.append(
            f"| {name} | {100 * r['paper_mission']['outside_share']:.1f} % | "
            f"{100 * fam['outside_share']:.1f} % | {r['family_missions_with_any_outside']} of "
            f"{r['family_missions']} | {names} |"
        )
    return "\n".join(lines) + "\n"
