"""A study's plan: loading, checking and sampling it (:mod:`chase.config.study`).

:func:`load_study` reads and checks a study as a whole before any case runs: the base
definitions are read, every factor path is looked up in its definition's schema (an unknown
path is refused with the fields allowed there), the sampled points are drawn, and every distinct
combination of overrides is validated into its definition (a value outside a field's allowed
range is refused with the range), the initial gross weight against the aircraft's mass range and
the initial altitude against its envelope. The cases are ordered so that those flying the same
definitions and the same initial condition are neighbours, and grouped into tasks of
``run.cases_per_task`` (:meth:`Study.tasks`). Flying and merging them is
:mod:`chase.studies.sweep`'s.
"""

from __future__ import annotations

import difflib
import hashlib
import itertools
import json
import math
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel

from chase import __version__
from chase import config as chase_config
from chase.batch.runner import (
    Task,
)
from chase.config.references import platform_problems
from chase.config.scenario import MODES
from chase.config.study import MISSION_COLUMN, RUN_FACTORS, FactorConfig, StudyConfig
from chase.errors import ConfigError
from chase.studies.family import training_seeds

#: columns every results table has besides the factors and metrics
STATUS_COLUMNS = ("case", "status", "reason", "wall_s", "loop_s")


_TARGET_SCHEMA = {
    "scenario": chase_config.ScenarioConfig,
    "aircraft": chase_config.AircraftConfig,
    "engine": chase_config.EngineConfig,
    "control": chase_config.ControlConfig,
    "platform": chase_config.PlatformConfig,
}


#: definitions that are built into the platform (the worker cache key); the scenario is not
_BUILT = ("aircraft", "engine", "control", "platform")


#: fields naming another definition: a study flies one set of definitions, so a factor may not
#: swap one (give each its own study, or vary the fields of the one flown)
_REFERENCES = (
    "scenario.platform",
    "platform.aircraft",
    "platform.control",
    "aircraft.engine",
    "control.engine",
)


@dataclass(frozen=True)
class Factor:
    """A checked factor: where it goes and the Python type of its values."""

    column: str
    path: str
    target: str | None  #: definition kind, or None for a run setting
    field: tuple[str, ...]  #: field path inside the definition
    kind: type  #: float, int, bool or str
    values: tuple | None  #: listed levels, or None for a sampled range
    low: float | None
    high: float | None

    def describe(self) -> dict[str, Any]:
        d: dict[str, Any] = {"column": self.column, "path": self.path}
        if self.values is not None:
            d["values"] = list(self.values)
        else:
            d["min"], d["max"] = self.low, self.high
        return d


@dataclass(frozen=True)
class CasePlan:
    """One case: its number and the value of every factor (by column)."""

    case: int
    values: dict[str, Any]


@dataclass(frozen=True)
class StudySpec:
    """What a worker needs to fly any case of a study (sent with each task, self-contained:
    the base definitions travel resolved, so a remote worker needs no definition files)."""

    name: str
    definitions: dict[str, dict]  #: resolved base definitions by kind
    factors: tuple[Factor, ...]
    law: str
    metrics: tuple[str, ...]
    modes: tuple[str, ...]
    noise: bool | None
    duration_s: float | None
    engine_solver: str | None
    chase_version: str
    family: dict | None = None  #: the [family] section (resolved), or None

    @property
    def columns(self) -> list[str]:
        """Every column of the results table, in order."""
        cols = ["case", *(f.column for f in self.factors)]
        if "law" not in cols:
            cols.append("law")
        cols += [f"{m}.{k}" for m in self.modes for k in self.metrics]
        return cols + [c for c in STATUS_COLUMNS if c != "case"]


@dataclass
class Study:
    """A loaded and checked study: its definition, the worker spec and the cases."""

    config: StudyConfig
    source: str
    spec: StudySpec
    cases: list[CasePlan] = field(repr=False)

    @property
    def n_cases(self) -> int:
        return len(self.cases)

    def plan_hash(self) -> str:
        """SHA-256 over the spec and every case (what a resumed run must match)."""
        h = hashlib.sha256()
        h.update(_canonical(_spec_dict(self.spec)).encode())
        for c in self.cases:
            h.update(_canonical([c.case, c.values]).encode())
        return h.hexdigest()

    def tasks(self) -> list[Task]:
        """The cases grouped into worker tasks (neighbours share definitions and start)."""
        n = self.config.run.cases_per_task
        out = []
        for i in range(0, len(self.cases), n):
            group = self.cases[i : i + n]
            payload = {"spec": self.spec, "cases": [_case_dict(c) for c in group]}
            out.append(Task(f"chunk-{i // n:05d}", payload))
        return out


