"""The process-wide GL context shared by every :class:`~sim2d3d.render.SceneRenderer`.

Created lazily (:func:`get_gl_context`) for the backend chosen by :mod:`sim2d3d.render.gl`, made
current at creation. Renderers register in :data:`_LIVE` so that, at exit, their ``MjrContext``
objects are freed while the GL context still exists, and then the context itself.
"""

from __future__ import annotations

import atexit
import weakref
from typing import Any, Protocol

from sim2d3d.render.gl import GLBackendError, select_gl_backend

try:  # before mujoco is imported (no-op when `import sim2d3d` already did it)
    select_gl_backend(quick=True)
except GLBackendError:
    pass  # raised again (cached) when a GL context is first needed

import mujoco  # noqa: E402

__all__ = ["GL_MAX_SIZE", "get_gl_context", "make_current_if_open"]

GL_MAX_SIZE = (2048, 2048)
"""Size the process-wide GL context is created with (EGL ignores it; OSMesa / GLFW allocate it)."""



class Closable(Protocol):
    """What the context needs of a renderer (a ``SceneRenderer``): a way to free its GL objects."""

    def close(self) -> None: ...


_GL_CONTEXT: Any = None
_LIVE: "weakref.WeakSet[Closable]" = weakref.WeakSet()


def _gl_context_class() -> type:
    backend = select_gl_backend()  # raises GLBackendError with install hints
    if backend == "egl":
        from mujoco.egl import GLContext
    elif backend == "osmesa":
        from mujoco.osmesa import GLContext
    elif backend == "glfw":
        from mujoco.glfw import GLContext
    else:
        GLContext = getattr(mujoco, "GLContext", None)
        if GLContext is None:
            raise GLBackendError(f"mujoco has no GL context for MUJOCO_GL={backend!r}")
    # Freed explicitly by _shutdown (at exit, before mujoco.egl terminates the display); a
    # __del__ running later, after some other library's atexit eglTerminate, would only raise.
    return type(f"_Shared{GLContext.__name__}", (GLContext,), {"__del__": lambda self: None})


def get_gl_context() -> Any:
    """The process-wide GL context (created and made current on first call)."""
    global _GL_CONTEXT
    if _GL_CONTEXT is None:
        ctx = _gl_context_class()(*GL_MAX_SIZE)
        ctx.make_current()
        _GL_CONTEXT = ctx
        # Registered after mujoco.egl registers its eglTerminate, so this runs first (LIFO).
        atexit.register(_shutdown)
    return _GL_CONTEXT


def make_current_if_open() -> None:
    """Make the shared context current when it exists (before freeing GL objects); else nothing."""
    if _GL_CONTEXT is not None:
        _GL_CONTEXT.make_current()


def _shutdown() -> None:
    """Free every live MjrContext while the GL context still exists, then the context."""
    global _GL_CONTEXT
    for r in list(_LIVE):
        try:
            r.close()
        except Exception:  # noqa: BLE001 - best effort at exit
            pass
    if _GL_CONTEXT is not None:
        try:
            _GL_CONTEXT.free()
        except Exception:  # noqa: BLE001
            pass
        _GL_CONTEXT = None
