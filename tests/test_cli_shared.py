"""What run, sweep, export and dataset share on the command line (issue 22): one reader of scenes= /
seeds=, a key a tool does not take is one line with the nearest valid keys, a bad out= / answer= /
summarize folder is rc 2 and one line, rounds=auto, an answer with a lone surrogate is written.

Each bad line runs through the tool's `main(argv)` in this process: rc 2, one stderr line, no
traceback (any exception fails the test)."""

import json
import traceback
from pathlib import Path

import pytest

from sim2d3d.config import ConfigError, load_config
from sim2d3d.config.selection import MAX_SEEDS, parse_scenes, parse_seeds
from sim2d3d.tasks.registry import scene_names, task_class
from scene_sample import SCENES as SCENE_SAMPLE

from answers import FixedAnswer

SMALL = ["render.width=64", "render.height=64"]


def _main(tool: str):
    if tool == "run":
        from sim2d3d.run import main
    elif tool == "sweep":
        from sim2d3d.sweep.__main__ import main
    elif tool == "export":
        from sim2d3d.export import main
    else:
        from sim2d3d.dataset.__main__ import main
    return main


def _one_error_line(capsys, tool: str, argv: list) -> str:
    """Runs `tool`'s main(argv); asserts rc 2 and exactly one stderr line; returns that line."""
    try:
        rc = _main(tool)(argv)
    except SystemExit as e:
        rc = e.code
    except Exception:  # noqa: BLE001 (what `python -m` would print as a traceback)
        pytest.fail(traceback.format_exc())
    got = capsys.readouterr()
    lines = [ln for ln in got.err.splitlines() if ln.strip()]
    assert rc == 2, (rc, got.err[-2000:])
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in got.err, got.err
    return lines[0]


def _base(tool: str, out: Path) -> list:
    """A tool's smallest command line (a bad line wrongly accepted does little work)."""
    return {"run": [f"out={out}", "quiet=true"],
            "sweep": ["scenes=wipe_table", "seeds=0:1", "workers=1", "progress=false", "plots=false", f"out={out}"],
            "export": ["scenes=wipe_table", "seeds=0", *SMALL, f"out={out}"],
            "dataset": ["scenes=wipe_table", "seeds=0", "workers=1", "progress=false", *SMALL, f"out={out}"]}[tool]


def _with(base: list, args: list) -> list:
    given = {a.split("=", 1)[0] for a in args}
    return [a for a in base if a.split("=", 1)[0] not in given] + args


TOOLS = ("run", "sweep", "export", "dataset")


# --- one reader of scenes= / seeds= -------------------------------------------------------------

SEEDS = [("7", [7]), ("0:3", [0, 1, 2]), ("2:10:4", [2, 6]), ("[3,1,3]", [1, 3]), ("1,4", [1, 4]), ("1:30", list(range(1, 30)))]
SCENES = [("all", list(scene_names())), ("press_button", ["press_button"]),
          ("[open_door,wipe_table]", ["open_door", "wipe_table"]), ("open_door,wipe_table", ["open_door", "wipe_table"])]


@pytest.mark.parametrize("spec, seeds", SEEDS)
def test_export_sweep_and_dataset_read_seeds_the_same_way(spec, seeds, tmp_path):
    """`export seeds=a:b` / `seeds=N` was a raw OmegaConf ValidationError; now the sweep's forms, one parser."""
    from sim2d3d.dataset.config import make_plan as dataset_plan
    from sim2d3d.export import parse as export_parse
    from sim2d3d.sweep.config import make_plan as sweep_plan

    assert export_parse(["scenes=wipe_table", f"seeds={spec}"]).seeds == seeds
    assert sorted({s.seed for s in sweep_plan(["scenes=wipe_table", f"seeds={spec}"]).specs}) == seeds
    assert sorted({e.rel for e in dataset_plan(["scenes=wipe_table", f"seeds={spec}"]).episodes}) == seeds


