"""Small scenes for the tests: quick on lavapipe, with structure in every image."""
import copy
import json

TRANSFER = {"points": [[0.0, 0.0, 0.0, 0.0, 0.0], [0.35, 0.2, 0.4, 1.0, 0.0], [0.6, 1.0, 0.6, 0.2, 6.0],
                       [1.0, 1.0, 1.0, 1.0, 12.0]]}
CAMERA = {"eye": [1.1, -1.9, 0.9], "target": [0.0, 0.0, 0.0], "up": [0.0, 0.0, 1.0], "fov_y_deg": 40.0}


def generated(size=24, width=48, height=40):
    """Marschner-Lobb on a size^3 grid of spacing 1/size (a unit box)."""
    return {"volume": {"generator": "marschner-lobb", "dims": [size, size, size]},
            "spacing": [1.0 / size] * 3, "transfer_function": copy.deepcopy(TRANSFER), "camera": dict(CAMERA),
            "image": {"width": width, "height": height}, "render": {"step": 0.02}}


def for_array(dims_xyz, width=48, height=40):
    """The same scene for an array volume: no source, a unit box."""
    scene = generated(width=width, height=height)
    del scene["volume"]
    scene["spacing"] = [1.0 / d for d in dims_xyz]
    return scene


def write(scene, path):
    path.write_text(json.dumps(scene))
    return path
