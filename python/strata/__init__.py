"""Strata from Python: render NumPy volumes and scene files with the engine's public C++ API.

    import strata
    image, stats = strata.render("scenes/ml256.json", width=256, height=256)

Images are float32 arrays of shape (height, width, 4), linear premultiplied RGBA (strata.Image, an
ndarray that shows itself inline in Jupyter). Volumes are 3-D arrays indexed [z][y][x] (C order) of
uint8, uint16, int16 or float32, borrowed without a copy where they are C-contiguous. Every rule
(scene keys, overrides, value maps, the reference, image differences) is the engine's: a scene
renders here exactly as `strata render` renders it. See docs/python.md.

Errors: strata.InputError (a ValueError) for bad input, with the engine's one-line message;
strata.VulkanError (a RuntimeError) for a device failure.
"""
import json as _json
import numbers as _numbers
import os as _os

import numpy as _numpy

from . import _strata
from ._strata import Cancelled, InputError, VulkanError

__all__ = ["Image", "InputError", "Renderer", "VulkanError", "compare", "read_image", "read_volume", "reference", "render",
           "to_srgb8", "version"]


def version():
    """The engine's version, e.g. "0.2.0"."""
    return _strata.version()


class Image(_numpy.ndarray):
    """A rendered eye: float32 (height, width, 4), linear premultiplied RGBA.

    `background` is the scene's render.background (straight RGBA), what PNGs and the inline picture
    are composited over."""

    def __new__(cls, array, background=(0.0, 0.0, 0.0, 0.0)):
        image = _numpy.asarray(array).view(cls)
        image.background = tuple(background)
        return image

    def __array_finalize__(self, obj):
        self.background = getattr(obj, "background", (0.0, 0.0, 0.0, 0.0))

    def srgb8(self, background=None):
        """8-bit sRGB RGBA over the background, as `strata render` writes a PNG."""
        return to_srgb8(self, self.background if background is None else background)

    def _repr_png_(self):
        if self.ndim != 3 or self.shape[2] != 4 or self.dtype != _numpy.float32 or self.size == 0:
            return None
        return _strata.png_bytes(_numpy.asarray(self), self.background)


def to_srgb8(image, background=(0.0, 0.0, 0.0, 0.0)):
    """uint8 (height, width, 4): `image` over `background` (straight RGBA in [0, 1]), un-premultiplied,
    sRGB encoded, rounded; alpha stays linear. Exactly the bytes `strata render` puts in a PNG."""
    return _strata.srgb8(_numpy.asarray(image), tuple(float(c) for c in background))


def _scene(scene):
    """(JSON text, origin) of a scene dict or a scene file's path."""
    if isinstance(scene, dict):
        try:
            return _json.dumps(scene, allow_nan=False), "scene"
        except (TypeError, ValueError) as e:
            raise InputError("scene: not expressible as JSON: " + str(e)) from None
    if isinstance(scene, (str, _os.PathLike)):
        path = _os.fspath(scene)
        return _strata.scene_file_text(path), path
    raise InputError("scene: expected a dict in the scene file's schema or a path, got " + type(scene).__name__)


def _voxels(volume):
    if volume is None:
        return None
    if not isinstance(volume, _numpy.ndarray):
        raise InputError("volume: expected a NumPy array, got " + type(volume).__name__)
    if volume.dtype.kind not in "uifc":  # objects, strings, dates: nothing the engine can even be shown
        raise InputError("volume: dtype " + str(volume.dtype) + " is not a voxel type Strata renders (" +
                         _strata.VOXEL_TYPES + "); convert it with astype")
    if not volume.dtype.isnative:  # big-endian data, as a big-endian raw file is read: in native order
        volume = volume.astype(volume.dtype.newbyteorder("="))
    # A strided view (a slice with a step) is copied into C order; a C-ordered array is borrowed.
    return volume if volume.flags.c_contiguous else _numpy.ascontiguousarray(volume)


def _integer(name, value, required=False):
    if value is None and not required:
        return None
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise InputError(name + "=: expected an integer, got " + repr(value))
    return int(value)


def _number(name, value):
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise InputError(name + "=: expected a number, got " + repr(value))
    return float(value)


def _stereo(stereo):
    if stereo is None or isinstance(stereo, str):
        return stereo
    if isinstance(stereo, bool):
        return "separate" if stereo else "mono"
    raise InputError("stereo=: expected a stereo mode's name or a bool, got " + type(stereo).__name__)


def _result(raw):
    eyes = [Image(eye, raw["background"]) for eye in raw["eyes"]]
    return (eyes[0] if len(eyes) == 1 else tuple(eyes)), raw["stats"]


