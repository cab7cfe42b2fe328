from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from privnav.hashes import (
    HASHES,
    THESIS_HASHES,
    HistogramHash,
    RawImage,
    TiledHash,
    make_hash,
    region_slices,
    rgb_to_grey,
)

TILED = ["patch", "hline", "vline", "hvline"]
ALL_HISTOGRAMS = [*TILED, "random-lines", "random-circles"]


def reference_cells(h: HistogramHash, height: int, width: int) -> list[tuple[range, range]]:
    """The regions written out: ``regions`` as in DESIGN.md, or a rows x cols grid whose edges
    fall at ``start + i * size // n`` over the band of rows ``[H*top//100, H*bottom//100)``."""
    if (h.grid_rows, h.grid_cols) == (0, 0):
        rows, cols = {1: (1, 1), 2: (1, 2), 4: (2, 2)}[h.regions]
    else:
        rows, cols = h.grid_rows, h.grid_cols
    top, bottom = height * h.band_top_pct // 100, height * h.band_bottom_pct // 100
    cells = []
    for i in range(rows):
        for j in range(cols):
            r0, r1 = top + i * (bottom - top) // rows, top + (i + 1) * (bottom - top) // rows
            c0, c1 = j * width // cols, (j + 1) * width // cols
            cells.append((range(r0, r1), range(c0, c1)))
    return cells


