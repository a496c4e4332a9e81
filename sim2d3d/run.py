"""`python -m sim2d3d.run scene=wipe_table seed=0 policy=oracle video=true out=DIR`: one episode."""

from __future__ import annotations

import sys

from sim2d3d.config import ConfigError, load_config, to_dict


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        from omegaconf import OmegaConf

        from sim2d3d.config import RunConfig

        print(OmegaConf.to_yaml(OmegaConf.structured(RunConfig)))
        return 0
    try:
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
