import pytest

from sim2d3d.config import ConfigError, load_config, to_dict


def test_defaults_are_the_embedded_demo():
    cfg = load_config([])
    assert cfg.scene == "wipe_table" and cfg.policy.name == "oracle" and cfg.seed == 0
    assert cfg.out == "outputs/wipe_table/seed0"


def test_group_shorthand_and_dotted_overrides():
    cfg = load_config(["seed=3", "policy=oracle", "policy.noise_px=5", "video=true", "robot=menagerie", "robot.path=/x"])
    d = to_dict(cfg)
    assert d["seed"] == 3 and d["policy"]["noise_px"] == 5.0 and d["video"] is True
    assert d["robot"] == {"kind": "menagerie", "path": "/x"}
    assert d["out"] == "outputs/wipe_table/seed3"


@pytest.mark.parametrize("bad", [["sed=3"], ["seed=abc"], ["novalue"], ["policy.nois_px=1"]])
def test_bad_overrides_name_the_valid_keys(bad):
    with pytest.raises(ConfigError) as e:
        load_config(bad)
    if "=" in bad[0]:
        assert "valid keys" in str(e.value) and "policy.noise_px" in str(e.value)


def test_base60_looking_values_stay_text():
    """YAML 1.1 reads `1:30` as 90: an int field rejects it (naming the key), a string keeps it."""
    with pytest.raises(ConfigError, match="seed"):
        load_config(["seed=1:30"])
    assert load_config(["out=1:30"]).out == "1:30"
