"""Benchmark: answer parsing time against input size, for well-formed and adversarial answers.

Prints CPU milliseconds per parse (best of `repeats`; CPU time, so other load on a shared machine
counts less) and the rate in MB/s, so a super-linear parse shows as a falling rate. Parses without
the length cap (`max_chars=None`), to time the parser itself. Asserts nothing.

    python3 scripts/bench_parse.py [repeats=3] [sizes=1000,10000,100000]
"""

from __future__ import annotations

import sys
import time

from sim2d3d.parsing import parse_answer


def _repeat(unit: str, n_bytes: int) -> str:
    return (unit * (n_bytes // len(unit) + 1))[:n_bytes]


def inputs(n_bytes: int) -> dict[str, str]:
    """Answers of about `n_bytes` characters, by kind: well-formed, runaway repetitions, adversarial."""
    pts = ", ".join(f"[{i % 1000}, {(7 * i) % 1000}]" for i in range(n_bytes // 12 + 1))
    return {
        "trace": f'<answer>{{"box": [1, 2, 3, 4], "trace": [{pts}]}}</answer>'[:n_bytes],
        "brackets": "[" * n_bytes,
        "digits": "1" * n_bytes,
        "minus": "-" * n_bytes,
        "tags": _repeat("<answer>", n_bytes),
        "boxes": _repeat("[1, 2, 3, 4] ", n_bytes),  # many small balanced groups
        "pairs": _repeat("[1,2]", n_bytes),
        "singles": _repeat("[1]", n_bytes),
        "parens": _repeat("(1)", n_bytes),
        "nested": _repeat("[[1]]", n_bytes),
        "pair_list": "[" + _repeat("[1,2],", n_bytes - 2) + "]",
        "numbers": _repeat("1, ", n_bytes),
        "unicode": _repeat("[\u22121, \uff12] ", n_bytes),
        "qwen": _repeat('{"point_2d": [123, 456], "label": "point"}, ', n_bytes),
        "keyed": _repeat('{"x": 1}', n_bytes),
        "ranges": _repeat("[1-2] ", n_bytes),  # a leaf with a dash between digits (extract._LEAF_SEP)
    }


def best_ms(text: str, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        parse_answer(text, want="both", max_chars=None)
        times.append(time.process_time() - t0)
    return 1000 * min(times)


def parse(argv: list[str]) -> tuple[int, list[int]]:
    """(repeats, sizes) of a command line (`repeats=N sizes=a,b,c`), checked; nothing runs."""
    from sim2d3d.config import ConfigError
    from sim2d3d.config.keys import check_keys

    bad = [a for a in argv if "=" not in a]
    if bad:
        raise ConfigError(f"arguments are key=value, got {bad[0]!r}")
    args = dict(a.split("=", 1) for a in argv)
    check_keys(args, ("repeats", "sizes"), "bench_parse", "keys: repeats=N, sizes=a,b,c")
    repeats, sizes = args.get("repeats", "3"), args.get("sizes", "1000,10000,100000").split(",")
    if not all(x.strip().isdigit() and int(x) >= 1 for x in [repeats, *sizes]):
        raise ConfigError(f"repeats= and sizes= take integers >= 1, got repeats={repeats}, sizes={','.join(sizes)}")
    return int(repeats), [int(s) for s in sizes]


def main(argv: list[str]) -> None:
    repeats, sizes = parse(argv)
    print(f"{'input':10s} " + " ".join(f"{s:>10d} B" for s in sizes) + "   [ms per parse; MB/s at the largest]")
    for kind in inputs(10):
        ms = [best_ms(inputs(s)[kind], repeats) for s in sizes]
        rate = sizes[-1] / 1e6 / (ms[-1] / 1000) if ms[-1] > 0 else float("inf")
        print(f"{kind:10s} " + " ".join(f"{m:12.2f}" for m in ms) + f"   {rate:6.1f} MB/s")


if __name__ == "__main__":
    main(sys.argv[1:])