@pytest.mark.parametrize("spec, scenes", SCENES)
def test_export_sweep_and_dataset_read_scenes_the_same_way(spec, scenes):
    from sim2d3d.dataset.config import make_plan as dataset_plan
    from sim2d3d.export import parse as export_parse
    from sim2d3d.sweep.config import make_plan as sweep_plan

    assert export_parse([f"scenes={spec}", "seeds=0"]).scenes == scenes
    assert list(dict.fromkeys(s.scene for s in sweep_plan([f"scenes={spec}", "seeds=0"]).specs)) == scenes
    assert list(dict.fromkeys(e.scene for e in dataset_plan([f"scenes={spec}", "seeds=0"]).episodes)) == scenes


@pytest.mark.parametrize("bad", ["", "-1", "abc", "5:2", "3:3", "0:5:0", "[]", "[0,-1]", "1.5", "true", "[[1]]", "1,x"])
def test_a_bad_seeds_value_is_one_line_naming_seeds(bad):
    with pytest.raises(ConfigError, match=r"^seeds: ") as e:
        parse_seeds(None if bad == "" else (json.loads(bad) if bad.startswith("[") else bad))
    assert "\n" not in str(e.value)


def test_a_huge_seed_range_is_refused_before_it_is_made():
    """`seeds=0:10**12` would build a list of 10**12 ints: counted first, refused in one line."""
    with pytest.raises(ConfigError, match="at most"):
        parse_seeds(f"0:{10 ** 12}")
    assert len(parse_seeds(f"0:{MAX_SEEDS}")) == MAX_SEEDS


@pytest.mark.parametrize("bad", ["nope", "", "[]", "[wipe_table,nope]", "5", "all,wipe_table"])
def test_a_bad_scenes_value_is_one_line_naming_the_registered_scenes(bad):
    spec = {"5": 5, "[]": [], "[wipe_table,nope]": ["wipe_table", "nope"]}.get(bad, bad)
    with pytest.raises(ConfigError, match=r"^scenes: ") as e:
        parse_scenes(spec)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("args, hint", [(["scene=press_button"], "scenes=press_button"), (["seed=3"], "seeds=3"),
                                        (["scene=press_button", "seed=3"], "scenes=press_button")])
def test_export_refuses_scene_and_seed_instead_of_exporting_the_default(capsys, tmp_path, args, hint):
    """`export scene=press_button seed=3` exported wipe_table seed 0 without a word."""
    line = _one_error_line(capsys, "export", _with(_base("export", tmp_path / "x"), args))
    assert hint in line
    assert not (tmp_path / "x" / "prompts.jsonl").exists()


def test_export_checks_scene_fields_against_every_exported_scene():
    from sim2d3d.export import parse as export_parse

    with pytest.raises(ConfigError, match="press_button"):
        export_parse(["scenes=press_button", "scene.towel_mass=1"])  # a field of wipe_table (the default scene) only
    assert export_parse(["scenes=press_button", "scene.n_buttons=[3,3]"]).scenes == ["press_button"]


# --- a key a tool does not take -----------------------------------------------------------------

TYPOS = [("sed=3", "seed"), ("rendr.width=64", "render.width="), ("noise_px=3", "policy.noise_px="),
         ("camera_jitter=true", "scene.camera_jitter=")]
TOOL_TYPOS = {"sweep": [("seedz=0:3", "seeds="), ("workerz=2", "workers="), ("ray.adress=auto", "ray.address=")],
              "export": [("scene=wipe_table", "scenes=wipe_table"), ("answer_out=a.jsonl", "answers_out=")],
              "dataset": [("splt=val", "split="), ("shard=5", "shard_size="), ("render.widht=64", "render.width=")],
              "run": [("rounds_=2", "rounds="), ("execution.dt=0.1", "execution.control_dt=")]}


