"""Is the comparison fair? Flags runs of different sim2d3d (or mujoco, mink) versions, runs whose
configs differ in more than the policy, and everything the pairing could not use.

The config of a run is its sweep's base config (``sweep.json``: the run config every episode
shares, without scene, seed and the swept keys); the `policy` section is what a comparison is
about and is reported as the runs' difference, not flagged. In a test-retest comparison (the same
config run again) the policy must match too, except `policy.sample_seed`.
"""

from __future__ import annotations

import json
from typing import NamedTuple, Sequence

from sim2d3d.compare.load import Run
from sim2d3d.compare.pair import Pairing
from sim2d3d.results.read import problem_lines

POLICY = "policy"
RETEST_FREE = ("policy.sample_seed",)  # may differ between the repeats of a test-retest


class Flag(NamedTuple):
    kind: str  # versions | config | swept_keys | manifest | unpaired | duplicates | lost | skipped | rewritten
    text: str


def flatten(d: dict, prefix: str = "") -> dict:
    """`{"a": {"b": 1}}` -> `{"a.b": 1}` (lists and scalars as values)."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def differences(runs: Sequence[Run]) -> dict:
    """Flattened config keys whose value is not the same in every run: key -> value per run."""
    flat = [flatten(r.base_config) for r in runs]
    keys = sorted(set().union(*flat))
    missing = "<unset>"
    return {k: tuple(f.get(k, missing) for f in flat) for k in keys
            if len({json.dumps(f.get(k, missing), sort_keys=True, default=str) for f in flat}) > 1}


def _text(values) -> str:
    return json.dumps(values, sort_keys=True, default=str)


def _per_run(names, values) -> str:
    return ", ".join(f"{n}: {_text(v)}" for n, v in zip(names, values))


def version_flags(runs: Sequence[Run]) -> list[Flag]:
    flags = [Flag("versions", f"{r.name} mixes versions: " + "; ".join(_text(v) for v in r.versions()))
             for r in runs if len(r.versions()) > 1]
    firsts = [r.versions()[0] for r in runs]
    if len({_text(v) for v in firsts}) > 1:
        flags.append(Flag("versions", "runs of different versions: " + _per_run([r.name for r in runs], firsts)))
    return flags


def config_flags(runs: Sequence[Run], retest: bool) -> list[Flag]:
    names = [r.name for r in runs]
    flags = []
    for key, values in differences(runs).items():
        if key in RETEST_FREE or (key.split(".")[0] == POLICY and not retest):
            continue
        what = "test-retest runs differ" if key.split(".")[0] == POLICY else "configs differ (beyond the policy)"
        flags.append(Flag("config", f"{what}: {key}: {_per_run(names, values)}"))
    if len({tuple(r.swept_keys) for r in runs}) > 1:
        swept = [list(r.swept_keys) for r in runs]
        flags.append(Flag("swept_keys", "runs sweep different keys: " + _per_run(names, swept)))
    flags += [Flag("manifest", f"{r.name}: no {'sweep.json'}; its config is read from an episode record")
              for r in runs if not r.from_manifest]
    return flags


def policy_differences(runs: Sequence[Run]) -> dict:
    """The policy settings that differ between runs (what the comparison compares)."""
    return {k: v for k, v in differences(runs).items() if k.split(".")[0] == POLICY}


def same_config(runs: Sequence[Run]) -> bool:
    """Every run has the same config, policy included (`policy.sample_seed` aside): a test-retest."""
    return all(k in RETEST_FREE for k in differences(runs))


def pairing_flags(runs: Sequence[Run], pairing: Pairing) -> list[Flag]:
    flags = []
    for r in runs:
        if pairing.unpaired[r.name]:
            flags.append(Flag("unpaired", f"{r.name}: {len(pairing.unpaired[r.name])} episode(s) not in every run "
                                          "(left out, listed below)"))
        if pairing.duplicates[r.name]:
            flags.append(Flag("duplicates", f"{r.name}: {len(pairing.duplicates[r.name])} identity(ies) with several "
                                            "episodes (left out, listed below)"))
        if r.lost():
            flags.append(Flag("lost", f"{r.name}: {r.lost()} episode(s) lost their worker (died or hung) and count "
                                      "as failures; rerun that sweep's command to retry them"))
        flags += [Flag("skipped", f"{r.name}: left out, not a record: {line}") for line in problem_lines(r.skipped)]
        if r.rewritten:
            flags.append(Flag("rewritten", f"{r.name}: {r.rewritten} episode(s) written more than once in "
                                           "episodes.jsonl (the last record is used, as the sweep does)"))
    return flags


def all_flags(runs: Sequence[Run], pairing: Pairing, retest: bool) -> list[Flag]:
    return version_flags(runs) + config_flags(runs, retest) + pairing_flags(runs, pairing)