def load_study(
    name_or_path: str | Path,
    *,
    platform: str | None = None,
    control=None,
    take: dict[str, int] | None = None,
) -> Study:
    """Read a study definition, check it against its definitions and plan its cases.

    ``platform`` (a reference) replaces the platform the study names; ``control`` (a
    :class:`~chase.config.ControlConfig`) the control definition the platform names (gains
    tuned afresh, say); ``take`` keeps the first n listed values of the factors it names
    (``mission_seed``: the family's first n missions), a part of the study in its own order.
    Every error is a :class:`ConfigError` naming the study file, the factor, the value and
    what is allowed, raised before any case runs.
    """
    path = chase_config.resolve("study", name_or_path)
    source = str(path)
    cfg = chase_config.validate(StudyConfig, chase_config.read_toml(path), source)
    if take:
        cfg = _first_values(cfg, take, source)
    scenario = _load_relative("scenario", cfg.scenario, path)
    platform_ref = platform or cfg.platform or scenario.platform
    plat = _load_relative("platform", platform_ref, path)
    aircraft = _load_relative("aircraft", plat.aircraft, None)
    engine = chase_config.load_engine(aircraft.engine)
    if control is None:
        control = _load_relative("control", plat.control, None)
    base = {
        "scenario": scenario.model_dump(mode="json"),
        "platform": plat.model_dump(mode="json"),
        "aircraft": aircraft.model_dump(mode="json"),
        "engine": engine.model_dump(mode="json"),
        "control": control.model_dump(mode="json"),
    }
    factors = tuple(_check_factor(i, f, source) for i, f in enumerate(cfg.factors))
    if cfg.family is not None:
        _check_family(cfg, factors, aircraft, plat, control, source)
        seeds = tuple(int(s) for s in cfg.family.seeds)
        # first: neighbouring cases (one worker task) fly the same mission, one pilot design
        factors = (
            Factor(MISSION_COLUMN, MISSION_COLUMN, None, (), int, seeds, None, None),
            *factors,
        )
    points = _sample(cfg, factors)
    cases = _order_cases(_reorder(_cross(factors, points), factors))
    _check_cases(cases, factors, base, source)
    noise = cfg.run.noise
    if noise is None and any(f.path == "noise_seed" for f in factors):
        noise = True
    if noise is False and any(f.path == "noise_seed" for f in factors):
        raise ConfigError(source, ["run.noise = false, but noise_seed is a factor: drop one"])
    spec = StudySpec(
        name=cfg.name,
        definitions=base,
        factors=factors,
        law=cfg.law,
        metrics=tuple(cfg.metrics),
        modes=(
            MODES
            if cfg.family is not None
            else tuple(
                m.name
                for m in scenario.modes
                if cfg.run.duration_s is None or m.start_s < cfg.run.duration_s
            )
        ),
        noise=noise,
        duration_s=cfg.run.duration_s,
        engine_solver=cfg.run.engine_solver,
        chase_version=__version__,
        family=None if cfg.family is None else cfg.family.model_dump(mode="json"),
    )
    return Study(cfg, source, spec, cases)


def _first_values(cfg: StudyConfig, take: dict[str, int], source: str) -> StudyConfig:
    """The study with the first ``take[path]`` listed values of each factor named."""
    listed = {f.path: f for f in cfg.factors if f.values is not None}
    problems = []
    for path in take:
        if path == MISSION_COLUMN and cfg.family is not None:
            continue
        if path not in listed:
            problems.append(
                f"take: {path!r} is not a factor with listed values here; those are "
                f"{sorted(listed) + ([MISSION_COLUMN] if cfg.family is not None else [])}"
            )
    bad = [f"take: {path} = {n}: at least 1" for path, n in take.items() if int(n) < 1]
    if problems or bad:
        raise ConfigError(source, problems + bad)
    factors = [
        f.model_copy(update={"values": f.values[: int(take[f.path])]}) if f.path in take else f
        for f in cfg.factors
    ]
    update: dict[str, Any] = {"factors": factors}
    if cfg.family is not None and MISSION_COLUMN in take:
        seeds = cfg.family.seeds[: int(take[MISSION_COLUMN])]
        update["family"] = cfg.family.model_copy(update={"seeds": seeds})
    return cfg.model_copy(update=update)


