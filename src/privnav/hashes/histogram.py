"""The analogue stage shared by every hash: feature extrema → binned (min, max) 2-D histogram."""

from __future__ import annotations

import dataclasses
from abc import abstractmethod
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.hashes.base import COLOUR_PLANES, ImageHash, colour_planes, to_grey

Extrema = tuple[NDArray[np.uint8], NDArray[np.uint8]]
"""Per-feature minimum and maximum, each ``(B, n_features)`` uint8."""

REGION_CHOICES = (1, 2, 4)
AGC_MEDIAN = 128
"""Median intensity the automatic gain control brings every frame to (``agc=1``)."""


def frame_gains(greys: NDArray[np.uint8], target: float = AGC_MEDIAN) -> NDArray[np.float32]:
    """The automatic gain of each frame of ``(B, H, W)``: ``target / median`` (``(B,)``).

    One gain per frame, metered on the frame's median as a sensor's automatic exposure/gain
    control meters on its luminance histogram. A global change of light (every intensity times
    ``g``) then leaves the hash nearly unchanged; the median, unlike the mean, barely moves when
    a person walks into view or bright surfaces clip (measured on place recognition:
    ``privnav.waypoints``).
    """
    gains = np.empty(len(greys), np.float32)
    for b, frame in enumerate(greys):  # a 256-level histogram: no float frame
        cumulative = np.cumsum(np.bincount(frame.ravel(), minlength=256))
        median = int(np.searchsorted(cumulative, cumulative[-1] / 2))
        gains[b] = target / max(median, 1)
    return gains


def gain_tables(greys: NDArray[np.uint8], target: float = AGC_MEDIAN) -> NDArray[np.uint8]:
    """The automatic gain of each frame of ``(B, H, W)`` (:func:`frame_gains`) as a lookup
    table ``(B, 256)``: the intensity ``v`` becomes ``min(255, round(v · gain))``.

    Each table is non-decreasing, so it commutes with min and max.
    """
    return luma_gain_tables(frame_gains(greys, target))


def luma_gain_tables(gains: NDArray[np.float32]) -> NDArray[np.uint8]:
    """Frame gains (:func:`frame_gains`) as lookup tables ``(B, 256)``: ``v`` becomes
    ``min(255, round(v · gain))``."""
    levels = np.arange(256, dtype=np.float32)
    return np.clip(np.rint(levels * gains[:, None]), 0, 255).astype(np.uint8)


def opponent_gain_tables(gains: NDArray[np.float32]) -> NDArray[np.uint8]:
    """Frame gains (:func:`frame_gains` of the luma) applied to an opponent-colour plane, as
    lookup tables ``(B, 256)``: ``v`` becomes ``clip(round(128 + (v - 128) · gain))``.

    A gain multiplies R, G and B alike, so it multiplies their differences, the planes' distance
    from 128; each table is non-decreasing, so, as for luma, it commutes with min and max.
    """
    levels = np.arange(256, dtype=np.float32) - 128.0
    return np.clip(np.rint(128.0 + levels * gains[:, None]), 0, 255).astype(np.uint8)


def automatic_gain(greys: NDArray[np.uint8], target: float = AGC_MEDIAN) -> NDArray[np.uint8]:
    """Scale each frame of ``(B, H, W)`` so its median intensity is ``target`` (clipped to 255):
    the camera's gain stage ahead of the extrema (:func:`gain_tables`).

    >>> frame = np.full((1, 2, 2), 64, np.uint8)
    >>> automatic_gain(frame).tolist()
    [[[128, 128], [128, 128]]]
    """
    tables = gain_tables(greys, target)
    return np.stack([table[frame] for table, frame in zip(tables, greys, strict=True)])


REGION_GRIDS = {1: (1, 1), 2: (1, 2), 4: (2, 2)}
"""``regions`` as the (rows, cols) grid it is: halves side by side, or quadrants."""


