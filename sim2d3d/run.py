"""`python -m sim2d3d.run scene=wipe_table seed=0 policy=oracle video=true out=DIR`: one episode.

`scene.<field>=value` sets a field of the chosen scene's config (`scene=NAME --help` lists them).
"""

from __future__ import annotations

import sys

from sim2d3d.config import ConfigError, load_config, to_dict


def help_text(argv: list[str]) -> str:
    """The docstring, every key with its default, and the fields of the scene `argv` picks."""
    from omegaconf import OmegaConf

    from sim2d3d.config import TASK_SECTION, RunConfig, scene_fields

    scene = next((a.split("=", 1)[1] for a in reversed(argv) if a.startswith("scene=")), RunConfig.scene)
    fields = scene_fields(scene)
    run = OmegaConf.to_container(OmegaConf.structured(RunConfig))
    run.pop(TASK_SECTION)
    width = max(len(f.key) + len(f.default) for f in fields) + 1
    lines = [f"{f.key}={f.default}".ljust(width) + f"  # {f.type}" for f in fields]
    return "\n".join([__doc__, OmegaConf.to_yaml(run), f"# fields of the {scene} scene (scene.<field>=value):", *lines])


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    try:
        if any(a in ("-h", "--help") for a in argv):
            print(help_text(argv))
            return 0
        cfg = load_config(argv)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    from sim2d3d.pipeline import run_episode
    from sim2d3d.report.result import write_episode
    from sim2d3d.report.summary import summarize

    try:
        output = run_episode(cfg, config_dict=to_dict(cfg))
    except ValueError as e:  # bad names (scene, policy, preset, robot): the message lists valid ones
        print(f"error: {e}", file=sys.stderr)
        return 2
    write_episode(cfg.out, output)
    if not cfg.quiet:
        print(summarize(output.result, str(cfg.out)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
