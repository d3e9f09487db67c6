# SPDX-License-Identifier: Apache-2.0
# Type stubs of the crease package (its functions live in the extension module crease._crease).
import os
from typing import Any, Callable, Mapping, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike[str]]
#: float32, shape (height, width, channels) or (height, width); row 0 is the top row.
Pixels = npt.NDArray[np.float32]
#: name to (x, y) or (x, y, z)
MarkerDict = Mapping[str, Sequence[float]]

class Error(RuntimeError):
    """A call failed although its inputs were acceptable (the CLI's exit status 1)."""

class BadInput(Error, ValueError):
    """The arguments, arrays or files are wrong; retrying cannot help (exit status 2)."""

class TransientError(Error):
    """A passing condition: the same call may succeed later (exit status 75)."""

class ImageFile:
    """An image file's pixels and header, as read_image returns them."""

    @property
    def pixels(self) -> Pixels:
        """(height, width, channels) of the data window; its memory is the image read."""
    @property
    def path(self) -> os.PathLike[str]: ...
    @property
    def channels(self) -> list[str]: ...
    @property
    def channel_types(self) -> list[str]:
        """Each channel's stored type: uint8, uint16, half, float or other."""
    @property
    def colorspace(self) -> str:
        """The colour space the file declares ("" when none)."""
    @property
    def data_window(self) -> tuple[int, int, int, int]:
        """(x0, y0, x1, y1), exclusive ends, y down."""
    @property
    def display_window(self) -> tuple[int, int, int, int]: ...
    @property
    def format(self) -> str: ...
    @property
    def subimage_name(self) -> str: ...
    @property
    def metadata(self) -> dict[str, Any]:
        """Every other attribute: int, float, str, or a list of them."""

def read_image(path: PathLike, channels: str = "", subimage: str = "") -> ImageFile:
    """Reads an image's pixels as float32, as stored (no colour transform)."""

def read_vector_image(path: PathLike, channels: str = "") -> ImageFile:
    """Reads a normal or difference map as four channels (xyz, validity), as crease diff does."""

def write_image(
    path: PathLike,
    pixels: Pixels,
    like: ImageFile | None = None,
    *,
    channels: Sequence[str] | None = None,
    colorspace: str | None = None,
    metadata: Mapping[str, Any] | None = None,
    type: str = "float",
    compression: str = "",
    tile_size: int = 0,
) -> None:
    """Writes an array as an image file (a temporary, renamed when complete)."""

def write_vector_image(path: PathLike, pixels: Pixels, like: ImageFile | None = None) -> None:
    """Writes a normal or difference map as the CLI does: float EXR, R,G,B,A, data colour space."""

def diff(
    expression: Pixels,
    neutral: Pixels,
    *,
    mask: Pixels | None = None,
    highpass: int = 0,
    out: Pixels | None = None,
) -> Pixels:
    """D = N_expression − N_neutral, (height, width, 4): RGB = D, A = validity × mask."""

def apply(
    base: Pixels,
    diff: Pixels,
    *,
    strength: float = 1.0,
    mode: str = "add",
    neutral: Pixels | None = None,
    out: Pixels | None = None,
) -> Pixels:
    """A difference map put onto a base normal map ("add" or "rnm"), (height, width, 4)."""

def blend(
    examples: PathLike,
    *,
    weights: PathLike | Mapping[str, Any] | None = None,
    markers: PathLike | MarkerDict | None = None,
    normalize: bool = False,
    similarity: bool = False,
    out: Pixels | None = None,
) -> Pixels:
    """Σ c_i D_i over EXAMPLES.json, from weights or from markers solved as crease solve does."""

def sfs(
    photo: PathLike,
    *,
    light: Sequence[float] | None = None,
    mask: PathLike | None = None,
    range: Sequence[float] | None = None,
    calibration: PathLike | None = None,
    calibration_mask: PathLike | None = None,
    calibration_target: str = "sphere",
    albedo: PathLike | None = None,
    denoise: Sequence[float] | None = None,
    gradient_sigma: float = 1.0,
    saturation: float | None = None,
    colorspace: str = "",
    channels: str = "",
    refine: bool = False,
    refine_iterations: int = 120,
    prior: PathLike | None = None,
    prior_depth: PathLike | None = None,
    camera: PathLike | None = None,
    prior_iterations: int = 8,
    albedo_sigma: float = 6.0,
    progress: Callable[[str], object] | None = None,
) -> dict[str, Any]:
    """Normals from one photo under one light, as crease sfs makes them: "normals", "depth",
    "light", "light_source", "range", "range_source"."""

def estimate_light(
    photo: PathLike,
    *,
    mask: PathLike | None = None,
    range: Sequence[float] | None = None,
    calibration: PathLike | None = None,
    calibration_mask: PathLike | None = None,
    calibration_target: str = "sphere",
    albedo: PathLike | None = None,
    saturation: float | None = None,
    colorspace: str = "",
    channels: str = "",
    progress: Callable[[str], object] | None = None,
) -> dict[str, Any]:
    """The light of one photo as crease sfs --estimate-light estimates it, with the range sfs
    would use: "light", "light_source", "range", "range_source"."""

