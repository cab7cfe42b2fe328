"""Procedural textures (numpy only, no downloads): floors with the taped track, walls, posters.

``richness`` in [0, 1] scales every pattern: 0 gives flat colours (the uniform scene the thesis
blamed for its weak hash results), 1 gives planks, wallpaper, posters and noise.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.sim.network import network_of
from privnav.sim.track import Track

RGB = NDArray[np.uint8]

CENTRE_DASH_M = 0.15
"""Length of each dash of the centre line, and of each gap [m]."""


def value_noise(
    rng: np.random.Generator, shape: tuple[int, int], cells: int
) -> NDArray[np.float32]:
    """Smooth noise in [0, 1]: a random ``cells × cells`` grid, bilinearly interpolated."""
    return _NoiseRows(rng, shape, cells).rows(0, shape[0])


class _NoiseRows:
    """:func:`value_noise` a band of rows at a time (the grid drawn and interpolated along the
    columns once): the same floats as the whole image at once."""

    def __init__(self, rng: np.random.Generator, shape: tuple[int, int], cells: int) -> None:
        grid = rng.random((cells + 1, cells + 1)).astype(np.float32)
        rows = np.linspace(0, cells, shape[0], dtype=np.float32)
        cols = np.linspace(0, cells, shape[1], dtype=np.float32)
        self.r0 = np.minimum(rows.astype(int), cells - 1)
        c0 = np.minimum(cols.astype(int), cells - 1)
        self.fr = (rows - self.r0)[:, None]
        fc = (cols - c0)[None, :]
        # each grid row interpolated along the columns once, then the rows between them (in
        # place: the same products and sums as ``a * (1 - fr) + b * fr``)
        self.across = grid[:, c0] * (1 - fc) + grid[:, c0 + 1] * fc

    def rows(self, start: int, stop: int) -> NDArray[np.float32]:
        r0, fr = self.r0[start:stop], self.fr[start:stop]
        out = self.across[r0]
        out *= 1 - fr
        below = self.across[r0 + 1]
        below *= fr
        out += below
        return out


def _shade(
    base: tuple[int, int, int], factor: NDArray[np.floating[Any]], out: RGB | None = None
) -> RGB:
    """``base`` scaled by ``factor`` (rows, cols), clipped to bytes (into ``out`` if given): a
    channel at a time, the same floats as scaling the three at once (a third of the memory)."""
    if out is None:
        out = np.empty((*factor.shape, 3), np.uint8)
    channel = np.empty(factor.shape, np.result_type(factor.dtype, np.float32))
    for c, value in enumerate(np.asarray(base, np.float32)):
        np.multiply(factor, value, out=channel)
        np.clip(channel, 0, 255, out=channel)
        out[..., c] = channel
    return out


FLOOR_BAND_ROWS = 64
"""Rows of the floor shaded at a time: a band's floats stay in the cache (measured: the
1320 × 1680 floor's shading took 28 ms at once, 15 ms in bands of 16-64 rows, 18 ms of 256)."""


