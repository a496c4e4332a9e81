"""The commands of the project's markdown (README.md, docs/*.md), as argument lists a tool's `parse` takes.

A command is `python -m sim2d3d.<tool> ...`, `python3 ...`, `.venv/bin/python ...` or `python scripts/<name>.py
...`, in a fenced code block (not a python / json / yaml one) or an inline code span. Line continuations
are joined, `# comments` dropped (a `#` inside a word, `report.html#scene=x`, stays), commands chained
with `&&`, `||`, `;` or `|` are split. Usage lines are not commands and are left out, each with its
reason: `...` (something elided), `<placeholder>`, `[A ...]` alternatives, `a|b` choices, or an inline
span that only names a tool (`python -m sim2d3d.report`, no arguments) or an option of it
(`python -m sim2d3d.score --convention auto`, no input). Fenced commands are always checked whole. What is
kept: `[key=value]` (an optional argument, checked as given) and placeholder values (`out=DIR`,
`seed=N`, `scene=NAME`), replaced by a value of that kind.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path
from typing import Iterator, NamedTuple

SHELL_LANGS = ("", "bash", "sh", "shell", "console", "zsh", "text")
"""Fenced blocks read for commands (others: python, json, yaml, ... hold no command lines)."""

PLACEHOLDER_VALUES = {"scene": "wipe_table", "scenes": "wipe_table", "policy": "oracle", "preset": "default",
                      "robot": "ours", "split": "train", "format": "hf", "backend": "local"}
"""A value that is a placeholder (`scene=NAME`), replaced by a valid one of its key."""
NUMERIC_PLACEHOLDERS = {"N", "K", "S", "M", "W", "H", "I", "J", "SEED", "STEPS"}
"""Placeholder values of numeric keys (`seed=N`, `workers=N`), replaced by a number that fits any of them."""
NUMBER = "64"  # >= every minimum (render.width >= 64, rounds >= 1, workers >= 0)

_FENCE = re.compile(r"^(\s*)(```+|~~~+)\s*([\w+-]*)")
_SPAN = re.compile(r"(?<!`)`([^`\n]+)`(?!`)")
_PROGRAM = re.compile(r"^(?:\S*/)?python(?:3(?:\.\d+)?)?$")
_CAPS = re.compile(r"^[A-Z][A-Z0-9_]*$")
_OPERATORS = {"&&", "||", ";", "|", "&"}


class Command(NamedTuple):
    """One command of a markdown file: where it is, the tool (`run`, `scripts/train_sft.py`), its arguments."""

    path: str
    line: int
    tool: str
    argv: tuple
    text: str
    inline: bool = False  # from an inline code span (prose), not a fenced block


class Skipped(NamedTuple):
    """A usage line, not a command: where, why, its text."""

    path: str
    line: int
    why: str
    text: str


def strip_comment(line: str) -> str:
    """`line` without its shell comment: a `#` at the start or after a space, outside quotes."""
    quote = None
    for i, ch in enumerate(line):
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i]
    return line


def _shell_lines(text: str) -> Iterator[tuple[int, str, bool]]:
    """(line number, logical line, inline?) of every shell-like fenced block and inline code span of `text`."""
    lines = text.splitlines()
    fence, lang, pending, start = None, "", "", 0
    for no, raw in enumerate(lines, 1):
        m = _FENCE.match(raw)
        if fence is None and m:
            fence, lang = m[2], m[3].lower()
            continue
        if fence is not None:
            if raw.strip().startswith(fence[:3]) and raw.strip().strip(fence[0]) == "":
                fence = None
                continue
            if lang not in SHELL_LANGS:
                continue
            body = strip_comment(re.sub(r"^\s*\$\s+", "", raw)).rstrip()
            if not pending:
                start = no
            if body.endswith("\\"):
                pending += body[:-1] + " "
                continue
            yield start, pending + body, False
            pending = ""
            continue
        for span in _SPAN.finditer(raw):  # inline code: `python -m sim2d3d.run scene=x`
            yield no, span[1], True


def _usage(tokens: list[str]) -> str:
    """Why `tokens` are a usage line rather than a command ("" when they are a command)."""
    for t in tokens:
        if t in ("...", "…") or t.endswith("...") and "=" not in t:
            return "elided (...)"
        if "<" in t and ">" in t:
            return "a <placeholder>"
        if t.startswith("[") and not (t.endswith("]") and "=" in t):
            return "[alternatives ...]"
        if "|" in t:
            return "a|b choices"
    return ""


def _mention(args: list[str]) -> str:
    """Why an inline span is a mention in prose rather than a command ("" when it is a command): it
    names the tool (no arguments) or one of its options (`score --convention auto`, no input given)."""
    if not args:
        return "names the tool"
    if args[0].startswith("--") and not any("=" in a or "/" in a or "." in a for a in args):
        return "names an option"
    return ""


def _argument(token: str) -> str:
    """`token` as a command would have it: `[key=value]` unwrapped, a placeholder value replaced."""
    if token.startswith("[") and token.endswith("]") and "=" in token:
        token = token[1:-1]
    key, eq, value = token.partition("=")
    if not eq:
        return token
    if value in ("...", "…"):
        return f"{key}=x"
    if _CAPS.match(value):
        bare = key.lstrip("+").rsplit(".", 1)[-1]
        if key in PLACEHOLDER_VALUES:
            return f"{key}={PLACEHOLDER_VALUES[key]}"
        if value in NUMERIC_PLACEHOLDERS or bare in ("seed", "seeds", "workers", "rounds", "steps"):
            return f"{key}={NUMBER}"
    return token


def _tool(tokens: list[str]) -> tuple[str, list[str]] | None:
    """(tool, arguments) of one simple command, or None when it runs no sim2d3d tool or script."""
    while tokens and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", tokens[0]):  # MUJOCO_GL=egl python ...
        tokens = tokens[1:]
    if not tokens or not _PROGRAM.match(tokens[0]):
        return None
    rest = tokens[1:]
    if len(rest) >= 2 and rest[0] == "-m" and rest[1].startswith("sim2d3d."):
        return rest[1][len("sim2d3d."):], rest[2:]
    if rest and re.match(r"^(?:\./)?scripts/[\w-]+\.py$", rest[0]):
        return rest[0].removeprefix("./"), rest[1:]
    return None


def commands(path: Path, root: Path | None = None) -> tuple[list[Command], list[Skipped]]:
    """The commands of the markdown file `path`, and the usage lines left out (with why)."""
    name = str(path.relative_to(root)) if root else str(path)
    found, skipped = [], []
    for no, line, inline in _shell_lines(path.read_text(encoding="utf-8")):
        try:
            tokens = shlex.split(line)
        except ValueError as e:  # an unclosed quote: prose in backticks, not a command
            if re.search(r"python\S*\s", line):
                skipped.append(Skipped(name, no, f"not shell words ({e})", line))
            continue
        chunk: list[str] = []
        for t in tokens + [";"]:
            if t in _OPERATORS or t.endswith(";") and t != ";":
                if t.endswith(";") and t != ";":
                    chunk.append(t[:-1])
                hit = _tool(chunk)
                if hit is not None:
                    why = _usage(hit[1]) or (_mention(hit[1]) if inline else "")
                    if why:
                        skipped.append(Skipped(name, no, why, line))
                    else:
                        found.append(Command(name, no, hit[0], tuple(_argument(a) for a in hit[1]), line, inline))
                chunk = []
            else:
                chunk.append(t)
    return found, skipped


def markdown_files(root: Path) -> list[Path]:
    """README.md and docs/*.md (sorted)."""
    return [p for p in [root / "README.md", *sorted((root / "docs").glob("*.md"))] if p.is_file()]
