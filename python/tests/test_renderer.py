"""strata.Renderer keeps its devices and bricks: frames after the first upload nothing."""
import threading
import time

import numpy as np

import strata
from scenes import CAMERA, generated


def orbit(angle):
    camera = dict(CAMERA)
    camera["eye"] = [2.2 * np.cos(angle), 2.2 * np.sin(angle), 0.9]
    return camera


def test_ten_frames_upload_once():
    renderer = strata.Renderer(generated(), devices=2)
    images, stats = [], []
    for i in range(10):
        image, s = renderer.render(camera=orbit(0.3 * i))
        images.append(image)
        stats.append(s)
    assert stats[0]["uploads"] > 0
    assert all(s["uploads"] == stats[0]["uploads"] for s in stats), [s["uploads"] for s in stats]
    assert all(s["uploaded_bytes"] == 0 for s in stats[1:])
    assert strata.compare(images[0], images[1])["max_abs"] > 0.0, "the camera should have moved"
    scene = generated()
    scene["camera"] = orbit(0.0)
    again, _ = strata.render(scene, devices=2)
    assert strata.compare(images[0], again)["max_abs"] == 0.0


def test_render_changes_sections_but_not_the_volume():
    renderer = strata.Renderer(generated())
    first, _ = renderer.render()
    wider, _ = renderer.render(image={"width": 30, "height": 20})
    assert wider.shape == (20, 30, 4)
    tf = {"points": [[0.0, 0, 0, 0, 0], [1.0, 1, 0, 0, 20.0]]}
    uploads = renderer.render()[1]["uploads"]
    red, stats = renderer.render(transfer_function=tf)
    assert stats["uploaded_bytes"] == 0 and stats["uploads"] == uploads, "a new transfer function uploads no brick"
    fresh_scene = generated()
    fresh_scene["transfer_function"] = tf
    fresh, _ = strata.render(fresh_scene)
    assert strata.compare(red, fresh)["max_abs"] <= 1e-5  # sort-last's promise: its partition may differ
    back, _ = renderer.render()
    assert strata.compare(back, first)["max_abs"] == 0.0


def count_for(seconds):
    count, end = 0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        count += 1
    return count


def test_the_gil_is_released_while_rendering():
    renderer = strata.Renderer(generated(size=32, width=192, height=192))
    renderer.render()  # pipelines made, bricks uploaded
    idle_rate = count_for(0.2) / 0.2
    took = {}

    def one_long_frame():
        start = time.perf_counter()
        renderer.render(step=0.001)
        took["s"] = time.perf_counter() - start

    worker = threading.Thread(target=one_long_frame)
    counted = 0
    worker.start()
    while worker.is_alive():
        counted += 1
    worker.join()
    assert took["s"] > 0.2, "the frame should be long enough to tell"
    # Held for the whole frame, the GIL would let this thread count only until the worker entered the
    # engine (one switch interval, 5 ms): a share of 0.007 when measured so. Released, it counts
    # throughout, at 0.12 of its idle rate when measured (lavapipe's threads keep both cores busy).
    share = counted / (idle_rate * took["s"])
    assert share > 0.04, (counted, idle_rate, took["s"])


def test_a_new_clipping_uploads_only_what_it_shows():
    scene = generated()
    scene["render"]["clip"] = [{"normal": [1.0, 0.0, 0.0], "offset": 0.2}]
    renderer = strata.Renderer(scene, devices=2, bricks_per_device=4)
    _, first = renderer.render()
    other = dict(scene["render"], clip=[{"normal": [-1.0, 0.0, 0.0], "offset": 0.2}])
    image, second = renderer.render(render=other)
    assert second["uploads"] > first["uploads"], "the other half's bricks upload"
    fresh_scene = generated()
    fresh_scene["render"] = other
    fresh, _ = strata.Renderer(fresh_scene, devices=2, bricks_per_device=4).render()
    assert strata.compare(image, fresh)["max_abs"] == 0.0
    _, back = renderer.render()
    assert back["uploaded_bytes"] == 0 and back["uploads"] == second["uploads"]