def photometric_stereo(
    photos: Sequence[PathLike],
    lights: PathLike | Sequence[Sequence[float]],
    *,
    light_intensities: PathLike | Sequence[Sequence[float]] | None = None,
    mask: PathLike | None = None,
    denoise: Sequence[float] | None = None,
    colorspace: str = "",
    channels: str = "",
    saturation: float | None = None,
    progress: Callable[[str], object] | None = None,
) -> dict[str, Pixels]:
    """Normals and albedo from three or more photos under known lights, as crease sfs
    PHOTOS --lights FILE makes them: "normals" and "albedo"."""

class Weights:
    """One frame's expression-space weights (c_i ≥ 0, Σ c_i = 1)."""

    @property
    def names(self) -> list[str]: ...
    @property
    def values(self) -> npt.NDArray[np.float64]: ...
    @property
    def weights(self) -> dict[str, float]: ...
    @property
    def residual(self) -> float: ...
    @property
    def sum_multiplier(self) -> float: ...
    @property
    def bound_multipliers(self) -> npt.NDArray[np.float64]: ...
    @property
    def rigid_rms(self) -> float: ...
    def to_dict(self) -> dict[str, Any]:
        """WEIGHTS.json's contents, as crease solve writes them."""

class ExpressionSpace:
    """An EXAMPLES.json's expression space."""

    def __init__(self, examples: PathLike, *, similarity: bool = False) -> None: ...
    @property
    def weight_names(self) -> list[str]: ...
    @property
    def marker_names(self) -> list[str]: ...
    def solve(
        self,
        markers: PathLike | MarkerDict | npt.ArrayLike,
        *,
        lambda_: float = 0.0,
        previous: Weights | None = None,
    ) -> Weights:
        """The weights for one frame's markers (a CSV, a dict, or an array in marker_names' order)."""
    def solve_sequence(
        self, frames: Sequence[PathLike | MarkerDict | npt.ArrayLike], *, lambda_: float = 0.0
    ) -> list[Weights]:
        """Every frame's weights, each temporal term starting from the frame before."""

def render(
    scene: PathLike | Mapping[str, Any],
    *,
    spp: int | None = None,
    preview: bool = False,
    aovs: Sequence[str] | None = None,
    frame: int | None = None,
    folder: PathLike | None = None,
    progress: Callable[[int, int], object] | None = None,
) -> dict[str, Any]:
    """Path-traces a scene as crease render does: "beauty", the AOVs and "lights" as arrays."""

def run(
    graph: PathLike,
    *,
    frames: str | Sequence[int] | None = None,
    force: bool = False,
    resume: bool = False,
    threads: int | None = None,
    chunk: int | None = None,
    task: int | None = None,
    first: int | None = None,
    last: int | None = None,
    quiet: bool = False,
    progress: Callable[[int, int], object] | None = None,
) -> None:
    """Runs a pipeline graph as crease run does, in this process; raises the command's error
    when a frame is unfinished. progress(done, total) after each step of each frame."""

def detect_markers(
    photos: PathLike | Sequence[PathLike],
    *,
    layout: PathLike | MarkerDict,
    color: Sequence[float] = (0.0, 1.0, 0.0),
    threshold: float = 0.5,
    min_area: int = 5,
    max_area: int = 5000,
    min_roundness: float = 0.5,
    margin: int = 2,
    gate: float = 0.4,
    max_rotation: float = 45.0,
    colorspace: str = "",
    progress: Callable[[str], object] | None = None,
) -> Any:
    """Dot markers found in a photo and named after a layout, as crease markers detect finds
    them: a dict ("markers", "names", "positions", "not_found", "extra", "rms_px"), or a list of
    them for a list of photos, tracked from photo to photo."""

def triangulate(
    left: PathLike | MarkerDict,
    right: PathLike | MarkerDict,
    *,
    cameras: PathLike | Sequence[PathLike],
) -> dict[str, Any]:
    """3D markers from two views' 2D markers, as crease triangulate places them: "markers",
    "names", "positions" and "report" (what --report writes)."""

def fit(
    generic: PathLike,
    landmarks: PathLike,
    markers: PathLike | MarkerDict,
    *,
    lambda_: float = 0.0,
    output: PathLike | None = None,
    progress: Callable[[str], object] | None = None,
) -> dict[str, Any]:
    """The generic face fitted to 3D markers, as crease fit fits it: "vertices",
    "face_vertex_counts", "face_vertex_indices", "uvs", "uv_indices" and "report"."""

def bake(
    mesh: PathLike,
    map: Pixels,
    *,
    camera: PathLike,
    size: int | None = None,
    padding: int = 4,
    inverse: bool = False,
    min_facing: float = 0.2,
    depth_tolerance: float = 0.001,
    progress: Callable[[str], object] | None = None,
) -> Pixels:
    """A camera-space vector map baked into the mesh's UV layout (size x size x 4), or with
    inverse a UV map moved back into the camera's image, as crease bake does."""
