from __future__ import annotations

import math

import numpy as np
import pytest

from privnav.sim import (
    BicycleModel,
    CameraConfig,
    CarConfig,
    CarState,
    RoomSim,
    SceneConfig,
    Track,
    TrackConfig,
    make_scene,
)
from privnav.sim.layout import place_obstacles
from privnav.sim.mjcf import FRONT_CAMERA, WALLS
from privnav.sim.rooms import random_scene
from privnav.sim.textures import SCREEN_PICTURES
from privnav.sim.world import _fast_render_flags


@pytest.fixture(scope="module")
def sim():
    room = RoomSim(make_scene("default"))
    yield room
    room.close()


def test_track_is_a_closed_loop_of_the_intended_size_turning_both_ways():
    track = Track(TrackConfig())
    assert 15.0 <= track.length_m <= 25.0
    gaps = np.linalg.norm(np.diff(np.vstack([track.points, track.points[:1]]), axis=0), axis=1)
    assert gaps.max() < 2 * track.config.spacing_m  # closed: the last point meets the first
    assert (track.curvature > 0.3).any() and (track.curvature < -0.3).any()
    assert 1 / np.abs(track.curvature).max() > 0.75  # drivable with a 25° / 0.25 m car


def _cross(u, v):
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def test_track_never_crosses_itself():
    pts = Track(TrackConfig()).points[::5]
    a, b = pts, np.roll(pts, -1, axis=0)
    n = len(a)
    for i in range(n):
        # segments i and j (non-adjacent) must not intersect
        j = np.arange(i + 2, n - (1 if i == 0 else 0))
        d1 = _cross(b[i] - a[i], a[j] - a[i])
        d2 = _cross(b[i] - a[i], b[j] - a[i])
        d3 = _cross(b[j] - a[j], a[i] - a[j])
        d4 = _cross(b[j] - a[j], b[i] - a[j])
        assert not np.any((d1 * d2 < 0) & (d3 * d4 < 0))


def test_projection_gives_signed_cte_and_arc_length():
    track = Track(TrackConfig())
    for s in (0.0, 3.3, 10.0, track.length_m - 0.01):
        for offset in (-0.2, 0.0, 0.15):
            x, y, _ = track.pose_at(s, offset)
            p = track.project(x, y)
            assert p.cte_m == pytest.approx(offset, abs=2e-3)
            assert track.progress_delta(s, p.s_m) == pytest.approx(0.0, abs=5e-3)
    assert track.progress_delta(track.length_m - 0.1, 0.1) == pytest.approx(0.2)
    assert track.progress_delta(0.1, track.length_m - 0.1) == pytest.approx(-0.2)


def _project_by_numpy(track: Track, x: float, y: float) -> tuple[float, float, float]:
    """Track.project as first written, on numpy's 2-vectors: the reference it must equal."""
    dx, dy = track.points[:, 0] - x, track.points[:, 1] - y
    i = int(np.argmin(dx * dx + dy * dy))
    point = np.array([x, y])
    best, t, j = math.inf, 0.0, i
    for c in ((i - 1) % len(track.points), i):
        tangent, length = track._tangent[c], track._segment_length[c]
        along = float(np.clip((point - track.points[c]) @ tangent, 0.0, length))
        dist2 = float(np.sum((point - track.points[c] - along * tangent) ** 2))
        if dist2 < best:
            best, t, j = dist2, along, c
    rel = point - track.points[j]
    cte = float(track._tangent[j][0] * rel[1] - track._tangent[j][1] * rel[0])
    return float((track.s_m[j] + t) % track.length_m), cte, float(track.headings[j])


@pytest.mark.parametrize(
    "config",
    [TrackConfig(), TrackConfig(clockwise=True), TrackConfig(network="eight")],
    ids=["anticlockwise", "clockwise", "eight"],
)
def test_projection_and_sampling_are_the_numpy_reference_to_the_bit(config):
    track = Track(config)
    rng = np.random.default_rng(0)
    points = np.concatenate(
        [
            track.points[::7] + rng.normal(0, 0.2, track.points[::7].shape),
            rng.uniform(-4, 4, (300, 2)),
        ]
    )
    for x, y in points:
        assert tuple(track.project(x, y)) == _project_by_numpy(track, x, y)
    s = np.concatenate([np.linspace(-track.length_m, 2 * track.length_m, 999), track.s_m[:20]])
    for offset in (0.0, 0.25):
        by_one = np.array([track.pose_at(v, offset)[:2] for v in s])
        np.testing.assert_array_equal(track.points_at(s, offset), by_one)