def reference_counts(h: TiledHash, grey: np.ndarray) -> np.ndarray:
    """The obvious loop implementation of the contract in DESIGN.md."""
    k, levels = h.segment, h.levels
    channels = []
    for rows, cols in reference_cells(h, *grey.shape):
        region = grey[rows.start : rows.stop, cols.start : cols.stop].astype(int)
        for direction in h.directions:
            counts = np.zeros((levels, levels), np.int64)
            rh, rw = region.shape
            if direction == "h":
                features = [
                    region[r, c * k : (c + 1) * k] for r in range(rh) for c in range(rw // k)
                ]
            elif direction == "v":
                features = [
                    region[r * k : (r + 1) * k, c] for r in range(rh // k) for c in range(rw)
                ]
            else:
                features = [
                    region[r * k : (r + 1) * k, c * k : (c + 1) * k]
                    for r in range(rh // k)
                    for c in range(rw // k)
                ]
            for f in features:
                counts[f.min() // h.bin, f.max() // h.bin] += 1
            channels.append(counts)
    return np.stack(channels)


images = st.integers(8, 40).flatmap(
    lambda h: st.integers(8, 40).flatmap(
        lambda w: arrays(np.uint8, (h, w), elements=st.integers(0, 255))
    )
)
tiled_specs = st.builds(
    lambda name, k, b, r: f"{name}:segment={k},bin={b},regions={r}",
    st.sampled_from(TILED),
    st.integers(1, 4),
    st.sampled_from([1, 4, 16, 64]),
    st.sampled_from([1, 2, 4]),
)


grid_specs = st.builds(
    lambda name, k, b, rows, cols, top, height: (
        f"{name}:segment={k},bin={b},grid_rows={rows},grid_cols={cols},"
        f"band_top_pct={top},band_bottom_pct={min(100, top + height)}"
    ),
    st.sampled_from(TILED),
    st.integers(1, 3),
    st.sampled_from([4, 16, 64]),
    st.integers(1, 3),
    st.integers(1, 6),
    st.sampled_from([0, 25, 50]),
    st.sampled_from([50, 75, 100]),
)


@settings(max_examples=60, deadline=None)
@given(image=images, spec=tiled_specs)
def test_tiled_hashes_match_the_reference_loop(image, spec):
    h = make_hash(spec)
    np.testing.assert_array_equal(h.counts(image), reference_counts(h, image))


@settings(max_examples=60, deadline=None)
@given(
    image=st.integers(24, 48).flatmap(
        lambda h: st.integers(24, 64).flatmap(
            lambda w: arrays(np.uint8, (h, w), elements=st.integers(0, 255))
        )
    ),
    spec=grid_specs,
)
def test_grid_and_band_hashes_match_the_reference_loop(image, spec):
    h = make_hash(spec)
    try:
        counts = h.counts(image)
    except ValueError as error:  # a cell the segment does not fit: refused, never miscounted
        assert "does not fit" in str(error) or "cannot be split" in str(error)
        return
    np.testing.assert_array_equal(counts, reference_counts(h, image))
    rows, cols = h.grid
    assert counts.shape[0] == rows * cols * len(h.directions)


def test_a_band_hash_ignores_every_row_outside_its_band():
    rng = np.random.default_rng(0)
    image = rng.integers(0, 256, (120, 160), dtype=np.uint8)
    h = make_hash("hvline:segment=8,bin=8,grid_rows=2,grid_cols=6,band_top_pct=50,agc=0")
    changed = image.copy()
    changed[:60] = 255 - changed[:60]  # the upper half: outside the band
    np.testing.assert_array_equal(h.counts(changed), h.counts(image))
    changed[100, 3] ^= 0xFF  # one pixel inside: cell (1, 0) of the lower half
    diff = np.flatnonzero((h.counts(changed) != h.counts(image)).any(axis=(1, 2)))
    assert set(diff.tolist()) <= {12, 13}  # row 1, column 0: its h and v channels
    assert h.output_shape(120, 160) == (24, 32, 32)


def test_the_regions_are_the_grids_they_name():
    image = np.random.default_rng(1).integers(0, 256, (48, 64), dtype=np.uint8)
    for regions, (rows, cols) in {2: (1, 2), 4: (2, 2)}.items():
        by_regions = make_hash(f"hvline:segment=4,regions={regions}")
        by_grid = make_hash(f"hvline:segment=4,grid_rows={rows},grid_cols={cols}")
        np.testing.assert_array_equal(by_grid.counts(image), by_regions.counts(image))
    # the thesis specs keep their canonical strings (grid and band keys appear only when set)
    assert make_hash("hvline:regions=4").spec == "hvline:bin=4,regions=4,segment=16"


def test_a_grid_hash_of_the_mirror_is_its_columns_reversed():
    """A left-right flip maps cell (i, j) onto cell (i, cols-1-j) when the cell widths and the
    segment tile the frame exactly: the grid hash can tell left from right."""
    image = np.random.default_rng(2).integers(0, 256, (40, 96), dtype=np.uint8)
    h = make_hash("hvline:segment=4,grid_rows=2,grid_cols=6,band_top_pct=50")
    original, mirrored = h.counts(image), h.counts(np.fliplr(image))
    assert not np.array_equal(original, mirrored)
    cells = original.reshape(2, 6, 2, *original.shape[1:])
    np.testing.assert_array_equal(mirrored, cells[:, ::-1].reshape(original.shape))


@settings(max_examples=40, deadline=None)
@given(image=images, name=st.sampled_from(ALL_HISTOGRAMS), b=st.sampled_from([2, 8, 32]))
def test_counts_per_channel_sum_to_the_number_of_features(image, name, b):
    h = make_hash(f"{name}:bin={b}" + (",segment=4" if name in TILED else ""))
    counts = h.counts(image)
    expected = h.channel_feature_counts(*image.shape)
    assert counts.sum(axis=(1, 2)).tolist() == expected
    assert all(n > 0 for n in expected)


@settings(max_examples=40, deadline=None)
@given(image=images, name=st.sampled_from(ALL_HISTOGRAMS))
def test_no_count_below_the_diagonal_since_min_le_max(image, name):
    counts = make_hash(name + (":segment=4" if name in TILED else "")).counts(image)
    assert np.tril(counts, k=-1).sum() == 0


@settings(max_examples=25, deadline=None)
@given(
    batch=st.integers(1, 5).flatmap(
        lambda b: arrays(np.uint8, (b, 24, 32), elements=st.integers(0, 255))
    ),
    name=st.sampled_from(ALL_HISTOGRAMS),
)
def test_batch_equals_stacked_singles(batch, name):
    h = make_hash(name + ":regions=2" + (",segment=4" if name in TILED else ""))
    singles = np.stack([h.counts(image) for image in batch])
    np.testing.assert_array_equal(h.counts_batch(batch), singles)
    np.testing.assert_array_equal(h.encode_batch(batch), np.stack([h.encode(i) for i in batch]))


@pytest.mark.parametrize("name", ALL_HISTOGRAMS)
def test_same_input_gives_same_output_even_from_a_new_hash(name):
    image = np.random.default_rng(1).integers(0, 256, (60, 80), dtype=np.uint8)
    first = make_hash(name).counts(image)
    np.testing.assert_array_equal(make_hash(name).counts(image.copy()), first)
    np.testing.assert_array_equal(make_hash(name).counts(image), first)


@settings(max_examples=30, deadline=None)
@given(
    image=arrays(np.uint8, (16, 24), elements=st.integers(0, 255)),
    name=st.sampled_from(["hline", "vline", "hvline", "patch"]),
    axis=st.sampled_from([0, 1]),
)
def test_global_hashes_unchanged_by_flips_that_map_features_onto_features(image, name, axis):
    # segment 4 divides both 16 and 24: a flip maps every segment/patch onto another one.
    h = make_hash(f"{name}:segment=4")
    np.testing.assert_array_equal(h.counts(np.flip(image, axis)), h.counts(image))


def test_region_hashes_change_under_a_left_right_flip():
    image = np.zeros((16, 32), np.uint8)
    image[:, :16] = np.tile([0, 255], (16, 8))  # stripes on the left only
    for regions in (2, 4):
        h = make_hash(f"hvline:segment=4,regions={regions}")
        flipped, original = h.counts(np.fliplr(image)), h.counts(image)
        assert not np.array_equal(flipped, original)
        # ...and the change is exactly the left and right channels swapping.
        per_region = original.reshape(regions, 2, *original.shape[1:])
        swap = [1, 0] if regions == 2 else [1, 0, 3, 2]
        np.testing.assert_array_equal(flipped, per_region[swap].reshape(original.shape))
    # while the global hash does not see the flip at all
    np.testing.assert_array_equal(
        make_hash("hvline:segment=4").counts(np.fliplr(image)),
        make_hash("hvline:segment=4").counts(image),
    )


def test_encode_never_wraps_when_counts_exceed_255():
    h = make_hash("hline:segment=16,bin=4")
    flat = np.full((120, 160), 100, np.uint8)  # all 1200 segments land in one cell
    assert h.counts(flat).max() == 1200
    encoded = h.encode(flat)
    assert encoded.dtype == np.uint8
    assert encoded[0, 25, 25] == 255
    assert encoded.sum() == 255


def test_encode_is_monotonic_in_the_count():
    h = make_hash("hline:segment=2,bin=128")
    image = np.zeros((1, 64), np.uint8)  # 32 segments
    values = []
    for n_bright in range(33):
        image[0, : 2 * n_bright] = 255
        values.append(int(h.encode(image)[0, 1, 1]))
    assert values == sorted(values)
    assert values[0] == 0 and values[-1] == 255 and len(set(values)) > 20


def test_rgb_is_converted_with_itu_601_weights():
    rgb = np.random.default_rng(0).integers(0, 256, (30, 40, 3), dtype=np.uint8)
    expected = np.rint(rgb @ np.array([0.299, 0.587, 0.114])).astype(np.uint8)
    assert np.abs(rgb_to_grey(rgb).astype(int) - expected).max() <= 1
    h = make_hash("hline:segment=4")
    np.testing.assert_array_equal(h.counts(rgb), h.counts(rgb_to_grey(rgb)))
    np.testing.assert_array_equal(h.counts(rgb_to_grey(rgb)[..., None]), h.counts(rgb_to_grey(rgb)))


@pytest.mark.parametrize("name", [*ALL_HISTOGRAMS, "none"])
def test_spec_round_trips_through_make_hash(name):
    h = make_hash(name)
    assert make_hash(h.spec) == h
    assert make_hash(h.spec).spec == h.spec
    assert set(HASHES) >= {name}


def test_thesis_specs_build_with_the_thesis_shapes():
    shapes = {key: make_hash(spec).output_shape(120, 160) for key, spec in THESIS_HASHES.items()}
    assert shapes["hline"] == (1, 64, 64)
    assert shapes["hvline"] == (2, 64, 64)
    assert shapes["hvline-4regions"] == (8, 64, 64)
    assert shapes["raw"] == (1, 64, 64)  # the experiment's raw baseline, area-resized


def test_raw_image_resizes_by_area_and_keeps_size_by_default():
    frame = np.random.default_rng(0).integers(0, 256, (120, 160), dtype=np.uint8)
    np.testing.assert_array_equal(make_hash("none").encode(frame)[0], frame)
    small = make_hash("none:height=60,width=80").encode(frame)[0]
    expected = frame.reshape(60, 2, 80, 2).mean(axis=(1, 3))
    assert np.abs(small - expected).max() <= 0.5 + 1e-3
    assert not RawImage().is_private and make_hash("hline").is_private


def test_random_features_are_fixed_by_seed_and_stay_in_their_region():
    a = make_hash("random-lines:regions=4,seed=3")
    b = make_hash("random-lines:regions=4,seed=3")
    c = make_hash("random-lines:regions=4,seed=4")
    pa = a.feature_pixels(40, 60)
    assert all(
        np.array_equal(x, y) for x, y in zip(pa[0], b.feature_pixels(40, 60)[0], strict=True)
    )
    assert not all(
        np.array_equal(x, y) for x, y in zip(pa[0], c.feature_pixels(40, 60)[0], strict=True)
    )
    for channel, (rows, cols) in zip(pa, region_slices(40, 60, 4), strict=True):
        for pixels in channel:
            r, col = np.divmod(pixels, 60)
            assert r.min() >= rows.start and r.max() < rows.stop
            assert col.min() >= cols.start and col.max() < cols.stop
            assert len(pixels) == len(np.unique(pixels)) >= 2
    circles = make_hash("random-circles:circles=10").feature_pixels(40, 60)[0]
    assert len(circles) == 10 and all(len(p) >= 4 for p in circles)


def test_random_segments_have_the_requested_length():
    h = make_hash("random-lines:segment=9,lines=50")
    for pixels in h.feature_pixels(30, 30)[0]:
        r, c = np.divmod(pixels, 30)
        # a k-pixel segment spans k - 1 pixel steps end to end, up to rounding
        assert 8 - 1.5 <= np.hypot(np.ptp(r), np.ptp(c)) <= 8 + 1.5


@pytest.mark.parametrize(
    ("image", "error", "words"),
    [
        (np.zeros((8, 8), np.float32), TypeError, ["dtype", "uint8", "float32"]),
        (np.zeros((8, 8), np.int16), TypeError, ["dtype", "uint8", "int16"]),
        (np.zeros((8, 8, 4), np.uint8), ValueError, ["(H, W, 3)", "(8, 8, 4)"]),
        (np.zeros((0, 8), np.uint8), ValueError, ["empty", "(0, 8)"]),
        ([[1, 2], [3, 4]], TypeError, ["numpy", "list"]),
    ],
)
def test_bad_images_raise_errors_naming_what_was_expected(image, error, words):
    with pytest.raises(error) as excinfo:
        make_hash("hline:segment=2").counts(image)
    for word in words:
        assert word in str(excinfo.value)


@pytest.mark.parametrize(
    ("spec", "error", "words"),
    [
        ("hline:bin=3", ValueError, ["bin", "divide 256", "bin=3"]),
        ("hline:bin=0", ValueError, ["bin", "bin=0"]),
        ("hline:regions=3", ValueError, ["regions", "(1, 2, 4)", "regions=3"]),
        ("hline:grid_rows=2", ValueError, ["grid_rows", "grid_cols", "both"]),
        ("hline:regions=2,grid_rows=2,grid_cols=2", ValueError, ["regions or a grid"]),
        ("hline:band_top_pct=60,band_bottom_pct=50", ValueError, ["band_top_pct", "60"]),
        ("hexagon", ValueError, ["unknown hash", "hexagon", "hline", "random-lines"]),
        ("hline:size=3", ValueError, ["unknown key", "size", "valid keys", "segment"]),
        ("hline:segment=abc", TypeError, ["segment", "integer", "abc"]),
        ("hline:segment", ValueError, ["key=value"]),
        ("random-lines:lines=0", ValueError, ["lines", "lines=0"]),
        ("none:height=-1", ValueError, ["height", "-1"]),
    ],
)
def test_bad_specs_raise_errors_naming_the_parameter(spec, error, words):
    with pytest.raises(error) as excinfo:
        make_hash(spec)
    for word in words:
        assert word in str(excinfo.value)


def test_a_segment_longer_than_a_region_is_rejected_with_its_size():
    with pytest.raises(ValueError, match=r"segment=40 does not fit a region 32 pixels wide"):
        make_hash("hline:segment=40,regions=2").counts(np.zeros((64, 64), np.uint8))
    with pytest.raises(ValueError, match=r"segment=40 does not fit a region 32 pixels high"):
        make_hash("vline:segment=40,regions=4").counts(np.zeros((64, 64), np.uint8))
    # features that do not fill a whole segment are ignored, not an error
    assert make_hash("hline:segment=5").counts(np.zeros((3, 12), np.uint8)).sum() == 6


def test_observation_space_matches_encode():
    for name in [*ALL_HISTOGRAMS, "none:height=32,width=48"]:
        h = make_hash(name)
        space = h.observation_space(120, 160)
        obs = h.encode(np.random.default_rng(0).integers(0, 256, (120, 160), dtype=np.uint8))
        assert space.contains(obs), name
        assert isinstance(h, HistogramHash) or name.startswith("none")


@pytest.mark.parametrize("name", ["hline", "hvline:regions=4", "random-lines", "patch"])
def test_automatic_gain_makes_a_hash_see_through_a_global_change_of_light(name):
    rng = np.random.default_rng(5)
    # a textured scene: smooth bands plus noise, mid-grey on average
    base = 120 + 60 * np.sin(np.arange(160) / 9)[None, :] + rng.normal(0, 20, (120, 160))
    frame = np.clip(base, 0, 255).astype(np.uint8)
    dim = np.rint(frame * 0.5).astype(np.uint8)
    plain, agc = make_hash(name), make_hash(f"{name}{',' if ':' in name else ':'}agc=1")

    def overlap(a: np.ndarray, b: np.ndarray) -> float:  # shared histogram mass, 0..1
        return float(np.minimum(a, b).sum() / a.sum())

    without = overlap(plain.counts(frame), plain.counts(dim))
    with_agc = overlap(agc.counts(frame), agc.counts(dim))
    assert without < 0.2 and with_agc > 0.6, (without, with_agc)
    assert agc.spec.count("agc=1") == 1 and "agc" not in plain.spec  # the default stays unsaid
    assert make_hash(agc.spec) == agc


@pytest.mark.parametrize(
    "name",
    [
        "hline:bin=8",
        "vline:segment=8,bin=1",
        "patch:segment=4,bin=16",
        "hvline:segment=4,bin=8,grid_rows=3,grid_cols=7,band_top_pct=40",
        "random-lines:bin=8",
        "random-circles:bin=4",
    ],
)
@settings(max_examples=15, deadline=None)
@given(
    frames=arrays(np.uint8, (2, 36, 48), elements=st.integers(0, 255)),
    scale=st.sampled_from([0.1, 0.5, 1.0]),
)
def test_agc_counts_are_the_plain_hash_of_the_gained_frame(name, frames, scale):
    # the hash applies the gain to the features' extrema; defined on pixels, it is the same
    from privnav.hashes.histogram import automatic_gain

    frames = np.rint(frames * scale).astype(np.uint8)  # dark frames: gains far above 1, clipping
    plain, agc = make_hash(name), make_hash(f"{name},agc=1")
    gained = automatic_gain(frames)
    assert np.array_equal(agc.counts_batch(frames), plain.counts_batch(gained))
    assert np.array_equal(agc.counts(frames[1]), plain.counts(gained[1]))


def test_agc_must_be_off_or_on():
    with pytest.raises(ValueError, match=r"agc must be 0 \(off\) or 1 \(on\); got agc=3"):
        make_hash("hline:agc=3")


@pytest.mark.parametrize("name", ["random-lines", "random-circles"])
def test_random_features_batch_path_in_chunks_equals_single_frames(name, monkeypatch):
    import privnav.hashes.random_features as random_features

    h = make_hash(f"{name}:regions=2")
    frames = np.random.default_rng(3).integers(0, 256, (7, 24, 32), dtype=np.uint8)
    pixels = len(h._layout(24, 32).pixels)
    monkeypatch.setattr(random_features, "GATHER_BYTES", 2 * pixels + 1)  # chunks of 2 frames
    singles = np.stack([h.counts(f) for f in frames])
    np.testing.assert_array_equal(h.counts_batch(frames), singles)


@pytest.mark.parametrize("name", ["random-lines:lines=64", "random-circles:circles=32"])
def test_random_features_keep_to_their_grid_cell_and_band(name):
    rng = np.random.default_rng(3)
    image = rng.integers(0, 256, (120, 160), dtype=np.uint8)
    h = make_hash(f"{name},grid_rows=1,grid_cols=4,band_top_pct=50")
    changed = image.copy()
    changed[:60] = 255 - changed[:60]
    np.testing.assert_array_equal(h.counts(changed), h.counts(image))
    changed[60:, 120:] = 255 - changed[60:, 120:]  # the last cell only
    diff = np.flatnonzero((h.counts(changed) != h.counts(image)).any(axis=(1, 2)))
    assert diff.tolist() == [3]


def test_the_challenge_form_is_each_circles_max_and_min_with_new_circles_every_frame():
    from privnav.hashes import ChallengeCirclesHash

    rng = np.random.default_rng(4)
    frames = rng.integers(0, 256, (2, 120, 160), dtype=np.uint8)
    h = make_hash("challenge-circles:circles=50")
    assert isinstance(h, ChallengeCirclesHash) and h.output_shape(120, 160) == (2, 1, 50)
    encoded = h.encode_batch(frames)  # frames 0 and 1 of this hash
    reference = make_hash("challenge-circles:circles=50")  # its own draws, read back
    for k, frame in enumerate(frames):
        rows, cols, radii = reference.draw(k, 120, 160)
        assert np.all((radii >= 15) & (radii <= 50))
        for i in range(50):  # the plain loop: walk the outline, keep the extremes
            values = []
            steps = int(np.ceil(4 * np.pi * radii.max())) + 4
            for t in range(steps):
                angle = 2 * np.pi * t / steps
                r = int(np.rint(rows[i] + radii[i] * np.sin(angle)))
                c = int(np.rint(cols[i] + radii[i] * np.cos(angle)))
                values.append(int(frame[r, c]))
            assert (encoded[k, 0, 0, i], encoded[k, 1, 0, i]) == (max(values), min(values))
    again = h.encode(frames[0])  # the same frame a third time: new circles, another hash
    assert not np.array_equal(again, encoded[0])
    assert make_hash(h.spec) == h and h.spec.startswith("challenge-circles:circles=50")
    with pytest.raises(ValueError, match="radius_min=15 does not fit a 20x20 frame"):
        h.encode(np.zeros((20, 20), np.uint8))
    with pytest.raises(ValueError, match="radius_min <= radius_max"):
        make_hash("challenge-circles:radius_min=30,radius_max=20")


# -- the colour camera (colour=1) ---------------------------------------------------------------
COLOUR_SPECS = [
    "hline:bin=8",
    "patch:segment=4,bin=16",
    "hvline:segment=4,bin=8,grid_rows=3,grid_cols=7,band_top_pct=40",
    "random-lines:bin=8",
]


@pytest.mark.parametrize("name", COLOUR_SPECS)
@settings(max_examples=10, deadline=None)
@given(frames=arrays(np.uint8, (2, 36, 48, 3), elements=st.integers(0, 255)))
def test_a_colour_hash_is_the_grey_hash_of_each_plane(name, frames):
    from privnav.hashes import colour_planes

    grey, colour = make_hash(name), make_hash(f"{name},colour=1")
    planes = colour_planes(frames)
    counts = colour.counts_batch(frames)
    channels = grey.output_shape(36, 48)[0]
    assert counts.shape == (2, 3 * channels, *grey.output_shape(36, 48)[1:])
    for p in range(3):  # plane-major: luma first, equal to the grey camera's hash
        assert np.array_equal(
            counts[:, p * channels : (p + 1) * channels],
            grey.counts_batch(np.ascontiguousarray(planes[:, p])),
        )
    assert np.array_equal(colour.counts(frames[1]), counts[1])
    assert np.array_equal(colour.encode(frames[0]), colour.encode_batch(frames)[0])


def test_colour_planes_are_luma_and_two_opponent_differences_in_range():
    from privnav.hashes import colour_planes

    every = np.stack(np.meshgrid(*[np.arange(0, 256, 15)] * 3, indexing="ij"), -1)
    rgb = every.reshape(1, -1, 1, 3).astype(np.uint8)
    planes = colour_planes(rgb).astype(int)[0, :, :, 0]
    r, g, b = (rgb[0, :, 0, i].astype(int) for i in range(3))
    assert np.array_equal(planes[0], rgb_to_grey(rgb)[0, :, 0])
    assert np.array_equal(planes[1], (r - g + 256) // 2)
    assert np.array_equal(planes[2], (2 * b - r - g + 512) // 4)
    grey = r == g
    assert np.all(planes[1][grey] == 128) and np.all(planes[2][grey & (g == b)] == 128)


def test_a_tape_as_bright_as_the_floor_is_invisible_in_grey_and_seen_in_colour():
    # green tape on an orange floor of the same luma (validation room 1000005 is close to this)
    floor, tape = np.array([200, 110, 60]), np.array([60, 181, 60])
    assert (
        abs(rgb_to_grey(tape[None].astype(np.uint8)) - rgb_to_grey(floor[None].astype(np.uint8)))[0]
        <= 1
    )
    plain = np.broadcast_to(floor, (1, 48, 64, 3)).astype(np.uint8).copy()
    taped = plain.copy()
    taped[:, 24:, 30:34] = tape
    spec = "hvline:segment=4,bin=8,grid_rows=3,grid_cols=7,band_top_pct=40"
    grey, colour = make_hash(spec), make_hash(f"{spec},colour=1")
    assert np.array_equal(grey.encode_batch(plain), grey.encode_batch(taped))
    differs = np.any(colour.encode_batch(plain) != colour.encode_batch(taped), axis=(0, 2, 3))
    channels = grey.output_shape(48, 64)[0]
    assert not differs[:channels].any() and differs[channels : 2 * channels].any()


@pytest.mark.parametrize("scale", [0.3, 0.5])
def test_colour_agc_sees_through_a_global_change_of_light_on_every_plane(scale):
    # every channel times the same gain: the luma gain undoes it on all three planes
    rng = np.random.default_rng(3)
    frame = rng.integers(60, 200, (1, 48, 64, 3)).astype(np.uint8)
    dim = np.rint(frame * scale).astype(np.uint8)
    spec = "hvline:segment=4,bin=16,grid_rows=2,grid_cols=2,colour=1"
    agc, plain = make_hash(f"{spec},agc=1"), make_hash(spec)

    def overlaps(h):
        a, b = h.counts_batch(frame)[0], h.counts_batch(dim)[0]
        return [np.minimum(a[p], b[p]).sum() / a[p].sum() for p in (slice(0, 8), slice(8, 16))]

    assert max(overlaps(plain)) < 0.4  # luma and red-green move with the light...
    assert min(overlaps(agc)) > 0.85  # ...and stay put behind the gain


def test_colour_agc_gains_the_opponent_planes_about_128():
    from privnav.hashes.histogram import frame_gains, opponent_gain_tables

    tables = opponent_gain_tables(np.array([2.0, 0.5], np.float32))
    assert tables[:, 128].tolist() == [128, 128]
    assert tables[0, [100, 140]].tolist() == [72, 152] and tables[1, [100, 140]].tolist() == [
        114,
        134,
    ]
    assert np.all(np.diff(tables.astype(int), axis=1) >= 0)  # non-decreasing: commutes with min/max
    assert frame_gains(np.full((1, 4, 4), 64, np.uint8)).tolist() == [2.0]


def test_a_colour_hash_refuses_grey_frames_and_bad_values():
    with pytest.raises(ValueError, match=r"colour=1 reads RGB frames.*got shape \(1, 36, 48\)"):
        make_hash("hline:colour=1").encode(np.zeros((36, 48), np.uint8))
    with pytest.raises(ValueError, match=r"colour must be 0 \(grey\) or 1.*got colour=2"):
        make_hash("hline:colour=2")
    with pytest.raises(
        ValueError, match=r"RawImage: colour must be 0 \(grey\) or 1 \(RGB\); got 2"
    ):
        make_hash("none:colour=2")
    h = make_hash("hvline:bin=8,colour=1")
    assert h.spec == "hvline:bin=8,regions=1,colour=1,segment=16" and make_hash(h.spec) == h
    assert "colour" not in make_hash("hvline:bin=8").spec  # the grey default stays unsaid


def test_the_colour_raw_image_is_each_rgb_channel_resized():
    rng = np.random.default_rng(0)
    frames = rng.integers(0, 256, (2, 48, 64, 3)).astype(np.uint8)
    raw, grey = make_hash("none:height=24,width=32,colour=1"), make_hash("none:height=24,width=32")
    out = raw.encode_batch(frames)
    assert out.shape == (2, 3, 24, 32) == (2, *raw.output_shape(48, 64))
    for c in range(3):
        assert np.array_equal(
            out[:, c], grey.encode_batch(np.ascontiguousarray(frames[..., c]))[:, 0]
        )
    assert np.array_equal(raw.encode(frames[1]), out[1])


@pytest.mark.parametrize(
    "spec",
    ["hvline:regions=2", "hvline:regions=4,agc=1", "patch:segment=8,grid_rows=2,grid_cols=4"],
)
def test_mirror_channels_give_the_hash_of_the_mirrored_frame(spec):
    from privnav.hashes.symmetry import mirror_channels

    frames = np.random.default_rng(1).integers(0, 256, (3, 64, 96), dtype=np.uint8)
    h = make_hash(spec)
    perm = mirror_channels(spec)
    mirrored = h.encode_batch(np.ascontiguousarray(frames[:, :, ::-1]))
    np.testing.assert_array_equal(h.encode_batch(frames)[:, perm], mirrored)
    assert not np.array_equal(h.encode_batch(frames), mirrored)  # the order matters
    np.testing.assert_array_equal(perm[perm], np.arange(len(perm)))  # a mirror undoes itself


def test_mirror_channels_of_an_uneven_colour_grid_are_close_and_refuse_random_features():
    from privnav.hashes.symmetry import mirror_channels

    spec = "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1"
    rng = np.random.default_rng(2)
    frames = (rng.integers(0, 4, (2, 120, 160, 3)) * 60).astype(np.uint8)  # flat patches
    frames = np.repeat(np.repeat(frames[:, ::8, ::8], 8, axis=1), 8, axis=2)
    h = make_hash(spec)
    perm = mirror_channels(spec)
    plain = h.encode_batch(frames)
    mirrored = h.encode_batch(np.ascontiguousarray(frames[:, :, ::-1]))
    error = np.abs(plain[:, perm].astype(int) - mirrored).mean()
    # cells of 22 and 23 pixels: not exact, but far nearer than the unpermuted hash (0.23 of its
    # error on these blocky frames; 0.12 on rendered room frames)
    assert error < 0.3 * np.abs(plain.astype(int) - mirrored).mean()
    with pytest.raises(ValueError, match="RandomLines"):
        mirror_channels("random-lines")


@settings(max_examples=30, deadline=None)
@given(
    size=st.sampled_from([64, 640, 129024, 100, 1]),
    filled=st.floats(0.0, 1.0),
    seed=st.integers(0, 2**16),
)
def test_nonzero_bins_are_flatnonzero_in_order(size, filled, seed):
    """The hash's non-zero bins, found 8 bins and then 64 at a time, are ``np.flatnonzero``'s
    (sizes that are no multiple of 64, and arrays that are not uint8, take numpy's path)."""
    from privnav.hashes import nonzero_bins

    rng = np.random.default_rng(seed)
    hashed = np.where(rng.random(size) < filled**4, rng.integers(1, 256, size), 0).astype(np.uint8)
    assert np.array_equal(nonzero_bins(hashed), np.flatnonzero(hashed))
    assert np.array_equal(nonzero_bins(hashed.reshape(1, -1)), np.flatnonzero(hashed))
    assert np.array_equal(nonzero_bins(hashed.astype(np.float32)), np.flatnonzero(hashed))
