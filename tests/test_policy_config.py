"""One config section per policy adapter (`policy=NAME` picks it), `--help` per adapter, and the
scheduling traits a sweep reads without building a policy."""

import json
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from sim2d3d.config import POLICY_SECTIONS, ConfigError, OracleConfig, PolicyConfig, load_config, to_dict
from sim2d3d.export import ExportConfig, main as export_main
from sim2d3d.policies import POLICIES, Policy, PolicyTraits, make_policy, policy_traits
from sim2d3d.policies.base import register
from sim2d3d.policies.oracle import OraclePolicy
from sim2d3d.run import main as run_main
from sim2d3d.sweep.config import make_plan

ROOT = Path(__file__).resolve().parents[1]


def _policy(*overrides):
    return to_dict(load_config(list(overrides)))["policy"]


def _readme_commands(module: str) -> list[list[str]]:
    """The arguments of every `python3 -m <module> ...` line of README.md and docs/*.md (continuations joined)."""
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    text = "\n".join(p.read_text() for p in pages).replace("\\\n", " ")
    out = []
    for line in text.splitlines():
        m = re.search(rf"python3 -m {re.escape(module)} (.*)", line)
        if m:
            args = shlex.split(m.group(1), comments=True)
            out.append([a.replace("=...", "=placeholder") for a in args if a not in ("--help", "-h")])
    return out


def test_every_readme_command_still_parses():
    runs, exports = _readme_commands("sim2d3d.run"), _readme_commands("sim2d3d.export")
    assert len(runs) >= 5 and len(exports) >= 2
    for args in runs:
        load_config(args)
    for args in exports:
        load_config(args, schema=ExportConfig)
    openai = [a for a in runs if "policy=openai" in a and "policy.api_key_env=MY_KEY" in a][0]  # docs/models.md
    p = _policy(*openai)
    assert (p["name"], p["base_url"], p["model"], p["api_key_env"], p["concurrency"]) == \
        ("openai", "http://127.0.0.1:8000/v1", "qwen", "MY_KEY", 8)


def test_each_adapter_has_only_its_own_fields():
    oracle, hf, openai, replay = (_policy(f"policy={n}") for n in ("oracle", "hf", "openai", "replay"))
    common = {"preset": "default", "max_answer_chars": 100_000, "history": False}
    assert oracle == {"name": "oracle", **common, "noise_px": 0.0, "error": "none", "error_px": 0.0}
    assert replay == {"name": "replay", **common, "replay_path": "", "replay_check_hash": True}
    shared = {"name", "preset", "max_answer_chars", "history", "model", "max_new_tokens", "temperature", "top_p", "top_k", "sample_seed", "cache",
              "cache_dir"}
    assert set(hf) - shared == {"repetition_penalty", "device", "dtype", "attn_implementation", "batch_size",
                                "min_pixels", "max_pixels", "trust_remote_code"}
    assert set(openai) - shared == {"base_url", "api_key_env", "concurrency", "timeout_s", "max_retries", "backoff_s",
                                    "backoff_max_s", "max_response_bytes", "retry_after_max_s"}
    assert hf["batch_size"] == 8 and openai["concurrency"] == 4 and hf["name"] == "hf"
    # the generation / cache settings are the same fields for both model adapters
    for name in ("hf", "openai"):
        p = _policy(f"policy={name}", "policy.temperature=0.5", "policy.cache_dir=/c", "policy.preset=maniplvm_r1")
        assert (p["temperature"], p["cache_dir"], p["preset"]) == (0.5, "/c", "maniplvm_r1")


@pytest.mark.parametrize("argv,chosen,owner", [
    (["policy=oracle", "policy.base_url=x"], "oracle", "openai"),
    (["policy.base_url=x"], "oracle", "openai"),  # the default policy
    (["policy=hf", "policy.noise_px=1"], "hf", "oracle"),
    (["policy=openai", "policy.batch_size=4"], "openai", "hf"),
    (["policy=replay", "policy.model=m"], "replay", "hf"),
    (["policy.noise_px=1", "policy=openai"], "openai", "oracle"),  # the pick applies to every policy.* key
])
def test_another_adapters_field_is_a_one_line_error(argv, chosen, owner):
    with pytest.raises(ConfigError) as e:
        load_config(argv)
    msg = str(e.value)
    assert "\n" not in msg and f"is not a field of policy={chosen}" in msg and f"policy={owner}" in msg
    valid = re.search(rf"valid keys of policy={chosen}: ([^(]*)", msg).group(1)
    expected = [f"policy.{k}" for k in _policy(f"policy={chosen}") if k != "name"]
    assert valid.strip().split(", ") == expected
    # the command line says the same, with exit status 2
    assert run_main(argv) == 2


