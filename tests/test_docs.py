"""The documents stay true.

The generated ones (``docs/cli.md``, ``docs/definitions.md``, ``docs/results.md`` and the
README's results block) equal what :mod:`chase.report.docs` makes now; the README stays short
and keeps the two commands a new user types; every relative link of the README, the changelog
and ``docs/`` points to a file and heading that exist; the README's examples name commands that
exist, its definition validates and its Python runs.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import click
import pytest

from chase import config
from chase.cli import cli, main
from chase.errors import ChaseError
from chase.report import docs

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
MARKDOWN = [README, ROOT / "CHANGELOG.md", *sorted((ROOT / "docs").glob("*.md"))]

INSTALL_AND_REPRODUCE = (
    "```bash\n"
    "python3 -m venv .venv && . .venv/bin/activate && pip install . && chase reproduce\n"
    "```\n"
)
TEST_COMMAND = (
    "<!-- test-command -->\n"
    "```bash\n"
    "python3 -m venv .venv && . .venv/bin/activate && "
    'pip install -e ".[test]" && python -m pytest -n 2\n'
    "```\n"
    "<!-- /test-command -->\n"
)

pytestmark = pytest.mark.skipif(
    not README.is_file() or not (ROOT / "docs").is_dir(), reason="needs the source tree"
)


def _stale(name: str) -> str:
    return f"{name} is not what the generator makes now: run `chase docs` and commit the result"


def test_cli_reference_is_current():
    assert (ROOT / "docs/cli.md").read_text(encoding="utf-8") == docs.cli_reference(cli), _stale(
        "docs/cli.md"
    )


def test_definitions_reference_is_current():
    text = (ROOT / "docs/definitions.md").read_text(encoding="utf-8")
    assert text == docs.definitions_reference(), _stale("docs/definitions.md")


def test_results_are_generated_from_their_record():
    record = json.loads((ROOT / docs.RECORD_FILE).read_text(encoding="utf-8"))
    results = (ROOT / "docs/results.md").read_text(encoding="utf-8")
    assert results == docs.results_markdown(record), _stale("docs/results.md")
    block = docs.read_block(README.read_text(encoding="utf-8"))
    assert block == docs.readme_results(record), _stale("the README's results block")


def test_every_cli_command_is_in_the_reference():
    text = (ROOT / "docs/cli.md").read_text(encoding="utf-8")
    for path, _command in docs._commands(cli, ("chase",)):
        assert f"## `{' '.join(path)}`" in text


# --------------------------------------------------------------------------- the README


def test_readme_is_short_and_keeps_its_two_commands():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 245  # the generated results block is about 70 of them
    assert INSTALL_AND_REPRODUCE in text
    assert TEST_COMMAND in text
    assert text.count(docs.RESULTS_BEGIN) == 1 and text.count(docs.RESULTS_END) == 1


def test_ci_reads_the_test_command_from_the_readme():
    """``.ci/run`` takes the lines between the markers that do not start with a backtick."""
    lines = README.read_text(encoding="utf-8").splitlines()
    i, j = lines.index("<!-- test-command -->"), lines.index("<!-- /test-command -->")
    command = [line for line in lines[i + 1 : j] if line and not line.startswith("`")]
    assert command == [TEST_COMMAND.splitlines()[2]]


def _fenced(text: str, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.S | re.M)


def _resolves(words: list[str]) -> bool:
    """Whether ``chase WORDS...`` names a command of the live tree (options after it)."""
    group: click.Command = cli
    ctx = click.Context(cli, info_name="chase")
    for word in words:
        if not isinstance(group, click.Group) or word.startswith("-"):
            break
        command = group.get_command(ctx, word)
        if command is None:
            return False
        group = command
    return not isinstance(group, click.Group) or group is cli


@pytest.mark.parametrize("path", ["README.md", "docs/guide.md"])
def test_example_commands_exist(path):
    text = (ROOT / path).read_text(encoding="utf-8")
    commands = [
        line.split("#")[0].split()[1:]
        for block in _fenced(text, "bash")
        for line in block.splitlines()
        if line.startswith("chase ")
    ]
    assert commands
    unknown = [" ".join(c) for c in commands if not _resolves(c)]
    assert not unknown, f"{path} names commands that do not exist: {unknown}"


def test_readme_definition_example_validates(tmp_path):
    from chase.config.references import check_references

    (example,) = _fenced(README.read_text(encoding="utf-8"), "toml")
    path = tmp_path / "my-mission.toml"
    path.write_text(example, encoding="utf-8")
    data = config.read_toml(path)
    kind = config.detect_kind(data)
    obj = config.validate(config.SCHEMAS[kind], data, str(path))
    check_references(kind, obj, str(path))


def test_readme_python_example_runs():
    (example,) = _fenced(README.read_text(encoding="utf-8"), "python")
    scope: dict = {}
    exec(compile(example, "README.md", "exec"), scope)
    assert scope["result"].metrics()
    assert 3e5 < scope["t"].hpa < 1.5e6


# --------------------------------------------------------------------------- links


def _links(text: str) -> list[str]:
    """Link targets of a markdown text outside code fences and inline code."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    text = re.sub(r"`[^`\n]*`", "", text)
    return re.findall(r"\]\(([^)\s]+)\)", text)


@pytest.mark.parametrize("path", MARKDOWN, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(path):
    broken = []
    for target in _links(path.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:", target):
            continue  # a web address
        file, _, anchor = target.partition("#")
        goal = (path.parent / file).resolve() if file else path
        if not goal.exists():
            broken.append(f"{target}: no such file")
        elif anchor and goal.suffix == ".md":
            if anchor not in docs.anchors(goal.read_text(encoding="utf-8")):
                broken.append(f"{target}: no such heading")
    assert not broken, broken


def test_anchors_follow_github():
    text = "# A\n## The engine's once-through step\n## A\n```\n# not a heading\n```\n"
    assert docs.anchors(text) == {"a", "the-engines-once-through-step", "a-1"}
    assert docs.slug("`chase engine steady`") == "chase-engine-steady"
    assert docs.slug("The paper's result against the paper (§5)") == (
        "the-papers-result-against-the-paper-5"
    )


