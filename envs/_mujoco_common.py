"""Shared plumbing of the two MuJoCo envs: headless GL backend choice, model loading, lazy offscreen
rendering and the env methods both envs share (state i/o, pickling, subgoal rendering input).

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
from typing import Sequence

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

from envs.common import restore_rng, rng_state  # noqa: E402

RGBA = tuple[float, float, float, float]


def load_model(filename: str) -> mujoco.MjModel:
    """Load an MJCF file shipped in ``envs/assets`` (path relative to this module, not the cwd)."""
    return mujoco.MjModel.from_xml_path(str(ASSETS / filename))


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


class MujocoGoalEnvMixin:
    """The methods the MuJoCo envs share; an env sets ``_model``, ``_data``, ``_renderer``, ``_subgoal``
    and ``_time_left`` in its constructor and calls ``_bind_views()`` once ``_data`` exists.
    """

    _VIEW_KEYS = ("_qpos", "_qvel", "_ctrl")

    def _bind_views(self) -> None:
        self._qpos = self._data.qpos
        self._qvel = self._data.qvel
        self._ctrl = self._data.ctrl

    # ------------------------------------------------------------ state i/o
    def get_state(self) -> dict:
        """Only the RNG carries over between episodes (every reset starts from ``mj_resetData``)."""
        return {"np_random": rng_state(self.np_random)}

    def set_state(self, state: dict) -> None:
        self.np_random = restore_rng(state["np_random"])

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_renderer"] = None
        for key in self._VIEW_KEYS:
            state.pop(key, None)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._bind_views()

    # ------------------------------------------------------------ rendering
    def set_render_subgoal(self, subgoal: np.ndarray | None, time_left: float | None = None) -> None:
        """Also draw this subgoal (and a time-left bar when ``time_left`` is given) in later renders."""
        self._subgoal = None if subgoal is None else np.asarray(subgoal, dtype=np.float64).reshape(-1).copy()
        self._time_left = None if time_left is None else float(time_left)

    def _time_bar_fraction(self) -> float:
        """``time_left`` in [-1, 1] mapped to the filled fraction of the time bar, clipped to [0, 1]."""
        return min(max((self._time_left + 1.0) / 2.0, 0.0), 1.0)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
