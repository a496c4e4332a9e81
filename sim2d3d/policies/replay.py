"""`policy=replay`: answers produced elsewhere, from a JSONL file keyed by scene + seed + round + asks.

Each line: ``{"scene", "seed", "asks", "round", "prompt_hash", "answer", ...}`` — what ``python -m
sim2d3d.export`` writes (its prompts.jsonl with an ``answer`` added, or the answers.jsonl of
``python -m sim2d3d.export answer=...``). ``asks`` tells the calls of a two-call preset apart
("box" / "trace"; "both" for one call), ``round`` the rounds of a ``rounds=K`` episode (1, 2, ...;
a line without one is round 1, as older files are). When a line has a ``prompt_hash`` it must equal the hash of
the prompt built now (else :class:`ReplayMismatchError`: the scene, preset or render settings
changed since the export). A missing line or answer is a ``model_error`` episode, not a crash.

Every line's fields are type-checked (`LINE`, with the record's own checks, `results.fields`): a
seed is a non-negative integer (``0.9`` and ``1e400`` are errors, not seed 0 or an overflow), a
preset a string; a wrong one is an error naming the file, line and field.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from sim2d3d.config.paths import expand
from sim2d3d.policies.base import Answer, ModelError, Policy, PolicyRequest, register
from sim2d3d.results.fields import json_value, nullable, printable, record, text
from sim2d3d.results.read import lines
from sim2d3d.results.schema import INDEX, SEED

ANSWER_KEYS = ("answer", "response", "completion", "output")
LINE = record({"scene": text, "seed": SEED, "round": INDEX, "asks": text, "preset": nullable(text),
               "prompt_hash": nullable(text), "text_hash": nullable(text)}, required=("scene", "seed"), rest=json_value)
"""A replay line's key and provenance fields; the others (the answer under one of `ANSWER_KEYS`, the
exported prompt's messages) are any JSON (an answer that is not a string is a `missing_answer`)."""


class ReplayMismatchError(ValueError):
    """The answers file was made for a different prompt than the one this run builds."""


@register("replay")
class ReplayPolicy(Policy):
    """Looks answers up by (scene, seed, round, asks)."""

    runs_in_worker = True  # a file lookup: no reason for a second (main-process) phase

    def __init__(self, cfg):  # cfg: config.ReplayConfig
        path = str(cfg.replay_path or "")
        if not path:
            raise ValueError("policy=replay needs policy.replay_path=<answers .jsonl>")
        try:
            self.path = expand(path)
        except ValueError as e:  # a ~user of no known user
            raise ValueError(f"policy.replay_path={path}: {e}") from None
        if not self.path.is_file():
            raise ValueError(f"policy.replay_path: no file {self.path}")
        self.check_hash = bool(cfg.replay_check_hash)
        self.entries: dict = {}
        self.presets: set = set()
        for lineno, data in lines(self.path):
            try:
                if isinstance(data, str):
                    raise ValueError(data)
                rec = LINE(data, "")
            except (ValueError, RecursionError) as e:
                raise ValueError(f"{printable(str(self.path))}:{lineno}: not a replay line (JSON with scene, seed, "
                                 f"asks and round): {printable(str(e), 300)}") from None
            k = (rec["scene"], rec["seed"], rec.get("round", 1), rec.get("asks", "both"))
            self.entries[k] = (rec, lineno)  # a later line for the same key wins
            self.presets.add(rec.get("preset"))

    def respond(self, requests: Sequence[PolicyRequest]) -> list[Answer]:
        out: list[Answer] = []
        for req in requests:
            scene, seed = req.episode
            p = req.prompt
            if self.presets and None not in self.presets and p.preset not in self.presets:  # an empty file: no answer
                raise ReplayMismatchError(f"{self.path}: answers were made with preset(s) {sorted(self.presets)}, this run "
                                          f"uses {p.preset!r} (set policy.preset={sorted(self.presets)[0]})")
            got = self.entries.get((scene, seed, int(req.round), p.asks))
            if got is None:
                out.append(ModelError("missing_answer", f"no line for scene={scene} seed={seed} round={req.round} "
                                                        f"asks={p.asks} in {self.path.name}"))
                continue
            rec, lineno = got
            where = f"{self.path}:{lineno}"
            want = rec.get("prompt_hash")
            if self.check_hash and want and want != p.prompt_hash():
                what = "text" if rec.get("text_hash") not in (None, p.text_hash()) else "image"
                raise ReplayMismatchError(
                    f"{where}: the prompt of {req.episode} (asks={p.asks}) is not the one the answer was made for: "
                    f"prompt_hash {want[:12]}… in the file, {p.prompt_hash()[:12]}… now (the {what} differs). The scene, "
                    "preset, render size or sim2d3d version changed since the export: re-export and re-run the model, "
                    "or set policy.replay_check_hash=false to score these answers anyway")
            ans = next((rec[k] for k in ANSWER_KEYS if rec.get(k) is not None), None)
            if isinstance(ans, str):
                out.append(ans)
            elif rec.get("error"):
                err = rec["error"]
                out.append(ModelError(str(err.get("kind", "error")) if isinstance(err, dict) else "error",
                                      str(err.get("message", "")) if isinstance(err, dict) else str(err)))
            else:
                out.append(ModelError("missing_answer", f"{where}: no answer text"))
        return out