def _typo_cases():
    for tool in TOOLS:
        typos = [t for t in TYPOS if not (tool == "dataset" and t[1] == "policy.noise_px=")] + TOOL_TYPOS[tool]
        for arg, guess in typos:
            yield pytest.param(tool, arg, guess, id=f"{tool}-{arg}")


@pytest.mark.parametrize("tool, arg, guess", list(_typo_cases()))
def test_an_unknown_key_is_one_short_line_with_the_nearest_keys(capsys, tmp_path, tool, arg, guess):
    """Was OmegaConf's message and ~60 valid keys (760 bytes); now the key and what it may have meant."""
    if tool == "sweep" and arg.startswith("sed="):
        guess = "seeds="
    line = _one_error_line(capsys, tool, _with(_base(tool, tmp_path / "o"), [arg]))
    assert arg.split("=", 1)[0] in line and guess in line and len(line) < 300, line


# --- files and folders named on the command line ------------------------------------------------


@pytest.mark.parametrize("tool", TOOLS)
@pytest.mark.parametrize("what", ["file", "empty", "under_a_file"])
def test_a_bad_out_is_rc2_and_one_line_in_every_tool(capsys, tmp_path, tool, what):
    """`out=` a file, or empty: a traceback in export and dataset before."""
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    out = {"file": str(a_file), "empty": "", "under_a_file": f"{a_file}/sub"}[what]
    line = _one_error_line(capsys, tool, _with(_base(tool, tmp_path / "o"), [f"out={out}"]))
    assert "out" in line
    assert a_file.read_text() == "x"


@pytest.mark.parametrize("answer, why", [("/nonexistent/prompts.jsonl", "no such file"), ("DIR", "is a folder"),
                                         ("", "empty"), ("NOTPROMPTS", "not a line of an exported prompts.jsonl")])
def test_export_answer_of_a_missing_or_wrong_file_is_one_line(capsys, tmp_path, answer, why):
    other = tmp_path / "other.jsonl"
    other.write_text('{"scene": "wipe_table"}\n')
    answer = {"DIR": str(tmp_path), "NOTPROMPTS": str(other)}.get(answer, answer)
    argv = [f"answer={answer}", "policy=openai", "policy.model=m", "policy.base_url=http://127.0.0.1:9/v1"]
    line = _one_error_line(capsys, "export", argv)
    assert why in line, line


@pytest.mark.parametrize("what", ["missing", "file", "no_records", "no_arg"])
def test_sweep_summarize_of_a_missing_folder_is_one_line(capsys, tmp_path, what):
    (tmp_path / "f").write_text("x")
    folder = {"missing": [str(tmp_path / "nope")], "file": [str(tmp_path / "f")], "no_records": [str(tmp_path)],
              "no_arg": []}[what]
    line = _one_error_line(capsys, "sweep", ["summarize", *folder])
    assert "summarize" in line


# --- an answer holding a lone UTF-16 surrogate --------------------------------------------------


@pytest.fixture(scope="module")
def exported(tmp_path_factory) -> Path:
    from sim2d3d.export import main as export_main

    out = tmp_path_factory.mktemp("export")
    assert export_main(["scenes=[wipe_table]", "seeds=[0]", *SMALL, f"out={out}"]) == 0
    return out / "prompts.jsonl"


@pytest.mark.parametrize("text", ["\ud83d", "ok \ud83d\ude00 then cut \udc00", "\ud800" * 3])
def test_an_answer_with_a_lone_surrogate_is_written_and_reads_back(exported, tmp_path, text):
    """What a cut `\\ud83d` escape in a model's JSON gives: UTF-8 cannot encode it, and the export aborted."""
    from sim2d3d.export import answer_prompts

    path = answer_prompts(exported, FixedAnswer(text), tmp_path / "answers.jsonl")
    rows = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]
    assert rows and all(r["answer"] == json.loads(json.dumps(text)) for r in rows)  # a paired surrogate reads as one


