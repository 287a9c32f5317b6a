"""strata.render and strata.reference against `strata render`: the same scene gives the same image,
bit for bit, whether its voxels come from a generator, a raw file or a NumPy array."""
import numpy as np
import pytest

import strata
from scenes import for_array, generated, write


def field(dims_xyz, dtype):
    """A smooth blob with structure, [z][y][x], scaled to dtype's range."""
    x, y, z = np.meshgrid(*[np.linspace(-1, 1, d) for d in dims_xyz], indexing="ij")
    v = np.exp(-2.5 * (x * x + 1.5 * y * y + 0.7 * z * z)) * (0.75 + 0.25 * np.cos(6 * x))
    v = v.transpose(2, 1, 0)  # to [z][y][x]
    if dtype == np.float32:
        return v.astype(np.float32)
    info = np.iinfo(dtype)
    return (info.min + v * (info.max - info.min)).round().astype(dtype)


def cli_image(run_strata, scene, tmp_path, *flags):
    out = tmp_path / "cli.exr"
    run_strata("render", "--scene", write(scene, tmp_path / "scene.json"), "--out", out, "--quiet", *flags)
    return strata.read_image(out)


def test_generated_volume_matches_the_command(run_strata, tmp_path):
    scene = generated()
    image, stats = strata.render(scene)
    assert isinstance(image, strata.Image) and image.dtype == np.float32 and image.shape == (40, 48, 4)
    assert image[..., 3].max() > 0.5, "the scene should show something"
    assert strata.compare(image, cli_image(run_strata, scene, tmp_path))["max_abs"] == 0.0
    assert stats["samples"] > 0 and stats["bricks"] >= 1


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.int16, np.float32])
def test_array_matches_the_same_voxels_in_a_raw_file(run_strata, tmp_path, dtype):
    dims = (20, 16, 12)
    voxels = field(dims, dtype)
    raw = tmp_path / "voxels.raw"
    voxels.tofile(raw)
    file_scene = for_array(dims)
    file_scene["volume"] = {"file": str(raw), "dims": list(dims), "type": np.dtype(dtype).name}
    array_scene = for_array(dims)
    if dtype == np.float32:
        file_scene["volume"]["range"] = [0.0, 1.0]
        array_scene["volume"] = {"range": [0.0, 1.0]}
    image, _ = strata.render(array_scene, volume=voxels)
    assert image[..., 3].max() > 0.1
    assert strata.compare(image, cli_image(run_strata, file_scene, tmp_path))["max_abs"] == 0.0


def test_strided_view_renders_as_its_copy():
    big = field((40, 16, 24), np.uint8)
    view = big[::2, :, ::2]  # a slice with a step: not C-contiguous
    assert not view.flags.c_contiguous
    dims = (view.shape[2], view.shape[1], view.shape[0])
    a, _ = strata.render(for_array(dims), volume=view)
    b, _ = strata.render(for_array(dims), volume=np.ascontiguousarray(view))
    assert strata.compare(a, b)["max_abs"] == 0.0


def test_devices_and_overrides_as_the_command(run_strata, tmp_path):
    scene = generated()
    image, stats = strata.render(scene, width=36, height=30, step=0.03, devices=2)
    assert image.shape == (30, 36, 4) and stats["bricks"] >= 2
    cli = cli_image(run_strata, scene, tmp_path, "--width", 36, "--height", 30, "--step", 0.03, "--devices", 2)
    assert strata.compare(image, cli)["max_abs"] == 0.0


def test_stereo_gives_the_commands_left_and_right(run_strata, tmp_path):
    scene = generated()
    (left, right), _ = strata.render(scene, stereo=True)
    run_strata("render", "--scene", write(scene, tmp_path / "s.json"), "--stereo", "separate", "--out",
               tmp_path / "eye.exr", "--quiet")
    assert strata.compare(left, strata.read_image(tmp_path / "eye_left.exr"))["max_abs"] == 0.0
    assert strata.compare(right, strata.read_image(tmp_path / "eye_right.exr"))["max_abs"] == 0.0
    assert strata.compare(left, right)["max_abs"] > 0.0


def test_reference_matches_the_commands_reference(run_strata, tmp_path):
    scene = generated(size=16, width=24, height=20)
    image, stats = strata.reference(scene)
    assert stats["kind"] == "exact" and stats["max_bound"] < 1e-5
    cli = cli_image(run_strata, scene, tmp_path, "--reference")
    assert strata.compare(image, cli)["max_abs"] == 0.0
    gpu, _ = strata.render(scene)
    assert strata.compare(gpu, image)["rmse"] < 0.02
    lattice, stats = strata.reference(scene, kind="lattice")
    assert stats["kind"] == "lattice"


def test_tolerance_is_met():
    scene = generated(size=16, width=64, height=48)
    image, stats = strata.render(scene, tolerance=5e-3)
    truth, _ = strata.reference(scene, width=64, height=48)
    assert stats["tolerance"]["estimated_rmse"] <= 5e-3
    assert strata.compare(image, truth)["rmse"] <= 5e-3


def test_scene_file_path_and_relative_volume(tmp_path):
    dims = (8, 8, 8)
    field(dims, np.uint8).tofile(tmp_path / "v.raw")
    scene = for_array(dims)
    scene["volume"] = {"file": "v.raw", "dims": list(dims), "type": "uint8"}
    path = write(scene, tmp_path / "scene.json")
    from_path, _ = strata.render(path)
    from_array, _ = strata.render(for_array(dims), volume=field(dims, np.uint8))
    assert strata.compare(from_path, from_array)["max_abs"] == 0.0


def test_crop_and_clip_as_the_command(run_strata, tmp_path):
    scene = generated()
    scene["render"]["crop"] = {"min": [-0.4, -0.5, -0.5], "max": [0.5, 0.3, 0.5]}
    scene["render"]["clip"] = [{"normal": [1.0, 0.2, 0.0], "offset": -0.1}]
    image, _ = strata.render(scene, devices=2)
    assert strata.compare(image, cli_image(run_strata, scene, tmp_path, "--devices", 2))["max_abs"] == 0.0
    whole, _ = strata.render(generated(), devices=2)
    assert strata.compare(image, whole)["max_abs"] > 0.05, "the cut should show"
