"""Bad input raises strata.InputError (a ValueError) with the engine's one-line message, naming the
argument or key; nothing renders."""
import numpy as np
import pytest

import strata
from scenes import for_array, generated


def raises(match, call, *args, **kwargs):
    with pytest.raises(strata.InputError, match=match) as caught:
        call(*args, **kwargs)
    assert isinstance(caught.value, ValueError)
    assert "\n" not in str(caught.value)


def test_bad_dtype():
    raises(r"volume: dtype float64 is not a voxel type", strata.render, for_array((4, 4, 4)),
           volume=np.zeros((4, 4, 4)))
    raises(r"volume: dtype int64", strata.render, for_array((4, 4, 4)), volume=np.zeros((4, 4, 4), np.int64))
    raises(r"volume: dtype bool", strata.render, for_array((4, 4, 4)), volume=np.zeros((4, 4, 4), bool))


def test_bad_shape():
    raises(r"volume: a 2-D array", strata.render, for_array((4, 4, 4)), volume=np.zeros((4, 4), np.uint8))
    raises(r"volume: an empty array", strata.render, for_array((4, 4, 4)), volume=np.zeros((0, 4, 4), np.uint8))
    raises(r"volume: expected a NumPy array", strata.render, for_array((4, 4, 4)), volume=[[[1]]])


def test_nan_and_inf_voxels_name_their_position():
    voxels = np.zeros((4, 5, 6), np.float32)
    voxels[3, 2, 1] = np.nan  # [z][y][x]: voxel x 1, y 2, z 3
    raises(r"volume: voxel \(1, 2, 3\) is NaN", strata.render, for_array((6, 5, 4)), volume=voxels)
    voxels[3, 2, 1] = np.inf
    raises(r"volume: voxel \(1, 2, 3\) is \+Inf", strata.reference, for_array((6, 5, 4)), volume=voxels)


def test_scene_keys():
    scene = generated()
    scene["camera"]["fovy"] = 30
    raises(r"^scene: camera.fovy: unknown key$", strata.render, scene)
    scene = generated()
    scene["render"]["step"] = -1
    raises(r"^scene: render.step: must be > 0", strata.render, scene)
    raises(r"^volume: missing \(required\)$|^scene: volume: missing", strata.render, for_array((4, 4, 4)))
    scene = generated()
    raises(r"volume.generator: the voxels are given as an array", strata.render, scene,
           volume=np.zeros((4, 4, 4), np.uint8))
    raises(r"scene: not expressible as JSON", strata.render, {"render": {"step": float("nan")}})
    raises(r"scene: expected a dict", strata.render, 42)
    raises(r"volume.range: needs hi > lo", strata.render, {"volume": {"range": [2, 2]}},
           volume=np.zeros((4, 4, 4), np.uint8))


def test_a_renderer_keeps_the_range_its_volume_was_mapped_with():
    # With "values": "volume" and no volume.range, the points set the range: a Renderer cannot move it.
    tf = {"values": "volume", "points": [[0, 0, 0, 0, 0], [100, 1, 1, 1, 2]]}
    renderer = strata.Renderer({"transfer_function": tf, "image": {"width": 8, "height": 8}},
                               volume=np.full((4, 4, 4), 50, np.int16))
    renderer.render()
    same_range = {"values": "volume", "points": [[0, 0, 0, 0, 0], [50, 1, 0, 0, 1], [100, 1, 1, 1, 2]]}
    renderer.render(transfer_function=same_range)
    raises(r"^transfer_function: its first and last points set volume.range", renderer.render,
           transfer_function={"values": "volume", "points": [[0, 0, 0, 0, 0], [200, 1, 1, 1, 2]]})


def test_integer_arrays_take_a_window_and_int8():
    # A range on integer voxels is a window: stored 40 of [0, 80] renders as v = 0.5 would.
    tf = {"points": [[0, 1, 1, 1, 0], [1, 1, 1, 1, 4]]}
    settings = {"transfer_function": tf, "image": {"width": 8, "height": 8}}
    windowed, _ = strata.render({"volume": {"range": [0, 80]}, **settings}, volume=np.full((4, 4, 4), 40, np.int8))
    half, _ = strata.render(settings, volume=np.full((4, 4, 4), 0.5, np.float32))
    assert np.allclose(windowed, half, atol=1e-5)


def test_keyword_overrides_are_checked_and_named():
    raises(r"^width=: must be in \[1, 16384\], got 0$", strata.render, generated(), width=0)
    raises(r"^step=: must be a finite number > 0", strata.render, generated(), step=float("inf"))
    raises(r"^stereo=: unknown stereo mode 'sideways'", strata.render, generated(), stereo="sideways")
    raises(r"^devices=: must be in \[1, 64\]", strata.render, generated(), devices=0)
    raises(r"^kind=: 'best' is not a reference kind", strata.reference, generated(), kind="best")
    raises(r"step=: .* too small", strata.render, generated(), step=1e-12)


def test_missing_scene_file(tmp_path):
    raises(r"missing.json: cannot open scene file", strata.render, tmp_path / "missing.json")


def test_renderer_keeps_its_volume():
    renderer = strata.Renderer(generated())
    other = generated(size=16)
    with pytest.raises(strata.InputError, match="volume: a Renderer renders the volume it was made with"):
        renderer._engine.render(__import__("json").dumps(other), None, None, None, None, None)


def test_arrays_numpy_can_hold_but_not_lend():
    raises(r"volume: dtype object is not a voxel type", strata.render, for_array((4, 4, 4)),
           volume=np.zeros((4, 4, 4), object))
    raises(r"volume: a 0-D array", strata.render, for_array((4, 4, 4)), volume=np.array(3, np.uint8))
    raises(r"volume: a 4-D array", strata.render, for_array((4, 4, 4)), volume=np.zeros((1, 4, 4, 4), np.uint8))


def test_big_endian_and_read_only_arrays_render_as_native():
    native = (np.arange(8 * 8 * 8) % 200).astype(np.uint16).reshape(8, 8, 8)
    expected, _ = strata.render(for_array((8, 8, 8)), volume=native)
    swapped, _ = strata.render(for_array((8, 8, 8)), volume=native.astype(">u2"))
    read_only = native.copy()
    read_only.flags.writeable = False
    kept, _ = strata.render(for_array((8, 8, 8)), volume=read_only)
    assert strata.compare(swapped, expected)["max_abs"] == 0.0
    assert strata.compare(kept, expected)["max_abs"] == 0.0


def test_keyword_types():
    raises(r"^width=: expected an integer, got 1.5$", strata.render, generated(), width=1.5)
    raises(r"^height=: expected an integer, got '3'$", strata.render, generated(), height="3")
    raises(r"^step=: expected a number, got True$", strata.render, generated(), step=True)
    raises(r"^devices=: expected an integer", strata.render, generated(), devices=None)
    raises(r"^stereo=: expected a stereo mode's name or a bool", strata.render, generated(), stereo=1)
