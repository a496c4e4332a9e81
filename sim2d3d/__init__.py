"""sim2d3d: does a vision-language model's 2D affordance box and trace work on a robot?"""

__version__ = "0.1.0"

# Choose the headless GL backend (sets MUJOCO_GL / PYOPENGL_PLATFORM) before anything imports
# mujoco, which reads MUJOCO_GL once at import. Never imports mujoco itself; see sim2d3d/render/gl.py.
from sim2d3d.render.gl import GLBackendError as _GLBackendError
from sim2d3d.render.gl import select_gl_backend as _select_gl_backend

try:
    _select_gl_backend(quick=True)  # a ~2 ms listing; the full probe runs at the first render
except _GLBackendError as _exc:  # rendering unavailable; the rest of the package still works
    import warnings as _warnings

    _warnings.warn(str(_exc), RuntimeWarning, stacklevel=2)
    del _warnings, _exc
