"""`perturb=suite`: every implemented perturbation axis at every level against level 0, on the same seeds.

The suite is one swept key of its own, `perturb`, whose values are `none` (level 0: no axis perturbed)
and `AXIS:LEVEL` (that one axis at LEVEL 1..MAX_LEVEL, every other at 0). Each value sets the one
override `perturb.<axis>=LEVEL`, so level 0 is run once per seed and shared by every axis (1 + 3 x axes
episodes per seed and other swept setting, not a cartesian product of the axes), and an episode's key
reads `wipe_table/seed=3/perturb=sensor:2/policy.name=oracle`. `perturb=suite:camera,light` runs a
subset of the axes, `perturb=suite@3` (or `suite:camera,light@2,3`) a subset of the levels (level 0 is
always run): the same episodes, under the same keys, as the whole suite's. Which axes the suite holds never enters the base config (every `perturb.<axis>` is popped from
it), so a folder swept with `suite:sensor` resumes as `suite` and reuses its level-0 and sensor episodes.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

from sim2d3d.config import ConfigError
from sim2d3d.perturb.levels import AXES, MAX_LEVEL
from sim2d3d.perturb.registry import implemented

SUITE_KEY = "perturb"
"""The command-line key (`perturb=suite`) and the swept key its episodes carry."""

NONE = "none"
"""The suite value of level 0 (no axis perturbed)."""

LEVEL_KEYS = tuple(f"{SUITE_KEY}.{a}" for a in AXES)
"""The per-axis level keys the suite sets (and which may not be given beside it)."""

FORMS = ("perturb=suite (every implemented axis), perturb=suite:AXIS[,AXIS...] (a subset), either "
         "with @LEVEL[,LEVEL...] (those levels only, e.g. perturb=suite@3), "
         "or perturb.<axis>=LEVEL / perturb.<axis>=[0,1,2,3] (one axis)")


def _implemented_text() -> str:
    return ", ".join(implemented()) or "none yet"


def parse_levels(value: str, text: str) -> tuple[int, ...]:
    """The levels after `@` in `perturb=<value>` (ascending, each once, in 1..MAX_LEVEL); ConfigError."""
    parts = [p.strip() for p in text.split(",")]
    if not text.strip() or any(not p.isdigit() or not 1 <= int(p) <= MAX_LEVEL for p in parts):
        raise ConfigError(f"perturb={value}: levels after @ are integers in 1..{MAX_LEVEL} "
                          f"(level 0 is always run), got {text!r}; use {FORMS}")
    return tuple(sorted({int(p) for p in parts}))


def parse_suite_levels(value: str) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """(axes, levels) of `perturb=<value>`: `parse_suite` of the part before `@`, and the levels after
    it (every level 1..MAX_LEVEL without one)."""
    text, at, levels = str(value).strip().partition("@")
    axes = parse_suite(text)
    return axes, (parse_levels(value, levels) if at else tuple(range(1, MAX_LEVEL + 1)))


def parse_suite(value: str) -> tuple[str, ...]:
    """The axes of `perturb=<value>` (AXES order, each once); ConfigError (one line) naming the valid forms."""
    text = str(value).strip()
    head, sep, rest = text.partition(":")
    if head.strip() != "suite":
        raise ConfigError(f"perturb={value}: not a valid form; use {FORMS}")
    if not sep:
        axes = implemented()
        if not axes:
            raise ConfigError("perturb=suite: no perturbation axis is implemented yet")
        return axes
    names = [n.strip() for n in rest.split(",")]
    if not rest.strip() or any(not n for n in names):
        raise ConfigError(f"perturb={value}: an empty axis name; use {FORMS}")
    for n in names:
        if n not in AXES:
            raise ConfigError(f"perturb={value}: {n!r} is not an axis (axes: {', '.join(AXES)}); use {FORMS}")
        if n not in implemented():
            raise ConfigError(f"perturb={value}: axis {n!r} is not implemented (implemented: {_implemented_text()})")
    return tuple(a for a in AXES if a in names)


def suite_values(axes: Sequence[str], levels: Sequence[int] = tuple(range(1, MAX_LEVEL + 1))) -> tuple[str, ...]:
    """The suite's swept values: `none`, then `AXIS:LEVEL` for each axis and level (default 1..MAX_LEVEL)."""
    return (NONE,) + tuple(f"{a}:{k}" for a in axes for k in levels)


class Condition(NamedTuple):
    """What one suite value perturbs: the axis ("" for level 0) and its level."""

    axis: str
    level: int

    def overrides(self) -> list[str]:
        """The RunConfig override of this value ([] for level 0)."""
        return [f"{SUITE_KEY}.{self.axis}={self.level}"] if self.axis else []


def condition_of(value: str) -> Condition:
    """The Condition of a suite value (`none` or `AXIS:LEVEL`); ValueError for anything else."""
    if value == NONE:
        return Condition("", 0)
    axis, _, level = str(value).partition(":")
    if axis not in AXES or not level.isdigit() or not 1 <= int(level) <= MAX_LEVEL:
        raise ValueError(f"not a perturbation suite value: {value!r}")
    return Condition(axis, int(level))


class Suite(NamedTuple):
    """The suite asked for on a command line: its axes (None: no `perturb=` given) and the other items."""

    axes: tuple[str, ...] | None
    run_items: list
    levels: tuple[int, ...] = tuple(range(1, MAX_LEVEL + 1))


def take_suite(run_items: Sequence[tuple[str, str]]) -> Suite:
    """Takes `perturb=` out of the sweep's RunConfig items; with it, no `perturb.<axis>=` may be given
    (the suite sets every axis's level itself): a one-line ConfigError says so."""
    mine = [v for k, v in run_items if k == SUITE_KEY]
    rest = [(k, v) for k, v in run_items if k != SUITE_KEY]
    if not mine:
        return Suite(None, rest)
    axes, levels = parse_suite_levels(mine[-1])
    clash = [f"{k}={v}" for k, v in rest if k in LEVEL_KEYS]
    if clash:
        raise ConfigError(f"perturb={mine[-1]} sets every axis's level itself; leave out {', '.join(clash)} "
                          "(to sweep one axis alone: perturb.<axis>=[0,1,2,3] without perturb=suite)")
    return Suite(axes, rest, levels)


def expand(combos: Sequence[tuple[list, tuple]], axes: Sequence[str],
           levels: Sequence[int] = tuple(range(1, MAX_LEVEL + 1))) -> list[tuple[list, tuple]]:
    """Every combination of the other swept keys (`sweep.config._combos`) times the suite's values (of
    `levels`): its overrides plus the value's one `perturb.<axis>=LEVEL`, its swept values plus
    ("perturb", value)."""
    out = []
    for combo, swept in combos:
        for value in suite_values(axes, levels):
            out.append((list(combo) + condition_of(value).overrides(),
                        tuple(sorted(tuple(swept) + ((SUITE_KEY, value),)))))
    return out
