"""``chase sim simulate`` and ``chase sim compare``: closed-loop missions on the integrated
platform."""

from __future__ import annotations

from pathlib import Path

import click

from chase.cli.common import FINITE, Alias, emit, eprint, fail, json_option, out_dir_option
from chase.control.registry import ESTIMATORS, LAWS
from chase.laws import PAPER_BASELINE, PAPER_LAWS, PROPOSED, REFERENCE

scenario_option = click.option(
    "--scenario",
    default="paper-mission",
    show_default=True,
    help="Scenario definition: shipped name or path to a TOML file.",
)
estimator_option = click.option(
    "--estimator",
    type=click.Choice(ESTIMATORS),
    default=None,
    help="Ng-dot estimator (default: the control definition's, the paper's high-order filter).",
)
platform_option = click.option(
    "--platform",
    default=None,
    help="Platform definition (default: the one the scenario names).",
)
predictor_option = click.option(
    "--predictor",
    default=None,
    help="Demanded-power predictor evaluated in the loop: a shipped model's name (x2-t800, "
    "x2-t800-forecast), a model file's path, or 'oracle' (the true demanded power: the bound of "
    "a perfect prediction). Default: the platform's.",
)


def _predictor_arg(plat, predictor: str | None) -> dict:
    """The ``predictor`` option of Platform.simulate for --predictor, the model read (and
    checked for the platform) before anything flies."""
    if predictor is None:
        return {}
    if predictor == "oracle":
        return {"predictor": "oracle"}
    from chase.prediction.model import PowerPredictor

    return {"predictor": PowerPredictor.load(predictor, platform=plat.name)}


#: the first-run compile CPU time of a simulation in the command's own process on the project's
#: machine kind (2 cores: about 35 s of the 60-65 s measured in all, the loop's steps compiled
#: by a second process meanwhile, chase.sim.warmup), from ``python benchmarks/run.py coldstart``
#: and its wall time [s]
TYPICAL_COMPILE_S = 35.0


def _platform(scenario_cfg, platform: str | None):
    from chase.aircraft.trim import newton_trim
    from chase.cli.common import announce_compile
    from chase.engine.steady import solve_kernel
    from chase.sim import Platform, warmup
    from chase.sim.loop import fly_samples

    announce_compile([newton_trim, solve_kernel, fly_samples], TYPICAL_COMPILE_S)
    warmup.start()  # the loop's steps compiled in a second process meanwhile, if cold
    return Platform.load(platform or scenario_cfg.platform)