def _check_family(cfg: StudyConfig, factors, aircraft, plat, control, source: str) -> None:
    """A family's ranges inside the aircraft's, no scenario factor beside it, and no seed that
    trained the predictor or tuned the gains (:func:`chase.studies.family.training_seeds`)."""
    fam = cfg.family
    problems = []
    scen = [f.path for f in factors if f.target == "scenario"]
    if scen:
        problems.append(
            f"factors {scen} set scenario fields, but [family] draws each case's scenario: "
            "vary the family's ranges instead"
        )
    lo, hi = aircraft.mass.weight_range_kg
    if fam.gross_weight_kg is not None and not (
        lo - 1e-9 <= fam.gross_weight_kg[0] and fam.gross_weight_kg[1] <= hi + 1e-9
    ):
        problems.append(
            f"family.gross_weight_kg = {fam.gross_weight_kg} is outside the {aircraft.name} mass "
            f"range: allowed {lo:g} to {hi:g} kg"
        )
    top = aircraft.envelope.max_altitude_m
    if fam.altitude_m[1] > top:
        problems.append(
            f"family.altitude_m = {fam.altitude_m} reaches above the {aircraft.name} envelope: "
            f"allowed 0 to {top:g} m (aircraft.envelope.max_altitude_m)"
        )
    noise = [v for f in factors if f.path == "noise_seed" for v in (f.values or ())]
    for what, used in training_seeds(plat, control).items():
        clash = sorted(set(fam.seeds) & used)
        if clash:
            problems.append(
                f"family.seeds {clash[:10]} {'were' if len(clash) > 1 else 'was'} used for "
                f"{what}: a held-out mission must never have been trained or tuned on"
            )
        clash = sorted(set(noise) & used)
        if clash:
            problems.append(
                f"noise_seed values {clash[:10]} were used for {what}: held-out flights draw "
                "noise of their own"
            )
    if problems:
        raise ConfigError(source, problems)


def _load_relative(kind: str, ref: str, study_path: Path | None):
    """A definition named by a study: a path relative to the study file, or a shipped name."""
    if study_path is not None and chase_config.loader.looks_like_path(ref):
        candidate = (study_path.parent / ref).expanduser()
        if not Path(ref).is_absolute() and candidate.is_file():
            ref = str(candidate)
    return chase_config.load(kind, ref, chase_config.SCHEMAS[kind])