def grid_slices(
    height: int,
    width: int,
    rows: int,
    cols: int,
    band_top_pct: int = 0,
    band_bottom_pct: int = 100,
) -> list[tuple[slice, slice]]:
    """Row and column slices of the cells of a ``rows × cols`` grid, row-major (left to right,
    then top to bottom), laid over the band of image rows ``[H·top/100, H·bottom/100)``.

    Cell edges fall at ``start + (i · size) // n``, so a 1×2 grid splits at ``W//2`` and a 2×2
    grid at ``H//2`` and ``W//2``, as ``regions`` 2 and 4 do.

    >>> grid_slices(120, 160, 1, 3, band_top_pct=50)
    [(slice(60, 120, None), slice(0, 53, None)), (slice(60, 120, None), slice(53, 106, None)), (slice(60, 120, None), slice(106, 160, None))]
    """
    top, bottom = height * band_top_pct // 100, height * band_bottom_pct // 100
    row_edges = [top + (i * (bottom - top)) // rows for i in range(rows + 1)]
    col_edges = [(j * width) // cols for j in range(cols + 1)]
    return [
        (slice(row_edges[i], row_edges[i + 1]), slice(col_edges[j], col_edges[j + 1]))
        for i in range(rows)
        for j in range(cols)
    ]


def region_slices(height: int, width: int, regions: int) -> list[tuple[slice, slice]]:
    """Row and column slices of each region, in channel order.

    ``regions=2``: left ``[:, :W//2]`` then right ``[:, W//2:]``; ``regions=4``: top-left,
    top-right, bottom-left, bottom-right, split at ``H//2`` and ``W//2``.
    """
    if regions not in REGION_GRIDS:
        raise ValueError(f"regions must be one of {REGION_CHOICES}; got {regions!r}")
    return grid_slices(height, width, *REGION_GRIDS[regions])


@dataclasses.dataclass(frozen=True)
class HistogramHash(ImageHash):
    """Base of every privacy-preserving hash: ``C`` channels of ``L × L`` (min, max) counts.

    For each feature (a fixed set of pixels) of channel ``c`` the camera measures the minimum
    and maximum intensity, bins both (``value // bin``) and adds one to
    ``counts[c, min // bin, max // bin]``; ``L = 256 // bin``. Where a feature was is lost.

    The analogue sensor holds one bank of ``L × L`` counters per channel (``C · L²`` counters,
    read out once a frame) and a comparator pair per feature; what it destroys is where in its
    region a feature was: the histogram of a region is the same for any permutation of that
    region's features.

    Args:
        bin: bin size in intensity levels; must divide 256 (1, 2, 4, ..., 256).
        regions: 1 (whole frame), 2 (left/right halves) or 4 (quadrants); one channel per region
            (and per direction, for the multi-channel line hash).
        agc: 1 puts an automatic gain control ahead of the extrema (:func:`automatic_gain`);
            0 (the default, and the thesis's camera) measures the intensities as they are.
        grid_rows, grid_cols: a region grid of any ``rows × cols`` cells instead of
            ``regions`` (which must then stay 1); one channel per cell (and direction), cells
            row-major. 0 and 0: the grid ``regions`` names.
        band_top_pct, band_bottom_pct: the band of image rows the features (and the grid) cover,
            in percent of the height from the top (``band_top_pct=50``: the lower half, the
            floor ahead of the car); rows outside it reach no counter.
        colour: 1 reads the RGB frame and measures every feature on three planes, luma and two
            opponent colours (:func:`~privnav.hashes.base.colour_planes`): three times the
            channels, plane-major (all luma channels first, then red-green, then blue-yellow),
            the luma ones equal to the grey hash's. With ``agc`` the luma gain scales the
            opponent planes' distance from 128 too. 0 (the default): the grey camera.
    """

    bin: int = 4
    regions: int = 1
    agc: int = dataclasses.field(default=0, metadata={"spec_omit_default": True})
    grid_rows: int = dataclasses.field(default=0, metadata={"spec_omit_default": True})
    grid_cols: int = dataclasses.field(default=0, metadata={"spec_omit_default": True})
    band_top_pct: int = dataclasses.field(default=0, metadata={"spec_omit_default": True})
    band_bottom_pct: int = dataclasses.field(default=100, metadata={"spec_omit_default": True})
    colour: int = dataclasses.field(default=0, metadata={"spec_omit_default": True})
    _feature_counts: dict[tuple[int, int], list[int]] = dataclasses.field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    _encode_tables: dict[tuple[int, int], tuple[NDArray[np.uint8], int]] = dataclasses.field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    _gain_bins: dict[float, tuple[NDArray[np.intp], NDArray[np.intp]]] = dataclasses.field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        component = type(self).__name__
        for key in (f.name for f in dataclasses.fields(self) if f.init):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int):
                raise TypeError(f"{component}: {key} must be an int; got {value!r}")
        if self.bin < 1 or 256 % self.bin:
            raise ValueError(
                f"{component}: bin must divide 256 (1, 2, 4, 8, 16, 32, 64, 128 or 256); "
                f"got bin={self.bin}"
            )
        if self.agc not in (0, 1):
            raise ValueError(f"{component}: agc must be 0 (off) or 1 (on); got agc={self.agc}")
        if self.colour not in (0, 1):
            raise ValueError(
                f"{component}: colour must be 0 (grey) or 1 (luma and two opponent colours); "
                f"got colour={self.colour}"
            )
        if self.regions not in REGION_CHOICES:
            raise ValueError(
                f"{component}: regions must be one of {REGION_CHOICES}; got regions={self.regions}"
            )
        if (self.grid_rows, self.grid_cols) != (0, 0):
            if self.grid_rows < 1 or self.grid_cols < 1:
                raise ValueError(
                    f"{component}: grid_rows and grid_cols must both be >= 1 (or both 0: the grid "
                    f"of regions); got grid_rows={self.grid_rows}, grid_cols={self.grid_cols}"
                )
            if self.regions != 1:
                raise ValueError(
                    f"{component}: give regions or a grid, not both; got regions={self.regions}, "
                    f"grid_rows={self.grid_rows}, grid_cols={self.grid_cols}"
                )
        if not 0 <= self.band_top_pct < self.band_bottom_pct <= 100:
            raise ValueError(
                f"{component}: the band must satisfy 0 <= band_top_pct < band_bottom_pct <= 100; "
                f"got band_top_pct={self.band_top_pct}, band_bottom_pct={self.band_bottom_pct}"
            )

    @property
    def grid(self) -> tuple[int, int]:
        """``(rows, cols)`` of the region grid: the explicit grid, or the one ``regions`` names."""
        if (self.grid_rows, self.grid_cols) != (0, 0):
            return self.grid_rows, self.grid_cols
        return REGION_GRIDS[self.regions]

    @property
    def n_regions(self) -> int:
        """Cells of the region grid (``regions`` for the thesis hashes)."""
        rows, cols = self.grid
        return rows * cols

    def region_slices(self, height: int, width: int) -> list[tuple[slice, slice]]:
        """Row and column slices of each region (grid cell) of a ``height × width`` frame, in
        channel order; empty cells are refused by the subclass's feature check."""
        return grid_slices(height, width, *self.grid, self.band_top_pct, self.band_bottom_pct)

    @property
    def n_planes(self) -> int:
        """Planes each feature is measured on: 3 with ``colour=1`` (:data:`COLOUR_PLANES`), else 1."""
        return len(COLOUR_PLANES) if self.colour else 1

    @property
    def levels(self) -> int:
        """Histogram side ``L = 256 // bin``."""
        return 256 // self.bin

    # -- what a subclass provides -------------------------------------------------------------
    def channel_feature_counts(self, height: int, width: int) -> list[int]:
        """Number of features in each channel for a ``height × width`` frame.

        Raises:
            ValueError: the features do not fit the frame or its regions.
        """
        key = (height, width)
        if key not in self._feature_counts:
            self._feature_counts[key] = self._count_features(height, width) * self.n_planes
        return list(self._feature_counts[key])

    @abstractmethod
    def _count_features(self, height: int, width: int) -> list[int]:
        """Uncached :meth:`channel_feature_counts`; validates that the features fit."""

    @abstractmethod
    def feature_extrema(self, greys: NDArray[np.uint8]) -> tuple[Extrema, NDArray[np.intp]]:
        """The (min, max) of every feature of a grey batch ``(B, H, W)``, each ``(B, N)``, and
        the channel of each feature ``(N,)`` (features in any order: a histogram has none)."""

    # -- the shared histogram ----------------------------------------------------------------
    def output_shape(self, height: int, width: int) -> tuple[int, int, int]:
        return (len(self.channel_feature_counts(height, width)), self.levels, self.levels)

    def counts(self, grey: NDArray[np.uint8]) -> NDArray[np.int64]:
        """Histogram of one frame.

        Args:
            grey: uint8 ``(H, W)``; ``(H, W, 1)`` and RGB ``(H, W, 3)`` are converted to grey
                (a colour hash reads RGB ``(H, W, 3)`` only).

        Returns:
            int64 ``(C, L, L)``; ``counts[c, i, j]`` is the number of features of channel ``c``
            whose minimum falls in bin ``i`` and maximum in bin ``j`` (so ``i <= j``).
        """
        if self.colour:
            return self.counts_batch(np.asarray(grey)[None])[0]
        return self.counts_batch(to_grey(grey, type(self).__name__)[None])[0]

    def counts_batch(self, greys: NDArray[np.uint8]) -> NDArray[np.int64]:
        """Histograms of a batch ``(B, H, W)`` (or ``(B, H, W, 3)``) → int64 ``(B, C, L, L)``.

        A colour hash's planes go through the same features as frames of a batch ``P`` times
        as long, so its histogram is the grey machinery's, plane by plane.
        """
        frames = self.camera_batch(greys)
        n_frames, height, width = frames.shape[:3]
        # validates the shape with a clear message before any work
        channels = len(self.channel_feature_counts(height, width)) // self.n_planes
        levels = self.levels
        if self.colour:  # (B, 3, H, W) -> 3B frames, each frame's planes side by side
            planes = colour_planes(frames, self._rows_read(height, width))
            greys, luma = planes.reshape(-1, height, width), planes[:, 0]
        else:
            greys = luma = frames
        batch = len(greys)
        (mn, mx), channel = self.feature_extrema(np.ascontiguousarray(greys))
        cells = levels * levels
        low_bins, high_bins = self._bin_tables(luma)
        low: NDArray[np.integer[Any]] = mn
        high: NDArray[np.integer[Any]] = mx
        if batch > 1:  # one flat table for the batch; a single frame indexes it with its uint8s
            offset = (np.arange(batch, dtype=np.intp) * 256)[:, None]
            low, high = mn + offset, mx + offset
        index = low_bins.reshape(-1)[low]
        index += high_bins.reshape(-1)[high]
        # one pass over every feature, whatever the number of channels
        index += channel * cells
        index += (np.arange(batch, dtype=np.intp) * (channels * cells))[:, None]
        counts = np.bincount(index.ravel(), minlength=batch * channels * cells)
        return counts.reshape(n_frames, self.n_planes * channels, levels, levels)

    def _rows_read(self, height: int, width: int) -> slice:
        """The rows of a frame the features read: the band of the region grid."""
        slices = self.region_slices(height, width)
        return slice(min(r.start for r, _ in slices), max(r.stop for r, _ in slices))

    def _bin_tables(self, luma: NDArray[np.uint8]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Every intensity's bin, per frame and plane, as tables ``(B · planes, 256)`` intp:
        the bin times ``L`` (for the minimum's row of the histogram) and the bin (for the
        maximum's column).

        With agc the gain comes first; it is non-decreasing, so the extrema of the gained frame
        are the gained extrema and the gain is a lookup of the features' (min, max), not of
        every pixel (exactly equal). A gain is one of 256 (one a median), so its tables are
        made once. Tables in intp also keep numpy < 2's value-based casting from doing
        uint8 * levels in uint8, where it wraps (the donkeycar environment runs 1.26)."""
        gains = frame_gains(luma) if self.agc else np.zeros(len(luma), np.float32)
        tables = [self._gain_bins.get(float(gain)) or self._make_gain_bins(gain) for gain in gains]
        if len(tables) == 1:
            return tables[0]
        return np.concatenate([t[0] for t in tables]), np.concatenate([t[1] for t in tables])

    def _make_gain_bins(self, gain: np.float32) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        shift = self.bin.bit_length() - 1  # bin is a power of two: value // bin == value >> shift
        if not self.agc:
            tables = np.broadcast_to(np.arange(256, dtype=np.uint8), (self.n_planes, 256))
        elif self.colour:
            gains = np.array([gain], np.float32)
            tables = np.repeat(opponent_gain_tables(gains), self.n_planes, axis=0)
            tables[0] = luma_gain_tables(gains)[0]
        else:
            tables = luma_gain_tables(np.array([gain], np.float32))
        bins = tables.astype(np.intp) >> shift
        self._gain_bins[float(gain)] = (bins * self.levels, bins)
        return self._gain_bins[float(gain)]

    def encode_batch(self, greys: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """uint8 CNN observation ``(B, C, L, L)``: ``round(255 · log(1 + n) / log(1 + N_c))``.

        ``n`` is the count of a cell and ``N_c`` the number of features of channel ``c`` (the
        largest count a cell can reach), so the scaling is monotonic, maps 0 → 0 and a full cell
        → 255, and never wraps; the log keeps single features visible next to crowded cells.
        """
        frames = self.camera_batch(greys)
        counts = self.counts_batch(frames)
        # a cell holds at most N_c features, so the scaling is a table per channel, and it is
        # looked up only where a cell is not empty (1-10 % of them): no float histogram
        table, stride = self._encode_table(*frames.shape[1:3])
        channels, cells = counts.shape[1], counts.shape[2] * counts.shape[3]
        flat = counts.reshape(-1)
        full = np.flatnonzero(flat != 0)  # 6x faster than flatnonzero of the int64 counts
        channel = (full // cells) % channels
        encoded = np.zeros(flat.shape, np.uint8)
        encoded[full] = table[channel * stride + flat[full]]
        return encoded.reshape(counts.shape)

    def _encode_table(self, height: int, width: int) -> tuple[NDArray[np.uint8], int]:
        """``round(255 · log(1 + n) / log(1 + N_c))`` for every channel ``c`` and count ``n`` up
        to the largest ``N_c``, flat with ``stride`` entries a channel (cached per frame size)."""
        key = (height, width)
        if key not in self._encode_tables:
            n_features = self.channel_feature_counts(height, width)
            stride = max(n_features) + 1
            n = np.arange(stride, dtype=np.float32)
            scale = self._encode_scale(height, width).reshape(-1, 1)
            encoded = np.log1p(n)[None, :] * scale
            table = np.rint(encoded, out=encoded).clip(0, 255).astype(np.uint8).reshape(-1)
            self._encode_tables[key] = (table, stride)
        return self._encode_tables[key]

    def _encode_scale(self, height: int, width: int) -> NDArray[np.float32]:
        n_features = np.asarray(self.channel_feature_counts(height, width), dtype=np.float32)
        scale = (255.0 / np.log1p(n_features)).astype(np.float32)[None, :, None, None]
        return scale
