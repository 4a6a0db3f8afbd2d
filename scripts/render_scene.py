#!/usr/bin/env pvpython
"""Renders the steel-scrap scene (inputs/scrap_charge.in) with ParaView: the pieces as
spheres of their true size coloured by temperature, the ladle mesh cut in half so the
inside shows, and the bath as a translucent disc at the logged liquid level.

  pvpython scripts/render_scene.py OUT -o docs/scrap_basket_1.png --time 0.5 \\
      [--range 300 1900] [--size 1000 900]

OUT is the run's --out folder: it reads OUT/dumps/particles.xdmf, OUT/dumps/mesh_ladle.xdmf
and, for the level, OUT/thermo.csv. ParaView needs an X server: without a display, run it
under Xvfb (scripts/render_baskets.py starts one and renders a picture per basket).
"""
import argparse
import csv
import os
import sys

from paraview.simple import (Clip, ColorBy, Cylinder, GetActiveViewOrCreate, GetColorTransferFunction, GetScalarBar,
                             Glyph, Render, SaveScreenshot, Show, Text, Transform, Xdmf3ReaderS)


def nearest(times, t):
    """The dump time nearest t: dumps fall on the first step at or after each interval."""
    return min(times, key=lambda x: abs(x - t))


def level_at(thermo, t):
    """The logged liquid level (m) at the last row at or before t; None without the column."""
    if not os.path.exists(thermo):
        return None
    with open(thermo, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("liquid_level", "") != ""]
    rows = [r for r in rows if float(r["time"]) <= t * (1 + 1e-12)] or rows[:1]
    return float(rows[-1]["liquid_level"]) if rows else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", help="the run's --out folder")
    ap.add_argument("-o", "--output", required=True, help="PNG file to write")
    ap.add_argument("--time", type=float, required=True, help="simulated time of the frame (s)")
    ap.add_argument("--mesh", default="ladle", help="the mesh id (dumps/mesh_ID.xdmf)")
    ap.add_argument("--range", type=float, nargs=2, default=[300, 1900], metavar=("LO", "HI"),
                    help="temperature colour range, K (default 300 1900)")
    ap.add_argument("--bath-radius", type=float, default=0.17, help="radius of the bath disc (m)")
    ap.add_argument("--size", type=int, nargs=2, default=[1000, 900], metavar=("W", "H"))
    a = ap.parse_args()

    dumps = os.path.join(a.out, "dumps")
    parts = Xdmf3ReaderS(FileName=[os.path.join(dumps, "particles.xdmf")])
    times = list(parts.TimestepValues) if parts.TimestepValues else [0.0]
    t = nearest(times, a.time)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = a.size
    view.ViewTime = t
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 0

    glyph = Glyph(Input=parts, GlyphType="Sphere")
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 20
    glyph.GlyphType.PhiResolution = 14
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the glyph sphere has radius 0.5
    shown = Show(glyph, view)
    ColorBy(shown, ("POINTS", "temperature"))
    lut = GetColorTransferFunction("temperature")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.RescaleTransferFunction(a.range[0], a.range[1])
    shown.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "temperature (K)"
    bar.ComponentTitle = ""
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]

    # The ladle, its front half (y < 0) cut away so the charge inside shows.
    mesh = Xdmf3ReaderS(FileName=[os.path.join(dumps, "mesh_%s.xdmf" % a.mesh)])
    clip = Clip(Input=mesh)
    clip.ClipType = "Plane"
    clip.ClipType.Origin = [0, 0, 0]
    clip.ClipType.Normal = [0, -1, 0]
    try:
        clip.Invert = 1
    except AttributeError:
        pass
    walls = Show(clip, view)
    walls.ColorArrayName = ["POINTS", ""]
    walls.DiffuseColor = [0.62, 0.55, 0.5]
    walls.AmbientColor = [0.62, 0.55, 0.5]

    level = level_at(os.path.join(a.out, "thermo.csv"), t)
    if level is not None:
        disc = Cylinder(Radius=a.bath_radius, Height=0.002, Resolution=64)
        # The cylinder source's axis is y: turn it to z and lift it to the level.
        up = Transform(Input=disc)
        up.Transform.Rotate = [90, 0, 0]
        up.Transform.Translate = [0, 0, level]
        bath = Show(up, view)
        bath.ColorArrayName = ["POINTS", ""]
        bath.DiffuseColor = [1.0, 0.45, 0.1]
        bath.Opacity = 0.35

    label = Text(Text="t = %.1f s%s" % (t, "" if level is None else ", bath level %.1f mm" % (1000 * level)))
    lab = Show(label, view)
    lab.Color = [0, 0, 0]
    lab.FontSize = 14
    lab.WindowLocation = "Upper Left Corner"

    view.CameraFocalPoint = [0, 0, 0.25]
    view.CameraPosition = [0.35, -1.25, 0.75]
    view.CameraViewUp = [0, 0, 1]
    view.CameraViewAngle = 30
    Render(view)
    SaveScreenshot(a.output, view, ImageResolution=a.size)
    print("render_scene.py: t = %g s -> %s" % (t, a.output))
    return 0


if __name__ == "__main__":
    rc = main()
    # Under Xvfb, ParaView 5.11's OpenGL context fails at interpreter teardown (GLXBadContext)
    # and turns a finished render into exit code 1: leave before the teardown.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)
