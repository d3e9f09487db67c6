# SPDX-License-Identifier: Apache-2.0
"""crease.sfs gives the bits crease sfs writes, and normals near an analytic sphere's."""


import numpy as np
import pytest

import crease
from conftest import assert_python_runs_during, bits, reports_before_interrupt, run_cli


def write_sphere(folder, h, w, radius):
    """A Lambertian sphere (albedo 0.8) photographed under a frontal and a side light, linear
    ACEScg (front.exr, side.exr), with its silhouette (mask.exr); returns (folder, true normals
    (h, w, 3), inside (h, w))."""
    y, x = np.mgrid[0:h, 0:w]
    nx, ny = (x + 0.5 - w / 2) / radius, -(y + 0.5 - h / 2) / radius  # y up in camera space
    inside = nx**2 + ny**2 < 0.98
    nz = np.sqrt(np.clip(1 - nx**2 - ny**2, 0, 1))
    normals = np.stack([nx, ny, nz], axis=2) * inside[..., None]
    for name, light in [("front", [0, 0, 1]), ("side", [0.3, 0.25, 0.92])]:
        s = np.array(light) / np.linalg.norm(light)
        grey = 0.05 + 0.8 * np.clip(normals @ s, 0, None) * inside
        crease.write_image(folder / f"{name}.exr",
                           np.repeat(grey[..., None], 3, axis=2).astype(np.float32),
                           colorspace="ACEScg")
    crease.write_image(folder / "mask.exr", inside.astype(np.float32)[..., None])
    return folder, normals, inside


@pytest.fixture(scope="module")
def sphere(tmp_path_factory):
    return write_sphere(tmp_path_factory.mktemp("sphere"), 72, 96, 30.0)


def cli_normals(folder, *args):
    run_cli("sfs", *args, "-o", folder / "n.exr")
    return crease.read_vector_image(folder / "n.exr")


@pytest.mark.parametrize("options, flags", [
    ({"light": (0.3, 0.25, 0.92)}, ["--light", "0.3,0.25,0.92"]),
    ({"light": (0.3, 0.25, 0.92), "range": (0.05, 0.85)}, ["--light", "0.3,0.25,0.92",
                                                           "--range", "0.05,0.85"]),
    ({"light": (0.3, 0.25, 0.92), "refine": True, "refine_iterations": 4},
     ["--light", "0.3,0.25,0.92", "--refine", "--refine-iterations", "4"]),
    ({"light": (0.3, 0.25, 0.92), "refine": True, "refine_iterations": 4, "silhouette": True},
     ["--light", "0.3,0.25,0.92", "--refine", "--refine-iterations", "4", "--silhouette"]),
    ({"light": (0.3, 0.25, 0.92), "denoise": (2, 30), "gradient_sigma": 1.5},
     ["--light", "0.3,0.25,0.92", "--denoise", "2,30", "--gradient-sigma", "1.5"]),
    ({}, ["--estimate-light"]),
])
def test_sfs_is_the_clis(sphere, tmp_path, options, flags):
    folder, _, _ = sphere
    cli = cli_normals(tmp_path, folder / "side.exr", "--mask", folder / "mask.exr", *flags)
    ours = crease.sfs(folder / "side.exr", mask=folder / "mask.exr", **options)
    assert np.array_equal(bits(ours["normals"]), bits(cli.pixels))
    m = cli.metadata
    assert m["crease:light"] == ",".join(f"{v:.6f}" for v in ours["light"])
    assert m["crease:light_source"] == ours["light_source"]
    assert ours["light_source"] == ("given" if "light" in options else "estimated")
    assert m["crease:range"] == "{:g},{:g}".format(*ours["range"])
    assert ours["depth"] is None


def test_frontal_light_recovers_the_spheres_normals(sphere):
    # Under a frontal light the photo is 0.05 + 0.8 n_z, and the gradient points along the
    # tilt: the formula's normals are the sphere's up to the gradient's blur at the rim.
    folder, truth, inside = sphere
    r = crease.sfs(folder / "front.exr", light=(0, 0, 1), mask=folder / "mask.exr",
                   range=(0.05, 0.85))
    n = r["normals"]
    valid = (n[..., 3] > 0.5) & inside
    assert valid.sum() > 0.9 * inside.sum()
    cos = np.clip(np.sum(n[..., :3] * truth, axis=2), -1, 1)
    error = np.degrees(np.arccos(cos[valid]))
    assert np.median(error) < 2.0, np.median(error)
    assert r["range"] == pytest.approx((0.05, 0.85))


