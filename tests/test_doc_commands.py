"""Every command of README.md and docs/*.md parses (--help-level): each tool's `parse(argv)`, the one its
`main` uses, takes the documented arguments without running anything (extraction: tests/doc_commands.py).

A documented command a tool now refuses (a renamed key, a removed value) fails here, naming the file,
the line and the tool's one-line error."""

import contextlib
import importlib
import importlib.util
import io
from functools import lru_cache
from pathlib import Path

import pytest

from doc_commands import NUMBER, Command, commands, markdown_files, strip_comment

ROOT = Path(__file__).resolve().parents[1]

HOOKS = {
    "run": "sim2d3d.run", "sweep": "sim2d3d.sweep.__main__", "export": "sim2d3d.export",
    "dataset": "sim2d3d.dataset.__main__", "compare": "sim2d3d.compare.__main__",
    "report": "sim2d3d.html_report.__main__", "html_report": "sim2d3d.html_report.__main__",
    "score": "sim2d3d.score.cli", "scenes": "sim2d3d.scenes", "doctor": "sim2d3d.doctor",
    "library": "sim2d3d.library.__main__", "perturb": "sim2d3d.perturb.__main__", "train.experiment": "sim2d3d.train.experiment.__main__",
    "train.experiment.grounding": "sim2d3d.train.experiment.grounding",
}
"""The module holding each tool's `parse` (`python -m sim2d3d.score` runs on import: its parser is in score.cli)."""


@lru_cache(maxsize=None)
def parser(tool: str):
    """The `parse(argv)` of a tool (`run`) or a script (`scripts/train_sft.py`)."""
    if tool.startswith("scripts/"):
        spec = importlib.util.spec_from_file_location(Path(tool).stem, ROOT / tool)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)  # scripts run their main under `if __name__ == "__main__"` only
    elif tool in HOOKS:
        module = importlib.import_module(HOOKS[tool])
    else:
        raise AssertionError(f"no parse hook for python -m sim2d3d.{tool}: add it to HOOKS")
    if not callable(getattr(module, "parse", None)):
        raise AssertionError(f"{tool} has no parse(argv)")
    return module.parse


def documented() -> list[Command]:
    return [c for p in markdown_files(ROOT) for c in commands(p, ROOT)[0]]


def _parses(cmd: Command) -> str:
    """"" when `cmd` parses, else why not (the tool's one-line error)."""
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            parser(cmd.tool)(list(cmd.argv))
    except SystemExit as e:  # argparse: --help exits 0, a bad option 2
        last = (err.getvalue().strip().splitlines() or [""])[-1]
        return "" if e.code in (0, None) else f"exit {e.code}: {last}"
    except Exception as e:  # noqa: BLE001 (the tool's usage error, whatever its class)
        return f"{type(e).__name__}: {e}"
    return ""


COMMANDS = documented()


def test_the_docs_hold_commands_of_every_tool():
    """The extraction finds the documented commands (an empty list would pass the test below vacuously)."""
    tools = {c.tool for c in COMMANDS}
    assert len(COMMANDS) >= 20, COMMANDS
    assert {"run", "sweep", "export", "dataset", "compare", "report", "score", "scenes"} <= tools, tools


@pytest.mark.parametrize("cmd", COMMANDS, ids=[f"{c.path}:{c.line}:{c.tool}" for c in COMMANDS])
def test_a_documented_command_parses(cmd, capsys):
    why = _parses(cmd)
    capsys.readouterr()  # --help text
    assert not why, f"{cmd.path}:{cmd.line}: {cmd.text.strip()}\n  -> {why}"


# --- the extraction itself ----------------------------------------------------------------------

SAMPLE = """
# Title `python -m sim2d3d.report` (a mention) and `python3 -m sim2d3d.run seed=3 out=o`
Its option (`python -m sim2d3d.score --convention auto`), a command (`python -m sim2d3d.score p.jsonl --gt a.json`)

```bash
.venv/bin/python -m sim2d3d.sweep scenes=all seeds=0:5 \\
    "policy.noise_px=[0,5]" out=DIR   # a comment
MUJOCO_GL=egl python3 -m sim2d3d.run scene=NAME seed=N && python3 scripts/train_sft.py model=m dataset=d
open out/report.html#scene=wipe_table
python -m pytest -q
python -m sim2d3d.compare A B [C ...] out=DIR
python -m sim2d3d.sweep ... out=x
python3 scripts/bench_sim_reward.py [generations=8] [workers=2]
python -m sim2d3d.run scene.<field>=V
python -m sim2d3d.sweep scenes=[a,b]|all
```

```python
python -m sim2d3d.run this=is_python
```
"""


def test_the_extraction_reads_blocks_continuations_chains_and_placeholders(tmp_path):
    md = tmp_path / "x.md"
    md.write_text(SAMPLE)
    found, skipped = commands(md)
    got = [(c.line, c.tool, c.argv, c.inline) for c in found]
    assert got == [
        (2, "run", ("seed=3", "out=o"), True),
        (3, "score", ("p.jsonl", "--gt", "a.json"), True),
        (6, "sweep", ("scenes=all", "seeds=0:5", "policy.noise_px=[0,5]", "out=DIR"), False),
        (8, "run", ("scene=wipe_table", f"seed={NUMBER}"), False),
        (8, "scripts/train_sft.py", ("model=m", "dataset=d"), False),
        (13, "scripts/bench_sim_reward.py", ("generations=8", "workers=2"), False),
    ]
    assert [(s.line, s.why) for s in skipped] == [(2, "names the tool"), (3, "names an option"),
                                                 (11, "[alternatives ...]"), (12, "elided (...)"),
                                                 (14, "a <placeholder>"), (15, "a|b choices")]


@pytest.mark.parametrize("line, kept", [("a b # c", "a b "), ("open r.html#x=1", "open r.html#x=1"),
                                        ("echo '# not' # yes", "echo '# not' "), ("# all", "")])
def test_comments_are_cut_at_a_hash_that_starts_a_word(line, kept):
    assert strip_comment(line) == kept


def test_a_refused_command_fails_with_the_tools_line():
    """The check can fail: a command a tool refuses gives its one-line error."""
    bad = [Command("x.md", 1, "run", ("sed=3",), "python -m sim2d3d.run sed=3"),
           Command("x.md", 2, "export", ("scene=press_button",), ""),
           Command("x.md", 3, "score", ("--protocl", "x"), ""),
           Command("x.md", 4, "scripts/train_grpo.py", ("model=m",), ""),
           Command("x.md", 5, "sweep", ("scenes=nope",), "")]
    whys = [_parses(c) for c in bad]
    assert all(whys), whys
    assert "did you mean seed=" in whys[0] and "scenes=press_button" in whys[1] and "dataset=" in whys[3]
