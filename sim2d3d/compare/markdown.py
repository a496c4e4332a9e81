"""compare.md: the comparison for a person: runs, flags, one verdict per scene and pair, the tables."""

from __future__ import annotations

import json
import math
import re
from typing import Sequence

from sim2d3d.compare.analysis import ALPHA, Comparison, agreement_of
from sim2d3d.compare.check import Flag, policy_differences
from sim2d3d.compare.load import Run
from sim2d3d.compare.pair import identity_text
from sim2d3d.compare.retest import RetestRow
from sim2d3d.metrics.registry import registered

LIST_MAX = 50  # episodes listed per run and kind in the markdown (compare.csv lists them all)


def _f(v, digits=3) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{v:.{digits}g}" if abs(v) >= 1000 else f"{v:.{digits}f}"


def _ci(v, lo, hi, sign="") -> str:
    return "–" if v is None or math.isnan(v) else f"{v:{sign}.3f} [{lo:{sign}.3f}, {hi:{sign}.3f}]"


MD_SPECIAL = re.compile(r"([\\|`*<>])")


def cell(text: str) -> str:
    """`text` as one markdown table cell that shows it as it is: `|`, `\\`, backticks, `*`, `<`, `>`
    backslash-escaped, line breaks as spaces (GFM: an escaped `|` is part of the cell)."""
    return MD_SPECIAL.sub(r"\\\1", " ".join(str(text).splitlines()))


def _table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    return (["| " + " | ".join(cell(h) for h in head) + " |", "|" + "---|" * len(head)]
            + ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows])


def runs_section(runs: Sequence[Run], cmp: Comparison, folders: Sequence[str] | None = None) -> list[str]:
    """The runs table; `folders`: how each run's folder is written (default: its path as given)."""
    p = cmp.pairing
    folders = [str(r.path) for r in runs] if folders is None else folders
    rows = [[r.name, f, str(len(r.records)), str(len(p.records[r.name])), str(len(p.unpaired[r.name])),
             str(len(p.duplicates[r.name])), json.dumps(r.versions()[0], sort_keys=True)] for r, f in zip(runs, folders)]
    head = ["run", "folder", "episodes", "matched", "unpaired", "duplicates", "versions"]
    lines = ["## Runs", ""] + _table(head, rows)
    keys = ", ".join(p.keys) or "none"
    lines += ["", f"Episodes are paired by (scene, seed, swept setting); swept keys in the identity: {keys}."]
    diff = policy_differences(runs)
    if diff:
        lines += ["", "Policy settings that differ:", ""]
        lines += [f"- `{k}`: " + ", ".join(f"{n} = {json.dumps(v, default=str)}" for n, v in zip(p.runs, vals))
                  for k, vals in diff.items()]
    return lines


def flags_section(flags: Sequence[Flag]) -> list[str]:
    if not flags:
        return ["## Flags", "", "None: same versions, same config beyond the policy, every episode paired."]
    return ["## Flags", ""] + [f"- **{f.kind}**: {f.text}" for f in flags]


def verdicts_section(cmp: Comparison) -> list[str]:
    return (["## Verdicts", "", f"McNemar's exact test, significant at p < {ALPHA} (not adjusted for the number "
             "of comparisons); differences are paired-bootstrap 95% intervals "
             f"({cmp.n_boot} resamples, bootstrap seed {cmp.seed}).", ""] + [f"- {r.verdict()}" for r in cmp.pairs])


def success_section(cmp: Comparison) -> list[str]:
    runs = cmp.pairing.runs
    rows = []
    for g in cmp.groups:
        by = {r.run: r for r in cmp.runs if r.group == g}
        rows.append([g.label, str(len(g.idents))] + [_ci(by[n].rate, by[n].low, by[n].high) for n in runs])
    return ["## Success (Wilson 95% CI)", ""] + _table(["group", "n", *runs], rows)


def metrics_section(cmp: Comparison) -> list[str]:
    metrics = registered()
    rows = [[r.group.label, r.run] + [_f(r.metrics[m.name]) for m in metrics] for r in cmp.runs]
    head = ["group", "run"] + [f"{m.axis_label} ({m.better} better)" for m in metrics]
    return ["## Open-loop metrics (means, failures counted at their penalty)", ""] + _table(head, rows)


