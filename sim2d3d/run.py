"""`python -m sim2d3d.run scene=wipe_table seed=0 policy=oracle video=true out=DIR`: one episode.

`--help policy=NAME` lists the fields of that policy (oracle, expert, hf, openai, replay) with the defaults;
`scene.<field>=value` sets a field of the chosen scene's config (`scene=NAME --help` lists them).
"""

from __future__ import annotations

import sys

from sim2d3d.config import ConfigError, check_files, config_help, load_config, to_dict
from sim2d3d.config.keys import check_repeated, check_text
from sim2d3d.config.paths import out_dir


def parse(argv: list[str]):
    """The RunConfig of a command line, checked (keys, values, the scene's fields), nothing run or written;
    a ConfigError says what is wrong in one line. `main` runs what it returns."""
    check_text(argv)
    check_repeated(argv, "run")
    return load_config([a for a in argv if a not in ("-h", "--help")])


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    try:
        if any(a in ("-h", "--help") for a in argv):
            print(__doc__)
            print(config_help(argv))
            return 0
        cfg = parse(argv)
        check_files(cfg)
        out = out_dir(cfg.out)  # made and checked before the episode: a bad folder costs no episode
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
    except RuntimeError as e:  # the episode cannot start (e.g. the affordance object is not visible)
        print(f"error: {e}", file=sys.stderr)
        return 1
    try:
        write_episode(out, output)
    except OSError as e:  # e.g. the disk filled up during the episode
        print(f"error: out={cfg.out}: cannot write the episode's files: {e}", file=sys.stderr)
        return 1
    if not cfg.quiet:
        print(summarize(output.result, str(cfg.out)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