def floor_texture(
    rng: np.random.Generator,
    track: Track,
    size_m: tuple[float, float],
    px_per_m: float,
    richness: float,
    base: tuple[int, int, int] = (150, 118, 84),
    tape_edge_rgb: tuple[int, int, int] = (245, 245, 245),
    tape_centre_rgb: tuple[int, int, int] = (250, 205, 30),
) -> RGB:
    """Floor of ``size_m = (x, y)`` metres, centred on the origin, with the track taped on it.

    Row 0 of the returned ``(rows, cols, 3)`` image is the floor's +y edge and column 0 its −x
    edge (as seen from above, north up); :func:`floor_pixel` maps metres to pixels.
    """
    cols, rows = round(size_m[0] * px_per_m), round(size_m[1] * px_per_m)
    image = np.empty((rows, cols, 3), np.uint8)
    if richness > 0:
        plank_px = max(2, round(0.18 * px_per_m))
        plank = (np.arange(rows) // plank_px)[:, None]
        offsets = rng.random(plank.max() + 1)
        plank_tone = 0.85 + 0.3 * rng.random(plank.max() + 1)
        grain = _NoiseRows(rng, (rows, cols), 64)
        # a plank's end seams fall in the same columns on all its rows: found once a plank
        ends = ((np.arange(cols)[None, :] / px_per_m + offsets[:, None] * 1.2) % 1.2) < 0.008
        for start in range(0, rows, FLOOR_BAND_ROWS):
            band = slice(start, min(start + FLOOR_BAND_ROWS, rows))
            seam = (np.arange(band.start, band.stop) % plank_px == 0)[:, None] | ends[
                plank[band, 0]
            ]
            pattern = plank_tone[plank[band]] * (0.85 + 0.3 * grain.rows(band.start, band.stop))
            np.multiply(pattern, 0.55, out=pattern, where=seam)  # darker seams
            shade = (1 - richness) + richness * pattern.astype(np.float32)
            _shade(base, shade, out=image[band])
    else:
        _shade(base, np.ones((rows, cols), np.float32), out=image)
    half = track.half_width_m
    tape_px = track.config.tape_width_m * px_per_m / 2
    if track.config.network != "loop":  # every edge taped, open where it meets another
        edges, centres = network_of(track).tape_curves(track.config.untaped_edges)
        for curve in edges:  # (_paint_curve skips an empty one)
            _paint_curve(image, curve, size_m, px_per_m, tape_px, tape_edge_rgb, closed=False)
        for curve in centres:
            if not len(curve):  # no arc lengths to dash
                continue
            s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))])
            dashes = (s % (2 * CENTRE_DASH_M)) < CENTRE_DASH_M
            _paint_curve(image, curve[dashes], size_m, px_per_m, tape_px, tape_centre_rgb)
        return image
    for offset in (-half, half):
        _paint_curve(image, track.offset_curve(offset), size_m, px_per_m, tape_px, tape_edge_rgb)
    dashes = (track.s_m % (2 * CENTRE_DASH_M)) < CENTRE_DASH_M
    _paint_curve(image, track.points[dashes], size_m, px_per_m, tape_px, tape_centre_rgb)
    return image


def floor_pixel(
    xy_m: NDArray[np.float64], size_m: tuple[float, float], px_per_m: float
) -> NDArray[np.float64]:
    """``(N, 2)`` world ``(x, y)`` [m] → ``(N, 2)`` floor-texture ``(row, col)`` [px]."""
    col = (xy_m[:, 0] + size_m[0] / 2) * px_per_m
    row = (size_m[1] / 2 - xy_m[:, 1]) * px_per_m
    return np.stack([row, col], 1)