def _unwrap(annotation: Any) -> list[Any]:
    """The member types of an annotation (Optional/Union/Annotated unwrapped)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        out = []
        for a in typing.get_args(annotation):
            if a is not type(None):
                out += _unwrap(a)
        return out
    return [annotation]


def _check_factor(i: int, f: FactorConfig, source: str) -> Factor:
    """Look the factor's path up in its definition's schema; the type of its values."""
    where = f"factors[{i}].path = {f.path!r}"
    if f.path in RUN_FACTORS:
        kind = int if f.path == "noise_seed" else str
        target, parts = None, ()
    elif f.path in _REFERENCES:
        raise ConfigError(
            source,
            [
                f"{where}: that field names another definition, which a factor cannot swap (a "
                "study flies one platform, aircraft, engine and control); vary their fields, or "
                "make one study for each"
            ],
        )
    else:
        target, rest = f.path.split(".", 1)
        parts = tuple(rest.split("."))
        model: type[BaseModel] = _TARGET_SCHEMA[target]
        kind = None
        for depth, part in enumerate(parts):
            fields = model.model_fields
            here = ".".join((target, *parts[:depth])) or target
            if part not in fields:
                close = difflib.get_close_matches(part, list(fields), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise ConfigError(
                    source,
                    [
                        f"{where}: {here} has no field {part!r}{hint} (allowed here: "
                        f"{', '.join(sorted(fields))})"
                    ],
                )
            members = _unwrap(fields[part].annotation)
            sections = [m for m in members if isinstance(m, type) and issubclass(m, BaseModel)]
            last = depth == len(parts) - 1
            if sections and not last:
                model = sections[0]
                continue
            if sections or not last:
                what = "a section" if sections else "not a section"
                raise ConfigError(
                    source,
                    [
                        f"{where}: {'.'.join((target, *parts[: depth + 1]))} is {what}; a factor "
                        "sets one number, flag or name of a definition"
                    ],
                )
            kind = _scalar_kind(members)
            if kind is None:
                raise ConfigError(
                    source,
                    [
                        f"{where}: the field is a {fields[part].annotation!s} (a list or table); "
                        "a factor sets one number, flag or name of a definition"
                    ],
                )
    if f.sampled and kind not in (float, int):
        raise ConfigError(source, [f"{where}: a {kind.__name__} field takes values, not a range"])
    values = None
    if f.values is not None:
        values = tuple(_coerce(v, kind, f"factors[{i}] ({f.path})", source) for v in f.values)
    return Factor(f.column, f.path, target, parts, kind, values, f.min, f.max)


def _scalar_kind(members: list[Any]) -> type | None:
    kinds = set()
    for m in members:
        if typing.get_origin(m) is typing.Literal:
            kinds |= {type(a) for a in typing.get_args(m)}
        elif m in (float, int, bool, str):
            kinds.add(m)
        else:
            return None
    for k in (float, int, bool, str):  # a float field takes ints too
        if k in kinds:
            return k
    return None


def _coerce(value: Any, kind: type, where: str, source: str) -> Any:
    ok = (
        (kind is float and isinstance(value, int | float) and not isinstance(value, bool))
        or (kind is int and isinstance(value, int) and not isinstance(value, bool))
        or (kind is int and isinstance(value, float) and value.is_integer())
        or (kind is bool and isinstance(value, bool))
        or (kind is str and isinstance(value, str))
    )
    if not ok:
        raise ConfigError(source, [f"{where}: value {value!r} is not a {kind.__name__}"])
    return kind(value)


def _sample(cfg: StudyConfig, factors: tuple[Factor, ...]) -> list[dict[str, Any]]:
    """The sampled points of the range factors (one empty point if there are none).

    Latin hypercube: each factor's range is cut into ``samples`` equal strata, one uniform draw
    in each, the strata paired at random across factors (McKay, Beckman and Conover,
    Technometrics 21(2), 1979). Draws come from ``numpy.random.SeedSequence(seed)``, so a study
    is the same wherever and however it runs.
    """
    ranged = [f for f in factors if f.values is None]
    if not ranged:
        return [{}]
    s = cfg.sampling
    rng = np.random.default_rng(np.random.SeedSequence(s.seed))
    n, k = s.samples, len(ranged)
    if s.method == "random":
        u = rng.random((n, k))
    else:
        u = np.empty((n, k))
        for j in range(k):
            u[:, j] = (rng.permutation(n) + rng.random(n)) / n
    points = []
    for row in u:
        point = {}
        for f, x in zip(ranged, row, strict=True):
            if f.kind is int:  # whole numbers min..max inclusive, equally likely
                v = math.floor(f.low + x * (math.floor(f.high) - math.ceil(f.low) + 1))
                point[f.column] = min(max(v, math.ceil(f.low)), math.floor(f.high))
            else:
                point[f.column] = float(f.low + x * (f.high - f.low))
        points.append(point)
    return points


def _cross(factors: tuple[Factor, ...], points: list[dict[str, Any]]) -> list[dict[str, Any]]:
    grid = [f for f in factors if f.values is not None]
    combos = list(itertools.product(*(f.values for f in grid)))
    out = []
    for point in points:
        for combo in combos:
            values = dict(point)
            values.update({f.column: v for f, v in zip(grid, combo, strict=True)})
            out.append({f.column: values[f.column] for f in factors})
    return out


def _order_cases(rows: list[dict[str, Any]]) -> list[CasePlan]:
    """Cases ordered so that neighbours share their built definitions, then their scenario
    (stable: first appearance decides), numbered in that order."""
    return [CasePlan(i, values) for i, values in enumerate(rows)]


def _overrides(values: dict[str, Any], factors: tuple[Factor, ...]) -> dict[str, dict]:
    """A case's definition overrides: kind → {dotted field: value}."""
    out: dict[str, dict] = {}
    for f in factors:
        if f.target is not None:
            out.setdefault(f.target, {})[".".join(f.field)] = values[f.column]
    return out


