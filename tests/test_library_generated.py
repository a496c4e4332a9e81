"""sim2d3d.library.generated: a generator's object file is its text, written only when the library's
schema accepts it; every generator beside a library object reproduces its committed file."""

from __future__ import annotations

import runpy

import pytest
import yaml

from sim2d3d.library import catalog, schema
from sim2d3d.library.generated import FILE_NAME, object_text, r6, write_beside

GENERATORS = sorted(catalog.objects_dir().glob("*/generate.py"))


def test_every_generator_reproduces_its_committed_file():
    assert len(GENERATORS) >= 4
    for gen in GENERATORS:
        assert (gen.parent / FILE_NAME).read_text() == runpy.run_path(str(gen))["text"](), gen.parent.name


def test_a_file_is_written_beside_its_generator_and_reads_back_as_the_definition(tmp_path):
    gen = catalog.objects_dir() / "slide_box" / "generate.py"
    definition = runpy.run_path(str(gen))["definition"]()
    folder = tmp_path / "slide_box"
    folder.mkdir()
    out = write_beside(str(folder / "generate.py"), object_text("# a test copy\n", definition))
    assert out == folder / FILE_NAME and out.read_text().startswith("# a test copy\n")
    assert yaml.safe_load(out.read_text()) == definition
    assert schema.load(out)._replace(path=None) == catalog.load("slide_box")._replace(path=None)


def test_a_file_the_library_refuses_is_not_written(tmp_path):
    definition = runpy.run_path(str(catalog.objects_dir() / "mixer_tap" / "generate.py"))["definition"]()
    folder = tmp_path / "mixer_tap"
    folder.mkdir()
    with pytest.raises(schema.ObjectFileError) as e:
        write_beside(str(folder / "generate.py"), object_text("", {**definition, "base": "flying"}))
    assert "base" in str(e.value) and "\n" not in str(e.value)
    assert not (folder / FILE_NAME).exists()


def test_numbers_are_rounded_to_the_micrometre_and_minus_zero_is_zero():
    assert r6(0.1234567) == 0.123457 and str(r6(-0.0000001)) == "0.0"
    assert object_text("", {"pos": [r6(-1e-9), r6(2 / 3)]}) == "pos: [0.0, 0.666667]\n"
