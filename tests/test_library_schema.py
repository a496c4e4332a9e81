"""object.yaml validation: every unknown key and bad value is one ObjectFileError naming the file and the
field; the contact sheet renders every object."""

from __future__ import annotations

import copy
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from sim2d3d.library import catalog, schema

GOOD = yaml.safe_load((catalog.objects_dir() / "mug_red" / "object.yaml").read_text())
FURNITURE = yaml.safe_load((catalog.objects_dir() / "cabinet_drawers" / "object.yaml").read_text())
PATH = Path("/nowhere/my_mug/object.yaml")


def mutate(base, path, value):
    d = copy.deepcopy(base)
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


BAD = [
    (GOOD, ("colour",), "red", r"\(top\): unknown key\(s\) \['colour'\]"),
    (GOOD, ("category",), KeyError, r"\(top\): missing key\(s\) \['category'\]"),
    (GOOD, ("category",), "Mug!", "category: must be a lower-case word"),
    (GOOD, ("nouns",), [], "nouns: must be a list of 1..16 words"),
    (GOOD, ("nouns",), "mug", "nouns: must be a list"),
    (GOOD, ("adjectives",), [3], r"adjectives\[0\]: must be a lower-case word"),
    (GOOD, ("base",), "floating", "base: must be one of"),
    (GOOD, ("mass",), -1, "mass: must be a number"),
    (GOOD, ("mass",), True, "mass: must be a number"),
    (GOOD, ("mass",), KeyError, "mass: a free object needs its mass"),
    (GOOD, ("friction",), [1, 2], "friction: must be a list of 3 numbers"),
    (GOOD, ("condim",), 5, "condim: must be one of"),
    (GOOD, ("visual",), [], "visual: must be a list of 1..64"),
    (GOOD, ("visual", 0, "mesh"), {"sweep": {}}, r"visual\[0\].mesh: unknown key\(s\) \['sweep'\]"),
    (GOOD, ("visual", 0, "mesh", "revolve", "segments"), 2, r"visual\[0\].mesh.revolve: segments must be"),
    (GOOD, ("visual", 0, "mesh", "revolve", "segments"), "many", r"visual\[0\].mesh.revolve: segments must be"),
    (GOOD, ("visual", 0, "mesh", "revolve", "twist"), 1, r"visual\[0\].mesh.revolve: unknown key\(s\) \['twist'\]"),
    (GOOD, ("visual", 0, "mesh", "revolve", "profile_rz"), KeyError, r"mesh.revolve: missing key\(s\) \['profile_rz'\]"),
    (GOOD, ("visual", 0, "mesh", "revolve", "profile_rz"), [[0, 0], [0.01]], r"visual\[0\].mesh.revolve: profile_rz"),
    (GOOD, ("visual", 0, "mesh", "revolve", "profile_rz"), [["a", 0], [0.01, 0]], r"visual\[0\].mesh.revolve"),
    (GOOD, ("visual", 0, "material", "rgba"), [1, 0, 0], r"visual\[0\].material.rgba: must be a list of 4"),
    (GOOD, ("visual", 0, "material", "rgba"), [2, 0, 0, 1], r"visual\[0\].material.rgba\[0\]: must be a number"),
    (GOOD, ("visual", 0, "material", "texture"), "marble", r"visual\[0\].material.texture: must be one of"),
    (GOOD, ("visual", 0, "material", "glow"), 1, r"visual\[0\].material: unknown key\(s\) \['glow'\]"),
    (GOOD, ("visual", 0, "material"), {"rgba": [1, 0, 0, 1], "seed": 3}, r"visual\[0\].material: seed, size, texrepeat and params need"),
    (GOOD, ("visual", 0, "pos"), [0, 0, 99], r"visual\[0\].pos\[2\]: must be a number"),
    (GOOD, ("visual", 0, "size"), [1, 1, 1], r"visual\[0\].size: a mesh takes its size from its generator"),
    (GOOD, ("visual", 0, "primitive"), "box", r"visual\[0\]: needs exactly one of mesh"),
    (GOOD, ("collision", 0, "type"), "torus", r"collision\[0\].type: must be one of"),
    (GOOD, ("collision", 0, "size"), [0.01], r"collision\[0\].size: must be a list of 2"),
    (GOOD, ("collision", 0), {"type": "mesh", "of": 9}, r"collision\[0\].of: must be an integer in \[0, 1\]"),
    (GOOD, ("collision", 0), {"ring": {"radius": 0.05}}, r"collision\[0\].ring: missing key\(s\)"),
    (GOOD, ("collision", 0), {"ring": {"radius": 0.05, "height": 0.05, "count": 3}}, r"collision\[0\].ring.count"),
    (GOOD, ("grasp", "axis"), [0, 0, 1], "grasp.axis: must be a non-zero horizontal direction"),
    (GOOD, ("grasp", "width"), "wide", "grasp.width: must be a number"),
    (GOOD, ("grasp", "hand"), "left", r"grasp: unknown key\(s\) \['hand'\]"),
    (GOOD, ("parts",), [{"name": "lid"}], "parts: only a fixed object|parts\\[0\\]: missing key"),
    (FURNITURE, ("parts", 0, "joint", "type"), "ball", r"parts\[0\].joint.type: must be one of"),
    (FURNITURE, ("parts", 0, "joint", "range"), [0.2, 0.0], r"parts\[0\].joint.range: must be increasing"),
    (FURNITURE, ("parts", 0, "joint", "axis"), [0, 0, 0], r"parts\[0\].joint.axis: must not be zero"),
    (FURNITURE, ("parts", 0, "name"), "Top Drawer", r"parts\[0\].name: must match"),
    (FURNITURE, ("parts", 1, "name"), "drawer_bottom", "parts: part names must be distinct"),
    (FURNITURE, ("parts", 0, "visual", 0, "mesh", "rounded_box", "radius"), 1.0, r"parts\[0\].visual\[0\].mesh.rounded_box"),
]