def test_an_estimated_light_is_near_the_true_one(sphere):
    folder, _, _ = sphere
    r = crease.sfs(folder / "side.exr", mask=folder / "mask.exr")
    s = np.array([0.3, 0.25, 0.92]) / np.linalg.norm([0.3, 0.25, 0.92])
    assert np.degrees(np.arccos(np.dot(r["light"], s))) < 5


@pytest.mark.parametrize("options, flags", [
    ({}, []),
    ({"range": (0.05, 0.85)}, ["--range", "0.05,0.85"]),
    ({"saturation": 0.8}, ["--saturation", "0.8"]),
])
def test_estimate_light_is_the_clis(sphere, tmp_path, options, flags):
    # The light and the range crease sfs --estimate-light prints and stamps, and those of the
    # sfs binding to the bit.
    folder, _, _ = sphere
    photo, mask = folder / "side.exr", folder / "mask.exr"
    done = run_cli("sfs", photo, "--mask", mask, "--estimate-light", *flags, "-o",
                   tmp_path / "n.exr")
    ours = crease.estimate_light(photo, mask=mask, **options)
    assert set(ours) == {"light", "light_source", "range", "range_source"}
    text = ",".join(f"{v:.6f}" for v in ours["light"])
    assert f"sfs: estimated light {text} (" in done.stderr
    m = crease.read_vector_image(tmp_path / "n.exr").metadata
    assert m["crease:light"] == text and m["crease:light_source"] == "estimated"
    assert m["crease:range"] == "{:g},{:g}".format(*ours["range"])
    full = crease.sfs(photo, mask=mask, **options)
    for key in ours:
        assert ours[key] == full[key], key
    assert ours["light_source"] == "estimated"
    assert np.linalg.norm(ours["light"]) == pytest.approx(1, abs=1e-6)
    s = np.array([0.3, 0.25, 0.92]) / np.linalg.norm([0.3, 0.25, 0.92])
    assert np.degrees(np.arccos(np.dot(ours["light"], s))) < 5


def test_estimate_light_reports_and_refuses(sphere):
    folder, _, _ = sphere
    seen = []
    crease.estimate_light(folder / "side.exr", mask=folder / "mask.exr", progress=seen.append)
    assert seen[0] == f"read {folder / 'side.exr'}"
    assert seen[2].startswith("estimated light ") and seen[3].startswith("range Imin ")
    assert len(seen) == 4
    with pytest.raises(crease.BadInput, match="--estimate-light needs --mask"):
        crease.estimate_light(folder / "side.exr")
    with pytest.raises(crease.BadInput, match="missing.exr"):
        crease.estimate_light(folder / "side.exr", mask=folder / "missing.exr")
    with pytest.raises(crease.BadInput, match="calibration_target"):
        crease.estimate_light(folder / "side.exr", mask=folder / "mask.exr",
                              calibration_target="cube")
    # A black photo has no shading to estimate a light from: the CLI's words.
    crease.write_image(folder / "black.exr", np.zeros((72, 96, 3), np.float32),
                       colorspace="ACEScg")
    done = run_cli("sfs", folder / "black.exr", "--mask", folder / "mask.exr",
                   "--estimate-light", "-o", folder / "never.exr", expect=2)
    with pytest.raises(crease.BadInput) as error:
        crease.estimate_light(folder / "black.exr", mask=folder / "mask.exr")
    assert done.stderr.strip() == f"crease: error: {error.value}"


def test_progress_reports_each_stage(sphere):
    folder, _, _ = sphere
    seen = []
    crease.sfs(folder / "side.exr", light=(0.3, 0.25, 0.92), mask=folder / "mask.exr",
               refine=True, refine_iterations=2, progress=seen.append)
    assert seen[0].startswith("read ") and any("refine: level 0" in s for s in seen)
    assert seen[-1].startswith("refine (")


def test_the_gil_is_released_while_refining(tmp_path):
    folder, _, _ = write_sphere(tmp_path, 192, 256, 80.0)
    assert_python_runs_during(lambda: crease.sfs(
        folder / "side.exr", light=(0.3, 0.25, 0.92), mask=folder / "mask.exr", refine=True,
        refine_iterations=20))


