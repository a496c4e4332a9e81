"""``python -m sim2d3d.doctor [--json]``: can this machine render? What to install if not.

Probes EGL and OSMesa with :func:`sim2d3d.render.gl.probe_backend` and renders a small test frame
with each backend that passes, prints the versions that matter (python, sim2d3d, mujoco, mink,
numpy, PyOpenGL; the GL vendor / renderer of each working backend), the backend a run would use,
and for each failing piece the Debian/Ubuntu package and the command that installs it.

Every backend is tried in its own subprocess (``--probe NAME``): mujoco reads ``MUJOCO_GL`` once at
import and sim2d3d keeps one GL context per process, so one process can test only one backend.
Exit status 0 when the backend a run would use renders; 1 when it does not (none works, or only
another one does: the output then says which ``MUJOCO_GL`` to start with).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import platform
import shutil
import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

import sim2d3d
from sim2d3d.render.gl import BACKEND_PACKAGES, backend_info, probe_backend

__all__ = ["BackendReport", "DoctorReport", "diagnose", "format_report", "probe_in_this_process", "main"]

PROBED = ("egl", "osmesa")
"""The headless backends the doctor probes, in the order a run tries them."""
TEST_SIZE = (64, 48)
"""(width, height) [px] of the test frame."""
_TEST_XML = """<mujoco><worldbody><light pos="0 0 3"/>
  <camera name="eye" pos="0 0 2" xyaxes="1 0 0 0 1 0"/>
  <geom name="box" type="box" size="0.3 0.3 0.3" rgba="1 0 0 1"/>
