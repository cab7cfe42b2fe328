"""The sensor interface every hash implements, grey conversion and the raw-image baseline."""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Any, ClassVar, cast

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from _typeshed import DataclassInstance
    from gymnasium import spaces

# ITU-R BT.601 luma weights, as the thesis code (cv2.COLOR_RGB2GRAY) uses them.
_LUMA_601 = np.array([299.0, 587.0, 114.0], dtype=np.float32)


def _describe(image: Any) -> str:
    return f"shape {getattr(image, 'shape', '?')} and dtype {getattr(image, 'dtype', type(image))}"


def _check_uint8(component: str, images: Any) -> NDArray[np.uint8]:
    if not isinstance(images, np.ndarray):
        raise TypeError(
            f"{component}: image must be a numpy uint8 array; got {type(images).__name__}"
        )
    if images.dtype != np.uint8:
        raise TypeError(
            f"{component}: image dtype must be uint8 (8-bit intensities 0..255); got {images.dtype}"
        )
    if images.size == 0:
        raise ValueError(f"{component}: image must not be empty; got shape {images.shape}")
    return images


_EIGHT = np.arange(8)


def nonzero_bins(hashed: NDArray[np.uint8]) -> NDArray[np.intp]:
    """The flat positions of a hash's non-zero bins, in increasing order:
    ``np.flatnonzero(hashed)``, 4-5x faster on a hash (~99 % zeros). It looks at the bins 8 at a
    time (a uint64 word each), and at the words 8 at a time, and only then at the bins of the
    words that hold one.

    >>> nonzero_bins(np.eye(8, dtype=np.uint8)).tolist()
    [0, 9, 18, 27, 36, 45, 54, 63]
    """
    flat = np.ascontiguousarray(hashed).reshape(-1)
    if flat.dtype != np.uint8 or flat.size % 64:
        return np.flatnonzero(flat)
    filled = flat.view(np.uint64) != 0
    words = (np.flatnonzero(filled.view(np.uint64))[:, None] * 8 + _EIGHT).reshape(-1)
    words = words[filled[words]]
    bins = (words[:, None] * 8 + _EIGHT).reshape(-1)
    out: NDArray[np.intp] = bins[flat[bins] != 0]
    return out


