"""Platforms: a 2-D ball has to ride two moving platforms up to a goal on an upper ledge.

The original env is built on Box2D (one ``world.Step(1/60, 10, 8)`` per env step). This module
rebuilds it on pymunk (Chipmunk) and emulates the Box2D behaviour that matters here:

- Box2D integrates velocities, solves contacts and then moves bodies with the *new* velocity.
  Chipmunk moves bodies first with the *old* velocity. The ball therefore gets a no-op Chipmunk
  position function and is moved right after ``space.step`` (``p += (v + v_bias) dt``), which is the
  Box2D order. Velocities are clipped per component to +-0.9 (and the angular velocity to +-19.9)
  only after that move, so, as in the original, displacements use the unclipped velocity.
- Box2D polygons carry a 0.01 skin: the boxes get a pymunk polygon radius of 0.01, so the ball rests
  about 0.055 above a surface.
- Box2D's position correction removes 20% of the penetration beyond the 0.005 slop per step;
  ``collision_slop = 0.005`` and ``collision_bias = 0.8**60`` do the same in Chipmunk.
- Box2D bounces only for normal approach speeds above 1 m/s, measured after this step's gravity and
  push force have been integrated, with restitution max(0.4, 0) = 0.4. A pre-solve handler sets each
  contact's restitution so that Chipmunk (which measures the approach speed before integrating
  forces) produces exactly that bounce, and zero below the threshold.
- Box2D mixes friction as sqrt(0.2 * 0.2) = 0.2; the ball's pymunk friction is 1.0 and the boxes'
  0.2 so that pymunk's product is 0.2.
- Kinematic platforms are placed at their formula position and given their formula velocity before
  the step; Box2D collides them there and then integrates them, so the observation shows
  ``formula + v/60``. The triggered platform's velocity uses amplitude 0.75 while its position has
  derivative amplitude 0.5 (the original's wrong angular frequency), reproduced here.
- The trigger is a zone (strict inequalities) that activates platform1 for 60 pi steps; it updates
  after the physics step and can re-trigger in the same update when it deactivates.
- ``reset()`` moves only the ball, so the platform entries of the first observation of an episode are
  stale: zeros after construction, the previous episode's last values afterwards. They are kept in
  ``get_state()``.
- The goal x is ``-0.5 + U(-0.1, 0.1)`` drawn from ``self.np_random`` at every reset; y is 0.45.

Design choice: the pymunk space is rebuilt at every ``reset()``. Box2D keeps its world, but the
only things that carry over there (contact caches of a ball that is teleported, platforms that are
re-placed before the first solve) do not influence the next episode, whereas Chipmunk's cached
impulses and spatial-index state would make an episode depend on the history of the space object.
Rebuilding makes every episode a pure function of (np_random state, stale platform observation),
which is exactly what ``get_state``/``set_state`` store, so a restored env continues bit-identically.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
import pymunk
from gymnasium import spaces

from envs.common import check_ctor_args, rng_state
from envs.hierarchy import HierarchyView
from pymunk._chipmunk_cffi import ffi as _ffi, lib as _lib

DT = 1.0 / 60.0
GRAVITY = -9.8
EPISODE_LENGTH = 500
ITERATIONS = 10
SKIN = 0.01  # Box2D polygon radius
SLOP = 0.005  # Box2D linear slop
BAUMGARTE = 0.2
RESTITUTION = 0.4
RESTITUTION_THRESHOLD = 1.0  # m/s
FRICTION = 0.2

BALL_RADIUS = 0.05
BALL_DENSITY = 1.0
BALL_START = (-0.8, -0.55)
PUSH_FORCE = 0.1
MAX_VEL_COMP = 0.9  # 1 - 0.1
MAX_ANG_VEL = 20.0  # 1 / radius, normalisation of ang_vel
MAX_ANG_VEL_CLIP = 19.9

GOAL_Y = 0.45
GOAL_X_MEAN = -0.5
GOAL_X_HALF_RANGE = 0.1
GOAL_RADIUS = 0.05

PLATFORM_SIZE = (0.5, 0.1)
PLATFORM0_X = 0.75
PLATFORM1_X = 0.25
MAX_ACT_TIME = 2.0 * math.pi / DT / 2.0  # 60 pi = 188.4956 steps
TRIGGER_ZONE = (-0.05, 0.05, -0.6, -0.5)  # x_lo, x_hi, y_lo, y_hi (strict)

# (centre, size) of the static boxes: catch floor, ground, left wall, right wall, upper ledge
STATIC_BOXES = (
    ((0.0, -1.5), (2.0, 1.0)),
    ((-0.25, -0.95), (1.5, 0.7)),
    ((-1.5, 0.0), (1.0, 10.0)),
    ((1.5, 0.0), (1.0, 10.0)),
    ((-0.5, 0.35), (1.0, 0.1)),
)

OBS_DIM = 13
POSITION_IDX = (9, 10)
VELOCITY_IDX = (11, 12)


def platform0_motion(step_index: int) -> tuple[float, float]:
    """Centre y and vy of the continuous platform at ``t = step_index / 60``."""
    phase = 3.0 * step_index * DT - 0.8 * math.pi
    return -0.4 + 0.25 * math.sin(phase), 0.75 * math.cos(phase)


def platform1_motion(time_since_act: float, active: bool) -> tuple[float, float]:
    """Centre y and vy of the triggered platform (velocity amplitude 0.75, as in the original)."""
    phase = 2.0 * time_since_act * DT
    return 0.1 + 0.25 * math.cos(phase), (-0.75 * math.sin(phase) if active else 0.0)


def _achieved_subgoal(obs: np.ndarray) -> np.ndarray:
    """Ball position and velocity (flat indices 9-12); a plain copy, no clipping."""
    return np.array(np.asarray(obs, dtype=np.float64)[..., 9:13], dtype=np.float64)


HIERARCHY = HierarchyView(
    name="platforms",
    episode_length=EPISODE_LENGTH,
    low_obs_indices=tuple(range(OBS_DIM)),
    subgoal_low=-np.ones(4),
    subgoal_high=np.ones(4),
    achieved_subgoal=_achieved_subgoal,
    norm_groups=((0, 1), (2, 3)),
    epsilon0=np.array([0.05, 0.2]),
    top_budget={"hac": 10, "hits": 10},
    group_names=("position", "velocity"),
)


def _no_position_update(body: pymunk.Body, dt: float) -> None:
    """The ball is moved after the solve instead (Box2D order)."""


class PlatformsEnv(gymnasium.Env):
    """Gymnasium goal env reproducing the original Platforms-v1 on pymunk."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 60}

    def __init__(self, render_mode: str | None = None, goal_tolerance_scale: float = 1.0) -> None:
        scale = check_ctor_args(render_mode, goal_tolerance_scale, self.metadata["render_modes"])
        self.render_mode = render_mode
        self.goal_tolerance_scale = scale
        self._tol = GOAL_RADIUS * self.goal_tolerance_scale
        inf = np.inf
        low = np.array([-1.0, -1.0, -1.0, -inf, -inf, -1.0, -1.0, -inf, -inf, -1.0, -1.0, -1.0, -1.0])
        self.observation_space = spaces.Dict(
            {
                "observation": spaces.Box(low, -low, dtype=np.float64),
                "achieved_goal": spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64),
                "desired_goal": spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.max_episode_length = EPISODE_LENGTH
        # platform0 (x, y, vx, vy) + platform1 (x, y, vx, vy): what the next reset observation shows
        self._platform_obs = [0.0] * 8
        self._goal = (GOAL_X_MEAN, GOAL_Y)
        self._goal_arr = np.array(self._goal)
        self._step = 0
        self._trigger_active = False
        self._trigger_time = 0.0
        self._subgoal: np.ndarray | None = None
        self._subgoal_time: float | None = None
        self._build_space()

    # ---------------------------------------------------------------- world
    def _build_space(self) -> None:
        space = pymunk.Space()
        space.gravity = (0.0, GRAVITY)
        space.iterations = ITERATIONS
        space.collision_slop = SLOP
        space.collision_bias = (1.0 - BAUMGARTE) ** (1.0 / DT)
        space.sleep_time_threshold = float("inf")
        for centre, size in STATIC_BOXES:
            hx, hy = size[0] / 2.0, size[1] / 2.0
            cx, cy = centre
            corners = [(cx - hx, cy - hy), (cx + hx, cy - hy), (cx + hx, cy + hy), (cx - hx, cy + hy)]
            shape = pymunk.Poly(space.static_body, corners, radius=SKIN)
            shape.friction = FRICTION
            shape.elasticity = 0.0
            space.add(shape)
        self._platforms = []
        for _ in range(2):
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            body.position_func = _no_position_update
            shape = pymunk.Poly.create_box(body, PLATFORM_SIZE, radius=SKIN)
            shape.friction = FRICTION
            shape.elasticity = 0.0
            space.add(body, shape)
            self._platforms.append(body)
        ball = pymunk.Body()
        ball.position_func = _no_position_update
        circle = pymunk.Circle(ball, BALL_RADIUS)
        circle.density = BALL_DENSITY
        circle.friction = 1.0  # pymunk multiplies: 1.0 * 0.2 = Box2D's sqrt(0.2 * 0.2)
        circle.elasticity = RESTITUTION
        circle.collision_type = 1
        space.add(ball, circle)
        space.on_collision(1, None, pre_solve=self._pre_solve)
        self._space = space
        self._ball = ball
        self._ball_vel = (0.0, 0.0)  # unclipped post-solve velocity (for the Box2D-order move)
        self._ball_w = 0.0

    def _pre_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        """Make a ball contact behave like Box2D's.

        - Box2D puts the contact point midway between the two surfaces (so the ball's lever arm for
          friction is ``r - penetration / 2``); Chipmunk uses the ball's surface point. The ball-side
          point is moved to the midpoint and the other point follows, so the separation is unchanged.
        - Box2D restitution: bounce with 0.4 x the approach speed measured after this step's force and
          gravity have been integrated, but only above 1 m/s.
        """
        arb = arbiter._arbiter
        cps = _lib.cpArbiterGetContactPointSet(arb)
        nx, ny = cps.normal.x, cps.normal.y  # from shape a (the ball, handler order) to the other shape
        for i in range(cps.count):
            point = cps.points[i]
            pa, pb, dist = point.pointA, point.pointB, point.distance
            mx, my = 0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y)
            point.pointA = (mx, my)
            point.pointB = (mx + dist * nx, my + dist * ny)
        _lib.cpArbiterSetContactPointSet(arb, _ffi.addressof(cps))
        ball = self._ball
        bv = ball.velocity
        ov = arbiter.shapes[1].body.velocity
        # approach speed along the normal (positive when the ball moves towards the other shape)
        approach_now = (bv.x - ov.x) * nx + (bv.y - ov.y) * ny
        f = ball.force
        inv_m = 1.0 / ball.mass
        approach_b2 = approach_now + ((f.x * inv_m) * nx + (f.y * inv_m + GRAVITY) * ny) * DT
        if approach_b2 > RESTITUTION_THRESHOLD and approach_now > 1e-6:
            arbiter.restitution = RESTITUTION * approach_b2 / approach_now
        else:
            arbiter.restitution = 0.0

    # ------------------------------------------------------------------ api
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """New goal x from ``np_random``; ball back to the start; platforms keep their stale obs."""
        super().reset(seed=seed)
        gx = GOAL_X_MEAN + float(self.np_random.uniform(-GOAL_X_HALF_RANGE, GOAL_X_HALF_RANGE))
        self._goal = (gx, GOAL_Y)
        self._goal_arr = np.array(self._goal)
        self._build_space()
        ball = self._ball
        ball.position = BALL_START
        ball.angle = 0.0
        ball.velocity = (0.0, 0.0)
        ball.angular_velocity = 0.0
        p = self._platform_obs
        self._platforms[0].position = (p[0], p[1])
        self._platforms[1].position = (p[4], p[5])
        self._step = 0
        self._trigger_active = False
        self._trigger_time = 0.0
        self._space.reindex_shapes_for_body(self._platforms[0])
        self._space.reindex_shapes_for_body(self._platforms[1])
        return self._obs(BALL_START[0], BALL_START[1], 0.0, 0.0, 0.0), {"is_success": False}

    def _obs(self, x: float, y: float, vx: float, vy: float, w: float) -> dict[str, np.ndarray]:
        p = self._platform_obs
        flat = np.array((w / MAX_ANG_VEL, p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], x, y, vx, vy))
        return {"observation": flat, "achieved_goal": flat[9:11], "desired_goal": self._goal_arr.copy()}

    def step(self, action):
        """Push, place the platforms, solve, move the ball, clip its velocity, update the trigger."""
        try:
            a = float(action[0])
        except (TypeError, IndexError):
            a = float(action)
        ball = self._ball
        ball.force = (PUSH_FORCE * a, 0.0)
        k = self._step
        y0, vy0 = platform0_motion(k)
        y1, vy1 = platform1_motion(self._trigger_time, self._trigger_active)
        p0, p1 = self._platforms
        p0.position = (PLATFORM0_X, y0)
        p0.velocity = (0.0, vy0)
        p1.position = (PLATFORM1_X, y1)
        p1.velocity = (0.0, vy1)
        self._space.step(DT)
        # Box2D order: move with the new (unclipped) velocity plus the position correction
        pymunk.Body.update_position(ball, DT)
        v = ball.velocity
        vx, vy = v.x, v.y
        w = ball.angular_velocity
        cx = -MAX_VEL_COMP if vx < -MAX_VEL_COMP else (MAX_VEL_COMP if vx > MAX_VEL_COMP else vx)
        cy = -MAX_VEL_COMP if vy < -MAX_VEL_COMP else (MAX_VEL_COMP if vy > MAX_VEL_COMP else vy)
        cw = -MAX_ANG_VEL_CLIP if w < -MAX_ANG_VEL_CLIP else (MAX_ANG_VEL_CLIP if w > MAX_ANG_VEL_CLIP else w)
        if cx != vx or cy != vy:
            ball.velocity = (cx, cy)
        if cw != w:
            ball.angular_velocity = cw
        pos = ball.position
        x, y = pos.x, pos.y
        # trigger (after the physics step, strict zone, may re-trigger right after deactivating)
        if self._trigger_active:
            self._trigger_time += 1.0
            if self._trigger_time >= MAX_ACT_TIME:
                self._trigger_active = False
        if not self._trigger_active and TRIGGER_ZONE[0] < x < TRIGGER_ZONE[1] and TRIGGER_ZONE[2] < y < TRIGGER_ZONE[3]:
            self._trigger_active = True
            self._trigger_time = 0.0
        self._step = k + 1
        self._platform_obs = [PLATFORM0_X, y0 + vy0 * DT, 0.0, vy0, PLATFORM1_X, y1 + vy1 * DT, 0.0, vy1]
        obs = self._obs(x, y, cx, cy, cw)
        dx, dy = x - self._goal[0], y - self._goal[1]
        success = math.sqrt(dx * dx + dy * dy) <= self._tol
        truncated = (not success) and self._step >= EPISODE_LENGTH
        return obs, (0.0 if success else -1.0), success, truncated, {"is_success": success}

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """0.0 where ``||achieved - desired|| <= 0.05 * goal_tolerance_scale`` else -1.0 (vectorised)."""
        ag = np.asarray(achieved_goal, dtype=np.float64)
        dg = np.asarray(desired_goal, dtype=np.float64)
        r = np.where(np.linalg.norm(ag - dg, axis=-1) <= self._tol, 0.0, -1.0)
        return float(r) if r.ndim == 0 else r

    # ------------------------------------------------------------ state i/o
    def get_state(self) -> dict:
        """What carries over between episodes: np_random's state and the stale platform observation."""
        return {
            "np_random": rng_state(self.np_random),
            "platform_obs": np.array(self._platform_obs, dtype=np.float64),
        }

    def set_state(self, state: dict) -> None:
        """Restore a ``get_state()`` taken at an episode boundary (the next call must be ``reset()``)."""
        self.np_random.bit_generator.state = state["np_random"]
        self._platform_obs = [float(v) for v in state["platform_obs"]]

    # ------------------------------------------------------------ rendering
    def set_render_subgoal(self, subgoal: np.ndarray | None, time_left: float | None = None) -> None:
        """Also draw this subgoal (position x, y, velocity x, y) in later renders."""
        self._subgoal = None if subgoal is None else np.asarray(subgoal, dtype=np.float64).copy()
        self._subgoal_time = time_left

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return self._render_image()

    def _render_image(self) -> np.ndarray:
        from PIL import Image, ImageDraw

        w_px, h_px = 600, 450
        scale = w_px / 2.0

        def px(x: float, y: float) -> tuple[float, float]:
            return ((x + 1.0) * scale, (0.75 - y) * scale)

        def box(draw, cx: float, cy: float, w: float, h: float, fill) -> None:
            x0, y0 = px(cx - w / 2, cy + h / 2)
            x1, y1 = px(cx + w / 2, cy - h / 2)
            draw.rectangle([x0, y0, x1, y1], fill=fill)

        def disc(draw, cx: float, cy: float, r: float, fill, outline=None, width: int = 1) -> None:
            x0, y0 = px(cx - r, cy + r)
            x1, y1 = px(cx + r, cy - r)
            draw.ellipse([x0, y0, x1, y1], fill=fill, outline=outline, width=width)

        def arrow(draw, x: float, y: float, vx: float, vy: float, colour) -> None:
            draw.line([px(x, y), px(x + 0.2 * vx, y + 0.2 * vy)], fill=colour, width=3)

        img = Image.new("RGB", (w_px, h_px), (255, 255, 255))
        draw = ImageDraw.Draw(img)
        for centre, size in STATIC_BOXES:
            box(draw, centre[0], centre[1], size[0], size[1], (102, 102, 102))
        box(draw, 0.0, -0.65, 0.1, 0.1, (230, 180, 40))  # trigger, drawn one height below its zone
        p0, p1 = self._platforms
        box(draw, p0.position.x, p0.position.y, *PLATFORM_SIZE, (179, 156, 130))
        colour1 = (51, 204, 51) if self._trigger_active else (204, 51, 51)
        box(draw, p1.position.x, p1.position.y, *PLATFORM_SIZE, colour1)
        gx, gy = self._goal
        disc(draw, gx, gy, 0.05, (0, 0, 0))
        disc(draw, gx, gy, 0.04, (255, 255, 255))
        if self._subgoal is not None:
            sx, sy, svx, svy = (float(v) for v in self._subgoal[:4])
            disc(draw, sx, sy, 0.05, (255, 127, 14), outline=(0, 0, 0), width=2)
            arrow(draw, sx, sy, svx, svy, (200, 90, 0))
            if self._subgoal_time is not None:
                frac = max(0.0, min(1.0, (float(self._subgoal_time) + 1.0) / 2.0))
                x0, y0 = px(sx - 0.05, sy + 0.08)
                draw.rectangle([x0, y0 - 4, x0 + frac * 0.1 * scale, y0], fill=(200, 90, 0))
        ball = self._ball
        bx, by = ball.position.x, ball.position.y
        disc(draw, bx, by, BALL_RADIUS, (0, 0, 0))
        ca, sa = math.cos(ball.angle), math.sin(ball.angle)
        draw.line([px(bx - ca * BALL_RADIUS, by - sa * BALL_RADIUS), px(bx + ca * BALL_RADIUS, by + sa * BALL_RADIUS)],
                  fill=(160, 160, 160), width=2)
        v = ball.velocity
        arrow(draw, bx, by, v.x, v.y, (30, 30, 200))
        return np.asarray(img, dtype=np.uint8)