def test_unknown_field_names_the_valid_ones():
    with pytest.raises(ConfigError, match=r"policy.nois_px is not a field of policy=oracle; .*policy.noise_px"):
        load_config(["policy.nois_px=1"])


def test_group_switching_last_pick_wins_and_name_is_the_same_key():
    assert _policy("policy=openai", "policy=oracle", "policy.noise_px=3") == \
        {"name": "oracle", "preset": "default", "max_answer_chars": 100_000, "history": False, "noise_px": 3.0, "error": "none",
         "error_px": 0.0}
    assert _policy("policy.name=replay", "policy.replay_path=a.jsonl")["replay_path"] == "a.jsonl"
    assert _policy("policy.concurrency=2", "policy=openai")["concurrency"] == 2  # order does not matter
    with pytest.raises(ConfigError, match="one policy name"):
        load_config(["policy=[oracle,hf]"])


def test_result_json_records_the_chosen_adapters_fields(tmp_path):
    assert run_main(["seed=0", "policy.noise_px=2", "quiet=true", f"out={tmp_path}"]) == 0
    rec = json.loads((tmp_path / "result.json").read_text())
    assert rec["config"]["policy"] == {"name": "oracle", "preset": "default", "max_answer_chars": 100_000, "history": False,
                                       "noise_px": 2.0, "error": "none", "error_px": 0.0}


def _help(main, *argv) -> str:
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["--help", *argv]) == 0
    return buf.getvalue()


@pytest.mark.parametrize("name,own,foreign", [
    ("oracle", ["noise_px"], ["base_url", "batch_size", "replay_path", "model"]),
    ("openai", ["base_url", "concurrency", "model", "temperature"], ["noise_px", "batch_size", "replay_path"]),
    ("hf", ["batch_size", "device", "model", "temperature"], ["noise_px", "base_url", "replay_path"]),
    ("replay", ["replay_path", "replay_check_hash"], ["noise_px", "base_url", "batch_size", "model"]),
])
def test_help_shows_only_the_chosen_adapters_fields(name, own, foreign):
    for text in (_help(run_main, f"policy={name}"), _help(export_main, f"policy={name}")):
        policy_block = re.search(r"^policy:\n((?:  .*\n)+)", text, re.M).group(1)
        keys = re.findall(r"^  (\w+):", policy_block, re.M)
        assert keys == list(_policy(f"policy={name}")) and f"name: {name}" in policy_block
        assert all(k in keys for k in own) and not any(k in keys for k in foreign)
        assert f"policy={name}" in text  # the section's own description
    assert "noise_px" in _help(run_main) and "base_url" not in _help(run_main)  # default: the oracle


def test_traits_come_from_the_class_and_config_without_building():
    assert policy_traits(load_config([]).policy) == PolicyTraits("oracle", True, True, 1, 1)
    assert policy_traits(load_config(["policy=replay"]).policy) == PolicyTraits("replay", False, True, 1, 1)
    # no model given: building would fail, reading the traits does not
    assert policy_traits(load_config(["policy=openai", "policy.concurrency=8"]).policy) == \
        PolicyTraits("openai", False, False, 1, 8)
    cfg = load_config(["policy=hf", "policy.batch_size=4"]).policy
    assert policy_traits(cfg) == PolicyTraits("hf", False, False, 4, 1)
    with pytest.raises(ValueError, match="policy.model"):
        make_policy(cfg)
    with pytest.raises(ValueError, match=r"not one of .*'openai'"):
        policy_traits(load_config(["policy=nope"]).policy)