def pairs_section(cmp: Comparison) -> list[str]:
    metrics = registered()
    rows = [[r.group.label, f"{r.a} − {r.b}", _ci(r.diff.estimate, r.diff.low, r.diff.high, "+"),
             f"{r.mcnemar.b}:{r.mcnemar.c}", f"{r.mcnemar.p:.3g}"]
            + [_ci(r.metrics[m.name].estimate, r.metrics[m.name].low, r.metrics[m.name].high, "+") for m in metrics]
            for r in cmp.pairs]
    head = ["group", "pair", "Δ success [95% CI]", "discordant", "McNemar p"] + [f"Δ {m.label}" for m in metrics]
    return ["## Paired differences (first − second run)", ""] + _table(head, rows)


def ranks_section(cmp: Comparison) -> list[str]:
    if not cmp.ranks:
        return []
    lines = ["## Would the open-loop metric have picked the same model?", "",
             "Spearman's rho of each metric (oriented: higher is better) with the success rate over the runs "
             "(p: exact permutation p-value up to 8 runs; with 3 runs a perfect rho has p = 1/3), "
             "and SimplerEnv's MMRV = (1/N) Σ_i max_j |s_i − s_j| · 1[(m_i > m_j) ≠ (s_i > s_j)] "
             "(success-rate units; 0: every pair of runs ordered as success orders it).", ""]
    for row in cmp.ranks:
        ranks = ", ".join(f"{n} {int(r) if r == int(r) else r}" for n, r in
                          zip(row.runs, row.agreements[0].success_ranks)) if row.agreements else "–"
        lines += [f"### {row.group.label}", "", f"Ranking by success: {ranks}.", ""]
        body = []
        for m in registered():
            a = agreement_of(row, m.name)
            if a is not None:
                order = ", ".join(n for _, n in sorted(zip(a.ranks, row.runs)))
                body.append([m.label, order, _f(a.rho), _f(a.p), _f(a.mmrv), "yes" if a.same_best else "no"])
        lines += _table(["metric", "ranking (best first)", "Spearman ρ", "p", "MMRV", "same best"], body) + [""]
    return lines


def retest_section(rows: Sequence[RetestRow]) -> list[str]:
    if not rows:
        return []
    metrics = registered()
    body = [[r.pair.group.label, f"{r.pair.a} / {r.pair.b}", f"{r.flips}/{r.diff.n}",
             _ci(r.flip_rate, r.flip_low, r.flip_high), _ci(r.diff.estimate, r.diff.low, r.diff.high, "+"),
             _f(r.se_diff)] + [_f(r.metric_abs[m.name]) for m in metrics] for r in rows]
    head = ["group", "repeats", "flips", "flip rate [95% CI]", "Δ success [95% CI]", "SE(Δ)"] + \
        [f"mean abs Δ {m.label}" for m in metrics]
    return ["## Test-retest (the same config run again)", "",
            "A difference between two models smaller than about 2 × SE(Δ) is within run-to-run noise.", ""] + \
        _table(head, body)


def left_out_section(cmp: Comparison) -> list[str]:
    p = cmp.pairing
    lines = []
    unpaired = {run: [identity_text(i) for i in p.unpaired[run]] for run in p.runs}
    for kind, per_run in (("Unpaired", unpaired), ("Duplicate", p.duplicate_keys)):
        for run in p.runs:
            ids = per_run[run]
            if ids:
                more = f" (first {LIST_MAX}; all in compare.csv)" if len(ids) > LIST_MAX else ""
                lines += [f"- {kind} in {run}: {len(ids)}{more}: " + ", ".join(ids[:LIST_MAX])]
    return ["## Episodes left out", ""] + (lines or ["None."])


def markdown(runs: Sequence[Run], cmp: Comparison, flags: Sequence[Flag], retest: Sequence[RetestRow],
             plots: Sequence[str], folders: Sequence[str] | None = None) -> str:
    sections = [runs_section(runs, cmp, folders), flags_section(flags), verdicts_section(cmp), success_section(cmp),
                pairs_section(cmp), metrics_section(cmp), ranks_section(cmp), retest_section(retest),
                left_out_section(cmp), [f"![{p}]({p})" for p in plots]]
    lines = ["# Comparison: " + " ".join(" vs ".join(cmp.pairing.runs).splitlines()), ""]
    for s in sections:
        if s:
            lines += s + [""]
    return "\n".join(lines)
