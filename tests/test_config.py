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
    assert d["robot"] == {"kind": "menagerie", "path": "/x", "look": "auto"}
    assert d["out"] == "outputs/wipe_table/seed3"


@pytest.mark.parametrize("bad, key, guess", [
    (["sed=3"], "sed", "did you mean seed="), (["noise_px=3"], "noise_px", "did you mean policy.noise_px="),
    (["rendr.width=3"], "rendr.width", "did you mean render.width="), (["seed=abc"], "seed", ""),
    (["novalue"], "novalue", ""), (["policy.nois_px=1"], "policy.nois_px", "policy.noise_px"),
    (["render=5"], "render", "render.width"), (["execution.dt=0.1"], "execution.dt", "execution.control_dt")])
def test_a_bad_override_is_one_short_line_naming_the_key_and_the_nearest_ones(bad, key, guess):
    """Not OmegaConf's message with every valid key (760 bytes): the key, and what it may have meant."""
    with pytest.raises(ConfigError) as e:
        load_config(bad)
    msg = str(e.value)
    assert "\n" not in msg and key in msg.split(":", 1)[0] + msg and len(msg) < 300, msg
    assert guess in msg, msg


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
