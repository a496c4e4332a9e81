"""python -m sim2d3d.report: the page's content, escaping, thumbnails, compare folders, CLI errors,
and the page opened in headless Chromium (cards per page, a filter, a screenshot that is not blank)."""

import html
import json
import re
import shutil
import subprocess
import sys
from collections import Counter

import cv2
import numpy as np
import pytest

from sim2d3d.html_report import REPORT, write_report
from sim2d3d.html_report.__main__ import main
from sim2d3d.html_report.episodes import THUMB_WIDTH_PX
from sim2d3d.results import EpisodeResult
from sim2d3d.sweep.store import EpisodeStore, load_records
from sim2d3d.sweep.summary import write_summaries

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
BLOB = re.compile(r'<script type="application/json" id="episodes">(.*?)</script>', re.S)
CARD = re.compile(r'<div class="card(?: ok)?" data-key="')
EVIL = "<script>alert('x')</script><img src=x onerror=alert(1)> & </script>"


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """A real sweep (2 scenes x 4 seeds x 2 noise levels, 2 sampled episodes per scene, with video), report=true."""
    from sim2d3d.sweep.runner import run_sweep

    out = tmp_path_factory.mktemp("html") / "sw"
    run_sweep(["scenes=[push_to_target,wipe_table]", "seeds=0:4", "workers=2", "policy=oracle",
               "policy.noise_px=[0,40]", f"out={out}", "progress=false", "sample_images=2", "render.width=160",
               "render.height=120", "video=true", "report=true"], log=lambda m: None)
    return out


def _blob(page: str) -> dict:
    return json.loads(BLOB.search(page).group(1))


def test_the_sweep_writes_a_report_with_every_episode_and_its_tables(sweep):
    page = (sweep / "report" / REPORT).read_text()
    records = load_records(sweep / "episodes.jsonl")
    data = _blob(page)
    assert sorted(e["key"] for e in data["episodes"]) == sorted(records)
    for e in data["episodes"]:
        r = records[e["key"]]
        assert (e["success"], e["failure"], e["answers"]) == (r.success, r.failure.value, list(r.answers))
        assert e["sweep"] == {"policy.noise_px": str(r.sweep["policy.noise_px"])}
    header = (sweep / "summary.csv").read_text().splitlines()[0].split(",")
    assert all(f"<th>{html.escape(h)}</th>" in page for h in header)
    assert page.count('<table class="sortable"') == len(list(sweep.glob("*.csv")))
    assert "http://" not in page and "https://" not in page and "<link" not in page  # nothing from the network


def test_pictures_are_copied_and_thumbnailed(sweep):
    sampled = sorted(p.name for p in (sweep / "episodes").iterdir())
    entries = [e for e in _blob((sweep / "report" / REPORT).read_text())["episodes"] if e["media"]]
    assert len(entries) == len(sampled) == 4
    videos = sorted((sweep / "episodes").glob("*/episode.mp4"))
    assert videos and sorted(e["media"]["video"].split("/")[-2] for e in entries if "video" in e["media"]) == \
        [v.parent.name for v in videos]  # an episode that never moved has no video
    for e in entries:
        if "video" in e["media"]:
            video = sweep / "episodes" / e["media"]["video"].split("/")[-2] / "episode.mp4"
            assert (sweep / "report" / e["media"]["video"]).read_bytes() == video.read_bytes()
        for name in ("prompt", "overlay"):
            full = cv2.imread(str(sweep / "report" / e["media"][name]["full"]))
            thumb = cv2.imread(str(sweep / "report" / e["media"][name]["thumb"]))
            assert thumb.shape[1] == min(THUMB_WIDTH_PX, full.shape[1])
            assert abs(thumb.shape[0] - full.shape[0] * thumb.shape[1] / full.shape[1]) <= 1
            small = cv2.resize(full, thumb.shape[1::-1], interpolation=cv2.INTER_AREA)
            assert cv2.PSNR(small, thumb) > 25  # a JPEG of the same picture, downscaled


def _evil_folder(tmp_path):
    records = [EpisodeResult("s<b>", i, success=i % 2 == 0, failure="none" if i % 2 == 0 else "invalid_output",
                             failure_detail=EVIL, answers=(EVIL, None), instruction=EVIL, key=f"s<b>/seed={i}",
                             subgoals={EVIL: True, "placed": False}) for i in range(3)]
    store = EpisodeStore(tmp_path)
    for r in records:
        store.append(r)
    store.close()
    write_summaries(tmp_path, records, plots=False)
    return records


def test_untrusted_answers_are_escaped(tmp_path):
    records = _evil_folder(tmp_path)
    page = write_report(tmp_path).read_text()
    assert page.count("<script") == 2  # the template's two: the data blob and the page's script
    assert "<script>alert" not in page and "<img src=x" not in page and "<b>" not in page
    data = _blob(page)  # the text itself is kept, to be shown as text
    assert [e["answers"] for e in data["episodes"]] == [[EVIL, None]] * 3
    assert data["episodes"][0]["subgoals"] == {EVIL: True, "placed": False}
    assert data["episodes"][0]["scene"] == "s<b>" and "<td>s&lt;b&gt;</td>" in page


