"""Held-out mission families: the paper-structure generator and the family in a study."""

from __future__ import annotations

import pytest

from chase.config.study import FamilyConfig
from chase.errors import ConfigError
from chase.studies.family import (
    HIGH_SPEED_KMH,
    MANOEUVRE_SHARE,
    climb_capability_mps,
    paper_structure_mission,
)
from chase.studies.sweep import load_study


@pytest.fixture(scope="module")
def family():
    return FamilyConfig(seeds=[11, 12, 13])


def test_a_seed_gives_one_mission_with_the_paper_structure(platform, family):
    a = paper_structure_mission(platform, family, 12)
    assert a == paper_structure_mission(platform, family, 12)
    assert a != paper_structure_mission(platform, family, 13)
    i = a.initial
    assert 1000.0 <= i.altitude_m <= 3500.0 and -15.0 <= i.temperature_offset_k <= 15.0
    lo, hi = platform.aircraft.config.mass.weight_range_kg
    assert lo <= i.gross_weight_kg <= hi
    kinds = [s.kind for s in a.segments]
    assert kinds[0] == "hover" and kinds[-1] == "decelerate"
    top = max(s.target_speed_kmh or 0.0 for s in a.segments)
    assert top >= HIGH_SPEED_KMH
    assert [m.name for m in a.modes] == ["low-speed", "transition", "high-speed"]
    # a brisk climb in every mode
    climbs = [s for s in a.segments if (s.climb_rate_mps or 0.0) > 0.0]
    assert len(climbs) == 3


def test_every_climb_is_within_what_the_aircraft_can_climb_there(platform, family):
    m = paper_structure_mission(platform, family, 11)
    i = m.initial
    speed = 0.0
    for s in m.segments:
        rate = s.climb_rate_mps or 0.0
        if rate > 0.0:
            v = s.target_speed_kmh or speed
            cap = climb_capability_mps(
                platform, v, i.altitude_m, i.gross_weight_kg, i.temperature_offset_k
            )
            assert 0.0 < rate <= MANOEUVRE_SHARE * cap * 1.05, (s.label, rate, cap)
        speed = s.target_speed_kmh or speed


def _family_study(tmp_path, body):
    p = tmp_path / "fam.toml"
    p.write_text(
        'name = "fam"\nscenario = "paper-mission"\n'
        '[[factors]]\npath = "law"\nvalues = ["none", "power-prediction"]\n'
        '[[factors]]\npath = "noise_seed"\nvalues = [1, 2]\n' + body
    )
    return p


def test_a_family_study_plans_one_case_per_mission_law_and_seed(tmp_path):
    study = load_study(_family_study(tmp_path, "[family]\nseeds = [7, 8, 9]\n"))
    assert study.n_cases == 2 * 2 * 3
    assert {c.values["mission_seed"] for c in study.cases} == {7, 8, 9}
    assert study.spec.modes == ("low-speed", "transition", "high-speed")


def test_a_part_of_a_family_study_is_its_first_missions_and_seeds(tmp_path):
    path = _family_study(tmp_path, "[family]\nseeds = [7, 8, 9]\n")
    whole = load_study(path)
    part = load_study(path, take={"mission_seed": 2, "noise_seed": 1})
    assert part.n_cases == 2 * 1 * 2
    assert {c.values["mission_seed"] for c in part.cases} == {7, 8}
    assert {c.values["noise_seed"] for c in part.cases} == {1}
    # each case of the part is the whole study's case of the same values
    keys = {tuple(sorted(c.values.items())) for c in whole.cases}
    assert all(tuple(sorted(c.values.items())) in keys for c in part.cases)
    with pytest.raises(ConfigError, match="'altitude' is not a factor"):
        load_study(path, take={"altitude": 1})
    with pytest.raises(ConfigError, match="at least 1"):
        load_study(path, take={"noise_seed": 0})


def test_a_malformed_family_is_refused_before_any_case(tmp_path):
    with pytest.raises(ConfigError, match="seedz"):
        load_study(_family_study(tmp_path, "[family]\nseeds = [7]\nseedz = [1]\n"))
    # the gain tuning's training flights drew their noise from seeds 1000 on
    with pytest.raises(ConfigError, match=r"family.seeds \[1000, 1003\].*tuning"):
        load_study(_family_study(tmp_path, "[family]\nseeds = [5, 1000, 1003]\n"))
    with pytest.raises(ConfigError, match="repeat a seed"):
        load_study(_family_study(tmp_path, "[family]\nseeds = [5, 5]\n"))
    with pytest.raises(ConfigError, match="mass range"):
        load_study(
            _family_study(tmp_path, "[family]\nseeds = [5]\ngross_weight_kg = [2000.0, 2700.0]\n")
        )


def test_a_family_is_flown_and_judged_from_the_command_line(tmp_path):
    from chase.cli import main

    study = _family_study(tmp_path, "[family]\nseeds = [21]\n[run]\ncases_per_task = 2\n")
    out = tmp_path / "out"
    assert main(["study", "sweep", str(study), "--out", str(out), "--workers", "0"]) == 0
    code = main(["study", "verdict", str(out), "--baselines", "none", "--out", str(tmp_path / "v")])
    assert code == 0
    cells = (tmp_path / "v" / "verdict.csv").read_text().splitlines()
    assert len(cells) == 1 + 2 * 3  # a header, 2 metrics x 3 modes of the one mission
    assert main(["study", "verdict", str(out), "--baselines", "collective"]) == 1
