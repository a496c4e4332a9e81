"""Export prompts for running a model elsewhere, and answer an export with any policy.

``python -m sim2d3d.export scenes=[wipe_table] seeds=[0,1,2] policy.preset=default out=DIR``
(``scenes=all|NAME|[a,b]``, ``seeds=N|a:b|a:b:step|[s1,s2]``, read as the sweep reads them; ``scene=`` /
``seed=`` are not export keys) writes ``DIR/prompts.jsonl`` (one line per prompt: scene, seed, asks,
preset, convention, messages with ``{"type": "image"}`` placeholders, generation_suffix, image path
and size, prompt_hash, text_hash, ``objects`` (the scene objects the line's image shows, as that
round's result.json lists them: name, category, role, canonical box, box_px, pixels), ``"answer":
null``) and ``DIR/images/<scene>_<seed>.png`` (exactly the image of the prompt; PNG is lossless, so the
hash holds). The prompts are built by the pipeline's own ``prepare`` step (the one a direct run and a
sweep's prompt phase use), so they are exactly what a direct run asks; nothing is executed.

Answer it on another machine, with any policy (or your own code filling in ``answer``):
``python -m sim2d3d.export answer=DIR/prompts.jsonl policy=hf policy.model=Qwen/Qwen2.5-VL-3B-Instruct``
writes ``DIR/answers.jsonl``; then score here: ``python -m sim2d3d.run policy=replay
policy.replay_path=DIR/answers.jsonl scene=... seed=...``.

Rounds (``rounds=K``; the default ``rounds=auto`` is each scene's ``min_rounds``): every line has a
``round`` (1 for a plain export). A later round's image
exists only once the earlier rounds' answers were executed, so an export with ``rounds=K
policy=replay policy.replay_path=ANSWERS`` plays each episode with the answers it has and writes the
prompts of its first round without an answer (none when it is done); answer those, put the new
answer lines beside the old ones (``cat``), export again, until every episode is done.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import cv2
import numpy as np
from omegaconf import OmegaConf

from sim2d3d.config import SCENE_PREFIX, ConfigError, RunConfig, config_help, load_config, schema_for
from sim2d3d.config.load import resolve_rounds
from sim2d3d.config.keys import check_repeated, check_text
from sim2d3d.config.paths import in_file, out_dir, out_file
from sim2d3d.config.selection import parse_scenes, parse_seeds
from sim2d3d.policies.base import ModelError, Policy, PolicyRequest
from sim2d3d.prompts import ContentPart, Message, Prompt
from sim2d3d.report.image_file import read_image, write_image
from sim2d3d.results import EpisodeId


@dataclass
class ExportConfig(RunConfig):
    """`scene`/`seed` are not keys of an export: `scenes` x `seeds` are exported (read as the sweep reads them)."""

    scenes: Any = "wipe_table"  # all, NAME, [a,b] (config.selection)
    seeds: Any = 0  # N, a:b, a:b:step, [s1,s2]
    out: str = "outputs/export"
    answer: str = ""  # a prompts.jsonl to answer with `policy` (instead of exporting)
    answers_out: str = ""  # default: answers.jsonl beside it


_PER_EPISODE = ("scene", "seed", "out")
"""RunConfig fields an export sets per episode; every other one (policy, robot, render, ...) is shared."""


def episode_config(cfg, scene: str, seed: int):
    """The RunConfig of one episode of an export config (same policy / robot / render / ... settings)."""
    shared = {f.name: cfg[f.name] for f in dataclasses.fields(RunConfig) if f.name not in _PER_EPISODE}
    merged = OmegaConf.merge(schema_for(cfg.policy.name), shared, {"scene": scene, "seed": int(seed), "out": "unused"})
    return resolve_rounds(merged)  # rounds=auto: this scene's min_rounds


def episode_prompts(cfg) -> list[PolicyRequest]:
    """The requests (prompts, with the ground truth) a direct run of RunConfig `cfg` makes, from the
    pipeline's `prepare` step; with `rounds` > 1 and `policy=replay`, those of its first unanswered round."""
    return episode_requests(cfg)[0]


def episode_requests(cfg) -> tuple[list[PolicyRequest], tuple]:
    """`episode_prompts` and the scene objects their image shows (`tasks.visible.VisibleObject`: what
    that round's record lists)."""
    from sim2d3d.pipeline import prepare

    if int(cfg.rounds) > 1 and cfg.policy.name == "replay":
        return _next_round_prompts(cfg)
    prep = prepare(cfg)
    prep.renderer.close()
    episode = EpisodeId(cfg.scene, int(cfg.seed))
    return [PolicyRequest(p, prep.ground_truth, episode) for p in prep.prompts], tuple(prep.objects)


