"""The MuJoCo room: one compiled model, the car placed kinematically, contacts and rendering.

Physics here is only geometry: the car's free joint is written from the bicycle model, then
``mj_kinematics`` + ``mj_collision`` report what the body touches (a mocap body would make no
contacts). Rendering uses EGL offscreen with shadows, reflections and multisampling off. Every
room's renderer draws in its process's one GL context, made at the process's first render, so a
``RoomSim`` can be built in one process and used in another (``SubprocVecEnv`` workers), and a
reset into a new room does not compile the shaders again.
"""

from __future__ import annotations

import logging
import math
import os
import sys
import threading
from typing import Any, ClassVar

os.environ.setdefault("MUJOCO_GL", "egl")
# llvmpipe: rasterise on the calling thread. Measured here at 120x160: 1.45 ms/frame with 0
# worker threads, 1.8 ms with 2 (the default on 2 cores), 2.1 ms with 1; and no contention
# between SubprocVecEnv workers.
os.environ.setdefault("LP_NUM_THREADS", "0")

import mujoco
import numpy as np
from numpy.typing import NDArray

from privnav.sim.geometry import MapGeometry, map_geometry
from privnav.sim.layout import Obstacle, walker_paths
from privnav.sim.mjcf import (
    CAR_BODY,
    CAR_GEOM,
    CAR_GEOM_GROUP,
    CAR_JOINT,
    FRONT_CAMERA,
    PERSON_GEOM_GROUP,
    SCREEN_GEOM_PREFIX,
    SCREEN_OFF_Z_M,
    TOP_CAMERA,
    WALKER_BODY_PREFIX,
    build_scene,
)
from privnav.sim.scene import SceneConfig
from privnav.sim.textures import SCREEN_PICTURES
from privnav.sim.track import Track

logger = logging.getLogger(__name__)

TOP_VIEW_SIZE_PX = (480, 640)
"""(height, width) of the top-down view."""


class _SharedContextRenderer(mujoco.Renderer):
    """A ``mujoco.Renderer`` that renders in its thread's one GL context instead of making its
    own (an EGL context is current in one thread at a time; a forked process makes its own).

    Under llvmpipe a new GL context recompiles MuJoCo's shaders: ~0.4 s a room (its MjrContext
    takes ~0.5 s in a fresh context, ~0.05 s in a used one), paid at every reset into a new
    room. Each renderer keeps its own ``MjrContext`` (the model's textures and offscreen
    buffer), binds it before each frame, and frees only that. The frames are the same pixels
    (tested). Written against mujoco 4.0.0's ``Renderer`` (the version pyproject pins).
    """

    _local = threading.local()  # this thread's {pid: GL context} and its generation
    _generation: ClassVar[int] = 0  # forget_contexts() starts a new one

    def __init__(self, model: mujoco.MjModel, height: int, width: int) -> None:
        # what Renderer.__init__ sets, less its GL context
        self._gl_context = None
        self._mjr_context = None
        for size, limit, name in (
            (width, model.vis.global_.offwidth, "width"),
            (height, model.vis.global_.offheight, "height"),
        ):
            if size > limit:
                raise ValueError(f"Renderer: image {name} {size} > the framebuffer's {limit}")
        self._width, self._height, self._model = width, height, model
        self._scene = mujoco.MjvScene(model=model, maxgeom=10000)
        self._scene_option = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, width, height)
        context = self._context()
        context.make_current()
        self._mjr_context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._mjr_context)
        self._mjr_context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._depth_rendering = False
        self._segmentation_rendering = False
        self._gl_context = context

    def render(self, *, out: NDArray[Any] | None = None) -> NDArray[Any]:
        if self._mjr_context is not None and self._gl_context is not None:
            self._gl_context.make_current()
            mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._mjr_context)
        return super().render(out=out)

    def close(self) -> None:
        """Free this renderer's MjrContext; the thread's GL context stays for the next (also
        from ``__del__``, so a context that died with its display is let go quietly)."""
        mjr, context = self._mjr_context, self._gl_context
        self._mjr_context = self._gl_context = None
        if mjr is not None and context is not None:
            try:
                with context.as_current():
                    mjr.free()
            except Exception as error:
                logger.debug("could not free a renderer's MjrContext: %s", error)

    @classmethod
    def _context(cls) -> Any:
        """This thread's GL context in this process, made on first use."""
        local = cls._local
        if getattr(local, "generation", None) != cls._generation:
            local.contexts, local.generation = {}, cls._generation
        if os.getpid() not in local.contexts:
            local.contexts[os.getpid()] = _shared_gl_context()
        return local.contexts[os.getpid()]

    @classmethod
    def forget_contexts(cls) -> None:
        """Make every thread start a new GL context (after the EGL display was terminated under
        the old ones)."""
        cls._generation += 1


