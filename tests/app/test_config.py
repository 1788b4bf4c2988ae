"""Scenario configs: YAML files, --set overrides, and errors that name the field."""

import pytest

from apprentice.diagrams.config import ConfigError, dump_config, load_config, load_config_text


def test_defaults_are_the_papers():
    config = load_config()
    assert (config.runs, config.episodes) == (100, 100)
    assert (config.learner.alpha, config.learner.gamma, config.learner.epsilon) == (0.3, 0.9, 0.2)
    assert (config.teacher.feedback_probability, config.teacher.consistency) == (0.2, 0.9)
    assert [s.name for s in config.setups] == ["rl", "irl_pro1_1m", "irl_snowflake_1m"]


def test_scenario_file_then_overrides(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("runs: 7\nlearner: {epsilon: 0.1}\n")
    config = load_config(scenario, ["learner.epsilon=0.05", "seed=3"])
    assert (config.runs, config.learner.epsilon, config.seed) == (7, 0.05, 3)
    assert load_config_text(dump_config(config)) == config


@pytest.mark.parametrize(
    "override, message",
    [
        ("learner.alpha=1.5", "learner.alpha = 1.5"),
        ("teacher.consistency=-0.1", "teacher.consistency"),
        ("runs=0", "runs = 0"),
        ("learner.alphaa=0.1", "alphaa"),
        ("teacher.inconsistency=maybe", "teacher.inconsistency"),
        ("hearing.mode=telepathy", "hearing.mode"),
        ("runs=many", "runs=many"),
        ("setups=[{name: x, teacher: true, microphone: ub2, placement: 1m}]", "microphone"),
        ("nonsense", "section.field=value"),
    ],
)
def test_bad_values_name_the_field(override, message):
    with pytest.raises(ConfigError, match=message.replace("[", r"\[")):
        load_config(overrides=[override])


def test_missing_scenario_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "nope.yaml")


def test_unknown_setup_is_named():
    with pytest.raises(ConfigError, match="unknown set-up 'irl_ub2'"):
        load_config().setup("irl_ub2")
