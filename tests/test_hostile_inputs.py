"""Hostile inputs across tools (the classes of issue 22 beyond its examples): a record, answer or
command line of any content is a classified result or one error line, never a traceback."""

import json

import pytest

from sim2d3d.results import EpisodeResult
from sim2d3d.results.read import read_jsonl


def _jsonl(path, rows) -> str:
    path.write_text("".join(r if isinstance(r, str) else json.dumps(r) + "\n" for r in rows))
    return str(path)


def test_the_parquet_table_takes_lone_surrogates_in_values_and_keys(tmp_path):
    """A record's string (a sweep key, an instruction typed as a non-UTF-8 byte, a dict key) may hold
    a lone surrogate; episodes.parquet stores it as U+FFFD instead of failing the summaries."""
    pq = pytest.importorskip("pyarrow.parquet")
    from sim2d3d.sweep.table import write_table

    rec = EpisodeResult("s", 1, success=True, key="s/\ud800", instruction="press \udcff",
                        attributes={"col\udc80": "x"}).to_dict()
    got = read_jsonl(_jsonl(tmp_path / "e.jsonl", [json.dumps(rec) + "\n"]))
    assert not got.skipped
    path = write_table(tmp_path, got.records)["episodes_parquet"]
    table = pq.read_table(path).to_pylist()[0]
    assert table["key"] == "s/\ufffd" and table["instruction"] == "press \ufffd"
    assert "attributes.col\ufffd" in table


NOT_UTF8 = b"\xff".decode("utf-8", "surrogateescape")  # what Python makes of a byte the locale cannot decode


def _tool_parsers():
    from sim2d3d.dataset.__main__ import parse as dataset
    from sim2d3d.export import parse as export
    from sim2d3d.run import parse as run
    from sim2d3d.sweep.__main__ import parse as sweep
    from sim2d3d.train.cli import parse as train_parse
    from sim2d3d.train.sft import SFTSettings

    return {"run": (run, ["scene=press_button"]), "sweep": (sweep, ["scenes=press_button", "seeds=0"]),
            "export": (export, ["scenes=press_button", "seeds=0"]), "dataset": (dataset, ["scenes=press_button", "seeds=0"]),
            "train": (lambda a: train_parse(a, SFTSettings, ("model", "dataset")), ["model=m", "dataset=d"])}


@pytest.mark.parametrize("tool", ["run", "sweep", "export", "dataset", "train"])
@pytest.mark.parametrize("item", [f"out=/tmp/{NOT_UTF8}x", f"sce{NOT_UTF8}ne=1", f"policy.preset={NOT_UTF8}"])
def test_a_non_utf8_argument_is_one_line_naming_it(tool, item):
    """A byte such as 0xff on the command line is a ConfigError before YAML sees it (a UnicodeEncodeError
    traceback from the YAML parser before)."""
    from sim2d3d.config import ConfigError

    parse, base = _tool_parsers()[tool]
    with pytest.raises(ConfigError) as e:
        parse(base + [item])
    msg = str(e.value)
    assert "not UTF-8" in msg and "\n" not in msg and (item.split("=")[0] + "=" in msg or "\\xff" in msg)
    msg.encode("utf-8")  # printable as it is


def test_images_are_read_and_written_by_a_non_utf8_path(tmp_path):
    """OpenCV's imread / imwrite crash the process on such a path (the report's thumbnails, out= of a
    folder with a 0xff byte): run in a child so that a crash fails the test instead of ending it."""
    import subprocess
    import sys

    code = ("import sys, numpy as np\n"
            "from pathlib import Path\n"
            "from sim2d3d.html_report.episodes import thumbnail\n"
            "from sim2d3d.report.overlay import write_png\n"
            "d = Path(sys.argv[1]) / (b'\\xff'.decode('utf-8', 'surrogateescape'))\n"
            "d.mkdir()\n"
            "write_png(d / 'a.png', np.zeros((20, 500, 3), np.uint8))\n"
            "assert thumbnail(d / 'a.png', d / 't' / 'a.jpg')\n"
            "assert not thumbnail(d / 'missing.png', d / 't' / 'b.jpg')\n")
    p = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]


