"""success@k and recovery of a sweep with `rounds=K` (rounds.csv, summary.md's "Rounds" table).

Per scene and swept value: success@k for k = 1..K (the fraction of episodes done after at most k
rounds, `success_round <= k`) with its Wilson 95% interval, and the recovery rate: of the episodes
not done in their planned rounds (the scene's `min_rounds`: 1, or one per step of a multi-step task),
the fraction done in a later one (a retry, or a sequence task's spare round). K is the group's largest
`rounds` (a record without it, an older one, played one round). Written only when some episode had K > 1.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterable, Sequence

from sim2d3d.results import EpisodeResult
from sim2d3d.sweep.stats import wilson_interval


def max_rounds(r: EpisodeResult) -> int:
    """The `rounds` the episode ran with (1 for a record older than rounds)."""
    return max(int((r.config or {}).get("rounds", 1) or 1), len(r.rounds), 1)


def planned_rounds(r: EpisodeResult) -> int:
    """The rounds the episode's scene needs at least (its task's `min_rounds`; 1 for a scene not registered)."""
    from sim2d3d.tasks.registry import scene_names, task_class

    return int(task_class(r.scene).min_rounds) if r.scene in scene_names() else 1


def success_at(records: Sequence[EpisodeResult], k: int) -> int:
    """How many of `records` were done after at most `k` rounds."""
    return sum(1 for r in records if r.success_round is not None and r.success_round <= k)


def rounds_row(records: Sequence[EpisodeResult]) -> dict:
    """success@1..K (counts, rates, Wilson intervals) and the recovery counts and rate of one group."""
    n, K = len(records), max((max_rounds(r) for r in records), default=1)
    row: dict = {"episodes": n, "max_rounds": K}
    for k in range(1, K + 1):
        s = success_at(records, k)
        lo, hi = wilson_interval(s, n)
        row[f"success@{k}"] = s / n if n else None
        row[f"success@{k}_ci"] = (lo, hi)
        row[f"successes@{k}"] = s
    planned = [planned_rounds(r) for r in records]
    late = [r.success_round is None or r.success_round > p for r, p in zip(records, planned)]
    failed = sum(late)
    recovered = sum(1 for r, x in zip(records, late) if x and r.success_round is not None)
    lo, hi = wilson_interval(recovered, failed)
    row.update({"planned_rounds": max(planned, default=1), "failed_planned": failed, "recovered": recovered,
                "recovery_rate": recovered / failed if failed else None, "recovery_ci": (lo, hi)})
    return row


def rounds_rows(records: Iterable[EpisodeResult], group_key) -> list[dict]:
    """One row per group (`group_key(record)` -> (scene, *swept values)), in sorted order, then ALL."""
    records = list(records)
    groups: dict[tuple, list] = {}
    for r in records:
        groups.setdefault(group_key(r), []).append(r)
    rows = [{"group": g, **rounds_row(rs)} for g, rs in sorted(groups.items(), key=lambda kv: str(kv[0]))]
    if len(groups) > 1:
        rows.append({"group": None, **rounds_row(records)})
    return rows


def _pct(rate, ci) -> str:
    if rate is None:
        return ""
    return f"{100 * rate:.1f}% [{100 * ci[0]:.1f}, {100 * ci[1]:.1f}]"


def write_rounds(out: Path, records: Sequence[EpisodeResult], group_key, swept_keys: Sequence[str], write_csv
                 ) -> tuple[dict, list[str]]:
    """rounds.csv and the markdown lines of the Rounds table; nothing when every episode had one round."""
    if not any(max_rounds(r) > 1 for r in records):
        return {}, []
    rows = rounds_rows(records, group_key)
    K = max(r["max_rounds"] for r in rows)
    names = ["scene", *swept_keys]
    header = [*names, "episodes", "max_rounds", *[f"success@{k}" for k in range(1, K + 1)],
              *[f"success@{k}_ci_{e}" for k in range(1, K + 1) for e in ("low", "high")],
              "planned_rounds", "failed_planned", "recovered", "recovery_rate"]
    table, lines = [], ["", "## Rounds: success after k rounds, recovery", "",
                        "success@k: done after at most k rounds (Wilson 95% interval); planned: the rounds the "
                        "task needs (1, or one per step); recovery: of the episodes not done in their planned "
                        "rounds, those done in a later round (a retry, a spare round).", "",
                        "| " + " | ".join([*names, "n", "K", "planned", *[f"success@{k}" for k in range(1, K + 1)],
                                           "recovered", "recovery"]) + " |",
                        "|" + "---|" * (len(names) + K + 5)]
    for row in rows:
        g = list(row["group"]) if row["group"] is not None else ["ALL"] * len(names)
        ats = [row.get(f"success@{k}") for k in range(1, K + 1)]
        cis = [v for k in range(1, K + 1) for v in row.get(f"success@{k}_ci", (None, None))]
        table.append([*g, row["episodes"], row["max_rounds"], *ats, *cis, row["planned_rounds"], row["failed_planned"],
                      row["recovered"], row["recovery_rate"]])
        cells = [*map(str, g), str(row["episodes"]), str(row["max_rounds"]), str(row["planned_rounds"]),
                 *[_pct(row.get(f"success@{k}"), row.get(f"success@{k}_ci")) for k in range(1, K + 1)],
                 f"{row['recovered']}/{row['failed_planned']}", _pct(row["recovery_rate"], row["recovery_ci"])]
        lines.append("| " + " | ".join(cells) + " |")
    path = out / "rounds.csv"
    write_csv(path, header, table)
    return {"rounds": path}, lines
