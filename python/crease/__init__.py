# SPDX-License-Identifier: Apache-2.0
"""Crease: fine facial detail from photos, and relighting.

The same operations as the ``crease`` command, on numpy arrays and Python values. Images are
float32 arrays of shape (height, width, channels), row 0 the top row; normal and difference
maps hold camera-space xyz (x right, y up, z toward the camera) and a validity channel.
Errors are ``crease.BadInput`` (also a ``ValueError``: the arguments or files are wrong),
``crease.TransientError`` (retrying may succeed) and ``crease.Error`` (their base: the
computation failed), with the messages the CLI prints. See docs/python.md.
"""

from ._crease import (
    BadInput,
    Error,
    ExpressionSpace,
    ImageFile,
    TransientError,
    Weights,
    __version__,
    apply,
    bake,
    blend,
    detect_markers,
    diff,
    estimate_light,
    fit,
    photometric_stereo,
    read_image,
    read_vector_image,
    render,
    run,
    sfs,
    triangulate,
    write_image,
    write_vector_image,
)

__all__ = [
    "BadInput",
    "Error",
    "ExpressionSpace",
    "ImageFile",
    "TransientError",
    "Weights",
    "__version__",
    "apply",
    "bake",
    "blend",
    "detect_markers",
    "diff",
    "estimate_light",
    "fit",
    "photometric_stereo",
    "read_image",
    "read_vector_image",
    "render",
    "run",
    "sfs",
    "triangulate",
    "write_image",
    "write_vector_image",
]
