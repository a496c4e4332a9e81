"""Rendering: one GL context per process; RGB, metric depth and geom segmentation.

``gl`` (backend selection) is imported eagerly and never imports mujoco; everything that needs
mujoco (``SceneRenderer`` ...) is loaded lazily on first attribute access, so that
``import sim2d3d`` can choose ``MUJOCO_GL`` before mujoco is imported. See ``README.md`` here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from sim2d3d.render.gl import (
    GLBackendError,
    GLBackendInfo,
    backend_info,
    select_gl_backend,
    selected_backend,
)

_LAZY = {"SceneRenderer", "RenderOutput", "FreeCamera", "get_gl_context", "DEPTH_BACKGROUND"}

__all__ = [
    "GLBackendError",
    "GLBackendInfo",
    "backend_info",
    "select_gl_backend",
    "selected_backend",
    *sorted(_LAZY),
]

if TYPE_CHECKING:
    from sim2d3d.render.renderer import (  # noqa: F401
        DEPTH_BACKGROUND,
        FreeCamera,
        RenderOutput,
        SceneRenderer,
        get_gl_context,
    )


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        from sim2d3d.render import renderer

        return getattr(renderer, name)
    raise AttributeError(f"module 'sim2d3d.render' has no attribute {name!r}")
