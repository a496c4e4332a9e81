"""The README and docs/*.md: every relative link and image points at a file that exists (and at a
heading that exists, for a `#anchor`), the README stays a five-minute page, its pictures stay small."""

from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

import pytest

ROOT = Path(__file__).resolve().parents[1]
README_MAX_LINES = 250
PICTURE_MAX_BYTES = 300_000

_INLINE = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]*)>?(?:\s+\"[^\"]*\")?\s*\)")
_REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
_HTML = re.compile(r"<(?:img|a)\b[^>]*?\b(?:src|href)\s*=\s*[\"']([^\"']+)[\"']", re.IGNORECASE)
_CODE_SPAN = re.compile(r"(`+)(.+?)\1")
_HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
_EXTERNAL = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:|^//")


class Link(NamedTuple):
    """A link target as written, with the file and line it is on."""
    source: Path
    line: int
    target: str


def doc_files() -> list[Path]:
    """README.md and every markdown page under docs/."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def prose_lines(text: str) -> list[tuple[int, str]]:
    """(line number, line) outside fenced code blocks, with inline code spans blanked: links and
    headings are only read where markdown renders them."""
    out, fence = [], None
    for number, line in enumerate(text.splitlines(), 1):
        marker = re.match(r"^\s{0,3}(`{3,}|~{3,})", line)
        if marker:
            if fence is None:
                fence = marker[1][0] * 3
            elif marker[1].startswith(fence):
                fence = None
            continue
        if fence is None:
            out.append((number, _CODE_SPAN.sub(lambda m: "code", line)))
    return out


def links_in(path: Path) -> list[Link]:
    """Every link and image target of a markdown file (inline, reference definitions, <img>/<a>)."""
    found = []
    for number, line in prose_lines(path.read_text(encoding="utf-8")):
        targets = [m[1] for m in _INLINE.finditer(line)] + [m[1] for m in _HTML.finditer(line)]
        ref = _REFERENCE.match(line)
        if ref:
            targets.append(ref[1])
        found += [Link(path, number, t) for t in targets]
    return found


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: markup dropped, lower case, punctuation removed, spaces to '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading).replace("`", "")
    return re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")


def anchors_of(path: Path) -> set[str]:
    """The anchors GitHub makes for a markdown file's headings (repeats get -1, -2, ...)."""
    seen: dict[str, int] = {}
    out = set()
    raw = path.read_text(encoding="utf-8").splitlines()
    for number, _ in prose_lines("\n".join(raw)):
        m = _HEADING.match(raw[number - 1])
        if not m:
            continue
        base = slug(m[2])
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


def broken(link: Link) -> str | None:
    """Why a relative link does not resolve, or None when it does (external links are not checked)."""
    target = link.target
    if not target or _EXTERNAL.match(target):
        return None if target else "empty link target"
    path_part, _, anchor = target.partition("#")
    dest = (link.source.parent / path_part).resolve() if path_part else link.source
    if not dest.exists():
        return f"{path_part}: no such file"
    if anchor and dest.suffix == ".md" and anchor not in anchors_of(dest):
        return f"#{anchor}: no such heading in {dest.name}"
    return None


def test_every_relative_link_and_image_resolves():
    problems = [f"{lk.source.relative_to(ROOT)}:{lk.line}: {lk.target} ({why})"
                for f in doc_files() for lk in links_in(f) if (why := broken(lk))]
    assert not problems, "\n".join(problems)


def test_readme_is_a_five_minute_page_with_the_docs_linked():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme.splitlines()) <= README_MAX_LINES
    linked = {(ROOT / lk.target.partition("#")[0]).resolve() for lk in links_in(ROOT / "README.md")}
    pages = set((ROOT / "docs").glob("*.md"))
    assert pages <= linked, f"pages the README does not link: {sorted(p.name for p in pages - linked)}"


def test_the_readme_shows_an_episode_picture_that_is_small():
    images = [lk for lk in links_in(ROOT / "README.md") if lk.target.endswith(".png")]
    assert images, "the README embeds no picture of an episode"
    for lk in images:
        size = (ROOT / lk.target).stat().st_size
        assert size < PICTURE_MAX_BYTES, f"{lk.target}: {size} bytes"


# The checker itself, on pages written to fail it.

def _page(tmp_path: Path, text: str) -> Path:
    (tmp_path / "there.md").write_text("# A title\n\n## Same\n\n## Same\n\n## With `code` and: (marks) × ok\n")
    page = tmp_path / "page.md"
    page.write_text(text, encoding="utf-8")
    return page


@pytest.mark.parametrize("text, why", [
    ("see [x](missing.md)", "missing.md: no such file"),
    ("![pic](img/none.png)", "img/none.png: no such file"),
    ("see [x](there.md#nope)", "#nope: no such heading in there.md"),
    ("see [x](#nowhere) here", "#nowhere: no such heading in page.md"),
    ('<img src="gone.png" width=10>', "gone.png: no such file"),
    ("[ref]: ./absent.txt", "./absent.txt: no such file"),
    ("two [a](there.md) and [b](gone.md)", "gone.md: no such file"),
])
def test_the_checker_finds_each_kind_of_broken_link(tmp_path, text, why):
    problems = [broken(lk) for lk in links_in(_page(tmp_path, text))]
    assert why in problems


@pytest.mark.parametrize("text", [
    "see [x](there.md), [y](there.md#a-title), [z](there.md#same-1) and [w](there.md#with-code-and-marks--ok)",
    "an [outside](https://example.org/missing.md) link and a [mail](mailto:a@b.c)",
    "```\n[inside a fence](missing.md)\n```\nand `[in code](missing.md)`",
    "# Here\n\njump [back](#here)",
])
def test_the_checker_accepts_what_resolves_and_ignores_code(tmp_path, text):
    assert [broken(lk) for lk in links_in(_page(tmp_path, text))] == [None] * len(links_in(_page(tmp_path, text)))