def test_a_home_folder_of_no_user_is_one_line_in_every_path_check():
    """`~nosuchuser/x` makes Path.expanduser raise RuntimeError (a traceback in every tool before)."""
    from sim2d3d.config import ConfigError
    from sim2d3d.config.paths import in_dir, in_file, out_dir, out_file
    from sim2d3d.report.files import OutError, check_out

    bad = "~sim2d3d-no-such-user/x"
    for check in (out_dir, lambda v: out_file(v, "answers_out"), lambda v: in_file(v, "answer"),
                  lambda v: in_dir(v, "summarize", sep=" ")):
        with pytest.raises(ConfigError, match="no home folder"):
            check(bad)
    with pytest.raises(OutError, match="no home folder"):
        check_out(bad)


def test_replay_path_of_no_user_is_a_value_error():
    from types import SimpleNamespace

    from sim2d3d.policies.replay import ReplayPolicy

    with pytest.raises(ValueError, match="policy.replay_path=.*no home folder"):
        ReplayPolicy(SimpleNamespace(replay_path="~sim2d3d-no-such-user/a.jsonl", replay_check_hash=True))


def test_compare_names_a_symlink_loop_as_no_folder(tmp_path):
    from sim2d3d.compare.load import LoadError, load_runs

    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    with pytest.raises(LoadError, match="no such folder"):
        load_runs([tmp_path / "a", tmp_path / "b"])


@pytest.mark.parametrize("item, key", [
    ("rounds=1000000000000", "rounds"),  # ran for ever
    ("rounds=null", "rounds"),  # a traceback: a null skipped every value check
    ("render.width=100000", "render.width"),  # no GL framebuffer is that large: a MuJoCo FatalError traceback
    ("render.height=1000000000000", "render.height"),
    ("scene.n_distractors=1000000000000", "n_distractors"),  # placed for ever
    ("robot.path=/etc/passwd", "robot.path"),  # MuJoCo's own warning line, then the error
    ("scene=[a", "scene=[a"),  # YAML cannot read it: a yaml traceback in sweep and dataset
    ("seeds=:", "seeds=:"),
])
@pytest.mark.parametrize("tool", ["run", "sweep", "dataset"])
def test_a_huge_null_or_unreadable_value_is_one_line_naming_the_key(tool, item, key):
    from sim2d3d.config import ConfigError, check_files

    parse, base = _tool_parsers()[tool]
    if tool == "run" and item.startswith("seeds="):
        item, key = "seed=:", "seed"
    if tool != "run" and item.startswith("scene=["):
        item, key = "scenes=[a", "scenes=[a"
    if tool == "dataset" and item.startswith("rounds="):
        pytest.skip("a dataset asks one round")
    base = [b for b in base if b.split("=", 1)[0] != item.split("=", 1)[0]]  # each key once
    try:
        got = parse(base + [item])
        cfg = getattr(got, "base_config", None) or getattr(got, "config", None) or got
        check_files(cfg)
    except ConfigError as e:
        assert key in str(e) and "\n" not in str(e), str(e)
        return
    except ValueError as e:  # a plan that checks its scene fields when built
        assert key in str(e) and "\n" not in str(e), str(e)
        return
    pytest.fail(f"{tool} {item}: accepted")


@pytest.mark.parametrize("item, key", [("lr=nan", "lr"), ("lr=-1", "lr"), ("batch_size=0", "batch_size"),
                                       ("limit=0", "limit"), ("seed=-1", "seed"), ("logging_steps=0", "logging_steps")])