def _apply(base: dict, overrides: dict[str, Any]) -> dict:
    """A copy of a resolved definition with dotted fields set."""
    data = json.loads(json.dumps(base))
    for dotted, value in overrides.items():
        node = data
        parts = dotted.split(".")
        for part in parts[:-1]:
            if node.get(part) is None:
                node[part] = {}
            node = node[part]
        node[parts[-1]] = value
    return data


def _definitions(base: dict[str, dict], overrides: dict[str, dict], source: str) -> dict:
    """The definition objects of one combination of overrides (each validated)."""
    out = {}
    for kind, schema in _TARGET_SCHEMA.items():
        mine = overrides.get(kind, {})
        data = _apply(base[kind], mine) if mine else base[kind]
        try:
            out[kind] = chase_config.validate(schema, data, source)
        except ConfigError as exc:
            given = ", ".join(f"{kind}.{k} = {v!r}" for k, v in mine.items())
            raise ConfigError(
                source, [f"with {given}: {kind} definition: {p}" for p in exc.problems]
            ) from None
    return out


def _reorder(cases: list[dict[str, Any]], factors: tuple[Factor, ...]) -> list[dict[str, Any]]:
    def key_of(values, kinds):
        return _canonical({k: v for k, v in _overrides(values, factors).items() if k in kinds})

    built: dict[str, int] = {}
    scen: dict[str, int] = {}
    for v in cases:
        built.setdefault(key_of(v, _BUILT), len(built))
        scen.setdefault(key_of(v, ("scenario",)), len(scen))
    return sorted(cases, key=lambda v: (built[key_of(v, _BUILT)], scen[key_of(v, ("scenario",))]))


def _check_cases(
    cases: list[CasePlan], factors: tuple[Factor, ...], base: dict, source: str
) -> None:
    """Validate every distinct combination of overrides; weight and altitude in the aircraft's
    ranges; the platform's definitions joined by the rules of a platform."""
    seen: set[str] = set()
    for c in cases:
        ov = _overrides(c.values, factors)
        key = _canonical(ov)
        if key in seen:
            continue
        seen.add(key)
        defs = _definitions(base, ov, source)
        aircraft, scenario = defs["aircraft"], defs["scenario"]
        given = ", ".join(f"{f.column} = {c.values[f.column]!r}" for f in factors) or "the base"
        weight = scenario.initial.gross_weight_kg
        lo, hi = aircraft.mass.weight_range_kg
        if weight is not None and not (lo - 1e-9 <= weight <= hi + 1e-9):
            raise ConfigError(
                source,
                [
                    f"case {c.case} ({given}): initial gross weight {weight:g} kg is outside the "
                    f"{aircraft.name} mass range: allowed {lo:g} to {hi:g} kg "
                    "(aircraft.mass.min_gross_weight_kg, aircraft.mass.max_gross_weight_kg)"
                ],
            )
        top = aircraft.envelope.max_altitude_m
        if scenario.initial.altitude_m > top:
            raise ConfigError(
                source,
                [
                    f"case {c.case} ({given}): initial altitude {scenario.initial.altitude_m:g} m "
                    f"is above the {aircraft.name} envelope: allowed 0 to {top:g} m "
                    "(aircraft.envelope.max_altitude_m)"
                ],
            )
        problems = platform_problems(defs["platform"], aircraft, defs["engine"], defs["control"])
        if problems:  # the rules Platform.from_config applies, checked before any case flies
            raise ConfigError(source, [f"case {c.case} ({given}): {p}" for p in problems])


def _canonical(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"))


def _case_dict(c: CasePlan) -> dict[str, Any]:
    return {"case": c.case, "values": c.values}


def _spec_dict(spec: StudySpec) -> dict[str, Any]:
    return {
        "name": spec.name,
        "definitions": spec.definitions,
        "factors": [f.describe() for f in spec.factors],
        "law": spec.law,
        "metrics": list(spec.metrics),
        "modes": list(spec.modes),
        "noise": spec.noise,
        "duration_s": spec.duration_s,
        "engine_solver": spec.engine_solver,
        "chase_version": spec.chase_version,
        "family": spec.family,
    }
