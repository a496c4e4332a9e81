"""A tiny random Qwen2.5-VL checkpoint folder (hub file layout) and a real `transformers serve` on it.

The builder is the package's (:mod:`sim2d3d.train.random_qwen`, which the RLVR experiment uses too).

Tests import the fixtures from here (``from tiny_qwen import tiny_qwen_dir, qwen_server``); the
checkpoint is built once per process, the server once per session (see
shared/reference/tiny_qwen_offline.md for the constraints the config must satisfy).
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import pytest

from sim2d3d.train.random_qwen import CHAT_TEMPLATE, PREPROCESSOR, SPECIAL_TOKENS  # noqa: F401  (tests read them)
from sim2d3d.train.random_qwen import build_random_qwen as build_tiny_qwen

_BUILT: dict[str, Path] = {}


def tiny_qwen_checkpoint() -> Path:
    """The checkpoint folder, built once per process (removed at exit)."""
    if "dir" not in _BUILT:
        root = Path(tempfile.mkdtemp(prefix="tiny_qwen_"))
        import atexit

        atexit.register(shutil.rmtree, root, True)
        _BUILT["dir"] = build_tiny_qwen(root / "Qwen2.5-VL-tiny")
    return _BUILT["dir"]


def require_hf() -> None:
    """Skips unless the hf extra is installed; imports torch the way the hf policy does (never
    `pytest.importorskip("torch")` first: see sim2d3d.policies.hf.hide_triton_if_unsafe)."""
    from sim2d3d.policies.hf import hide_triton_if_unsafe

    hide_triton_if_unsafe()
    for mod in ("torch", "torchvision", "transformers"):
        pytest.importorskip(mod)


@pytest.fixture(scope="session")
def tiny_qwen_dir() -> Path:
    require_hf()
    return tiny_qwen_checkpoint()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """`transformers serve` on loopback, started and stopped by the test code."""

    def __init__(self, model_dir: Path, log_dir: Path, port: int | None = None):
        self.model_dir, self.log_dir = Path(model_dir), Path(log_dir)
        self.port = port or free_port()
        self.proc: subprocess.Popen | None = None
        self.starts = 0

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}/v1"

    def start(self, timeout: float = 120.0) -> None:
        # this interpreter's transformers (a `transformers` script on PATH may belong to another python)
        cmd = [sys.executable, "-m", "transformers.cli.transformers", "serve", str(self.model_dir), "--host", "127.0.0.1", "--port", str(self.port), "--device", "cpu"]
        self.starts += 1
        log = open(self.log_dir / f"server{self.starts}.log", "wb")
        env = dict(os.environ, HF_HUB_OFFLINE="1", TRANSFORMERS_OFFLINE="1", TOKENIZERS_PARALLELISM="false")
        self.proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        log.close()
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"transformers serve exited with {self.proc.returncode}: "
                                   + (self.log_dir / f"server{self.starts}.log").read_text()[-3000:])
            try:
                with urllib.request.urlopen(self.base_url + "/models", timeout=2) as r:
                    if r.status == 200:
                        return
            except OSError:
                time.sleep(0.2)
        self.stop()
        raise RuntimeError(f"transformers serve did not answer within {timeout} s")

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=30)
        self.proc = None


@pytest.fixture(scope="session")
def qwen_server(tiny_qwen_dir, tmp_path_factory):
    pytest.importorskip("fastapi")
    pytest.importorskip("uvicorn")
    server = Server(tiny_qwen_dir, tmp_path_factory.mktemp("serve_logs"))
    server.start()
    try:
        yield server
    finally:
        server.stop()