def test_bicycle_model_turns_the_way_the_steering_says_and_limits_rate():
    model = BicycleModel(CarConfig())
    state = CarState(0.0, 0.0, 0.0, speed_mps=1.0)
    left = model.step(state, steering=-1.0, throttle=1.0, dt_s=1 / 15)
    right = model.step(state, steering=1.0, throttle=1.0, dt_s=1 / 15)
    assert left.yaw_rad > 0 > right.yaw_rad and left.y_m > 0 > right.y_m
    max_change = math.radians(CarConfig().steer_rate_deg_s) / 15
    assert abs(left.steer_rad) == pytest.approx(max_change)
    # full lock: turning radius L / tan(δ) at the rear axle
    state = CarState(0.0, 0.0, 0.0, speed_mps=1.0, steer_rad=math.radians(25))
    for _ in range(15):
        state = model.step(state, steering=-1.0, throttle=1.0, dt_s=1 / 15)
    yaw_rate = 2 * math.sin(math.atan(0.5 * math.tan(math.radians(25)))) / 0.25
    assert state.yaw_rad == pytest.approx(
        math.atan2(math.sin(yaw_rate), math.cos(yaw_rate)), abs=1e-6
    )


def test_speed_follows_the_throttle_to_first_order():
    model = BicycleModel(CarConfig(speed_time_constant_s=0.3, max_speed_mps=2.0))
    state = model.step(CarState(0, 0, 0), steering=0.0, throttle=0.5, dt_s=0.3)
    assert state.speed_mps == pytest.approx(1.0 * (1 - math.exp(-1)), rel=1e-9)


def test_furniture_is_clear_of_the_lane_and_inside_the_room(sim):
    scene = sim.scene
    assert len(sim.obstacles) == scene.n_obstacles
    for obstacle in sim.obstacles:
        outline = obstacle.footprint()
        assert np.abs(outline[:, 0]).max() < scene.room_x_m / 2
        assert np.abs(outline[:, 1]).max() < scene.room_y_m / 2
        gaps = np.linalg.norm(outline[:, None] - sim.track.points[None], axis=2)
        assert gaps.min() >= sim.track.half_width_m + scene.obstacle_clearance_m - 0.02


def test_same_seed_same_room_other_seed_other_room():
    a = place_obstacles(SceneConfig(seed=5), Track(TrackConfig()))
    b = place_obstacles(SceneConfig(seed=5), Track(TrackConfig()))
    c = place_obstacles(SceneConfig(seed=6), Track(TrackConfig()))
    assert a == b and a != c


def test_contacts_name_what_the_car_touches(sim):
    x, y, heading = sim.track.pose_at(1.0)
    sim.set_car_pose(x, y, heading)
    assert sim.touching() == []
    obstacle = sim.obstacles[0]
    sim.set_car_pose(obstacle.x_m, obstacle.y_m, 0.0)
    assert sim.touching() == [obstacle.name]
    sim.set_car_pose(sim.scene.room_x_m / 2 - 0.05, 0.0, 0.0)
    assert sim.touching() == [WALLS[1]]


def test_camera_renders_grey_scale_frames_that_change_with_the_pose(sim):
    frames = []
    for s in (0.0, 6.0):
        sim.set_car_pose(*sim.track.pose_at(s))
        frames.append(sim.render_camera())
    assert frames[0].shape == (120, 160, 3) and frames[0].dtype == np.uint8
    assert np.abs(frames[0].astype(int) - frames[1]).mean() > 5
    assert frames[0].std() > 10  # not a blank image


def test_floor_texture_is_aligned_with_the_track_geometry(sim):
    # In the top view, the edge tapes (bright) lie where the geometry says they are.
    image = sim.render_top().astype(int).sum(axis=2)
    geometry = sim.map_geometry()
    rows, cols = sim.top_view_pixels(geometry.left_edge[::20])
    tape = np.median(image[rows, cols])
    rows, cols = sim.top_view_pixels(sim.track.offset_curve(0.15)[::20])
    floor = np.median(image[rows, cols])
    assert tape > floor + 150