class Renderer:
    """A scene's devices, pipelines and uploaded bricks, kept between renders.

        r = strata.Renderer(scene, volume=array, devices=2)
        image, stats = r.render(camera={"eye": [0, -3, 1], "target": [0, 0, 0], "up": [0, 0, 1]})

    A render may change the camera, image, render settings, stereo and transfer function (each a
    section of the scene, replacing the scene's), but not the volume or spacing. A new camera,
    setting or transfer function uploads no brick again (stats["uploaded_bytes"] is 0): a new
    transfer function rewrites the tables and macro-cell occupancy, and uploads only bricks it turns
    from empty to non-empty. The array must not change while the renderer exists. One call at a time
    per renderer; other Python threads run while it renders."""

    _SECTIONS = ("camera", "image", "render", "stereo", "transfer_function", "lighting")

    def __init__(self, scene, volume=None, *, width=None, height=None, step=None, tolerance=None, devices=1,
                 stereo=None, bricks_per_device=1):
        text, self._origin = _scene(scene)
        self._scene = _json.loads(text)
        self._volume = _voxels(volume)
        self._defaults = dict(width=_integer("width", width), height=_integer("height", height),
                              step=_number("step", step), tolerance=_number("tolerance", tolerance),
                              stereo=_stereo(stereo))
        d = self._defaults
        self._engine = _strata.SceneRenderer(text, self._origin, self._volume, d["width"], d["height"], d["step"],
                                             d["tolerance"], d["stereo"], _integer("devices", devices, True),
                                             _integer("bricks_per_device", bricks_per_device, True))

    def render(self, *, camera=None, image=None, render=None, stereo=None, transfer_function=None, lighting=None,
               width=None, height=None, step=None, tolerance=None):
        """(image, stats), or ((left, right), stats) for a stereo scene. Sections given as dicts replace
        the scene's; `stereo` may also be a mode's name or a bool (True: "separate")."""
        scene = dict(self._scene)
        for key, value in (("camera", camera), ("image", image), ("render", render),
                           ("transfer_function", transfer_function), ("lighting", lighting)):
            if value is not None:
                scene[key] = value
        stereo_mode = self._defaults["stereo"]
        if isinstance(stereo, dict):
            scene["stereo"] = stereo
        elif stereo is not None:
            stereo_mode = _stereo(stereo)
        given = dict(width=_integer("width", width), height=_integer("height", height), step=_number("step", step),
                     tolerance=_number("tolerance", tolerance))
        pick = {name: self._defaults[name] if value is None else value for name, value in given.items()}
        text = _scene(scene)[0]
        return _result(self._engine.render(text, pick["width"], pick["height"], pick["step"], pick["tolerance"],
                                           stereo_mode))


def render(scene, volume=None, *, width=None, height=None, step=None, tolerance=None, devices=1, stereo=None):
    """Renders `scene` (a dict in the scene file's schema, or a path) on `devices` logical devices.

    volume: a 3-D NumPy array [z][y][x] of uint8, int8, uint16, int16 or float32, when the scene names
    no volume of its own (its "volume" may hold "range" alone: for integer data a window); the scene's "spacing"
    gives the voxel size. width, height, step, tolerance (an RMSE budget: the engine picks the
    cheapest settings within it) and stereo (a mode's name, or True for "separate") override the
    scene. Returns (image, stats), or ((left, right), stats) for stereo."""
    return Renderer(scene, volume, width=width, height=height, step=step, tolerance=tolerance, devices=devices,
                    stereo=stereo).render()


def reference(scene, volume=None, *, width=None, height=None, stereo=None, kind="auto"):
    """The CPU reference of `scene` in double precision: the exact integral where it models the
    settings, else the point-sampled reference on its converged lattice (kind "auto"); "exact" and
    "lattice" force one. Returns (image, stats) as render() does; stats has the error bounds."""
    text, origin = _scene(scene)
    if not isinstance(kind, str):
        raise InputError("kind=: expected \"auto\", \"exact\" or \"lattice\", got " + repr(kind))
    return _result(_strata.reference(text, origin, _voxels(volume), _integer("width", width),
                                     _integer("height", height), _stereo(stereo), kind))


def compare(a, b):
    """How far two images are apart: {"max_abs", "rmse", "psnr_db", "non_finite"}. A NaN or Inf in
    either makes max_abs and rmse NaN, never a small difference (strata compare's rule)."""
    return _strata.compare(_numpy.asarray(a), _numpy.asarray(b))


def read_image(path):
    """An image file `strata render` wrote, as an Image: EXR exactly, PNG decoded to linear
    premultiplied float."""
    return Image(_strata.read_image(_os.fspath(path)))


def read_volume(path, *, dims=None, dtype=None, variable=None, time_step=0):
    """(array, info): a volume file's voxels as a [z][y][x] array, read by the reader `strata render`
    would use (NRRD, NIfTI, MetaImage, NetCDF, InVesalius, raw). A raw file needs dims=(x, y, z) and
    dtype= ("uint8", "uint16", "int16", "float32"). info: dims, type, spacing, range, file, warnings."""
    return _strata.read_volume(_os.fspath(path), None if dims is None else tuple(dims), dtype, variable, time_step)
