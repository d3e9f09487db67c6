# SPDX-License-Identifier: Apache-2.0
"""What the Python package's tests share: the crease program, and small inputs of their own."""

import json
import os
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import crease


def crease_exe() -> str:
    exe = os.environ.get("CREASE_EXE")
    if not exe:
        pytest.skip("CREASE_EXE is not set (ctest sets it to the crease program)")
    return exe


def run_cli(*args, expect=0):
    """Runs `crease ARGS`; returns the completed process after checking its exit status."""
    done = subprocess.run([crease_exe(), "--quiet", *map(str, args)], capture_output=True,
                          text=True, check=False)
    assert done.returncode == expect, done.stderr
    return done


def reports_before_interrupt(call, counted="True", at=2):
    """Runs `call` (Python source that passes progress=progress to a crease function) in a fresh
    interpreter whose progress sends it SIGINT at the `at`-th report for which `counted` (an
    expression in `report`, the tuple of the report's arguments) holds; returns how many counted
    reports it saw before KeyboardInterrupt stopped the call (it fails if nothing stopped it)."""
    program = textwrap.dedent("""
        import os, signal, crease
        reports = []
        def progress(*report):
            if {counted}:
                reports.append(report)
                if len(reports) == {at}:
                    os.kill(os.getpid(), signal.SIGINT)
        try:
            {call}
            print("finished")
        except KeyboardInterrupt:
            print("interrupted after", len(reports))
    """).format(counted=counted, at=at, call=call)
    done = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.startswith("interrupted after"), done.stdout + done.stderr
    return int(done.stdout.split()[-1])


def assert_python_runs_during(call):
    """Runs call() (a crease function, with no progress callback) in another thread while this
    one counts as fast as it can, and checks that the count grew during the call at a tenth or
    more of its rate alone: a function that held the GIL in its C++ work would leave this
    thread stopped for all of it (the call runs no Python to switch at) but for a switch
    interval (1 ms here) around its start."""
    def count_for(seconds):
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            n += 1
        return n
    alone = count_for(0.2) / 0.2
    done = threading.Event()
    errors = []

    def work():
        try:
            call()
        except BaseException as e:  # reported below, in this thread
            errors.append(e)
        done.set()
    thread = threading.Thread(target=work)
    interval = sys.getswitchinterval()
    sys.setswitchinterval(0.001)
    try:
        count, start = 0, time.perf_counter()
        thread.start()
        while not done.is_set():
            count += 1
        seconds = time.perf_counter() - start
        thread.join()
    finally:
        sys.setswitchinterval(interval)
    assert not errors, errors
    assert seconds > 0.1, f"the call took {seconds:.3f} s: too short to tell"
    assert count >= 0.1 * alone * seconds, (count, alone, seconds)


def unit_normals(height, width, seed, invalid=0):
    """(height, width, 4) unit normals facing the camera (z > 0.2), A = 1 but for `invalid`
    random pixels, which get A = 0."""
    rng = np.random.default_rng(seed)
    xyz = rng.normal(size=(height, width, 3))
    xyz[..., 2] = np.abs(xyz[..., 2]) + 0.2
    xyz /= np.linalg.norm(xyz, axis=2, keepdims=True)
    a = np.ones((height, width, 1))
    flat = a.reshape(-1)
    flat[rng.choice(flat.size, size=invalid, replace=False)] = 0
    return np.concatenate([xyz, a], axis=2).astype(np.float32)


def bits(a):
    """The array's bits, so that comparisons are exact (NaN equals NaN of the same bits)."""
    return np.ascontiguousarray(a).view(np.uint32)


MARKERS = ["brow_l", "brow_r", "mouth_l", "mouth_r", "chin", "nose_bridge", "forehead_l",
           "forehead_r", "nose_tip"]
RIGID = ["nose_bridge", "forehead_l", "forehead_r", "nose_tip"]


def write_markers(path, positions):
    with open(path, "w", encoding="utf-8") as f:
        f.write("name,x,y,z\n")
        for name, p in zip(MARKERS, positions):
            f.write(f"{name},{p[0]!r},{p[1]!r},{p[2]!r}\n")
    return path