def test_the_floor_is_the_same_in_bands_and_its_tape_a_disc_at_every_point(monkeypatch):
    from privnav.sim import textures

    scene = random_scene(3)
    track = Track(scene.track)
    args = (track, (scene.room_x_m, scene.room_y_m), 50.0, scene.texture_richness)
    banded = textures.floor_texture(np.random.default_rng(0), *args)
    monkeypatch.setattr(textures, "FLOOR_BAND_ROWS", 10**6)  # the whole floor at once
    assert np.array_equal(banded, textures.floor_texture(np.random.default_rng(0), *args))

    # an arc, one point every 0.25 px, partly off the image: each point stamps a disc
    angle = np.linspace(0.0, 3.0, 1200)
    arc = np.stack([1.2 * np.cos(angle) - 0.9, 1.2 * np.sin(angle) - 0.4], axis=1)
    painted = np.zeros((60, 80, 3), np.uint8)
    textures._paint_curve(painted, arc, (1.6, 1.2), 50.0, 2.5, (9, 9, 9), closed=False)
    expected = np.zeros((60, 80), bool)
    rows, cols = np.mgrid[0:60, 0:80]
    for row, col in np.rint(textures.floor_pixel(arc, (1.6, 1.2), 50.0)):
        expected |= (rows - row) ** 2 + (cols - col) ** 2 <= 2.5**2 + 0.25
    assert 0 < expected.sum() < expected.size and np.array_equal(painted[..., 0] == 9, expected)


def test_camera_sees_the_tape_ahead(sim):
    # on the straightest metre of the loop, both edge tapes and the centre line are in view
    window = np.convolve(np.abs(sim.track.curvature), np.ones(100), mode="same")
    sim.set_car_pose(*sim.track.pose_at(float(sim.track.s_m[np.argmin(window)]) - 0.5))
    frame = sim.render_camera().astype(int)
    yellow = (frame[..., 0] > 150) & (frame[..., 1] > 120) & (frame[..., 2] < 90)
    white = frame.min(axis=2) > 170
    assert yellow[40:, 40:120].sum() > 20  # the dashed centre line, ahead in the middle
    assert white[40:, :60].sum() > 20 and white[40:, 100:].sum() > 20  # an edge tape each side


def test_plain_preset_has_flat_walls_and_floor():
    rich = RoomSim(make_scene("default"))
    plain = RoomSim(make_scene("plain"))
    for room in (rich, plain):
        room.set_car_pose(*room.track.pose_at(4.0))

    def texture_std(room):
        return float(np.std(room.render_camera().astype(float)[:40]))  # upper part: walls

    assert texture_std(plain) < texture_std(rich)
    rich.close()
    plain.close()


@pytest.mark.parametrize(
    ("factory", "words"),
    [
        (lambda: make_scene("castle"), ["unknown preset", "castle", "default", "plain"]),
        (
            lambda: make_scene(overrides={"colour": 1}),
            ["unknown key", "colour", "texture_richness"],
        ),
        (
            lambda: make_scene(overrides={"camera": {"width": 9}}),
            ["SceneConfig.camera", "width_px"],
        ),
        (lambda: CameraConfig(width_px=-4), ["width_px", "-4"]),
        (lambda: CameraConfig(height_px=0), ["height_px", "0"]),
        (lambda: SceneConfig(texture_richness=2.0), ["texture_richness", "[0, 1]", "2.0"]),
        (lambda: SceneConfig(room_x_m=-1.0), ["room_x_m", "-1.0"]),
        (lambda: CarConfig(wheelbase_m=0.0), ["wheelbase_m", "0.0"]),
        (lambda: TrackConfig(harmonics=((2, 0.6, 0.0), (3, 0.5, 0.0))), ["harmonic", "< 1"]),
    ],
)
def test_bad_config_values_raise_clear_errors(factory, words):
    with pytest.raises(ValueError) as excinfo:
        factory()
    assert all(word in str(excinfo.value) for word in words), str(excinfo.value)