def test_a_compare_folder_reports_both_runs(tmp_path, sweep):
    from sim2d3d.compare.write import run_compare

    other = tmp_path / "again"
    shutil.copytree(sweep, other, ignore=shutil.ignore_patterns("report"))
    run_compare([str(sweep), str(other)], out=str(tmp_path / "cmp"), n_boot=50, plots=True)
    page = write_report(tmp_path / "cmp").read_text()
    data = _blob(page)
    assert data["runs"] == ["sw", "again"]
    assert Counter(e["run"] for e in data["episodes"]) == {"sw": 16, "again": 16}
    assert "compare.csv" in page and "compare_success.png" in page
    verdicts = [ln[2:] for ln in (tmp_path / "cmp" / "compare.md").read_text().split("## Verdicts", 1)[1]
                .split("\n## ", 1)[0].splitlines() if ln.startswith("- ")]
    assert verdicts and all(f"<li>{html.escape(v)}</li>" in page for v in verdicts)
    assert (tmp_path / "cmp" / "report" / "plots" / "compare_success.png").is_file()


def test_cli_errors_are_one_line(tmp_path, capsys):
    assert main([str(tmp_path / "nope")]) == 2
    assert "no such folder" in capsys.readouterr().err
    assert main([str(tmp_path)]) == 2
    assert "no episodes.jsonl" in capsys.readouterr().err
    assert main([str(tmp_path), "colour=red"]) == 2
    assert "not a key of python -m sim2d3d.report" in capsys.readouterr().err
    assert main([str(tmp_path), "per_page=0"]) == 2
    assert main([]) == 2 and main(["--help"]) == 0
    proc = subprocess.run([sys.executable, "-m", "sim2d3d.report", str(tmp_path / "nope")], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1


needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="no chromium on PATH (bash scripts/setup.sh test "
                                    "installs it; or apt-get install chromium)")


def _chromium(tmp_path, url: str, *args: str) -> str:
    profile = tmp_path / f"profile{len(list(tmp_path.glob('profile*')))}"
    proc = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", "--virtual-time-budget=5000", *args, url],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


def _cards(tmp_path, sweep, fragment: str) -> tuple[int, dict]:
    dom = _chromium(tmp_path, (sweep / "report" / REPORT).resolve().as_uri() + fragment, "--dump-dom")
    count = re.search(r'<p id="count"([^>]*)>', dom).group(1)
    return len(CARD.findall(dom)), dict(re.findall(r'data-(\w+)="(\d+)"', count))


@needs_chromium
def test_in_chromium_one_card_per_episode_per_page_and_filters_change_the_count(tmp_path, sweep):
    records = list(load_records(sweep / "episodes.jsonl").values())
    n = len(records)
    dom = _chromium(tmp_path, (sweep / "report" / REPORT).resolve().as_uri(), "--dump-dom")
    videos = len(list((sweep / "episodes").glob("*/episode.mp4")))
    assert len(CARD.findall(dom)) == min(n, 50) and dom.count("<video") == videos > 0
    per = 5
    pages = -(-n // per)
    for page in range(1, pages + 1):
        shown, count = _cards(tmp_path, sweep, f"#per={per}&page={page}")
        assert shown == min(per, n - per * (page - 1)) and count["pages"] == str(pages)
    failures = Counter(r.failure.value for r in records)
    assert len(failures) > 1  # the noisy half fails: a filter has something to remove
    for failure, k in failures.items():
        shown, count = _cards(tmp_path, sweep, f"#failure={failure}")
        assert shown == k < n and count["matching"] == str(k) and count["total"] == str(n)
    want = sum(1 for r in records if r.success and r.scene == "wipe_table" and r.sweep["policy.noise_px"] == 0)
    assert _cards(tmp_path, sweep, "#scene=wipe_table&success=true&sweep.policy.noise_px=0.0")[0] == want > 0


@needs_chromium
def test_in_chromium_the_screenshot_is_not_blank(tmp_path, sweep):
    shot = tmp_path / "shot.png"
    _chromium(tmp_path, (sweep / "report" / REPORT).resolve().as_uri(), "--window-size=1200,1600",
              f"--screenshot={shot}")
    img = cv2.imread(str(shot), cv2.IMREAD_GRAYSCALE)
    assert img is not None and img.shape == (1600, 1200)
    assert img.std() > 20 and len(np.unique(img)) > 50  # text, tables and plots, not one flat colour


CLICKS = """<script>
(function () {
  var th = Array.prototype.find.call(document.querySelectorAll('table[data-name="summary.csv"] th'),
                                     function (h) { return h.textContent === "success_rate"; });
  th.click(); th.click();  // twice: descending
  var sel = document.querySelector('#filters select[data-filter="failure"]');
  sel.value = "invalid_output";
  sel.dispatchEvent(new Event("change"));
})();
</script>
</body>"""


@needs_chromium
def test_in_chromium_a_header_click_sorts_and_a_filter_change_filters(tmp_path, sweep):
    page = (sweep / "report" / REPORT).read_text()
    clicked = sweep / "report" / "clicked.html"  # next to the report: the same relative picture paths
    clicked.write_text(page.replace("</body>", CLICKS))
    dom = _chromium(tmp_path, clicked.resolve().as_uri(), "--dump-dom")
    table = re.search(r'<table class="sortable" data-name="summary.csv">(.*?)</table>', dom, re.S).group(1)
    header = re.findall(r"<th[^>]*>(.*?)</th>", table)
    col = header.index("success_rate")
    rates = [float(re.findall(r"<td>(.*?)</td>", row)[col]) for row in re.findall(r"<tr>(.*?)</tr>", table)[1:]]
    assert rates == sorted(rates, reverse=True) and rates != sorted(rates)
    want = sum(1 for r in load_records(sweep / "episodes.jsonl").values() if r.failure.value == "invalid_output")
    assert 0 < len(CARD.findall(dom)) == want