@pytest.fixture(scope="session")
def space(tmp_path_factory):
    """An expression space of three examples over nine markers (four rigid), 24 × 16 maps, with
    two soft regions; returns (folder, neutral marker positions, example marker positions)."""
    folder = tmp_path_factory.mktemp("space")
    rng = np.random.default_rng(7)
    neutral = rng.uniform(-50, 50, size=(len(MARKERS), 3))
    write_markers(folder / "neutral.csv", neutral)
    examples = []
    for i, name in enumerate(["smile", "frown", "brow_raise"]):
        moved = neutral.copy()
        moved[:5] += rng.normal(scale=4.0, size=(5, 3))  # the rigid markers stay
        write_markers(folder / f"{name}.csv", moved)
        detail = unit_normals(16, 24, seed=10 + i)
        detail[..., :3] -= np.array([0, 0, 1], dtype=np.float32)
        crease.write_vector_image(folder / f"{name}.exr", detail)
        examples.append({"name": name, "markers": f"{name}.csv", "detail": f"{name}.exr"})
    x = np.linspace(0, 1, 24, dtype=np.float32)[None, :].repeat(16, axis=0)
    crease.write_image(folder / "left.exr", x[..., None])
    crease.write_image(folder / "right.exr", (1 - x)[..., None])
    document = {"neutral": {"markers": "neutral.csv"}, "examples": examples}
    (folder / "EXAMPLES.json").write_text(json.dumps(document))
    document["rigid"] = RIGID
    document["regions"] = [{"mask": "left.exr", "markers": ["brow_l", "mouth_l", "chin"]},
                           {"mask": "right.exr", "markers": ["brow_r", "mouth_r", "chin"]}]
    (folder / "REGIONS.json").write_text(json.dumps(document))
    return folder


def write_scene(folder, width=48, height=32, samples=4, lights=None):
    """A bumpy quad in front of the camera, Lambertian, under a directional and a sphere light;
    returns the SCENE.json's path and its contents."""
    n = 12
    with open(folder / "bumps.obj", "w", encoding="utf-8") as f:
        for j in range(n + 1):
            for i in range(n + 1):
                u, v = i / n, j / n
                z = 0.15 * np.sin(6 * u) * np.cos(5 * v)
                f.write(f"v {2 * u - 1} {2 * v - 1} {z}\n")
        for j in range(n):
            for i in range(n):
                a = j * (n + 1) + i + 1
                f.write(f"f {a} {a + 1} {a + n + 2} {a + n + 1}\n")
    scene = {
        "camera": {"eye": [0.3, -0.2, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 40,
                   "width": width, "height": height},
        "meshes": [{"obj": "bumps.obj", "material": "clay"}],
        "materials": {"clay": {"type": "lambert", "albedo": [0.6, 0.5, 0.4]}},
        "lights": lights or [
            {"type": "directional", "name": "key", "direction": [0.5, 0.4, 1],
             "irradiance": [2, 2, 2]},
            {"type": "sphere", "name": "fill", "center": [-2, 1, 3], "radius": 0.5,
             "radiance": [1, 1, 1]}],
        "samples": samples,
        "aovs": ["albedo", "N", "Z", "diffuse", "specular", "lights"],
    }
    path = folder / "scene.json"
    path.write_text(json.dumps(scene))
    return path, scene


@pytest.fixture(scope="session")
def sample_capture(tmp_path_factory):
    """`crease sample-capture` at 256 × 256 pixels, 2 samples (about 4 s): the photos, cameras,
    layouts, generic face and landmarks, and their ground truth."""
    folder = tmp_path_factory.mktemp("capture") / "sample"
    run_cli("sample-capture", "--out", folder, "--photo-size", 256, "--uv-size", 32,
            "--samples", 2)
    return folder


def read_markers_csv(path):
    """A markers CSV as a dict of name to a tuple of floats (its shortest round-trip numbers read
    back to the doubles written)."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()[1:]
    return {name: tuple(float(v) for v in values)
            for name, *values in (line.split(",") for line in lines)}