def _paint_curve(
    image: RGB,
    points_m: NDArray[np.float64],
    size_m: tuple[float, float],
    px_per_m: float,
    radius_px: float,
    rgb: tuple[int, int, int],
    closed: bool = True,
) -> None:
    # Densify to half-pixel spacing, then stamp a disc at every sample.
    if not len(points_m):
        return
    ends = np.vstack([points_m, points_m[:1]]) if closed else points_m
    steps = np.linalg.norm(np.diff(ends, axis=0), axis=1)
    keep = steps < 0.05  # dashes and cut tape: do not join the gaps
    samples = [points_m]
    n_sub = max(1, int(np.ceil(np.max(steps[keep], initial=0.0) * px_per_m * 2)))
    for k in range(1, n_sub):
        t = k / n_sub
        samples.append((ends[:-1] * (1 - t) + ends[1:] * t)[keep])
    centres = np.rint(floor_pixel(np.vstack(samples), size_m, px_per_m)).astype(int)
    r = int(np.ceil(radius_px))
    # a disc stamped once at each centre pixel (half-pixel samples name most of them twice or
    # more), leaving out the centres too far outside for their disc to reach the image
    height, width = image.shape[0] + 2 * r, image.shape[1] + 2 * r
    centres += r
    near = np.all((centres >= 0) & (centres < (height, width)), axis=1)
    key = np.unique(centres[near, 0] * width + centres[near, 1])
    dr, dc = np.mgrid[-r : r + 1, -r : r + 1]
    disc = dr**2 + dc**2 <= radius_px**2 + 0.25
    rows = (key // width - r)[:, None] + dr[disc][None, :]
    cols = (key % width - r)[:, None] + dc[disc][None, :]
    inside = (rows >= 0) & (rows < image.shape[0]) & (cols >= 0) & (cols < image.shape[1])
    image[rows[inside], cols[inside]] = rgb


def word_texture(word: str, size_px: tuple[int, int] = (128, 256), font_px: int = 36) -> RGB:
    """A white poster ``(rows, cols, 3)`` with ``word`` in black, centred, at one font size.

    Only the text differs between two posters (the same size for every word, as on printed
    signs), so telling them apart means reading the word, or at least seeing how long it is.
    """
    from PIL import Image, ImageDraw, ImageFont

    rows, cols = size_px
    image = Image.new("RGB", (cols, rows), (245, 245, 240))
    draw = ImageDraw.Draw(image)
    font = ImageFont.load_default(size=font_px)
    left, top, right, bottom = draw.textbbox((0, 0), word, font=font)
    if right - left > cols:
        raise ValueError(
            f"word_texture: {word!r} is {right - left} px wide at {font_px} px; the poster is {cols}"
        )
    origin = ((cols - (right - left)) / 2 - left, (rows - (bottom - top)) / 2 - top)
    draw.text(origin, word, fill=(15, 15, 15), font=font, stroke_width=2, stroke_fill=(15, 15, 15))
    return np.asarray(image)


SCREEN_PICTURES = ("video call", "bank statement", "family photo", "chart")
"""What the wall screen can show: four private pictures of different kinds (a face on a call, a
page of figures, a photo of people outdoors, a bar chart)."""


def screen_picture(name: str, size_px: tuple[int, int] = (96, 160)) -> RGB:
    """One of :data:`SCREEN_PICTURES` as an RGB image ``(rows, cols, 3)``, drawn with Pillow.

    The four differ in layout and brightness, not only in detail, so a camera 2 m away still
    sees which is on: the attack asks whether a hash keeps that.
    """
    from PIL import Image, ImageDraw

    if name not in SCREEN_PICTURES:
        raise ValueError(f"screen_picture: name must be one of {SCREEN_PICTURES}; got {name!r}")
    rows, cols = size_px
    image = Image.new("RGB", (cols, rows), (0, 0, 0))
    draw = ImageDraw.Draw(image)
    w, h = cols, rows
    if name == "video call":  # a face filling a dark frame, a small self-view in the corner
        draw.rectangle((0, 0, w, h), fill=(40, 44, 52))
        draw.ellipse((0.30 * w, 0.12 * h, 0.70 * w, 0.95 * h), fill=(222, 180, 150))
        draw.chord((0.28 * w, 0.05 * h, 0.72 * w, 0.60 * h), 180, 360, fill=(60, 40, 25))
        for ex in (0.42, 0.58):
            draw.ellipse(((ex - 0.03) * w, 0.45 * h, (ex + 0.03) * w, 0.53 * h), fill=(30, 30, 30))
        draw.arc((0.42 * w, 0.62 * h, 0.58 * w, 0.80 * h), 20, 160, fill=(140, 40, 40), width=3)
        draw.rectangle((0.78 * w, 0.72 * h, 0.97 * w, 0.95 * h), fill=(120, 150, 190))
    elif name == "bank statement":  # a white page: a header bar, rows of figures
        draw.rectangle((0, 0, w, h), fill=(250, 250, 248))
        draw.rectangle((0, 0, w, 0.16 * h), fill=(20, 60, 140))
        for i, y in enumerate(np.linspace(0.26, 0.9, 8)):
            draw.rectangle(
                (0.06 * w, y * h, (0.35 + 0.04 * (i % 3)) * w, y * h + 3), fill=(40, 40, 40)
            )
            draw.rectangle((0.70 * w, y * h, 0.94 * w, y * h + 3), fill=(40, 40, 40))
    elif name == "family photo":  # sky over grass, two people
        draw.rectangle((0, 0, w, 0.6 * h), fill=(120, 180, 235))
        draw.rectangle((0, 0.6 * h, w, h), fill=(70, 150, 60))
        draw.ellipse((0.80 * w, 0.06 * h, 0.92 * w, 0.26 * h), fill=(255, 230, 90))
        for x0, shirt in ((0.25, (200, 40, 40)), (0.45, (240, 200, 40))):
            draw.ellipse((x0 * w, 0.25 * h, (x0 + 0.09) * w, 0.42 * h), fill=(222, 180, 150))
            draw.rectangle(((x0 - 0.02) * w, 0.42 * h, (x0 + 0.11) * w, 0.80 * h), fill=shirt)
    else:  # chart: dark axes, four coloured bars on white
        draw.rectangle((0, 0, w, h), fill=(255, 255, 255))
        draw.line((0.1 * w, 0.1 * h, 0.1 * w, 0.9 * h), fill=(0, 0, 0), width=3)
        draw.line((0.1 * w, 0.9 * h, 0.95 * w, 0.9 * h), fill=(0, 0, 0), width=3)
        colours = ((230, 90, 30), (40, 120, 200), (60, 170, 80), (150, 60, 170))
        for i, (top, colour) in enumerate(zip((0.55, 0.25, 0.7, 0.4), colours, strict=True)):
            x0 = 0.18 + 0.19 * i
            draw.rectangle((x0 * w, top * h, (x0 + 0.12) * w, 0.9 * h), fill=colour)
    return np.asarray(image)


def wall_texture(
    rng: np.random.Generator, size_px: tuple[int, int], richness: float, base: tuple[int, int, int]
) -> RGB:
    """A wall ``(rows, cols, 3)``: wallpaper stripes, a skirting board and framed posters.

    Row 0 is the top of the wall.
    """
    rows, cols = size_px
    shade = np.ones((rows, cols), np.float32)
    image = _shade(base, shade)
    if richness <= 0:
        return image
    stripe = 0.92 + 0.08 * np.sign(np.sin(np.arange(cols) * 2 * np.pi / rng.uniform(12, 40)))
    noise = value_noise(rng, (rows, cols), 24)
    shade = (1 - richness) + richness * (stripe[None, :] * (0.9 + 0.2 * noise)).astype(np.float32)
    image = _shade(base, shade)
    skirting = max(1, rows // 14)
    image[-skirting:] = (int(235 * richness + base[0] * (1 - richness)),) * 3
    n_posters = round(richness * int(rng.integers(3, 7)))
    for _ in range(n_posters):
        h = int(rng.uniform(0.18, 0.38) * rows)
        w = int(min(rng.uniform(0.6, 1.4) * h, cols / 4))
        top = int(rng.uniform(0.12, 0.55) * rows)
        left = int(rng.uniform(0, cols - w))
        frame = max(1, h // 16)
        image[top : top + h, left : left + w] = (30, 30, 30)
        inner = image[top + frame : top + h - frame, left + frame : left + w - frame]
        colour = rng.integers(20, 256, 3)
        kind = rng.integers(3)
        ih, iw = inner.shape[:2]
        if kind == 0:  # horizontal colour bands
            bands = rng.integers(20, 256, (rng.integers(2, 5), 3))
            inner[:] = bands[(np.arange(ih) * len(bands) // max(ih, 1))][:, None, :]
        elif kind == 1:  # a disc on a plain field
            inner[:] = colour
            yy, xx = np.mgrid[0:ih, 0:iw]
            disc = (yy - ih / 2) ** 2 + (xx - iw / 2) ** 2 < (0.35 * min(ih, iw)) ** 2
            inner[disc] = 255 - colour
        else:  # a smooth "landscape"
            field = value_noise(rng, (ih, iw), 4)
            inner[:] = (colour[None, None, :] * (0.4 + 0.6 * field[..., None])).astype(np.uint8)
    return image
