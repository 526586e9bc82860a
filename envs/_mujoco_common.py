"""Shared plumbing of the two MuJoCo envs: headless GL backend choice, lazy offscreen rendering, RNG state.

Headless rendering: ``mujoco`` reads ``MUJOCO_GL`` once, when it is first imported. Importing this
module before ``mujoco`` picks a backend that needs no display: ``egl`` when libEGL is present, else
``osmesa`` when libOSMesa is present. A value the user set explicitly is always kept. On Debian 12
the EGL path needs ``apt-get install -y --no-install-recommends libegl1 libopengl0 libgl1-mesa-dri``
(``libosmesa6`` for the OSMesa fallback).
"""

from __future__ import annotations

import ctypes.util
import os
import sys
from pathlib import Path
from typing import Any, Sequence

ASSETS = Path(__file__).resolve().parent / "assets"


def select_gl_backend() -> str | None:
    """Set ``MUJOCO_GL`` (and nothing else) to a headless backend if the user has not chosen one.

    Returns the backend in effect, or None when nothing could be chosen (mujoco then falls back to
    GLFW, which needs a display). Does nothing once ``mujoco`` has been imported, since mujoco only
    reads the variable at import time.
    """
    if "MUJOCO_GL" in os.environ:
        return os.environ["MUJOCO_GL"]
    if "mujoco" in sys.modules:
        return None
    platform = os.environ.get("PYOPENGL_PLATFORM", "").lower()
    if platform in ("egl", "osmesa"):
        choice: str | None = platform
    elif ctypes.util.find_library("EGL"):
        choice = "egl"
    elif ctypes.util.find_library("OSMesa"):
        choice = "osmesa"
    else:
        choice = None
    if choice is not None:
        os.environ["MUJOCO_GL"] = choice
    return choice


select_gl_backend()

import mujoco  # noqa: E402  (must follow the backend choice)
import numpy as np  # noqa: E402

RGBA = tuple[float, float, float, float]


def load_model(filename: str) -> mujoco.MjModel:
    """Load an MJCF file shipped in ``envs/assets`` (path relative to this module, not the cwd)."""
    return mujoco.MjModel.from_xml_path(str(ASSETS / filename))


def check_ctor_args(render_mode: str | None, goal_tolerance_scale: float, modes: Sequence[str]) -> float:
    """Validate the two common constructor arguments; returns the scale as a float."""
    if render_mode is not None and render_mode not in modes:
        raise ValueError(f"render_mode must be None or one of {list(modes)}, got {render_mode!r}")
    try:
        scale = float(goal_tolerance_scale)
    except (TypeError, ValueError):
        raise ValueError(f"goal_tolerance_scale must be a positive number, got {goal_tolerance_scale!r}") from None
    if not np.isfinite(scale) or scale <= 0.0:
        raise ValueError(f"goal_tolerance_scale must be > 0, got {goal_tolerance_scale!r}")
    return scale


def rng_state(rng: np.random.Generator) -> dict[str, Any]:
    """A picklable deep copy of a generator's bit-generator state."""
    state = rng.bit_generator.state
    return {k: (dict(v) if isinstance(v, dict) else v) for k, v in state.items()}


def restore_rng(state: dict[str, Any]) -> np.random.Generator:
    """A fresh generator of the same bit-generator type, set to ``state``."""
    bit_generator = getattr(np.random, state["bit_generator"])()
    bit_generator.state = state
    return np.random.Generator(bit_generator)


class LazyRenderer:
    """An offscreen ``mujoco.Renderer`` created on the first frame, so envs that never render pay nothing.

    It is not picklable; envs drop it in ``__getstate__`` and it is recreated on demand.
    """

    def __init__(self, model: mujoco.MjModel, width: int, height: int, camera: str) -> None:
        self._model = model
        self._width = width
        self._height = height
        self._camera = camera
        self._renderer: mujoco.Renderer | None = None

    def frame(self, data: mujoco.MjData, boxes: Sequence[tuple[np.ndarray, np.ndarray, RGBA]] = ()) -> np.ndarray:
        """Render one HxWx3 uint8 frame; ``boxes`` are extra (centre, half-size, rgba) boxes to draw."""
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self._model, height=self._height, width=self._width)
        renderer = self._renderer
        renderer.update_scene(data, camera=self._camera)
        scene = renderer.scene
        eye = np.eye(3).reshape(-1)
        for centre, half_size, rgba in boxes:
            if scene.ngeom >= scene.maxgeom:
                break
            mujoco.mjv_initGeom(
                scene.geoms[scene.ngeom], int(mujoco.mjtGeom.mjGEOM_BOX),
                np.asarray(half_size, dtype=np.float64), np.asarray(centre, dtype=np.float64),
                eye, np.asarray(rgba, dtype=np.float32),
            )
            scene.ngeom += 1
        return renderer.render().copy()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
