"""Render one time step of a sorting run's snapshots with ParaView.

    pvpython clients/paraview/render_sorting.py RUN.particles.xdmf [--time T] [--out sorter.png]
                                                [--colour class|fate|material] [--size 1600x900]

RUN.particles.xdmf is the XDMF index that sorter-sim writes next to a result file (and the
server beside every result with snapshots; `sorterctl download ID` fetches both). The
picture: every sphere as a glyph of its radius, coloured by its particle's class (accept
blue, reject orange; or by its fate at the end of the run, or by material), the sorter's
belt, chute, side walls and the two containers as translucent surfaces, the nozzle outlets
(red while their valve is open), and the jet of the whole bar, all valves open, as the air
speed on the plane through the bar's middle. Without a display, run it under
`xvfb-run -a -s "-noreset -screen 0 1600x1200x24" pvpython ...`: -noreset, because pvpython
connects more than once and an X server that resets after its last client refuses a
connection made during the reset.

The functions are importable (tests/clients_paraview/paraview_test.py uses them).
"""
import argparse
import sys

from paraview import simple as pv

CLASS_COLOURS = [0.13, 0.40, 0.80, 0.95, 0.45, 0.10]  # accept blue, reject orange (RGB, RGB)


def blocks(reader):
    """The run's four parts as pipeline sources: particles, sorter, nozzles, jet."""
    out = {}
    for name in ("particles", "sorter", "nozzles", "jet"):
        out[name] = pv.ExtractBlock(Input=reader, Selectors=["/Root/" + name])
    return out


def dark_bar(lut, view, title):
    bar = pv.GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = [0.1, 0.1, 0.1]
    bar.LabelColor = [0.1, 0.1, 0.1]


def open_run(xdmf):
    # ParaView's XDMF reader keeps the index's four top-level grids as four blocks with
    # their names at every time (the Xdmf3 readers merge or rename them).
    reader = pv.XDMFReader(FileNames=[xdmf])
    reader.UpdatePipelineInformation()
    return reader, list(reader.TimestepValues or [])


def render(xdmf, time=None, out="sorter.png", colour="class", size=(1600, 900)):
    reader, times = open_run(xdmf)
    if not times:
        raise SystemExit(f"{xdmf}: no time steps")
    t = times[-1] if time is None else min(times, key=lambda x: abs(x - time))
    parts = blocks(reader)
    view = pv.CreateView("RenderView")
    view.ViewSize = list(size)
    view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 0
    view.ViewTime = t

    glyph = pv.Glyph(Input=parts["particles"], GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 12
    glyph.GlyphType.PhiResolution = 8
    g = pv.Show(glyph, view)
    array = {"class": "particle_class", "fate": "fate", "material": "material"}[colour]
    pv.ColorBy(g, ("POINTS", array))
    lut = pv.GetColorTransferFunction(array)
    if colour == "class":
        lut.InterpretValuesAsCategories = 1
        lut.Annotations = ["0", "accept", "1", "reject"]
        lut.IndexedColors = CLASS_COLOURS
    elif colour == "fate":
        lut.InterpretValuesAsCategories = 1
        lut.Annotations = ["0", "accept container", "1", "reject container", "2", "lost", "3", "in flight"]
        lut.IndexedColors = [0.13, 0.40, 0.80, 0.95, 0.45, 0.10, 0.5, 0.5, 0.5, 0.2, 0.7, 0.3]
    g.SetScalarBarVisibility(view, True)
    dark_bar(lut, view, "particle " + colour)

    s = pv.Show(parts["sorter"], view)
    pv.ColorBy(s, None)
    s.DiffuseColor = [0.55, 0.55, 0.6]
    s.Opacity = 0.35

    n = pv.Show(parts["nozzles"], view)
    pv.ColorBy(n, ("CELLS", "open"))
    nlut = pv.GetColorTransferFunction("open")
    nlut.RGBPoints = [0.0, 0.3, 0.3, 0.3, 1.0, 0.9, 0.1, 0.1]

    jet = parts["jet"]
    plane = pv.Slice(Input=jet)
    plane.SliceType = "Plane"
    plane.SliceType.Normal = [0.0, 1.0, 0.0]
    info = jet.GetDataInformation().DataInformation
    b = info.GetBounds()
    plane.SliceType.Origin = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    speed = pv.Calculator(Input=plane, ResultArrayName="air_speed", Function="mag(air_velocity)")
    # Only where the jets blow: still air would hide what lies behind the plane.
    blown = pv.Threshold(Input=speed, Scalars=["POINTS", "air_speed"], LowerThreshold=2.0, UpperThreshold=1e4)
    j = pv.Show(blown, view)
    pv.ColorBy(j, ("POINTS", "air_speed"))
    jlut = pv.GetColorTransferFunction("air_speed")
    jlut.ApplyPreset("Inferno (matplotlib)", True)
    jlut.RescaleTransferFunction(0.0, 60.0)
    j.Opacity = 0.8
    j.SetScalarBarVisibility(view, True)
    dark_bar(jlut, view, "air speed [m/s], all valves open")

    label = pv.Text(Text=f"t = {t:.3f} s")
    lt = pv.Show(label, view)
    lt.WindowLocation = "Upper Left Corner"
    lt.Color = [0.1, 0.1, 0.1]
    lt.FontSize = 14

    # Seen from the side, a little from above and upstream: the belt's end, the flights,
    # the jets and both containers in one picture (the belt's edge is x = 0, the bar
    # below it, the containers downstream at x ~ 0.1-0.2 m).
    view.CameraFocalPoint = [0.06, 0.07, -0.05]
    view.CameraPosition = [-0.03, -0.36, 0.10]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30
    pv.Render(view)
    pv.SaveScreenshot(out, view, ImageResolution=list(size))
    return t


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("xdmf")
    ap.add_argument("--time", type=float, default=None, help="s, the frame nearest to it (default: the last)")
    ap.add_argument("--out", default="sorter.png")
    ap.add_argument("--colour", choices=["class", "fate", "material"], default="class")
    ap.add_argument("--size", default="1600x900")
    a = ap.parse_args(argv)
    w, h = (int(v) for v in a.size.split("x"))
    t = render(a.xdmf, a.time, a.out, a.colour, (w, h))
    print(f"{a.out}: t = {t:.4f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