def _next_round_prompts(cfg) -> tuple[list[PolicyRequest], tuple]:
    """Plays the episode with the replay file's answers; the requests of the first round it has none for
    ([] when the episode ends first: done, or its last round played), with that round's objects in view."""
    from sim2d3d.pipeline import EpisodeSession
    from sim2d3d.policies import make_policy

    policy = make_policy(cfg.policy)
    with EpisodeSession(cfg, policy) as session:
        while not session.done:
            obs = session.observe()
            reqs = [PolicyRequest(p, obs.ground_truth, session.episode_id, obs.index) for p in obs.prompts]
            answers = policy.respond(reqs)
            if any(isinstance(a, ModelError) and a.kind == "missing_answer" for a in answers):
                return reqs, tuple(obs.objects)
            session.step(answers)
    return [], ()


def _record(req: PolicyRequest, image_rel: str, objects: list) -> dict:
    p = req.prompt
    scene, seed = req.episode
    return {
        "scene": scene, "seed": int(seed), "asks": p.asks, "preset": p.preset, "convention": p.convention,
        "image": image_rel, "image_size": list(p.image_size), "messages": p.to_dicts(),
        "generation_suffix": p.generation_suffix, "prompt_hash": p.prompt_hash(), "text_hash": p.text_hash(),
        "round": int(req.round), "objects": objects, "answer": None,
    }


def export_prompts(cfg) -> Path:
    """Writes prompts.jsonl + images/ for cfg.scenes x cfg.seeds into cfg.out; returns the jsonl path."""
    from sim2d3d.pipeline.record import visible_record

    out = Path(cfg.out)
    (out / "images").mkdir(parents=True, exist_ok=True)
    path = out / "prompts.jsonl"
    tmp = path.with_suffix(".jsonl.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        for scene in cfg.scenes:
            for seed in cfg.seeds:
                reqs, seen = episode_requests(episode_config(cfg, scene, seed))
                if not reqs:
                    continue  # rounds: this episode is over, no round left to ask
                later = f"_round{reqs[0].round}" if reqs[0].round > 1 else ""
                rel = f"images/{scene}_{int(seed)}{later}.png"
                write_image(out / rel, cv2.cvtColor(np.ascontiguousarray(reqs[0].prompt.image), cv2.COLOR_RGB2BGR))
                objects = [o._asdict() for o in visible_record(seen)]
                for r in reqs:
                    f.write(json_line(_record(r, rel, objects)))
    tmp.replace(path)
    return path


def json_line(obj) -> str:
    """One JSONL line of `obj`: UTF-8 text as is; a string holding a lone UTF-16 surrogate (a cut `\\ud83d`
    escape in a model's answer), which UTF-8 cannot encode, is written escaped (the same JSON value)."""
    text = json.dumps(obj, ensure_ascii=False)
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        text = json.dumps(obj, ensure_ascii=True)
    return text + "\n"


def prompt_from_record(rec: dict, root: Path) -> Prompt:
    """The Prompt of one exported line (image read from its PNG); ValueError if its hash differs."""
    bgr = read_image(Path(root) / rec["image"])
    if bgr is None:
        raise ValueError(f"cannot read image {rec['image']} under {root}")
    msgs = tuple(Message(m["role"], tuple(ContentPart("image") if c["type"] == "image" else ContentPart("text", c["text"])
                                          for c in m["content"])) for m in rec["messages"])
    p = Prompt(image=cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), messages=msgs, asks=rec["asks"], convention=rec["convention"],
               preset=rec["preset"], generation_suffix=rec.get("generation_suffix", ""))
    if rec.get("prompt_hash") and p.prompt_hash() != rec["prompt_hash"]:
        raise ValueError(f"exported prompt {rec['scene']}/{rec['seed']} ({rec['asks']}) does not match its prompt_hash")
    return p