def _metrics_rows(summary: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    from chase.sim.metrics import ModeMetrics, settling_text

    t = Table(title=f"{summary['scenario']} with the {summary['law']!r} law")
    for col in (
        "mode",
        "Np sag [%]",
        "Np overshoot [%]",
        "settling [s]",
        "fuel [kg]",
        "limits [s]",
    ):
        t.add_column(col.replace("[", "\\["), justify="right")
    for m in summary["modes"]:
        t.add_row(
            m["name"] + ("" if m["complete"] else " (cut short)"),
            f"{m['np_sag_pct']:.3f}",
            f"{m['np_overshoot_pct']:.3f}",
            settling_text(ModeMetrics(**m)),
            f"{m['fuel_used_kg']:.2f}",
            f"{sum(m['limit_time_s'].values()):.2f}",
        )
    Console().print(t)
    for w in summary.get("modes_not_flown", []):
        click.echo(
            f"mode {w['name']!r} ({w['start_s']:g}-{w['end_s']:g} s) not flown: {w['reason']}"
        )


def _check_size(plat, scen, scenario: str, duration_s: float | None) -> None:
    """Refuse a scenario the platform cannot fly (weight, envelope) and a run too long for its
    plant step before anything is trimmed or flown; the scenario's file named."""
    from chase import config
    from chase.errors import EnvelopeError
    from chase.sim.scenario import check_run_size, flown_profile

    try:
        flown_profile(scen, plat.aircraft.config, plat.sample_time_s,
                      plat.config.pilot.command_smoothing_s)  # fmt: skip
    except EnvelopeError as exc:
        where = config.resolve("scenario", scenario)
        raise config.loader.ConfigError(
            str(where), [f"flown by platform {plat.name!r}: {exc}"]
        ) from None

    integ = plat.config.integration
    dt = plat.sample_time_s
    if duration_s is not None and duration_s < 2.0 * dt:
        fail(
            f"--duration-s {duration_s:g}: a run needs at least two control samples "
            f"({2.0 * dt:g} s)"
        )
    length = scen.duration_s if duration_s is None else min(duration_s, scen.duration_s)
    check_run_size(length, integ.plant_step_s, integ.engine_substeps)


@click.group("sim")
def sim_group() -> None:
    """Closed-loop flights of the integrated platform: one law, or several compared."""


@sim_group.command("simulate")
@scenario_option
@click.option(
    "--law",
    "--controller",
    "law",
    type=click.Choice(LAWS),
    default=REFERENCE,
    show_default=True,
    help="Feedforward law of the engine control (--controller: its former name, kept for one "
    "release).",
)
@estimator_option
@platform_option
@predictor_option
@click.option("--noise/--no-noise", default=None, help="Sensor noise on or off (default: file).")
@click.option("--duration-s", type=FINITE, default=None, help="Stop after this time [s].")
@click.option(
    "--engine-solver",
    type=click.Choice(["once-through", "converged"]),
    default=None,
    help="Engine gas-path solver: the real-time once-through step (residual bounded) or the "
    "reference solved to convergence every step (default: the engine definition's).",
)
@out_dir_option(default=None)
@json_option
def simulate_cmd(
    scenario, law, estimator, platform, predictor, noise, duration_s, engine_solver, out_dir,
    as_json,
):  # fmt: skip
    """Fly a scenario closed loop; metrics per mode, and with --out the signals and figures."""
    from chase import config
    from chase.io import atomic_directory

    scen = config.load_scenario(scenario)
    plat = _platform(scen, platform)
    _check_size(plat, scen, scenario, duration_s)
    result = plat.simulate(
        scen,
        law,
        estimator=estimator,
        noise=noise,
        duration_s=duration_s,
        engine_solver=engine_solver,
        **_predictor_arg(plat, predictor),
    )
    summary = result.to_dict()
    if out_dir is not None:
        with atomic_directory(Path(out_dir)) as tmp:
            files = [p.name for p in result.save(tmp, stem=f"{scen.name}-{law}")]
        summary["files"] = [str(Path(out_dir) / f) for f in files]

    def human(d):
        _metrics_rows(d)
        click.echo(
            f"{d['simulated_s']:.1f} s simulated in {d['wall_time_s']:.2f} s "
            f"({d['real_time_factor']:.0f}x real time)"
        )
        res = ", ".join(
            f"{m['name']} {m['engine_residual_max']:.1e}/{m['engine_residual_mean']:.1e}"
            for m in d["modes"]
        )
        click.echo(f"engine gas-path residual ({d['engine_solver']}), max/mean per mode: {res}")
        if "files" in d:
            click.echo(f"results written to {out_dir}")

    emit(summary, as_json, human)


@sim_group.command("compare")
@scenario_option
@click.option(
    "--laws",
    "--controllers",
    "laws",
    default=",".join(PAPER_LAWS),
    show_default=True,
    help="Comma-separated feedforward laws to fly (--controllers: its former name, kept for one "
    "release).",
)
@click.option("--baseline", default=None, help="Law the reductions refer to (default: the first).")
@estimator_option
@platform_option
@predictor_option
@click.option("--noise/--no-noise", default=None, help="Sensor noise on or off (default: file).")
@click.option(
    "--noise-seed", type=click.IntRange(0, None), default=None, help="Seed of the sensor noise."
)
@out_dir_option(default=None)
@json_option
def compare_cmd(
    scenario, laws, baseline, estimator, platform, predictor, noise, noise_seed, out_dir, as_json,
):  # fmt: skip
    """Fly the same scenario under each law and print the metrics table; with --out also the
    signals, overlaid figures per mode and the table as files (without --out nothing is
    written)."""
    from chase import config
    from chase.io import atomic_directory
    from chase.studies.comparison import compare

    laws = [c.strip() for c in laws.split(",") if c.strip()]
    scen = config.load_scenario(scenario)
    plat = _platform(scen, platform)
    _check_size(plat, scen, scenario, None)
    if not as_json:
        eprint(f"flying {scen.name} under {', '.join(laws)} ...")
    comp = compare(
        plat, scen, laws, baseline=baseline, estimator=estimator, noise=noise,
        noise_seed=noise_seed, **_predictor_arg(plat, predictor),
    )  # fmt: skip
    summary = comp.to_dict()
    paper = None
    if {PAPER_BASELINE, PROPOSED} <= set(laws):
        from chase.studies.paper import against_paper, metrics_by_mode

        paper = against_paper(metrics_by_mode(comp))
        summary["against_paper"] = paper
    if out_dir is not None:
        with atomic_directory(Path(out_dir)) as tmp:
            files = [p.name for p in comp.save(tmp)]
        summary["files"] = [str(Path(out_dir) / f) for f in files]

    def human(d):
        click.echo(comp.markdown())
        if paper is not None:
            from chase.studies.paper import paper_table_markdown

            click.echo(f"Against the {PAPER_BASELINE} feedforward, beside the paper's figures:\n")
            click.echo(paper_table_markdown(paper))
            click.echo(
                "goals: "
                + ", ".join(f"{k}: {'yes' if v else 'no'}" for k, v in paper["goals"].items())
            )
        click.echo(f"results written to {out_dir}" if "files" in d else "(no --out: no files)")

    emit(summary, as_json, human)


def register(cli: click.Group) -> None:
    cli.add_command(sim_group)
    for name, cmd in sim_group.commands.items():
        cli.add_command(Alias(name, cmd, f"sim {name}"))
