# SPDX-License-Identifier: Apache-2.0
"""`cmake --install --component python` stages a package that a fresh interpreter imports from
the install folder alone, and that reads colour through the OCIO config installed beside it."""

import os
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import crease
from conftest import bits

PROGRAM = textwrap.dedent("""
    import sys, numpy as np, crease
    print(crease.__file__)
    grey = np.full((24, 32, 3), 0.5, np.float32)
    grey[8:16, 10:22] = 0.8
    crease.write_image(sys.argv[1], grey, colorspace="sRGB", type="uint8")
    # An 8-bit sRGB photo read into the working space: the config's sRGB-to-ACEScg transform.
    n = crease.sfs(sys.argv[1], light=(0, 0, 1), range=(0.1, 0.9))["normals"]
    np.save(sys.argv[2], n)
""")


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    build = os.environ.get("CREASE_BUILD_DIR")
    if not build:
        pytest.skip("CREASE_BUILD_DIR is not set (ctest sets it to the build tree)")
    stage = tmp_path_factory.mktemp("stage")
    subprocess.run(["cmake", "--install", build, "--component", "python"], check=True,
                   capture_output=True, env={**os.environ, "DESTDIR": str(stage)})
    found = sorted(stage.rglob("crease/__init__.py"))
    assert len(found) == 1, found
    return stage, found[0].parent


def run_installed(folder, tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "OCIO")}
    env["PYTHONPATH"] = str(folder.parent)
    return subprocess.run(["/usr/bin/python3", "-c", PROGRAM, str(tmp_path / "grey.png"),
                           str(tmp_path / "n.npy")], cwd=tmp_path, env=env, capture_output=True,
                          text=True, check=False)


def test_the_installed_package_imports_and_reads_colour(installed, tmp_path):
    _, folder = installed
    for name in ("__init__.py", "__init__.pyi", "py.typed", "ocio_config/config.ocio"):
        assert (folder / name).exists(), name
    assert list(folder.glob("_crease*.so"))
    done = run_installed(folder, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0] == str(folder / "__init__.py")
    # The same numbers as the build tree's package on the same photo.
    ours = crease.sfs(tmp_path / "grey.png", light=(0, 0, 1), range=(0.1, 0.9))["normals"]
    assert np.array_equal(bits(np.load(tmp_path / "n.npy")), bits(ours))


def test_the_installed_package_reads_its_own_config(installed, tmp_path):
    # With the config beside it replaced by a broken one, the colour transform fails: the
    # package reads the config it was installed with, not the source tree's.
    _, folder = installed
    config = folder / "ocio_config/config.ocio"
    saved = tmp_path / "config.saved"
    shutil.copy(config, saved)
    config.write_text("ocio_profile_version: 2\nroles: {}\n")
    try:
        done = run_installed(folder, tmp_path)
    finally:
        shutil.copy(saved, config)
    assert done.returncode != 0
    assert "crease." in done.stderr and "Error" in done.stderr, done.stderr