@pytest.mark.parametrize("script", ["sft", "grpo"])
def test_a_train_script_value_out_of_range_is_one_line_before_training(script, item, key, tmp_path):
    """Checked with the command line, not after minutes of loading a model (or never: lr=nan trained)."""
    from sim2d3d.config import ConfigError
    from sim2d3d.train.cli import parse
    from sim2d3d.train.grpo import GRPOSettings
    from sim2d3d.train.sft import SFTSettings

    schema = {"sft": SFTSettings, "grpo": GRPOSettings}[script]
    with pytest.raises(ConfigError, match=f"^{key}: expected"):
        parse(["model=m", "dataset=d", item], schema, ("model", "dataset"))
    (tmp_path / "f").write_text("x")
    with pytest.raises(ConfigError, match="is a file"):
        parse(["model=m", "dataset=d", f"out={tmp_path / 'f'}"], schema, ("model", "dataset"))
    assert parse(["model=m", "dataset=d"], schema, ("model", "dataset")).lr > 0


@pytest.mark.parametrize("item", ["num_generations=1000000000", "num_generations=1", "sim_backend=spark", "vllm_mode=x",
                                  "temperature=inf", "sim=-1", "format=nan", "sim_workers=1000000000", "sim_timeout_s=0",
                                  "max_completion_length=0", "beta=-0.1"])
def test_a_grpo_value_out_of_range_is_one_line(item):
    from sim2d3d.config import ConfigError
    from sim2d3d.train.cli import parse
    from sim2d3d.train.grpo import GRPOSettings

    with pytest.raises(ConfigError, match=f"^{item.split('=')[0]}: expected"):
        parse(["model=m", "dataset=d", item], GRPOSettings, ("model", "dataset"))


@pytest.mark.parametrize("content", [b"[]", b'"x"', b"null", b"1", b"\xff{", b"[" * 100000, "folder"])
def test_a_sweep_resumed_over_a_broken_sweep_json_is_one_line(tmp_path, content):
    """A manifest that is no JSON object (or a folder) was an AttributeError / IsADirectoryError traceback."""
    from sim2d3d.sweep.store import MANIFEST, EpisodeStore, ManifestMismatch

    if content == "folder":
        (tmp_path / MANIFEST).mkdir()
    else:
        (tmp_path / MANIFEST).write_bytes(content)
    with pytest.raises(ManifestMismatch, match="is not a sweep manifest") as e:
        EpisodeStore(tmp_path).check_manifest({"base_hash": "h", "base_config": {}})
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("field, value", [("complete", None), ("complete", "yes"), ("rows", "1"), ("rows", 10 ** 400),
                                          ("episodes", -1), ("files", "a.parquet"), ("files", [1]), ("skipped", None),
                                          ("skipped", float("inf"))])
def test_a_dataset_manifest_entry_of_the_wrong_type_is_one_line(tmp_path, field, value):
    """A resumed (or complete) split trusts its entry: a wrong type was a traceback (KeyError, TypeError)."""
    from sim2d3d.dataset.staging import MANIFEST, read_manifest

    entry = {"identity": {"split": "train", "format": "hf"}, "complete": True, "episodes": 1, "rows": 1,
             "files": ["data/train-00000-of-00001.parquet"], "skipped": []}
    (tmp_path / MANIFEST).write_text(json.dumps({"splits": {"train": {**entry, field: value}}}))
    with pytest.raises(ValueError, match=f"splits.train.{field}"):
        read_manifest(tmp_path)
    (tmp_path / MANIFEST).write_text(json.dumps({"splits": {"train": entry}}))
    assert read_manifest(tmp_path)["splits"]["train"] == entry
    (tmp_path / MANIFEST).unlink()
    (tmp_path / MANIFEST).mkdir()
    with pytest.raises(ValueError, match="not a dataset manifest"):
        read_manifest(tmp_path)