def test_traits_of_hf_do_not_import_torch():
    code = ("import sys; from sim2d3d.config import load_config; from sim2d3d.policies import policy_traits; "
            "t = policy_traits(load_config(['policy=hf', 'policy.model=/nonexistent']).policy); "
            "print(t.batch_size, 'torch' in sys.modules, 'transformers' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    assert out.split() == ["8", "False", "False"]


@dataclass
class _EchoConfig(PolicyConfig):
    """`policy=test_echo`: says `word`."""

    word: str = "hello"
    batch_size: int = 3


def test_a_plugin_brings_its_section_and_traits(monkeypatch):
    for name in ("test_echo", "test_flaky_oracle", "test_remote"):
        monkeypatch.setitem(POLICIES, name, None)  # removed again after the test
        monkeypatch.setitem(POLICY_SECTIONS, name, None)

    @register("test_echo", config=_EchoConfig)
    class Echo(Policy):
        runs_in_worker = True

        def __init__(self, cfg):
            self.word = cfg.word

        @classmethod
        def traits(cls, cfg):
            return super().traits(cfg)._replace(batch_size=int(cfg.batch_size))

        def respond(self, requests):
            return [self.word] * len(requests)

    @register("test_flaky_oracle")
    class Flaky(OraclePolicy):
        pass

    @register("test_remote")
    class Remote(Policy):
        concurrency = 6

        def respond(self, requests):
            return []

    cfg = load_config(["policy=test_echo", "policy.word=hi", "policy.batch_size=5"])
    assert to_dict(cfg)["policy"] == {"name": "test_echo", "preset": "default", "max_answer_chars": 100_000, "history": False,
                                      "word": "hi", "batch_size": 5}
    assert make_policy(cfg.policy).word == "hi"
    assert policy_traits(cfg.policy) == PolicyTraits("test_echo", False, True, 5, 1)
    # a subclass of the oracle takes the oracle's section and needs the ground truth (so: in the worker)
    flaky = load_config(["policy=test_flaky_oracle", "policy.noise_px=4"]).policy
    assert Flaky.config_section is OracleConfig and make_policy(flaky).noise_px == 4.0
    assert policy_traits(flaky) == PolicyTraits("test_flaky_oracle", True, True, 1, 1)
    assert policy_traits(load_config(["policy=test_remote"]).policy) == PolicyTraits("test_remote", False, False, 1, 6)
    with pytest.raises(ConfigError, match="policy.word is not a field of policy=test_remote"):
        load_config(["policy=test_remote", "policy.word=x"])
    with pytest.raises(TypeError, match="PolicyConfig dataclass"):
        register("test_echo", config=dict)(Echo)


def test_a_sweep_over_policy_names_and_adapter_fields(tmp_path):
    plan = make_plan(["scenes=[wipe_table]", "seeds=0:2", "policy=[oracle,replay]", f"out={tmp_path}"])
    assert plan.swept_keys == ("policy.name",)
    names = sorted({load_config(list(s.overrides)).policy.name for s in plan.specs})
    assert names == ["oracle", "replay"] and len(plan.specs) == 4
    plan = make_plan(["scenes=[wipe_table]", "seeds=0:1", "policy.noise_px=[0,5]", f"out={tmp_path}"])
    assert sorted(load_config(list(s.overrides)).policy.noise_px for s in plan.specs) == [0.0, 5.0]
    with pytest.raises(ConfigError, match="not a field of policy=oracle"):
        make_plan(["scenes=[wipe_table]", "seeds=0:1", "policy.base_url=[a,b]", f"out={tmp_path}"])


def test_a_sweep_over_policies_keeps_each_adapters_own_fields(tmp_path):
    answers = tmp_path / "answers.jsonl"
    plan = make_plan(["scenes=[wipe_table]", "seeds=0:1", "policy=[oracle,replay]", f"policy.replay_path={answers}",
                      "policy.noise_px=[0,5]", "policy.preset=maniplvm_r1", f"out={tmp_path}"])
    got = sorted((c.policy.name, c.policy.get("noise_px"), c.policy.get("replay_path"), c.policy.preset)
                 for c in (load_config(list(s.overrides)) for s in plan.specs))
    assert got == [("oracle", 0.0, None, "maniplvm_r1"), ("oracle", 5.0, None, "maniplvm_r1"),
                   ("replay", None, str(answers), "maniplvm_r1")]
    for bad in (["policy=[oracle,replay]", "policy.base_url=x"], ["policy=[oracle,replay]", "policy.concurrency=[1,2]"]):
        with pytest.raises(ConfigError, match="a field of none of the swept policies"):
            make_plan(["scenes=[wipe_table]", "seeds=0:1", *bad, f"out={tmp_path}"])
