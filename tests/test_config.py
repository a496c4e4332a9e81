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
    assert d["robot"] == {"kind": "menagerie", "path": "/x", "look": "plain"}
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


@pytest.mark.parametrize("override, key", [
    ("seed=-1", "seed"), ("render.width=0", "render.width"), ("render.height=8", "render.height"),
    ("render.width=-640", "render.width"), ("execution.control_dt=0", "execution.control_dt"),
    ("execution.control_dt=-0.02", "execution.control_dt"), ("execution.control_dt=nan", "execution.control_dt"),
    ("execution.reach_tol_m=0", "execution.reach_tol_m"), ("execution.reach_tol_m=-1", "execution.reach_tol_m"),
    ("video_fps=0", "video_fps"), ("video_fps=-25", "video_fps"),
])
def test_out_of_range_values_name_the_key_and_the_valid_range(override, key):
    with pytest.raises(ConfigError) as e:
        load_config([override])
    msg = str(e.value)
    value = override.split("=", 1)[1]
    assert msg.startswith(f"{key}: expected ") and "\n" not in msg
    assert msg.endswith((f"got {value}", f"got {float(value)}"))


def test_in_range_values_pass():
    from sim2d3d.config.sections import MIN_IMAGE_PX

    cfg = load_config(["seed=0", f"render.width={MIN_IMAGE_PX}", f"render.height={MIN_IMAGE_PX}",
                       "execution.control_dt=0.001", "execution.reach_tol_m=1e-4", "video_fps=1"])
    assert (cfg.render.width, cfg.execution.control_dt, cfg.video_fps) == (MIN_IMAGE_PX, 0.001, 1)