def _shared_gl_context() -> Any:
    """A new EGL context that stays alive as long as its process (freed at exit with the
    display) and is made current only when it is not already (``eglMakeCurrent`` costs ~13 µs,
    asking ~2 µs)."""
    from mujoco import egl

    class _SharedGLContext(egl.GLContext):
        def make_current(self) -> None:
            current = egl.EGL.eglGetCurrentContext()
            if not (current and current.address == self._context.address):
                super().make_current()

        def __del__(self) -> None:
            pass

    return _SharedGLContext(*TOP_VIEW_SIZE_PX[::-1])


_DEAD_DISPLAY_ERRORS = ("EGL_NOT_INITIALIZED", "EGL_BAD_DISPLAY", "EGL_BAD_CONTEXT")
"""What EGL answers when the display was terminated under MuJoCo."""


def _make_renderer(model: mujoco.MjModel, height: int, width: int) -> mujoco.Renderer:
    """A renderer in its thread's shared EGL context (a plain ``mujoco.Renderer`` under other
    GL backends), re-initialising MuJoCo's shared EGL display if it was terminated.

    MuJoCo keeps one EGL display per process; another library that terminates the same Mesa
    device display (seen in a long test session) leaves every later context creation failing
    (``EGL_NOT_INITIALIZED`` in ``eglChooseConfig``) and the thread's context unusable once it
    is no longer current (``EGL_BAD_DISPLAY`` in ``eglMakeCurrent``). Initialising the display
    again and making a new context fixes both.
    """
    make = _SharedContextRenderer if os.environ.get("MUJOCO_GL") == "egl" else mujoco.Renderer
    try:
        return make(model, height, width)
    except Exception as error:
        egl = sys.modules.get("mujoco.egl")
        if egl is None or not any(code in str(error) for code in _DEAD_DISPLAY_ERRORS):
            raise
        logger.warning("MuJoCo's EGL display was terminated by someone else; initialising it again")
        egl.EGL_DISPLAY = None  # type: ignore[attr-defined]
        _SharedContextRenderer.forget_contexts()
        return make(model, height, width)


def _fast_render_flags(scene: mujoco.MjvScene) -> None:
    # Measured here: shadows and reflections cost ~20-60x per frame under llvmpipe.
    for flag in (
        mujoco.mjtRndFlag.mjRND_SHADOW,
        mujoco.mjtRndFlag.mjRND_REFLECTION,
        mujoco.mjtRndFlag.mjRND_SKYBOX,
    ):
        scene.flags[flag] = 0