def test_the_screen_shows_one_picture_at_a_time_and_only_the_screen_changes():
    scene = SceneConfig(screen=True, n_obstacles=0)
    room = RoomSim(scene)
    bezel = room.model.geom_pos[room.model.geom("tv_bezel").id][:2]
    inward = -np.sign(bezel) * (np.abs(bezel) == np.abs(bezel).max())  # the wall it hangs on
    x, y = bezel + 1.8 * inward
    room.set_car_pose(float(x), float(y), math.atan2(-inward[1], -inward[0]))
    frames = []
    for k in range(len(SCREEN_PICTURES)):
        room.show_picture(k)
        frames.append(room.render_camera())
        seen = room.visible_pixels("screen_")
        assert room.picture == k and seen[f"screen_{k}"] > 500
        assert all(seen[f"screen_{j}"] == 0 for j in range(len(SCREEN_PICTURES)) if j != k)
    changed = [np.any(frames[0] != f, axis=2) for f in frames[1:]]
    assert all(c.any() for c in changed)  # each picture looks different ...
    rows = np.flatnonzero(np.any(np.logical_or.reduce(changed), axis=1))
    assert rows.max() - rows.min() < 0.6 * frames[0].shape[0]  # ... and only on the screen
    with pytest.raises(ValueError, match=r"index must be in 0\.\.3; got 4"):
        room.show_picture(4)
    room.close()
    plain = RoomSim(SceneConfig())
    with pytest.raises(ValueError, match="has no screen"):
        plain.show_picture(0)
    plain.close()


def test_rendering_recovers_when_another_library_terminated_the_egl_display():
    import mujoco.egl
    from OpenGL import EGL

    room = RoomSim(make_scene("empty"))
    first = room.render_camera().copy()
    room.close()
    EGL.eglTerminate(mujoco.egl.EGL_DISPLAY)  # what another EGL user in the process may do
    again = RoomSim(make_scene("empty"))
    np.testing.assert_array_equal(again.render_camera(), first)
    again.close()
    # and once the other library has also released the context, a new one is made
    EGL.eglTerminate(mujoco.egl.EGL_DISPLAY)
    EGL.eglMakeCurrent(mujoco.egl.EGL_DISPLAY, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, None)
    fresh = RoomSim(make_scene("empty"))
    np.testing.assert_array_equal(fresh.render_camera(), first)
    fresh.close()


def _own_context_frame(room: RoomSim) -> np.ndarray:
    """The camera's frame through a plain mujoco.Renderer (a GL context of its own)."""
    import mujoco

    camera = room.scene.camera
    renderer = mujoco.Renderer(room.model, camera.height_px, camera.width_px)
    _fast_render_flags(renderer.scene)
    renderer.update_scene(room.data, camera=FRONT_CAMERA, scene_option=room._camera_option)
    frame = renderer.render().copy()
    renderer.close()
    return frame


def test_rooms_share_one_gl_context_and_render_what_a_context_of_their_own_renders():
    a, b = RoomSim(make_scene("default")), RoomSim(random_scene(3))
    b.set_car_pose(*b.track.pose_at(2.0))
    first_a, first_b = a.render_camera().copy(), b.render_camera().copy()
    assert a._camera_renderer._gl_context is b._camera_renderer._gl_context
    assert not np.array_equal(first_a, first_b)
    # interleaved: each renderer binds its own buffers and textures before its frame
    np.testing.assert_array_equal(a.render_camera(), first_a)
    np.testing.assert_array_equal(b.render_camera(), first_b)
    np.testing.assert_array_equal(_own_context_frame(a), first_a)
    np.testing.assert_array_equal(_own_context_frame(b), first_b)
    a.close()  # frees a's textures and buffers only
    np.testing.assert_array_equal(b.render_camera(), first_b)
    b.close()


def test_each_thread_renders_in_a_context_of_its_own():
    """An EGL context is current in one thread at a time: a room rendered in a thread (the
    sim server's) leaves the next thread's rooms rendering."""
    import threading

    frames = {}

    def render(key: str) -> None:
        room = RoomSim(make_scene("empty"))
        frames[key] = room.render_camera().copy()
        room.close()

    worker = threading.Thread(target=render, args=("thread",))
    worker.start()
    worker.join()
    render("main")
    np.testing.assert_array_equal(frames["main"], frames["thread"])
