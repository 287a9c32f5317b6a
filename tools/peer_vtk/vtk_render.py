#!/usr/bin/python3
"""Renders a scene exported by `strata_peer_files export` with VTK's fixed-point CPU ray caster.

Usage: xvfb-run -a /usr/bin/python3 vtk_render.py DIR [FRAMES]

Reads DIR/peer_scene.json and DIR/volume.raw, renders FRAMES timed frames after one untimed frame,
prints their median, and writes VTK's RGBA8 framebuffer to DIR/vtk.raw (README.md has the rest).

Strata's transfer function is extinction sigma per world unit, piecewise linear in the value; VTK's
is opacity per unit distance, piecewise linear, corrected to its sample distance. With a unit of
1e-4 world units, 1 - exp(-sigma * unit) is linear in sigma to 1% for sigma up to 200, so the two
interpolate alike between control points.
"""
import json
import math
import os
import statistics
import sys
import time

import vtk

OPACITY_UNIT = 1e-4

folder = sys.argv[1]
frames = int(sys.argv[2]) if len(sys.argv) > 2 else 3
with open(os.path.join(folder, "peer_scene.json")) as f:
    scene = json.load(f)

nx, ny, nz = scene["padded_dims"]
reader = vtk.vtkImageReader2()
reader.SetFileName(os.path.join(folder, scene["volume"]))
reader.SetDataScalarTypeToUnsignedChar()
reader.SetNumberOfScalarComponents(1)
reader.SetFileDimensionality(3)
reader.SetDataExtent(0, nx - 1, 0, ny - 1, 0, nz - 1)
reader.SetDataSpacing(*scene["spacing"])
reader.SetDataOrigin(*scene["origin"])
reader.Update()

colour = vtk.vtkColorTransferFunction()
opacity = vtk.vtkPiecewiseFunction()
for v, r, g, b, sigma in scene["transfer_function"]:
    colour.AddRGBPoint(v * 255.0, r, g, b)
    opacity.AddPoint(v * 255.0, -math.expm1(-sigma * OPACITY_UNIT))
prop = vtk.vtkVolumeProperty()
prop.SetColor(colour)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(OPACITY_UNIT)
prop.SetInterpolationTypeToLinear()
prop.ShadeOff()

mapper = vtk.vtkFixedPointVolumeRayCastMapper()
mapper.SetInputConnection(reader.GetOutputPort())
mapper.SetAutoAdjustSampleDistances(0)
mapper.SetSampleDistance(scene["step"])
mapper.SetImageSampleDistance(1.0)
mapper.SetCroppingRegionPlanes(*scene["box"])
mapper.SetCroppingRegionFlagsToSubVolume()
mapper.CroppingOn()

volume = vtk.vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
renderer = vtk.vtkRenderer()
renderer.AddVolume(volume)
renderer.SetBackground(0.0, 0.0, 0.0)
renderer.SetBackgroundAlpha(0.0)
camera = renderer.GetActiveCamera()
camera.SetPosition(*scene["eye"])
camera.SetFocalPoint(*scene["target"])
camera.SetViewUp(*scene["up"])
camera.SetViewAngle(scene["fov_y_deg"])
renderer.ResetCameraClippingRange()
window = vtk.vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetAlphaBitPlanes(1)
window.SetSize(scene["width"], scene["height"])
window.AddRenderer(renderer)

window.Render()
times = []
for _ in range(frames):
    start = time.perf_counter()
    window.Render()
    times.append(time.perf_counter() - start)

grab = vtk.vtkWindowToImageFilter()
grab.SetInput(window)
grab.SetInputBufferTypeToRGBA()
grab.ReadFrontBufferOff()
writer = vtk.vtkImageWriter()
writer.SetInputConnection(grab.GetOutputPort())
writer.SetFileName(os.path.join(folder, "vtk.raw"))
writer.SetFileDimensionality(2)
writer.Write()
print(f"VTK {vtk.vtkVersion.GetVTKVersion()} fixed-point ray caster: median {statistics.median(times) * 1000:.0f} ms "
      f"of {frames} frames ({', '.join(f'{t * 1000:.0f}' for t in times)})")