def load_prompts(path: str | Path) -> list[tuple[dict, Prompt]]:
    """(record, Prompt) for every line of an exported prompts.jsonl; ValueError `path:line: why` for a line
    that is not one (another JSONL, a field missing or of the wrong type, its image gone)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not a prompts.jsonl (not UTF-8 text: {e.reason} at byte {e.start})") from None
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        if line.strip():
            try:
                rec = json.loads(line)
                out.append((rec, prompt_from_record(rec, path.parent)))
            except (ValueError, KeyError, TypeError, AttributeError, RecursionError) as e:
                raise ValueError(f"{path}:{n}: not a line of an exported prompts.jsonl ({type(e).__name__}: {e})") from None
    return out


def answer_prompts(prompts_path: str | Path, policy: Policy, out_path: str | Path | None = None) -> Path:
    """Answers every prompt of an export with `policy` (one batched respond call); writes answers.jsonl."""
    prompts_path = Path(prompts_path)
    items = load_prompts(prompts_path)
    reqs = [PolicyRequest(p, None, EpisodeId(r["scene"], int(r["seed"])), int(r.get("round", 1))) for r, p in items]
    answers = policy.respond(reqs) if reqs else []
    out_path = Path(out_path) if out_path else prompts_path.with_name("answers.jsonl")
    with open(out_path, "w", encoding="utf-8") as f:
        for (rec, _), ans in zip(items, answers):
            rec = dict(rec)
            if isinstance(ans, ModelError):
                rec["answer"], rec["error"] = None, ans.to_dict()
            else:
                rec["answer"] = ans
            f.write(json_line(rec))
    return out_path


EXPORT_ONLY = {"scenes", "seeds", "out"}
ANSWER_ONLY = {"answers_out"}
"""Keys of one mode only: exporting (scenes x seeds into out) or answering (answer= into answers_out)."""
NOT_EXPORT_KEYS = {"scene": "scenes", "seed": "seeds"}
"""RunConfig keys an export takes in their plural form (it exports scenes x seeds)."""


def _check_keys(argv: Sequence[str]) -> None:
    """`scene=` / `seed=` are not export keys (ignoring them once exported the default episode instead)."""
    for item in argv:
        key, _, value = item.partition("=")
        key = key.lstrip("+")
        if key in NOT_EXPORT_KEYS:
            plural = NOT_EXPORT_KEYS[key]
            raise ConfigError(f"{key}: not a key of python -m sim2d3d.export; use {plural}={value} "
                              f"(an export takes {plural}= as the sweep does)")


def parse(argv: Sequence[str]):
    """The ExportConfig of a command line with `scenes` / `seeds` as lists, checked; nothing is written.
    A ConfigError says in one line what is wrong."""
    argv = [a for a in argv if a not in ("-h", "--help")]
    check_text(argv)
    check_repeated(argv, "export")
    _check_keys(argv)
    load = lambda items: load_config(items, schema=ExportConfig, tool="export", auto_rounds=False)  # noqa: E731
    cfg = load([a for a in argv if not a.lstrip("+").startswith(SCENE_PREFIX)])
    given = {a.split("=", 1)[0].lstrip("+") for a in argv}
    unused = sorted(given & (EXPORT_ONLY if cfg.answer else ANSWER_ONLY))
    if unused:  # a key of the other mode would be ignored
        raise ConfigError(f"{unused[0]}: not a key of an export with answer= (it answers that file's prompts; "
                          "answers_out= says where)" if cfg.answer else
                          f"{unused[0]}: only a key of an export with answer=PROMPTS (answering exported prompts)")
    if cfg.answer:
        return load(argv)
    scenes, seeds = parse_scenes(cfg.scenes), parse_seeds(cfg.seeds)
    for scene in scenes:  # the scene.<field> overrides are checked against every exported scene
        cfg = load(argv + [f"scene={scene}"])
    cfg.scene, cfg.scenes, cfg.seeds = scenes[0], scenes, seeds
    return cfg


def _check_paths(cfg) -> None:
    """The files an export reads and writes, checked before any prompt is rendered or answered."""
    if cfg.answer:
        src = in_file(cfg.answer, "answer")
        out_file(cfg.answers_out or src.with_name("answers.jsonl"), "answers_out")
    else:
        out_dir(cfg.out)


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        print(config_help(argv, ExportConfig))
        return 0
    try:
        cfg = parse(argv)
        _check_paths(cfg)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        if cfg.answer:
            from sim2d3d.policies import make_policy, policy_traits

            if policy_traits(cfg.policy).needs_ground_truth:
                raise ValueError(f"policy={cfg.policy.name} answers from the simulator's ground truth, which an export "
                                 "does not hold: answer it with a model policy (hf, openai)")
            policy = make_policy(cfg.policy)
            try:
                path = answer_prompts(cfg.answer, policy, cfg.answers_out or None)
            finally:
                policy.close()
        else:
            path = export_prompts(cfg)
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    n = sum(1 for line in open(path, encoding="utf-8") if line.strip())
    print(f"wrote {n} prompt(s) to {path}" if not cfg.answer else f"wrote {n} answer(s) to {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