def test_export_answer_with_a_replayed_lone_surrogate_is_rc0(exported, tmp_path, capsys):
    """Through the command line: the answers file of a replay whose answer is a lone surrogate."""
    from sim2d3d.export import main as export_main

    replay = tmp_path / "replay.jsonl"
    rows = [dict(json.loads(line), answer="\ud83d") for line in exported.read_text(encoding="utf-8").splitlines()]
    replay.write_text("".join(json.dumps(r) + "\n" for r in rows), encoding="utf-8")
    out = tmp_path / "answers.jsonl"
    assert export_main([f"answer={exported}", "policy=replay", f"policy.replay_path={replay}",
                        f"answers_out={out}"]) == 0, capsys.readouterr().err
    assert [json.loads(line)["answer"] for line in out.read_text(encoding="utf-8").splitlines()] == ["\ud83d"] * len(rows)


# --- rounds=auto --------------------------------------------------------------------------------

MULTI = [n for n in scene_names() if task_class(n).min_rounds > 1]


def test_some_scene_needs_more_than_one_round():
    assert MULTI, "no multi-step scene registered: the rounds=auto tests below test nothing"


def _budget(scene: str) -> int:
    cls = task_class(scene)
    return cls.round_budget(cls.config_class())


@pytest.mark.parametrize("scene", SCENE_SAMPLE)
def test_rounds_default_to_the_scenes_min_rounds(scene):
    assert load_config([f"scene={scene}"]).rounds == _budget(scene) == task_class(scene).min_rounds
    assert load_config([f"scene={scene}", "rounds=auto"]).rounds == task_class(scene).min_rounds
    assert load_config([f"scene={scene}", "rounds=3"]).rounds == 3


@pytest.mark.parametrize("bad", ["0", "-1", "1.5", "many", "true"])
def test_a_bad_rounds_is_one_line(bad):
    with pytest.raises(ConfigError, match="^rounds"):
        load_config([f"rounds={bad}"])


def test_a_sweep_of_every_scene_runs_each_with_its_own_rounds():
    """`sweep scenes=all` ran every scene with rounds=1: 0% for both multi-step scenes."""
    from sim2d3d.sweep.config import make_plan
    from sim2d3d.sweep.runner import _run_configs

    plan = make_plan(["scenes=all", "seeds=0"])
    cfgs = _run_configs(plan.specs)
    assert {s.scene: cfgs[s.key].rounds for s in plan.specs} == {n: _budget(n) for n in scene_names()}
    assert plan.base_config["rounds"] == "auto"
    explicit = make_plan(["scenes=all", "seeds=0", "rounds=1"])
    assert {c.rounds for c in _run_configs(explicit.specs).values()} == {1}


def test_an_export_of_a_multi_step_scene_uses_its_rounds():
    from sim2d3d.export import episode_config, parse

    cfg = parse([f"scenes=[wipe_table,{MULTI[0]}]"])
    assert [episode_config(cfg, s, 0).rounds for s in cfg.scenes] == [1, task_class(MULTI[0]).min_rounds]


def test_an_oracle_sweep_of_a_multi_step_scene_succeeds_and_records_its_rounds(tmp_path):
    """End to end: the record and the summary show the rounds used."""
    from sim2d3d.sweep.runner import run_sweep

    res = run_sweep([f"scenes=[{MULTI[0]}]", "seeds=0:1", "workers=1", "progress=false", "plots=false",
                     "sample_images=0", f"out={tmp_path}"])
    (rec,) = res.records.values()
    assert rec.config["rounds"] == task_class(MULTI[0]).min_rounds and len(rec.rounds) >= 1
    assert rec.success, (rec.failure, rec.failure_detail)


def test_sim_reward_keeps_one_round_per_completion():
    """rounds=auto is the run's default; SimReward scores one completion as one round (as before)."""
    from sim2d3d.rewards.sim_rows import Settings

    st = Settings(()).get(MULTI[0], "default", ())
    assert load_config(list(st.overrides) + ["seed=0"]).rounds == 1
    assert load_config(list(Settings(("rounds=2",)).get(MULTI[0], "default", ()).overrides) + ["seed=0"]).rounds == 2