@pytest.mark.parametrize("k", range(len(BAD)))
def test_bad_object_files_name_the_file_and_the_field(k):
    base, path, value, match = BAD[k]
    with pytest.raises(schema.ObjectFileError, match=match) as e:
        schema.parse(mutate(base, path, value), PATH)
    assert str(e.value).startswith("my_mug/object.yaml: ") and "\n" not in str(e.value)


def test_not_a_mapping_and_unreadable_files(tmp_path):
    with pytest.raises(schema.ObjectFileError, match=r"\(top\): must be a mapping"):
        schema.parse([1, 2], PATH)
    bad = tmp_path / "thing" / "object.yaml"
    bad.parent.mkdir()
    bad.write_text("visual: [unclosed\n")
    with pytest.raises(schema.ObjectFileError, match=r"thing/object.yaml: \(file\): ScannerError|ParserError"):
        schema.load(bad)
    bad.write_bytes(b"\xff\xfe")
    with pytest.raises(schema.ObjectFileError, match=r"thing/object.yaml: \(file\)"):
        schema.load(bad)
    with pytest.raises(schema.ObjectFileError, match=r"\(folder\)"):
        schema.parse(GOOD, Path("/x/Bad Name/object.yaml"))


def test_every_shipped_file_is_valid_and_documents_itself():
    for name in catalog.names():
        d = catalog.load(name)
        assert d.name == name and d.nouns
        text = (catalog.objects_dir() / name / "object.yaml").read_text()
        assert text.startswith(f"# {name}: ")  # a line saying what the object is


def test_contact_sheet_renders_every_object_distinctly(tmp_path):
    from sim2d3d.library.sheet import render_sheet

    names = list(catalog.names())
    sheet = render_sheet(tmp_path / "sheet.png", names=names, tile=64, cols=8)
    assert sheet.shape == (64 * -(-len(names) // 8), 64 * 8, 3) and (tmp_path / "sheet.png").stat().st_size > 1000
    tiles = [sheet[r * 64 + 20:(r + 1) * 64, c * 64:(c + 1) * 64] for r in range(-(-len(names) // 8)) for c in range(8)]
    floor = np.median(np.concatenate([t[:4].reshape(-1, 3) for t in tiles[:len(names)]]), axis=0)
    for name, t in zip(names, tiles):  # something other than the floor is in every tile
        assert (np.abs(t.astype(int) - floor).sum(-1) > 60).mean() > 0.02, name


def test_cli_writes_the_sheet(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    out = subprocess.run([sys.executable, "-m", "sim2d3d.library", f"sheet={tmp_path / 's.png'}", "tile=48", "cols=10"],
                         capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list) and len(node) <= 8:
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


HOSTILE = (None, 5, -1e308, float("nan"), float("inf"), True, "x", "", [], {}, [None], [[1, 2, 3]] * 3, {"a": 1},
           [1e9, 1e9, 1e9], 2**70)


@pytest.mark.parametrize("base", [GOOD, FURNITURE], ids=["mug_red", "cabinet_drawers"])
def test_any_hostile_value_anywhere_is_an_object_file_error(base):
    """Every field of a real file, replaced by each hostile value: valid, or one ObjectFileError line."""
    count = 0
    for path in _paths(base):
        if not path:
            continue
        for value in HOSTILE:
            try:
                schema.parse(mutate(base, path, value), PATH)
            except schema.ObjectFileError as e:
                assert str(e).startswith("my_mug/object.yaml: ") and "\n" not in str(e), (path, value)
            count += 1
    assert count > 500
