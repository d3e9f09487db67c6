# SPDX-License-Identifier: Apache-2.0
"""Arrays into and out of the bindings: what is viewed in place, what is copied, and the clear
exception each bad array gets."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import crease
from conftest import bits, unit_normals


def test_a_result_owns_its_image_without_a_copy():
    a, b = unit_normals(8, 6, 1), unit_normals(8, 6, 2)
    d = crease.diff(a, b)
    assert d.shape == (8, 6, 4) and d.dtype == np.float32
    assert not d.flags.owndata and d.base is not None  # the memory is the C++ image's
    assert d.ctypes.data % 64 == 0  # Crease's images start on a cache line; numpy's need not
    assert d.flags.c_contiguous and d.flags.writeable


def test_strided_and_flipped_inputs_give_the_same_result():
    a, b = unit_normals(20, 30, 3), unit_normals(20, 30, 4)
    expected = crease.diff(a, b)
    wide = np.zeros((20, 30, 8), dtype=np.float32)
    wide[..., ::2] = a  # every other channel: strided channels, copied
    assert np.array_equal(bits(crease.diff(wide[..., ::2], b)), bits(expected))
    wide[..., :4] = a  # adjacent channels, pixels 32 bytes apart: viewed in place
    assert np.array_equal(bits(crease.diff(wide[..., :4], b)), bits(expected))
    flipped = np.ascontiguousarray(a[::-1, ::-1])[::-1, ::-1]  # negative strides
    assert np.array_equal(bits(crease.diff(flipped, b)), bits(expected))
    fortran = np.asfortranarray(a)
    assert np.array_equal(bits(crease.diff(fortran, b)), bits(expected))
    misaligned = np.frombuffer(b"\0" + a.tobytes(), dtype=np.float32, offset=1).reshape(a.shape)
    assert np.array_equal(bits(crease.diff(misaligned, b)), bits(expected))


def test_three_channel_maps_read_as_valid_everywhere():
    a, b = unit_normals(5, 7, 5), unit_normals(5, 7, 6)
    assert np.array_equal(bits(crease.diff(a[..., :3], b[..., :3])), bits(crease.diff(a, b)))


def peak_memory_of(statement):
    """The rise of a fresh interpreter's peak resident memory over one statement, in MiB, with
    `a`, `b` and `strided` (4096 × 4096 × 4 float32 views of one array, 256 MiB each; the
    last one's channels every other float) made beforehand."""
    program = textwrap.dedent(f"""
        import resource, numpy as np, crease
        wide = np.ones((4096, 4096, 8), dtype=np.float32)
        wide[..., 2] = 1.0
        a, b, strided = wide[..., :4], wide[..., 4:], wide[..., ::2]
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        r = {statement}
        print((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024)
    """)
    done = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True,
                          check=True)
    return float(done.stdout)


def test_inputs_are_viewed_in_place_and_copied_only_when_strided():
    # The result is 256 MiB. Viewed in place, the inputs cost nothing more; channels every
    # other float cost a copy of 256 MiB.
    viewed = peak_memory_of("crease.diff(a, b)")
    copied = peak_memory_of("crease.diff(strided, b)")
    assert 200 < viewed < 330, viewed
    assert copied > viewed + 200, (viewed, copied)


def test_out_is_written_in_place():
    a, b = unit_normals(9, 4, 7), unit_normals(9, 4, 8)
    out = np.full((9, 4, 4), 7.0, dtype=np.float32)
    result = crease.diff(a, b, out=out)
    assert result is out
    assert np.array_equal(bits(out), bits(crease.diff(a, b)))


@pytest.mark.parametrize("bad, words", [
    (np.zeros((4, 4, 4), dtype=np.float64), ["expression", "float32", "float64", "astype"]),
    (np.zeros((4, 4, 5), dtype=np.float32), ["expression", "3 to 4 channels", "got 5"]),
    (np.zeros((4, 4, 2), dtype=np.float32), ["expression", "3 to 4 channels", "got 2"]),
    (np.zeros(16, dtype=np.float32), ["expression", "shape", "(16,)"]),
    (np.zeros((0, 4, 4), dtype=np.float32), ["expression", "no pixels"]),
    (np.zeros((4, 4, 4), dtype=">f4"), ["expression", "float32"]),
    ([[0.0, 0.0, 1.0, 1.0]], ["expression", "numpy array", "list"]),
    (None, ["expression", "numpy array", "NoneType"]),
])
def test_a_bad_array_is_bad_input_with_a_message(bad, words):
    with pytest.raises(crease.BadInput) as caught:
        crease.diff(bad, unit_normals(4, 4, 1))
    for word in words:
        assert word in str(caught.value)


def test_bad_input_is_a_value_error_and_a_crease_error():
    assert issubclass(crease.BadInput, ValueError)
    assert issubclass(crease.BadInput, crease.Error)
    assert issubclass(crease.TransientError, crease.Error)
    assert issubclass(crease.Error, RuntimeError)


def test_sizes_must_match():
    with pytest.raises(crease.BadInput, match=r"expression is 4×3 but neutral is 4×4"):
        crease.diff(unit_normals(3, 4, 1), unit_normals(4, 4, 2))
    with pytest.raises(crease.BadInput, match=r"mask is 2×2, the maps it masks 4×4"):
        crease.diff(unit_normals(4, 4, 1), unit_normals(4, 4, 2),
                    mask=np.ones((2, 2), np.float32))


def test_a_bad_out_is_refused():
    a, b = unit_normals(4, 4, 1), unit_normals(4, 4, 2)
    with pytest.raises(crease.BadInput, match=r"out: expected shape \(4, 4, 4\)"):
        crease.diff(a, b, out=np.zeros((4, 4, 3), np.float32))
    read_only = np.zeros((4, 4, 4), np.float32)
    read_only.setflags(write=False)
    with pytest.raises(crease.BadInput, match="read-only"):
        crease.diff(a, b, out=read_only)
    with pytest.raises(crease.BadInput, match="shares memory"):
        crease.diff(a, b, out=a)


def test_non_finite_pixels_come_out_invalid():
    a, b = unit_normals(4, 4, 1), unit_normals(4, 4, 2)
    a[1, 2, 0] = np.nan
    a[3, 0, 2] = np.inf
    d = crease.diff(a, b)
    assert d[1, 2, 3] == 0 and d[3, 0, 3] == 0
    assert np.all(np.isfinite(d))
    valid = np.ones((4, 4), bool)
    valid[1, 2] = valid[3, 0] = False
    assert np.all(d[valid][:, 3] == 1)