</worldbody></mujoco>"""
_VERSIONS = ("sim2d3d", "mujoco", "mink", "numpy", "PyOpenGL")
_CHILD_TIMEOUT_S = 120.0


class BackendReport(NamedTuple):
    backend: str  # 'egl', 'osmesa' (or the user's MUJOCO_GL)
    ok: bool  # probe passed and the test frame rendered, not blank
    detail: str  # what the probe found, or why it failed
    frame: str  # "64x48, not blank" / what was wrong with it; "" when nothing was rendered
    gl_vendor: str  # GL_VENDOR of the test frame's context ("" when unknown)
    gl_renderer: str  # GL_RENDERER ("" when unknown)


class DoctorReport(NamedTuple):
    versions: dict[str, str]  # package -> version ("not installed"); 'python' -> version and path
    backends: tuple[BackendReport, ...]
    run_backend: str | None  # the backend a run would use (None: nothing usable was listed)
    run_source: str  # how a run chooses it
    install: tuple[str, ...]  # commands that install what is missing
    ok: bool  # the backend a run would use renders


# --------------------------------------------------------------------------------- one backend


def _test_frame_verdict(rgb, seg, box_id: int) -> str:
    """'' when the frame shows the red test box at the centre on an empty background; else why not."""
    h, w = seg.shape
    centre, corner = rgb[h // 2, w // 2].astype(int), int(seg[0, 0])
    if int(seg[h // 2, w // 2]) != box_id:
        return "the test box is not at the centre of the segmentation"
    if corner != -1:
        return f"the corner shows geom {corner}, not background"
    if not (centre[0] > 100 and centre[0] > 2 * max(centre[1], centre[2], 1)):
        return f"the red test box renders as RGB {tuple(centre.tolist())}"
    return ""


def _gl_strings() -> tuple[str, str]:
    """(GL_VENDOR, GL_RENDERER) of the current context; empty strings when PyOpenGL cannot say."""
    try:
        from OpenGL import GL

        return tuple((GL.glGetString(k) or b"").decode(errors="replace") for k in (GL.GL_VENDOR, GL.GL_RENDERER))
    except Exception:  # noqa: BLE001 - informational only
        return "", ""


def _render_test_frame() -> tuple[str, str, str, bool]:
    """(frame note, vendor, renderer, ok): a red box seen from above through :class:`SceneRenderer`."""
    import mujoco

    from sim2d3d.render import SceneRenderer

    model = mujoco.MjModel.from_xml_string(_TEST_XML)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    w, h = TEST_SIZE
    with SceneRenderer(model, w, h) as renderer:
        out = renderer.render_all(data, "eye", depth=False)
        vendor, gl_renderer = _gl_strings()
    why = _test_frame_verdict(out.rgb, out.seg, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "box"))
    return f"{w}x{h}, " + (why or "not blank"), vendor, gl_renderer, not why


def probe_in_this_process(backend: str) -> BackendReport:
    """Probe ``backend`` and render the test frame with it, in this process (the ``--probe`` child).

    Must run in a fresh process whose ``PYOPENGL_PLATFORM`` (egl / osmesa) or ``MUJOCO_GL`` (any
    other backend) names ``backend``, so that mujoco is set up for it."""
    if backend in PROBED:
        ok, detail = probe_backend(backend)
    else:
        ok, detail = True, f"MUJOCO_GL={backend} set by the user (not probed)"
    if not ok:
        return BackendReport(backend, False, detail, "", "", "")
    try:
        frame, vendor, gl_renderer, rendered = _render_test_frame()
    except Exception as exc:  # noqa: BLE001 - reported, not raised
        return BackendReport(backend, False, f"{detail}; the test frame failed: {exc}", "", "", "")
    return BackendReport(backend, rendered, detail, frame, vendor, gl_renderer)


# --------------------------------------------------------------------------------- the parent


def _child_env(backend: str) -> dict[str, str]:
    """The environment of the ``--probe`` child: only ``backend`` allowed."""
    env = dict(os.environ)
    if backend in PROBED:
        env.pop("MUJOCO_GL", None)
        env["PYOPENGL_PLATFORM"] = backend  # the import-time listing then tries only this one
    return env


def _probe_in_child(backend: str) -> BackendReport:
    """The ``--probe`` child's report; it starts in the folder this sim2d3d was imported from, so
    that ``-m`` finds the same package first."""
    cmd = [sys.executable, "-m", "sim2d3d.doctor", "--probe", backend]
    root = Path(sim2d3d.__file__).resolve().parents[1]
    try:
        proc = subprocess.run(cmd, env=_child_env(backend), cwd=root, capture_output=True, text=True,
                              timeout=_CHILD_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return BackendReport(backend, False, f"the probe process hung for {_CHILD_TIMEOUT_S:.0f} s", "", "", "")
    lines = proc.stdout.strip().splitlines()
    try:
        return BackendReport(**json.loads(lines[-1]))
    except (IndexError, ValueError, TypeError):
        tail = " | ".join(proc.stderr.strip().splitlines()[-3:])
        return BackendReport(backend, False, f"the probe process exited with {proc.returncode}: {tail}", "", "", "")


def _versions() -> dict[str, str]:
    out = {"python": f"{platform.python_version()} ({sys.executable})"}
    for name in _VERSIONS:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    out["sim2d3d"] += f" ({Path(sim2d3d.__file__).resolve().parent})"
    return out


def _not_installed(packages: list[str]) -> list[str]:
    """The Debian packages dpkg does not list as installed (all of them when there is no dpkg)."""
    if shutil.which("dpkg-query") is None:
        return packages
    missing = []
    for p in packages:
        q = subprocess.run(["dpkg-query", "-W", "-f=${Status}", p], capture_output=True, text=True)
        if "install ok installed" not in q.stdout:
            missing.append(p)
    return missing


def _install_commands(backends: tuple[BackendReport, ...], versions: dict[str, str]) -> tuple[str, ...]:
    """`sudo apt-get install` per failing backend: what dpkg lacks, or, when all its packages are
    installed but it still fails, all of them with ``--reinstall``; `pip install PyOpenGL` when missing."""
    out = []
    for r in backends:
        if not r.ok and r.backend in BACKEND_PACKAGES:
            wanted = BACKEND_PACKAGES[r.backend].split()
            missing = _not_installed(wanted)
            flags = "-y" if missing else "-y --reinstall"
            out.append(f"sudo apt-get install {flags} {' '.join(missing or wanted)}")
    if versions["PyOpenGL"] == "not installed":
        out.append(f"{sys.executable} -m pip install PyOpenGL")
    return tuple(out)


def _run_choice() -> tuple[str | None, str]:
    """(backend, how): what a run started like this process would use (import's listing)."""
    info = backend_info()
    if info is None:
        return None, f"neither {' nor '.join(PROBED)} loads"
    if info.source == "user":
        return info.backend, f"MUJOCO_GL={os.environ.get('MUJOCO_GL', info.backend)} set by the user"
    return info.backend, f"MUJOCO_GL is not set: the first of {', '.join(PROBED)} whose library is there"


def diagnose() -> DoctorReport:
    """Probe every backend (one subprocess each) and put the report together."""
    run_backend, run_source = _run_choice()
    names = list(PROBED) + ([run_backend] if run_backend and run_backend not in PROBED else [])
    backends = tuple(_probe_in_child(name) for name in names)
    versions = _versions()
    ok = any(r.ok and r.backend == run_backend for r in backends)
    return DoctorReport(versions, backends, run_backend, run_source, _install_commands(backends, versions), ok)


# --------------------------------------------------------------------------------- output


def _backend_lines(r: BackendReport) -> list[str]:
    if not r.ok:
        return [f"  {r.backend:<7} FAIL  {r.detail}" + (f"; frame {r.frame}" if r.frame else "")]
    gl = " / ".join(s for s in (r.gl_vendor, r.gl_renderer) if s)
    return [f"  {r.backend:<7} ok    test frame {r.frame}; {r.detail}", *([f"          GL: {gl}"] if gl else [])]


def _verdict_lines(report: DoctorReport) -> list[str]:
    working = [r.backend for r in report.backends if r.ok]
    if report.ok:
        return [f"rendering works (with {report.run_backend})."]
    if working:
        return [f"a run would use {report.run_backend or 'nothing'}, which does not render here; "
                f"{working[0]} does: start with MUJOCO_GL={working[0]} (e.g. export MUJOCO_GL={working[0]})."]
    return ["rendering does not work: no backend can render.",
            "Install EGL (preferred) or OSMesa as above, then run `python -m sim2d3d.doctor` again."]


def format_report(report: DoctorReport) -> str:
    """The short human-readable report."""
    v = report.versions
    lines = ["sim2d3d doctor", f"  python   {v['python']}", f"  sim2d3d  {v['sim2d3d']}",
             "  " + "  ".join(f"{k} {v[k]}" for k in _VERSIONS[1:]), "GL backends (each in its own process):"]
    for r in report.backends:
        lines += _backend_lines(r)
    lines.append(f"a run would use: {report.run_backend or 'none'} ({report.run_source})")
    if report.install:
        lines.append("to install what is missing (Debian/Ubuntu):")
        lines += [f"  {cmd}" for cmd in report.install]
    return "\n".join(lines + _verdict_lines(report))


def _as_json(report: DoctorReport) -> str:
    d = report._asdict()
    d["backends"] = [r._asdict() for r in report.backends]
    return json.dumps(d, indent=2)


def parse(argv: list[str] | None) -> argparse.Namespace:
    """The command line's options, checked, nothing probed (what `main` runs); a bad one exits 2 (argparse)."""
    parser = argparse.ArgumentParser(prog="python -m sim2d3d.doctor", description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--probe", metavar="BACKEND", help=argparse.SUPPRESS)  # the per-backend child
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    if args.probe:
        print(json.dumps(probe_in_this_process(args.probe)._asdict()))
        return 0
    report = diagnose()
    print(_as_json(report) if args.json else format_report(report))
    return 0 if report.ok else 1


if __name__ == "__main__":
    sys.exit(main())
