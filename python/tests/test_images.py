"""Images out: compare sees NaN, PNG bytes and sRGB pixels are the command's, read_volume reads files."""
import numpy as np

import strata
from scenes import generated, write


def test_compare_never_calls_nan_small():
    a = np.zeros((4, 4, 4), np.float32)
    b = a.copy()
    assert strata.compare(a, b) == {"max_abs": 0.0, "rmse": 0.0, "psnr_db": float("inf"), "non_finite": 0}
    b[1, 2, 0] = np.nan
    d = strata.compare(a, b)
    assert np.isnan(d["max_abs"]) and np.isnan(d["rmse"]) and d["non_finite"] == 1


def test_png_and_srgb_are_the_commands(run_strata, tmp_path):
    scene = generated()
    scene["render"]["background"] = [0.1, 0.2, 0.3, 1.0]
    image, _ = strata.render(scene)
    run_strata("render", "--scene", write(scene, tmp_path / "s.json"), "--out", tmp_path / "a.png", "--quiet")
    assert image._repr_png_() == (tmp_path / "a.png").read_bytes()
    pixels = image.srgb8()
    assert pixels.dtype == np.uint8 and pixels.shape == image.shape
    assert (pixels[..., 3] == 255).all()  # over an opaque background
    assert strata.to_srgb8(image, (0.1, 0.2, 0.3, 1.0)).tobytes() == pixels.tobytes()
    assert image[0]._repr_png_() is None  # a row is not a picture


def test_nan_image_is_never_encoded():
    image = strata.Image(np.full((2, 2, 4), np.nan, np.float32))
    try:
        image._repr_png_()
    except RuntimeError as e:
        assert "NaN or Inf" in str(e)
    else:
        raise AssertionError("a NaN image was encoded")


def test_read_volume_nrrd_and_raw(tmp_path):
    voxels = (np.arange(6 * 5 * 4) % 251).astype(np.uint16).reshape(4, 5, 6)
    data = tmp_path / "v.raw"
    voxels.tofile(data)
    (tmp_path / "v.nrrd").write_text("NRRD0004\ntype: uint16\ndimension: 3\nsizes: 6 5 4\nspacings: 1 2 3\n"
                                     "endian: little\nencoding: raw\ndata file: v.raw\n\n")
    array, info = strata.read_volume(tmp_path / "v.nrrd")
    assert array.dtype == np.uint16 and array.shape == (4, 5, 6) and (array == voxels).all()
    assert info["dims"] == (6, 5, 4) and info["spacing"] == (1.0, 2.0, 3.0) and info["type"] == "uint16"
    raw, _ = strata.read_volume(data, dims=(6, 5, 4), dtype="uint16")
    assert (raw == voxels).all()
