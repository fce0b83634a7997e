"""Scenario files: every kind of bad input gets an error naming the file, the field and why."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest
import yaml

from gazesim.scenarios import (
    ScenarioError,
    builtin_names,
    load_scenario,
    resolve,
    scenario_json_schema,
    to_yaml,
)

MINIMAL = """
name: tiny
agents:
  demonstrator: {role: demonstrator}
  imitator: {role: imitator}
task:
  steps:
    - {action: place-into, object: cup1, target: cup2}
conditions:
  gaze: {}
  no-gaze: {agents: {imitator: {gaze_signal: false}}}
"""


def write(tmp_path: Path, text: str, name: str = "scenario.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def with_change(change: dict) -> str:
    data = yaml.safe_load(MINIMAL)

    def merge(into: dict, new: dict) -> None:
        for key, value in new.items():
            if isinstance(value, dict) and isinstance(into.get(key), dict):
                merge(into[key], value)
            else:
                into[key] = value

    merge(data, change)
    return yaml.safe_dump(data)


def test_minimal_file_loads_with_the_standard_scene(tmp_path):
    scenario = load_scenario(write(tmp_path, MINIMAL))
    assert scenario.name == "tiny"
    assert [c.id for c in scenario.world.cups] == ["cup1", "cup2", "cup3", "cup4", "cup5"]
    assert scenario.demonstrator == "demonstrator"
    assert scenario.imitators == ["imitator"]
    assert scenario.condition_names() == ["gaze", "no-gaze"]


def test_every_builtin_scenario_loads():
    names = builtin_names()
    assert "cup-seriation" in names
    for name in names:
        assert load_scenario(name).name == name


BAD = [
    pytest.param(
        {"agents": {"imitator": {"role": "imitator", "stagee": "pot"}}},
        ["agents.imitator.stagee", "unknown key", "did you mean 'stage'"],
        id="misspelt-key",
    ),
    pytest.param({"colour_scheme": "dark"}, ["colour_scheme", "unknown key"], id="unknown-top-key"),
    pytest.param(
        {"timing": {"demonstration_s": "long"}},
        ["timing.demonstration_s", "valid number", "'long'"],
        id="wrong-type",
    ),
    pytest.param({"world": {"control_hz": 0}}, ["world.control_hz", "greater than or equal to 1"], id="zero-rate"),
    pytest.param({"world": {"control_hz": 70}}, ["world", "multiple of control_hz"], id="rate-not-divisor"),
    pytest.param(
        {"world": {"cups": [{"id": "cup1", "radius": -0.03, "height": 0.05, "colour": [1, 0, 0], "position": [0, 0]}]}},
        ["world.cups.0.radius", "greater than 0"],
        id="negative-size",
    ),
    pytest.param(
        {
            "world": {
                "cups": [
                    {"id": "cup1", "radius": 0.03, "height": 0.05, "colour": [1, 0, 0], "position": [0.9, 0.0]},
                    {"id": "cup2", "radius": 0.04, "height": 0.06, "colour": [0, 1, 0], "position": [0.0, 0.0]},
                ]
            }
        },
        ["cup1", "off the table"],
        id="off-the-table",
    ),
    pytest.param(
        {
            "world": {
                "cups": [
                    {"id": "cup1", "radius": 0.03, "height": 0.05, "colour": [1, 0, 0], "position": [0.0, 0.0]},
                    {"id": "cup2", "radius": 0.04, "height": 0.06, "colour": [0, 1, 0], "position": [0.02, 0.0]},
                ]
            }
        },
        ["cup1", "cup2", "overlap"],
        id="objects-inside-each-other",
    ),
    pytest.param(
        {"task": {"steps": [{"action": "place-into", "object": "cup9", "target": "cup2"}]}},
        ["task.steps.0", "unknown object 'cup9'"],
        id="unknown-object",
    ),
    pytest.param(
        {"task": {"steps": [{"action": "move", "object": "cup1"}]}},
        ["task.steps.0", "needs 'to'"],
        id="step-missing-argument",
    ),
    pytest.param({"default_conditions": ["scan"]}, ["default condition 'scan'"], id="unknown-default-condition"),
    pytest.param(
        {"conditions": {"gaze": {"agents": {"imitator": {"gaze_signall": True}}}}},
        ["conditions.gaze.agents.imitator.gaze_signall", "unknown key"],
        id="bad-condition-override",
    ),
    pytest.param({"seeds": [-1]}, ["seeds.0", "greater than or equal to 0"], id="negative-seed"),
    # names that become parts of paths: the scenario name's pattern, or a file lands anywhere
    pytest.param(
        {"conditions": {"../../../evil": {}}},
        ["conditions", "condition name '../../../evil'"],
        id="condition-name-climbs-out",
    ),
    pytest.param({"conditions": {"/tmp/x": {}}}, ["condition name '/tmp/x'"], id="condition-name-absolute"),
    pytest.param({"conditions": {"Gaze": {}}}, ["condition name 'Gaze'", "lowercase"], id="condition-name-case"),
    pytest.param({"name": "../up"}, ["name", "should match pattern"], id="scenario-name-climbs-out"),
    pytest.param({"condition": "../up"}, ["condition", "should match pattern"], id="resolved-condition-climbs-out"),
    pytest.param(
        {"agents": {"../imitator": {"role": "imitator"}}},
        ["agents", "agent name '../imitator'"],
        id="agent-name-climbs-out",
    ),
    pytest.param(
        {
            "world": {
                "humanoids": [
                    {"name": "demonstrator", "role": "demonstrator", "position": [-0.47, 0.0], "yaw_deg": 0},
                    {"name": "../imitator", "role": "imitator", "position": [0.47, 0.0], "yaw_deg": 180},
                ]
            }
        },
        ["world.humanoids.1.name", "should match pattern"],
        id="humanoid-name-climbs-out",
    ),
    pytest.param(
        {
            "world": {
                "humanoids": [
                    {"name": "demonstrator", "role": "demonstrator", "position": [-0.47, 0.0], "yaw_deg": 0},
                    {"name": "Imitator_1", "role": "imitator", "position": [0.47, 0.0], "yaw_deg": 180},
                ]
            }
        },
        ["world", "humanoid name 'Imitator_1'"],
        id="humanoid-name-case",
    ),
    pytest.param(
        {
            "world": {
                "cups": [
                    {"id": "-cup1", "radius": 0.03, "height": 0.05, "colour": [1, 0, 0], "position": [0.0, 0.1]},
                    {"id": "cup2", "radius": 0.04, "height": 0.06, "colour": [0, 1, 0], "position": [0.0, -0.1]},
                ]
            }
        },
        ["world", "object id '-cup1'"],
        id="object-id-leading-dash",
    ),
    pytest.param(
        {
            "world": {
                "blocks": [{"id": "Block_Red", "size": [0.05, 0.05, 0.05], "colour": [1, 0, 0], "position": [0.3, 0.3]}]
            }
        },
        ["world", "object id 'Block_Red'"],
        id="object-id-case",
    ),
    pytest.param(
        {"agents": {"imitator": {"attention": {"preset": ["gaze"]}}}},
        ["agents.imitator.attention.preset", "Input should be"],
        id="preset-not-a-name",
    ),
    pytest.param(  # 17 shapes in one body crashed pybullet (a segmentation fault) when the world was built
        {
            "world": {
                "cups": [
                    {
                        "id": "cup1",
                        "radius": 0.03,
                        "height": 0.05,
                        "colour": [1, 0, 0],
                        "position": [0.0, 0.1],
                        "wall_pieces": 16,
                    },
                ]
            }
        },
        ["world.cups.0.wall_pieces", "less than or equal to 15"],
        id="more-cup-pieces-than-pybullet-holds",
    ),
    pytest.param(
        {
            "world": {
                "toys": [
                    {
                        "id": "toy",
                        "position": [0.3, 0.3],
                        "parts": [
                            {"size": [0.01, 0.01, 0.01], "offset": [0.0, 0.0, 0.005 + 0.01 * k], "colour": [1, 0, 0]}
                            for k in range(17)
                        ],
                    }
                ]
            }
        },
        ["world.toys.0.parts", "at most 16 items"],
        id="more-toy-parts-than-pybullet-holds",
    ),
    # numbers past what the weight solver's linear program can hold (was a RuntimeError traceback)
    pytest.param(
        {"agents": {"imitator": {"attention": {"preset": "gaze", "constraint_gains": {"skin": 2**63}}}}},
        ["agents.imitator.attention.constraint_gains.skin", "less than or equal to 1000000"],
        id="constraint-gain-past-the-solver",
    ),
    pytest.param(
        {"agents": {"imitator": {"attention": {"preset": "gaze", "weight_budget": 1e300}}}},
        ["agents.imitator.attention.weight_budget", "less than or equal to 1000000"],
        id="weight-budget-past-the-solver",
    ),
    pytest.param(
        {"agents": {"imitator": {"perception": "blurry"}}},
        ["agents.imitator.perception", "'ideal' or 'acuity'", "'blurry'"],
        id="unknown-perception",
    ),
    pytest.param(
        {"agents": {"imitator": {"perception": "acuity", "acuity": {"foveal_radius_deg": -1}}}},
        ["agents.imitator.acuity.foveal_radius_deg", "greater than or equal to 0"],
        id="negative-foveal-radius",
    ),
    pytest.param(
        {"agents": {"imitator": {"acuity": {"e2_deg": 0}}}},
        ["agents.imitator.acuity.e2_deg", "greater than 0"],
        id="zero-e2",
    ),
    pytest.param(
        {"agents": {"imitator": {"acuity": {"foveal_radius": 3}}}},
        ["agents.imitator.acuity.foveal_radius", "unknown key", "did you mean 'foveal_radius_deg'"],
        id="misspelt-acuity-key",
    ),
    pytest.param(
        {"agents": {"imitator": {"attention": {"preset": "gaze", "gains": {"gaze": 1e300}}}}},
        ["agents.imitator.attention.gains.gaze", "less than or equal to 1000000"],
        id="unit-gain-past-the-sums",
    ),
]


@pytest.mark.parametrize(("change", "expected"), BAD)
def test_bad_input_names_file_field_and_reason(tmp_path, change, expected):
    path = write(tmp_path, with_change(change), "bad.yaml")
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    message = str(err.value)
    assert str(path) in message
    for part in expected:
        assert part in message, f"{part!r} not in:\n{message}"


def test_unknown_scenario_name_lists_the_known_ones():
    with pytest.raises(ScenarioError, match="unknown scenario 'cup-seriaton'") as err:
        load_scenario("cup-seriaton")
    assert "Did you mean 'cup-seriation'" in str(err.value)
    assert "cup-seriation" in str(err.value).split("Known scenarios:")[1]


def test_yaml_syntax_error_gives_line(tmp_path):
    path = write(tmp_path, "name: x\nagents: [unclosed\n", "broken.yaml")
    with pytest.raises(ScenarioError, match=r"broken.yaml: not valid YAML \(line \d+"):
        load_scenario(path)


def test_missing_file(tmp_path):
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_scenario(tmp_path / "nope.yaml")


def test_resolved_scenario_records_condition_and_seed_and_round_trips(tmp_path):
    base = load_scenario(write(tmp_path, MINIMAL))
    run = resolve(base, "no-gaze", 7)
    assert run.condition == "no-gaze" and run.seed == 7
    assert run.agents["imitator"].gaze_signal is False
    assert run.condition_names() == ["no-gaze"] and run.seeds == [7]
    again = load_scenario(write(tmp_path, to_yaml(run), "resolved.yaml"))
    assert again == run
    assert resolve(again, "no-gaze", 7) == run


def test_unknown_condition(tmp_path):
    base = load_scenario(write(tmp_path, MINIMAL))
    with pytest.raises(ScenarioError, match="unknown condition 'scan'"):
        resolve(base, "scan", 0)


def test_json_schema_exports_the_fields():
    schema = scenario_json_schema()
    assert {"name", "agents", "task", "world", "conditions", "seeds"} <= set(schema["properties"])


def test_a_condition_name_that_climbs_out_is_refused_at_resolve(tmp_path):
    # a scenario edited in code without validation is checked again when a run is resolved
    base = load_scenario(write(tmp_path, MINIMAL))
    sneaky = base.model_copy(update={"conditions": {**base.conditions, "../evil": {}}})
    with pytest.raises(ScenarioError, match="condition"):
        resolve(sneaky, "../evil", 0)


def test_a_scenario_file_that_is_not_utf8_text_is_a_one_line_error(tmp_path):
    latin1 = tmp_path / "latin1.yaml"
    latin1.write_bytes(MINIMAL.replace("tiny", "caf\xe9").encode("latin-1"))
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(bytes(range(256)))
    nul = tmp_path / "nul.yaml"
    nul.write_bytes(b"\x00\x01name: x\n")
    for path, reason in [
        (latin1, "not a UTF-8 text file (byte 10 is 0xe9)"),
        (binary, "not a UTF-8 text file (byte 128 is 0x80)"),
        (nul, "not valid YAML"),
    ]:
        with pytest.raises(ScenarioError) as err:
            load_scenario(path)
        message = str(err.value)
        assert message.startswith(f"{path}: ") and reason in message and "\n" not in message


BOMB = "".join(
    f"{name}: &{name} [{', '.join([f'*{prev}'] * 9) if prev else ', '.join(['x'] * 9)}]\n"
    for prev, name in zip([None, "a", "b", "c", "d", "e"], ["a", "b", "c", "d", "e", "f"])
)


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        pytest.param(BOMB, "expands to more than 100,000 values", id="alias-bomb"),
        pytest.param("[" * 3000 + "]" * 3000, "nested too deeply", id="deep-flow"),
        pytest.param("a: " + "[" * 60 + "]" * 60, "nested too deeply", id="deep-but-parsable"),
        pytest.param("a: &a [*a]\n", "nested too deeply", id="self-referencing"),
        pytest.param("!!python/object/apply:os.system ['echo hi']\n", "not valid YAML", id="python-tag"),
        pytest.param("a: 1\n" + "#" * 1_000_001, "at most 1,000,000", id="huge-file"),
    ],
)
def test_a_hostile_scenario_file_is_a_one_line_error(tmp_path, text, reason):
    path = write(tmp_path, text, "hostile.yaml")
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and reason in message and "\n" not in message


def test_anchors_and_aliases_of_a_normal_size_still_work(tmp_path):
    text = MINIMAL.replace("name: tiny", "name: &n tiny\ndescription: *n", 1)
    scenario = load_scenario(write(tmp_path, text))
    assert scenario.name == "tiny" and scenario.description == "tiny"


@pytest.mark.parametrize(
    ("extra", "reason"),
    [
        pytest.param("timing: {demonstration_s: 5}\n", "key 'timing' given twice", id="duplicate-key"),
        pytest.param("seeds: [9223372036854775808]\n", "seeds.0", id="seed-past-int64"),
    ],
)
def test_a_duplicate_key_or_an_oversized_seed_is_named(tmp_path, extra, reason):
    text = textwrap.dedent(MINIMAL) + "timing: {demonstration_s: 10}\n" + extra
    with pytest.raises(ScenarioError, match=reason):
        load_scenario(write(tmp_path, text))


@pytest.mark.parametrize("value", [".inf", ".nan", "1.0e+300"])
def test_an_endless_or_undefined_duration_is_refused(tmp_path, value):
    with pytest.raises(ScenarioError, match="timing.imitation_s"):
        load_scenario(write(tmp_path, textwrap.dedent(MINIMAL) + f"timing: {{imitation_s: {value}}}\n"))