# --------------------------------------------------------------------------- the generator


def _record() -> dict:
    """A small report record in the form ``chase reproduce`` writes (``summary.json``)."""
    law = {"sag": 0.2, "overshoot": 0.1}
    laws = {
        "none": law,
        "torque-error": {**law, "sag_vs_torque_error_pct": 0.0},
        "power-prediction": {
            "sag": 0.1,
            "overshoot": 0.08,
            "sag_vs_torque_error_pct": 50.0,
            "overshoot_vs_torque_error_pct": 20.0,
        },
    }
    return {
        "chase_version": "0.0.test",
        "created": "2026-01-01 00:00 UTC",
        "full": True,
        "retune": False,
        "samples": 1000,
        "seconds": 12.0,
        "stages": [
            {
                "name": "power-curve",
                "title": "Aircraft power required vs forward speed (paper Fig. 4)",
                "status": "done",
                "seconds": 1.5,
                "summary": {
                    "hover_hpa_kw": 700.0,
                    "minimum_hpa_kw": 300.0,
                    "minimum_power_speed_kmh": 220.0,
                    "hpa_450_kmh_kw": 730.0,
                },
                "files": ["power-curve/power_curve.png"],
                "text": "A power curve | with a pipe.",
            },
            {"name": "dataset", "title": "Data set", "status": "not built yet"},
            {
                "name": "comparison",
                "title": "The paper's comparison",
                "status": "done",
                "seconds": 3.0,
                "summary": {
                    "nominal": {
                        "modes": {
                            "low-speed": {
                                "laws": laws,
                                "paper_sag_pct": 28.1,
                                "paper_overshoot_pct": None,
                            }
                        },
                        "goals": {"no_feedforward_worse_than_none": True},
                    }
                },
                "files": [],
                "text": "| mode | law |\n|---|---|\n| low-speed | none |",
            },
            {
                "name": "verdict",
                "title": "The verdict",
                "status": "done",
                "seconds": 4.0,
                "summary": {
                    "judged": {"power-prediction": ["torque-error"],
                               "power-prediction-consistent": ["torque-error"]},
                    "studies": {
                        "paper-mission": {"study": "s", "cases": 20, "judged": {
                            "power-prediction": {"verdict": [
                                _verdict_row(1, 1, -40.0, -30.0, True, 1.5)]},
                            "power-prediction-consistent": {"verdict": [
                                _verdict_row(1, 0, -10.0, -5.0, False, 0.5)]}}},
                        "family": {"study": "f", "cases": 400, "judged": {
                            "power-prediction": {"verdict": [
                                _verdict_row(20, 9, -20.0, -5.0, False, None)],
                                "against_none": [{"law": "torque-error",
                                                  "metric": "np_sag_pct",
                                                  "mode": "low-speed", "pairs": 200,
                                                  "median_pct": -12.0, "q1_pct": -20.0,
                                                  "q3_pct": -4.0, "share_reduced": 0.9}]},
                            "power-prediction-consistent": {"verdict": [
                                _verdict_row(20, 0, -1.0, 5.0, False, None)],
                                "against_none": []}}},
                    },
                },
                "files": [],
                "text": "",
            },
        ],
    }  # fmt: skip