@pytest.mark.parametrize("args, key", [(["answer=PROMPTS", "scenes=all"], "scenes"), (["answer=PROMPTS", "seeds=3"], "seeds"),
                                       (["answer=PROMPTS", "out=o"], "out"), (["answers_out=a.jsonl"], "answers_out")])
def test_a_key_of_the_other_export_mode_is_an_error_not_ignored(capsys, tmp_path, args, key):
    prompts = tmp_path / "prompts.jsonl"
    prompts.write_text("")
    argv = [a.replace("PROMPTS", str(prompts)) for a in args] + ["policy=openai", "policy.model=m"]
    line = _one_error_line(capsys, "export", argv)
    assert line.startswith(f"error: {key}: ")


HOSTILE = ["=5", "a..b=1", "seeds={a:1}", "scenes={a:1}", "scene.colors={a:1}", "render={a:1}", "scene.=1",
           "render.width.x=1", "policy.=1"]


@pytest.mark.parametrize("tool", TOOLS)
@pytest.mark.parametrize("arg", HOSTILE)
def test_a_key_or_value_of_another_shape_is_one_line(capsys, tmp_path, tool, arg):
    """An empty key, a {mapping} for a list or a scalar field (OmegaConf's bare TypeError), a key below a leaf."""
    if tool == "run" and arg.startswith(("seeds=", "scenes=")):
        arg = arg.replace("seeds=", "seed=").replace("scenes=", "scene=")
    _one_error_line(capsys, tool, _with(_base(tool, tmp_path / "o"), [arg]))


def test_imports_of_another_shape_is_one_line(capsys, tmp_path):
    assert "imports" in _one_error_line(capsys, "sweep", _with(_base("sweep", tmp_path / "o"), ["imports={a:1}"]))


@pytest.mark.parametrize("content", ["[" * 100_000, "\x00\xff binary", '{"scene": "wipe_table", "messages": 5}'])
def test_export_answer_of_a_file_that_is_no_export_is_one_line(capsys, tmp_path, content):
    bad = tmp_path / "prompts.jsonl"
    bad.write_bytes(content.encode("latin-1"))
    line = _one_error_line(capsys, "export", [f"answer={bad}", "policy=openai", "policy.model=m"])
    assert str(bad) in line


@pytest.mark.parametrize("manifest", [b"[1, 2]", b"\xff\xfe not utf-8", b"[" * 100_000, b'{"swept_keys": 3}',
                                      b'{"swept_keys": [1]}', b"{"])
def test_sweep_summarize_of_a_broken_manifest_is_one_line(capsys, tmp_path, manifest):
    from sim2d3d.results import EpisodeResult

    rec = EpisodeResult(scene="wipe_table", seed=0, success=True, progress=1.0)
    (tmp_path / "episodes.jsonl").write_text(rec.to_json().replace("\n", "") + "\n")
    (tmp_path / "sweep.json").write_bytes(manifest)
    line = _one_error_line(capsys, "sweep", ["summarize", str(tmp_path)])
    assert "sweep.json" in line, line


@pytest.mark.parametrize("tool", ["library", "perturb"])
def test_a_small_tool_reads_its_keys_and_refuses_a_bare_word_or_an_unknown_key_in_one_line(tool):
    import importlib

    from sim2d3d.config.keys import key_values

    parse = importlib.import_module(f"sim2d3d.{tool}.__main__").parse
    for argv, says in ((["sheet"], "arguments are key=value ("),
                       (["shet=a.png"], f"not a key of python -m sim2d3d.{tool}; did you mean sheet=?")):
        with pytest.raises(ConfigError) as e:
            parse(argv)
        assert says in str(e.value) and "\n" not in str(e.value), str(e.value)
    assert key_values(["-h", "sheet=a=b.png", "--help"], ("sheet", "tile"), tool) == {"sheet": "a=b.png"}