class RoomSim:
    """A room with a car in it: place the car, ask what it touches, render its camera.

    Args:
        scene: the room description (see :class:`~privnav.sim.scene.SceneConfig`).
    """

    def __init__(self, scene: SceneConfig) -> None:
        self.scene = scene
        self.track = Track(scene.track)
        built = build_scene(scene, self.track)
        self.obstacles: list[Obstacle] = built.obstacles
        self.model = mujoco.MjModel.from_xml_string(built.xml)
        for name, image in built.textures.items():
            tex = self.model.texture(name)
            adr, size = int(tex.adr[0]), int(tex.height[0] * tex.width[0] * tex.nchannel[0])
            # Row 0 of a 2-D texture maps to the plane's +y edge (checked by tests/sim).
            self.model.tex_data[adr : adr + size] = np.ascontiguousarray(image).ravel()
        self.data = mujoco.MjData(self.model)
        self.walker_paths = walker_paths(scene, self.track)
        self._walker_mocap = [
            int(self.model.body(f"{WALKER_BODY_PREFIX}_{i}").mocapid[0])
            for i in range(len(self.walker_paths))
        ]
        self._qpos = int(self.model.joint(CAR_JOINT).qposadr[0])
        self._car_geom = self.model.geom(CAR_GEOM).id
        self._car_z = float(self.model.body(CAR_BODY).pos[2])
        self._camera_renderer: mujoco.Renderer | None = None
        self._top_renderer: mujoco.Renderer | None = None
        self._segment_renderer: mujoco.Renderer | None = None
        self._camera_option = mujoco.MjvOption()
        self._camera_option.geomgroup[CAR_GEOM_GROUP] = 0  # the lens does not see its own car
        self._no_person_option = mujoco.MjvOption()
        self._no_person_option.geomgroup[CAR_GEOM_GROUP] = 0
        self._no_person_option.geomgroup[PERSON_GEOM_GROUP] = 0
        self._screens = [
            self.model.geom(f"{SCREEN_GEOM_PREFIX}_{k}").id
            for k in range(len(SCREEN_PICTURES) if scene.screen else 0)
        ]
        self._screen_z = float(self.model.geom_pos[self._screens[0], 2]) if self._screens else 0.0
        self.picture: int | None = 0 if scene.screen else None
        """Index into ``SCREEN_PICTURES`` of what the screen shows (None: no screen)."""
        self.set_car_pose(*self.track.pose_at(0.0))

    # -- the wall screen ----------------------------------------------------------------------
    def show_picture(self, index: int) -> None:
        """Put picture ``index`` of ``SCREEN_PICTURES`` on the screen (applied at once)."""
        if not self._screens:
            raise ValueError("show_picture: this room has no screen (SceneConfig.screen=False)")
        if not 0 <= index < len(self._screens):
            raise ValueError(
                f"show_picture: index must be in 0..{len(self._screens) - 1}; got {index!r}"
            )
        for k, geom in enumerate(self._screens):
            self.model.geom_pos[geom, 2] = self._screen_z if k == index else SCREEN_OFF_Z_M
        self.picture = index
        mujoco.mj_kinematics(self.model, self.data)

    # -- the people walking beside the lane ---------------------------------------------------
    def set_time(self, time_s: float) -> None:
        """Move the walkers to where they are at ``time_s`` (applied at the next car pose)."""
        for path, mocap in zip(self.walker_paths, self._walker_mocap, strict=True):
            x, y = path.position(self.track, time_s)
            self.data.mocap_pos[mocap, :2] = (x, y)

    def walker_positions(self) -> list[tuple[float, float]]:
        """Current ``(x, y)`` of each walker [m]."""
        return [(float(p[0]), float(p[1])) for p in self.data.mocap_pos[self._walker_mocap]]

    # -- the car ------------------------------------------------------------------------------
    def set_car_pose(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """Place the car (centre of the wheelbase) and update geometry and cameras."""
        q = self.data.qpos
        q[self._qpos : self._qpos + 3] = (x_m, y_m, self._car_z)
        q[self._qpos + 3 : self._qpos + 7] = (
            math.cos(yaw_rad / 2),
            0.0,
            0.0,
            math.sin(yaw_rad / 2),
        )
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)

    def touching(self) -> list[str]:
        """Names of the walls and furniture the car body is in contact with, sorted."""
        names = set()
        contacts = self.data.contact
        for i in range(self.data.ncon):
            g1, g2 = int(contacts.geom1[i]), int(contacts.geom2[i])
            if self._car_geom in (g1, g2):
                other = g2 if g1 == self._car_geom else g1
                body = int(self.model.geom_bodyid[other])  # walkers: their body's name
                names.add(self.model.geom(other).name or self.model.body(body).name)
        return sorted(names)

    # -- rendering ----------------------------------------------------------------------------
    def render_camera(self, hide_person: bool = False) -> NDArray[np.uint8]:
        """The car camera's RGB frame ``(H, W, 3)`` uint8. Raw pixels: keep them inside the camera.

        Args:
            hide_person: leave the person-like figure out (to label whether it is in view).
        """
        cam = self.scene.camera
        if self._camera_renderer is None:
            self._camera_renderer = _make_renderer(self.model, cam.height_px, cam.width_px)
            _fast_render_flags(self._camera_renderer.scene)
        renderer = self._camera_renderer
        option = self._no_person_option if hide_person else self._camera_option
        renderer.update_scene(self.data, camera=FRONT_CAMERA, scene_option=option)
        return renderer.render()

    def render_top(self, trail_xy: NDArray[np.float64] | None = None) -> NDArray[np.uint8]:
        """Top-down RGB view ``(480, 640, 3)`` of the room, the car and its recent trail."""
        if self._top_renderer is None:
            self._top_renderer = _make_renderer(self.model, *TOP_VIEW_SIZE_PX)
            _fast_render_flags(self._top_renderer.scene)
        renderer = self._top_renderer
        renderer.update_scene(self.data, camera=TOP_CAMERA)
        image = renderer.render().copy()
        if trail_xy is not None and len(trail_xy):
            rows, cols = self.top_view_pixels(np.asarray(trail_xy, dtype=np.float64))
            height, width = image.shape[:2]
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    r, c = rows + dr, cols + dc
                    ok = (r >= 0) & (r < height) & (c >= 0) & (c < width)
                    image[r[ok], c[ok]] = (255, 40, 200)
        return image

    def visible_pixels(self, prefix: str) -> dict[str, int]:
        """Pixels of the camera frame showing each geom whose name starts with ``prefix``.

        A segmentation render of the camera (occlusion included); for dataset labels only.
        """
        cam = self.scene.camera
        if self._segment_renderer is None:
            self._segment_renderer = _make_renderer(self.model, cam.height_px, cam.width_px)
            _fast_render_flags(self._segment_renderer.scene)
            self._segment_renderer.enable_segmentation_rendering()
        renderer = self._segment_renderer
        renderer.update_scene(self.data, camera=FRONT_CAMERA, scene_option=self._camera_option)
        ids = renderer.render()[..., 0]
        counts = {}
        for geom in range(self.model.ngeom):
            name = self.model.geom(geom).name
            if name.startswith(prefix):
                counts[name] = int(np.count_nonzero(ids == geom))
        return counts

    def top_view_pixels(
        self, xy_m: NDArray[np.float64]
    ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """World ``(N, 2)`` [m] → (rows, cols) in :meth:`render_top` (orthographic camera)."""
        height, width = TOP_VIEW_SIZE_PX
        span_m = float(self.model.cam_fovy[self.model.camera(TOP_CAMERA).id])
        px_per_m = height / span_m
        cols = np.rint(width / 2 + xy_m[:, 0] * px_per_m).astype(np.int64)
        rows = np.rint(height / 2 - xy_m[:, 1] * px_per_m).astype(np.int64)
        return rows, cols

    def map_geometry(self) -> MapGeometry:
        """The room as 2-D shapes: centreline, lane edges, furniture, walls."""
        return map_geometry(self.scene, self.track)

    def close(self) -> None:
        """Free the GL contexts."""
        for renderer in (self._camera_renderer, self._top_renderer, self._segment_renderer):
            if renderer is not None:
                try:
                    renderer.close()
                except Exception as error:  # its EGL display was terminated under it
                    logger.debug("could not close a renderer cleanly: %s", error)
        self._camera_renderer = self._top_renderer = self._segment_renderer = None