def test_ctrl_c_stops_sfs_at_a_report(sphere):
    # SIGINT during the refinement's iterations: KeyboardInterrupt at the next report, long
    # before the 100000 iterations asked for are done.
    folder, _, _ = sphere
    call = (f"crease.sfs({str(folder / 'side.exr')!r}, light=(0.3, 0.25, 0.92), "
            f"mask={str(folder / 'mask.exr')!r}, refine=True, refine_iterations=100000, "
            "progress=progress)")
    assert reports_before_interrupt(call, counted='report[0].startswith("refine: ")') <= 3


def test_bad_requests_are_bad_input(sphere):
    folder, _, _ = sphere
    photo = folder / "side.exr"
    with pytest.raises(crease.BadInput, match="light"):
        crease.sfs(photo, light=(0, 0, -1))
    with pytest.raises(crease.BadInput, match="needs --mask"):
        crease.sfs(photo)
    with pytest.raises(crease.BadInput, match="needs --camera"):
        crease.sfs(photo, light=(0, 0, 1), prior=folder / "face.obj")
    with pytest.raises(crease.BadInput, match="gradient_sigma"):
        crease.sfs(photo, light=(0, 0, 1), gradient_sigma=float("nan"))
    with pytest.raises(crease.BadInput, match="denoise"):
        crease.sfs(photo, light=(0, 0, 1), denoise=(0, 30))
    with pytest.raises(crease.BadInput, match="missing.exr"):
        crease.sfs(folder / "missing.exr", light=(0, 0, 1))


LIGHTS = [(0.0, 0.0, 1.0), (0.5, 0.0, 0.87), (0.0, 0.5, 0.87), (-0.4, -0.3, 0.87)]


@pytest.fixture(scope="module")
def stack(sphere):
    """Four photos of the sphere (albedo 0.8, no ambient) under LIGHTS, and their lights file."""
    folder, normals, inside = sphere
    paths = []
    for i, light in enumerate(LIGHTS):
        s = np.array(light) / np.linalg.norm(light)
        grey = 0.8 * np.clip(normals @ s, 0, None) * inside
        paths.append(folder / f"ps{i}.exr")
        crease.write_image(paths[-1], np.repeat(grey[..., None], 3, axis=2).astype(np.float32),
                           colorspace="ACEScg")
    (folder / "lights.txt").write_text("".join(f"{x} {y} {z}\n" for x, y, z in LIGHTS))
    return paths, folder / "lights.txt"


def test_photometric_stereo_is_the_clis(sphere, stack, tmp_path):
    folder, truth, inside = sphere
    paths, lights = stack
    run_cli("sfs", *paths, "--lights", lights, "--mask", folder / "mask.exr", "--albedo-output",
            tmp_path / "a.exr", "-o", tmp_path / "n.exr")
    ours = crease.photometric_stereo(paths, lights, mask=folder / "mask.exr")
    assert np.array_equal(bits(ours["normals"]),
                          bits(crease.read_vector_image(tmp_path / "n.exr").pixels))
    assert np.array_equal(bits(ours["albedo"]), bits(crease.read_image(tmp_path / "a.exr").pixels))
    # The same lights as a list (the file's text and the list's doubles may round apart in the
    # last bit of a float).
    as_list = crease.photometric_stereo(paths, LIGHTS, mask=folder / "mask.exr")
    assert np.allclose(as_list["normals"], ours["normals"], atol=1e-6)
    # Where every light reaches the surface the solve is exact: the sphere's own normals.
    lit = inside & np.all([truth @ (np.array(l) / np.linalg.norm(l)) > 0.05 for l in LIGHTS],
                          axis=0)
    n = ours["normals"]
    cos = np.clip(np.sum(n[..., :3] * truth, axis=2), -1, 1)[lit]
    assert np.degrees(np.arccos(cos)).max() < 0.5
    assert np.allclose(ours["albedo"][lit], 0.8, atol=2e-3)


def test_photometric_stereo_refuses_what_does_not_fit(stack):
    paths, lights = stack
    with pytest.raises(crease.BadInput, match="at least three images"):
        crease.photometric_stereo(paths[:2], LIGHTS[:2])
    with pytest.raises(crease.BadInput, match="3 lights for 4 images"):
        crease.photometric_stereo(paths, LIGHTS[:3])
    with pytest.raises(crease.BadInput, match=r"lights\[1\]"):
        crease.photometric_stereo(paths, [(0, 0, 1), (1, 2), (0, 1, 1), (1, 0, 1)])