@pytest.mark.parametrize("content", [b"", b"\n\n"])
def test_an_empty_answers_file_is_missing_answers_not_a_crash(tmp_path, content):
    """No line gives no preset to compare with (an IndexError traceback before): each request is a
    `missing_answer` model error, as a file without the episode's line is."""
    from types import SimpleNamespace

    from sim2d3d.policies.replay import ReplayPolicy

    path = tmp_path / "answers.jsonl"
    path.write_bytes(content)
    policy = ReplayPolicy(SimpleNamespace(replay_path=str(path), replay_check_hash=True))
    req = SimpleNamespace(episode=("press_button", 0), round=1, prompt=SimpleNamespace(preset="default", asks="both"))
    (got,) = policy.respond([req])
    assert got.kind == "missing_answer"


@pytest.mark.parametrize("field", ["success", "progress", "invalid_reward", "error_reward", "timeout_s", "workers"])
@pytest.mark.parametrize("value", [10 ** 400, -10 ** 400, 10 ** 5000], ids=["1e400", "-1e400", "1e5000"])
def test_sim_reward_settings_beyond_any_float_are_one_value_error(field, value):
    """`math.isfinite(10**400)` raised OverflowError (and `repr` of a 5000-digit int a ValueError of its own)."""
    from sim2d3d.rewards.sim_config import SimRewardConfig

    with pytest.raises(ValueError, match=f"SimRewardConfig.{field} must be .*int of \\d+ bits"):
        SimRewardConfig.from_kwargs(**{field: value})


BIG, END = 10 ** 30, 2 ** 63  # (written as expressions: test_dataset scans this folder for literal seeds)


@pytest.mark.parametrize("tool, item", [("run", f"seed={BIG}"), ("run", f"seed={END}"), ("sweep", f"seeds=[{BIG}]"),
                                        ("sweep", f"seeds={END - 1}:{END + 1}"), ("export", f"seeds=[{END}]")])
def test_a_seed_no_record_holds_is_refused_before_the_episode(tool, item):
    """A seed >= 2**63 ran its episode, then failed when its record was checked (nothing written)."""
    from sim2d3d.config import ConfigError

    parse, base = _tool_parsers()[tool]
    with pytest.raises(ConfigError, match="2\\*\\*63"):
        parse([b for b in base if not b.startswith("seed")] + [item])


@pytest.mark.parametrize("tool, argv", [
    ("run", ["seed=0", "seed=1"]), ("run", ["policy=oracle", "policy.name=expert"]),
    ("sweep", ["seeds=0:2", "seeds=0:3"]), ("export", ["scenes=wipe_table", "scenes=open_drawer"]),
    ("dataset", ["preset=default", "preset=maniplvm_r1"]), ("compare", ["A", "B", "bootstrap=5", "bootstrap=6"]),
    ("report", ["A", "per_page=5", "per_page=6"]),
])
def test_a_key_given_twice_is_one_line(tmp_path, capsys, tool, argv):
    """`seed=0 seed=1` ran seed 1 silently (the last one won); which was meant is not for the tool to guess."""
    import importlib

    module = {"run": "sim2d3d.run", "sweep": "sim2d3d.sweep.__main__", "export": "sim2d3d.export",
              "dataset": "sim2d3d.dataset.__main__", "compare": "sim2d3d.compare.__main__",
              "report": "sim2d3d.html_report.__main__"}[tool]
    for d in ("A", "B"):
        (tmp_path / d).mkdir()
    argv = [str(tmp_path / a) if a in ("A", "B") else a for a in argv] + [f"out={tmp_path / 'out'}"]
    rc = importlib.import_module(module).main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "given twice" in err[0], err
    assert not (tmp_path / "out").exists()


def test_the_train_scripts_refuse_a_key_given_twice():
    from sim2d3d.config import ConfigError
    from sim2d3d.train.cli import parse
    from sim2d3d.train.sft import SFTSettings

    with pytest.raises(ConfigError, match="steps: given twice"):
        parse(["model=m", "dataset=d", "steps=1", "steps=2"], SFTSettings)