def rgb_to_grey(rgb: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """Convert ``(..., 3)`` uint8 RGB to uint8 grey with ITU-R 601 weights, rounded to nearest.

    ``(299 R + 587 G + 114 B + 500) // 1000``. Computed in float32, which is exact here: the
    weighted sum is an integer below 2**24 and the quotient's rounding error (< 2e-5) is far
    smaller than its distance to the next integer (>= 1e-3); checked over all 2**24 colours.

    >>> rgb_to_grey(np.array([[[255, 255, 255], [255, 0, 0]]], dtype=np.uint8)).tolist()
    [[255, 76]]
    """
    grey = rgb.astype(np.float32) @ _LUMA_601
    grey += 500.0
    grey /= 1000.0
    return np.floor(grey, out=grey).astype(np.uint8)


def to_grey(image: Any, component: str = "ImageHash") -> NDArray[np.uint8]:
    """Return one uint8 grey image ``(H, W)`` from ``(H, W)``, ``(H, W, 1)`` or ``(H, W, 3)``.

    Raises:
        TypeError: the image is not a uint8 numpy array.
        ValueError: the shape is not one of the accepted ones, or the image is empty.
    """
    image = _check_uint8(component, image)
    if image.ndim == 2:
        return image
    if image.ndim == 3 and image.shape[2] == 1:
        return image[:, :, 0]
    if image.ndim == 3 and image.shape[2] == 3:
        return rgb_to_grey(image)
    raise ValueError(
        f"{component}: image must have shape (H, W), (H, W, 1) or (H, W, 3); got {_describe(image)}"
    )


COLOUR_PLANES = ("luma", "red-green", "blue-yellow")
"""What a colour camera (``colour=1``) measures, in channel order: the ITU-R 601 luma and two
opponent-colour differences, each centred on 128 (:func:`colour_planes`)."""


def colour_planes(rgb: NDArray[np.uint8], rows: slice | None = None) -> NDArray[np.uint8]:
    """Split uint8 RGB ``(B, H, W, 3)`` into the colour camera's planes ``(B, 3, H, W)``
    (with ``rows``, the opponent planes only there, and nothing meaningful elsewhere: for a
    hash whose features read those rows alone; the luma is whole, for the gain's median).

    Luma (:func:`rgb_to_grey`), red-green ``(R - G + 256) // 2`` and blue-yellow
    ``(2B - R - G + 512) // 4``: integer differences an analogue front end forms as a retina
    does, exact in uint8 (each lies in 0..255, grey is 128 in both). A tape as bright as the
    floor in luma but of another hue differs in one of them (green on orange in red-green, blue
    on pink in blue-yellow).

    >>> colour_planes(np.array([[[[255, 0, 0], [128, 128, 128]]]], np.uint8))[0, :, 0].tolist()
    [[76, 128], [255, 128], [64, 128]]
    """
    planes = np.empty((rgb.shape[0], 3, *rgb.shape[1:3]), np.uint8)
    planes[:, 0] = rgb_to_grey(rgb)
    rows = slice(None) if rows is None else rows
    r, g, b = (rgb[:, rows, :, c].astype(np.int16) for c in range(3))
    planes[:, 1, rows] = (r - g + 256) >> 1
    planes[:, 2, rows] = (2 * b - r - g + 512) >> 2
    return planes


def to_rgb_batch(images: Any, component: str = "ImageHash") -> NDArray[np.uint8]:
    """Check a uint8 RGB batch ``(B, H, W, 3)``: what a hash with ``colour=1`` reads."""
    images = _check_uint8(component, images)
    if images.ndim == 4 and images.shape[3] == 3:
        return images
    raise ValueError(
        f"{component}: colour=1 reads RGB frames, a batch of shape (B, H, W, 3); got "
        f"{_describe(images)} (a grey frame has no colour to measure)"
    )


def to_grey_batch(images: Any, component: str = "ImageHash") -> NDArray[np.uint8]:
    """Return a uint8 grey batch ``(B, H, W)`` from ``(B, H, W)``, ``(B, H, W, 1)`` or ``(B, H, W, 3)``."""
    images = _check_uint8(component, images)
    if images.ndim == 3:
        return images
    if images.ndim == 4 and images.shape[3] == 1:
        return images[..., 0]
    if images.ndim == 4 and images.shape[3] == 3:
        return rgb_to_grey(images)
    raise ValueError(
        f"{component}: image batch must have shape (B, H, W), (B, H, W, 1) or (B, H, W, 3); "
        f"got {_describe(images)}"
    )


class ImageHash(ABC):
    """What the simulated camera hands to the digital side: an encoding of one grey frame.

    Subclasses are frozen dataclasses whose fields are the spec keys; ``spec`` is the canonical
    ``name:key=value,...`` string and round-trips through :func:`privnav.hashes.make_hash`.
    """

    name: ClassVar[str]

    @property
    def spec(self) -> str:
        """Canonical spec string: the name and every key in field order (a key marked
        ``spec_omit_default`` only when it is not its default, so adding an option never changes
        the specs of existing runs)."""
        fields = [
            f
            for f in dataclasses.fields(cast("DataclassInstance", self))
            if f.init
            and not (f.metadata.get("spec_omit_default") and getattr(self, f.name) == f.default)
        ]
        if not fields:
            return self.name
        return self.name + ":" + ",".join(f"{f.name}={getattr(self, f.name)}" for f in fields)

    @property
    def is_private(self) -> bool:
        """True when the output is a histogram, False for the raw-image baseline."""
        return True

    @abstractmethod
    def output_shape(self, height: int, width: int) -> tuple[int, int, int]:
        """Shape ``(C, H', W')`` of :meth:`encode` for a ``height × width`` frame."""

    @abstractmethod
    def encode_batch(self, greys: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """Encode a batch ``(B, H, W)`` (or RGB) to uint8 ``(B, C, H', W')``."""

    @property
    def reads_colour(self) -> bool:
        """True when the hash measures the camera's RGB frame (``colour=1``), not its grey."""
        return bool(getattr(self, "colour", 0))

    def camera_batch(self, images: Any) -> NDArray[np.uint8]:
        """What this hash reads from a batch of camera frames: RGB ``(B, H, W, 3)`` for a colour
        hash, else grey ``(B, H, W)`` (RGB converted with ITU-R 601)."""
        if self.reads_colour:
            return to_rgb_batch(images, type(self).__name__)
        return to_grey_batch(images, type(self).__name__)

    def encode(self, image: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """Encode one frame (grey ``(H, W)`` or RGB ``(H, W, 3)``; a colour hash needs RGB) to
        the uint8 channel-first CNN observation ``(C, H', W')``."""
        if self.reads_colour:
            return self.encode_batch(np.asarray(image)[None])[0]
        return self.encode_batch(to_grey(image, type(self).__name__)[None])[0]

    def observation_space(self, height: int, width: int) -> spaces.Box:
        """The Gymnasium ``Box`` of :meth:`encode` for frames of ``height × width`` pixels."""
        from gymnasium import spaces

        return spaces.Box(0, 255, self.output_shape(height, width), dtype=np.uint8)

    def __str__(self) -> str:
        return self.spec


def _area_matrix(n_in: int, n_out: int) -> NDArray[np.float32]:
    """``(n_out, n_in)`` matrix that averages the input cells each output cell covers."""
    edges = np.linspace(0.0, n_in, n_out + 1)
    matrix = np.zeros((n_out, n_in), dtype=np.float64)
    for i in range(n_out):
        lo, hi = edges[i], edges[i + 1]
        for j in range(math.floor(lo), min(math.ceil(hi), n_in)):
            matrix[i, j] = min(hi, j + 1) - max(lo, j)
        matrix[i] /= hi - lo
    return matrix.astype(np.float32)


@dataclasses.dataclass(frozen=True)
class RawImage(ImageHash):
    """The non-private baseline: the grey frame itself, optionally area-resized.

    Input: uint8 grey ``(H, W)`` (RGB converted with ITU-R 601). Output: uint8 ``(1, height,
    width)``. Keeps everything; a reference, not a hash.

    Args:
        height: output height in pixels; 0 keeps the frame's height.
        width: output width in pixels; 0 keeps the frame's width.
        colour: 1 keeps the RGB frame (output ``(3, height, width)``, channels R, G, B), the
            reference for the colour hashes; 0 (the default) the grey frame.

    >>> frame = np.kron([[10, 20], [30, 40]], np.ones((2, 2))).astype(np.uint8)
    >>> RawImage(height=2, width=2).encode(frame).tolist()
    [[[10, 20], [30, 40]]]
    """

    name: ClassVar[str] = "none"
    height: int = 0
    width: int = 0
    colour: int = dataclasses.field(default=0, metadata={"spec_omit_default": True})
    _matrices: dict[tuple[int, int], tuple[NDArray[np.float32], NDArray[np.float32]]] = (
        dataclasses.field(default_factory=dict, init=False, repr=False, compare=False)
    )

    def __post_init__(self) -> None:
        for key in ("height", "width"):
            value = getattr(self, key)
            if not isinstance(value, int) or value < 0:
                raise ValueError(
                    f"RawImage: {key} must be an int >= 0 (0 = unchanged); got {value!r}"
                )
        if self.colour not in (0, 1):
            raise ValueError(f"RawImage: colour must be 0 (grey) or 1 (RGB); got {self.colour!r}")

    @property
    def is_private(self) -> bool:
        return False

    def output_shape(self, height: int, width: int) -> tuple[int, int, int]:
        return (3 if self.colour else 1, self.height or height, self.width or width)

    def encode_batch(self, greys: NDArray[np.uint8]) -> NDArray[np.uint8]:
        frames = self.camera_batch(greys)
        if self.colour:  # each of R, G, B as a grey frame of its own
            batch, height, width, _ = frames.shape
            planes = np.moveaxis(frames, 3, 1).reshape(batch * 3, height, width)
            return self._resize(planes).reshape(batch, 3, *self.output_shape(height, width)[1:])
        return self._resize(frames)

    def _resize(self, greys: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """Area-resize a grey batch ``(B, H, W)`` to ``(B, 1, height, width)``."""
        _, height, width = greys.shape
        out_h, out_w = self.height or height, self.width or width
        if (out_h, out_w) == (height, width):
            return greys[:, None].copy()
        if (height, width) not in self._matrices:
            self._matrices[(height, width)] = (
                _area_matrix(height, out_h),
                _area_matrix(width, out_w).T.copy(),
            )
        rows, cols = self._matrices[(height, width)]
        resized = rows @ greys.astype(np.float32) @ cols
        return np.clip(np.rint(resized), 0, 255).astype(np.uint8)[:, None]