def _verdict_row(cells, met, mean, worst, holds, spread) -> dict:
    return {"baseline": "torque-error", "metric": "np_sag_pct", "mode": "low-speed",
            "cells": cells, "met": met, "mean_change_pct": mean, "worst_high_pct": worst,
            "claim_holds": holds, "step_spread_pts": spread}  # fmt: skip


def test_results_from_a_report_record():
    record = _record()
    results = docs.results_markdown(record)
    assert "## Aircraft power required vs forward speed (paper Fig. 4)" in results
    assert "| dataset | not built yet | – | Data set |" in results
    assert "## Data set" not in results  # a stage not built has no section
    assert "`power-curve/power_curve.png`" in results
    block = docs.readme_results(record)
    assert "| power-prediction | 0.100 | 0.080 |" in block
    assert "| power-prediction against torque-error | −50.0 % | −20.0 % |" in block
    assert "| the paper's | −28.1 % | – |" in block
    assert (
        "| paper-mission (20 flights) | power-prediction | torque-error | sag | "
        "**−40.0 % (≤ −30.0 %), ±1.5** |" in block
    )
    assert (
        "| family (400 flights) | power-prediction | torque-error | sag | 9/20 met, mean −20.0 % |"
        in block
    )
    # the README shows the proposed law's verdict, and points to the others'
    assert "power-prediction-consistent | torque-error" not in block
    assert "holds (bold) in 1 of 2" in block
    assert "The verdict of power-prediction-consistent: [docs/results.md]" in block
    assert "| torque-error | −12.0 % [-20, -4] |" in block
    assert "no feedforward law worse than none in any mode: met" in block
    assert "700 kW in hover, 300 kW at 220 km/h, 730 kW at 450 km/h" in block
    assert "Data set" not in block


def test_chase_docs_writes_into_a_tree(tmp_path):
    report = tmp_path / "report"
    report.mkdir()
    (report / "summary.json").write_text(json.dumps(_record()), encoding="utf-8")
    root = tmp_path / "tree"
    root.mkdir()
    readme = "# T\n\nbefore\n\n<!-- results -->\nold\n<!-- /results -->\n\nafter\n"
    (root / "README.md").write_text(readme, encoding="utf-8")

    assert main(["docs", "--root", str(root), "--report", str(report)]) == 0
    text = (root / "README.md").read_text(encoding="utf-8")
    assert text.startswith("# T\n\nbefore\n\n<!-- results -->\n")
    assert text.endswith("<!-- /results -->\n\nafter\n")
    assert "\nold\n" not in text and "−50.0 %" in text
    assert (root / "docs/cli.md").read_text(encoding="utf-8") == docs.cli_reference(cli)
    assert json.loads((root / docs.RECORD_FILE).read_text(encoding="utf-8")) == _record()

    # without --report the results are made again from the record beside them: the same
    first = {p.name: p.read_text(encoding="utf-8") for p in (root / "docs").iterdir()}
    assert main(["docs", "--root", str(root)]) == 0
    again = {p.name: p.read_text(encoding="utf-8") for p in (root / "docs").iterdir()}
    assert again == first and (root / "README.md").read_text(encoding="utf-8") == text


def test_chase_docs_refuses_what_it_cannot_use(tmp_path):
    with pytest.raises(ChaseError, match=r"summary\.json not found"):
        docs.load_record(tmp_path)
    # the documents come from the whole held-out family on the shipped gains, nothing less
    root = tmp_path / "tree"
    root.mkdir()
    (root / "README.md").write_text("# T\n<!-- results -->\n<!-- /results -->\n", "utf-8")
    for changed, words in (({"full": False}, "a part of the held-out family"),
                           ({"retune": True}, "gains tuned afresh")):  # fmt: skip
        report = tmp_path / f"report-{words[:4]}"
        report.mkdir()
        (report / "summary.json").write_text(json.dumps({**_record(), **changed}), "utf-8")
        with pytest.raises(ChaseError, match=words):
            docs.write_docs(root, cli, report)
    with pytest.raises(ChaseError, match=r"no README\.md"):
        docs.write_docs(tmp_path, cli)
    with pytest.raises(ChaseError, match="no <!-- results -->"):
        docs.replace_block("# no markers\n", "x\n")


def test_the_readme_states_the_default_runs_part_of_the_family():
    """ "6 of 20 by default": the part a default `chase reproduce` flies, of the shipped family."""
    from chase.report.stages import FAMILY_PART
    from chase.studies.sweep import load_study

    whole = len(load_study("paper-family").spec.family["seeds"])
    text = " ".join(README.read_text(encoding="utf-8").split())
    assert f"({FAMILY_PART['mission_seed']} of {whole} by default, all with `--full`)" in text
