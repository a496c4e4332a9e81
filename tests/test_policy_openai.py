"""`policy=openai`: retries / errors / secrets against a stub server (stdlib), then episodes against a
real `transformers serve` on loopback, with a server killed mid-run."""

import json
import time
from http.server import BaseHTTPRequestHandler
from pathlib import Path

import pytest

from sim2d3d.config import load_config, to_dict
from sim2d3d.pipeline import run_episode
from sim2d3d.policies import ModelError, make_policy
from sim2d3d.report.result import write_episode

from tiny_qwen import free_port, qwen_server, tiny_qwen_dir  # noqa: F401  (fixtures)
from loopback import loopback_server  # noqa: E402

SECRET = "sk-test-7f3c9e1d-NEVER-LOG-THIS"
KEY_ENV = "SIM2D3D_TEST_API_KEY"
ANSWER = '<answer>{"box": [400, 500, 600, 700], "trace": [[450, 600], [500, 620], [550, 600]]}</answer>'


class Stub(BaseHTTPRequestHandler):
    """Answers with the next (status, body) of `script`; records what it received."""

    script: list = []
    seen: list = []

    def do_POST(self):
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        type(self).seen.append({"auth": self.headers.get("Authorization"), "body": body})
        status, payload, headers = self.script.pop(0) if self.script else (200, {"choices": [{"message": {"content": ANSWER}}]}, {})
        data = json.dumps(payload).encode() if not isinstance(payload, bytes) else payload
        self.send_response(status)
        for k, v in headers.items():
            self.send_header(k, v)
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, *a):
        pass


@pytest.fixture()
def stub():
    Stub.script, Stub.seen = [], []
    with loopback_server(Stub) as url:
        yield url


def _cfg(base_url, tmp_path, *extra):
    return load_config(["policy=openai", "policy.model=tiny", f"policy.base_url={base_url}", "policy.backoff_s=0.01",
                        f"policy.api_key_env={KEY_ENV}", f"policy.cache_dir={tmp_path / 'cache'}", *extra])


def test_retries_on_429_and_5xx_then_answers(stub, tmp_path, monkeypatch):
    monkeypatch.setenv(KEY_ENV, SECRET)
    Stub.script = [(429, {"error": "slow down"}, {"Retry-After": "0"}), (503, {"error": "busy"}, {})]
    pol = make_policy(_cfg(stub, tmp_path, "policy.cache=off").policy)
    r = run_episode(load_config(["seed=0"]), policy=pol).result.to_dict()
    assert r["answers"] == [ANSWER] and r["failure"] != "model_error"
    assert len(Stub.seen) == 3 and all(s["auth"] == f"Bearer {SECRET}" for s in Stub.seen)
    body = Stub.seen[-1]["body"]
    assert body["model"] == "tiny" and body["temperature"] == 0.0 and body["max_tokens"] == 512
    img = body["messages"][0]["content"][0]
    assert img["type"] == "image_url" and img["image_url"]["url"].startswith("data:image/png;base64,")


def test_gives_up_and_scrubs_the_key(stub, tmp_path, monkeypatch, caplog):
    monkeypatch.setenv(KEY_ENV, SECRET)
    Stub.script = [(401, {"error": f"bad key {SECRET}"}, {})] + [(500, {"error": "boom"}, {})] * 3
    pol = make_policy(_cfg(stub, tmp_path, "policy.max_retries=2").policy)
    a = pol.respond([_req(0)])[0]
    assert isinstance(a, ModelError) and a.kind == "http_401" and a.attempts == 1  # not retried
    assert SECRET not in str(a) and "***" in a.message
    b = pol.respond([_req(1)])[0]
    assert isinstance(b, ModelError) and b.kind == "http_500" and b.attempts == 3
    Stub.script = [(200, {"choices": []}, {}), (200, {"choices": [{"message": {"content": None}}]}, {})]
    assert pol.respond([_req(2)])[0].kind == "bad_response"
    assert pol.respond([_req(3)]) == [""]  # empty content is an (empty) answer: invalid_output later
    assert SECRET not in caplog.text


def _req(seed):
    from sim2d3d.export import episode_config, episode_prompts

    return episode_prompts(episode_config(load_config([]), "wipe_table", seed))[0]


def test_unreachable_server_is_a_model_error_episode(tmp_path):
    cfg = _cfg(f"http://127.0.0.1:{free_port()}/v1", tmp_path, "policy.max_retries=1", "seed=0")
    r = run_episode(cfg).result.to_dict()
    assert r["failure"] == "model_error" and r["failure_detail"].startswith("connection:") and r["execution"] is None


# --- a real `transformers serve` -------------------------------------------------------------

def _grep_secret(paths):
    hits = []
    for root in paths:
        for f in Path(root).rglob("*"):
            if f.is_file() and SECRET.encode() in f.read_bytes():
                hits.append(str(f))
    return hits


def test_episodes_against_transformers_serve_and_a_server_killed_mid_run(qwen_server, tmp_path, monkeypatch,
                                                                           caplog, capsys):
    monkeypatch.setenv(KEY_ENV, SECRET)
    seeds = [0, 1, 2]
    extra = ["policy.max_new_tokens=12", "policy.concurrency=2", "policy.max_retries=1", "policy.timeout_s=20",
             "policy.preset=maniplvm_r1"]  # two calls per episode, in flight together

    def run(tag, kill_after=None):
        cfg0 = _cfg(qwen_server.base_url, tmp_path, f"policy.model={qwen_server.model_dir}", *extra)
        pol = make_policy(cfg0.policy)
        results, times = [], []
        for i, s in enumerate(seeds):
            if kill_after is not None and i == kill_after:
                qwen_server.stop()
            cfg = _cfg(qwen_server.base_url, tmp_path, f"policy.model={qwen_server.model_dir}", *extra, f"seed={s}",
                       f"out={tmp_path / tag / str(s)}")
            t0 = time.perf_counter()
            out = run_episode(cfg, policy=pol, config_dict=to_dict(cfg))
            times.append(time.perf_counter() - t0)
            write_episode(cfg.out, out)
            results.append(out.result.to_dict())
        pol.close()
        return results, pol, times

    try:
        first, pol1, t1 = run("first", kill_after=1)
    finally:
        qwen_server.start()  # back for the rerun (and for any later test)
    assert [r["failure"] == "model_error" for r in first] == [False, True, True], [r["failure_detail"] for r in first]
    assert all(r["failure_detail"].startswith("connection:") and r["execution"] is None for r in first[1:])
    assert all(isinstance(a, str) for a in first[0]["answers"])
    assert pol1.stats["model_calls"] == 6 and pol1.stats["errors"] == 4
    second, pol2, t2 = run("second")
    assert not any(r["failure"] == "model_error" for r in second)
    assert pol2.stats["cache_hits"] == 2 and pol2.stats["model_calls"] == 4  # only the failed episodes asked again
    assert second[0]["answers"] == first[0]["answers"]
    # the key: sent, but never in a result, the cache, a log or the console
    assert first[0]["config"]["policy"]["api_key_env"] == KEY_ENV
    assert not _grep_secret([tmp_path])
    assert SECRET not in caplog.text and SECRET not in "".join(capsys.readouterr())
    print(f"openai: per-episode wall {['%.2f' % t for t in t1]} s (first run, server killed before the 2nd); "
          f"rerun {['%.2f' % t for t in t2]} s (1st from the cache)")
