#!/usr/bin/env python3
"""Headless PNG pictures of bdem's VTK output (include/bdem/io/vtk.hpp).

  --view crack   broken bonds (points at the breakage position) coloured by
                 mode (tension, shear, mixed) inside the translucent sample
  --view force   force chains: contact and bond lines, tube width by |force|,
                 colour by force (red compression, blue tension)
  --view damage  intact bonds damaged beyond --min-damage as lines coloured
                 by phase pair (where the damage forms: ITZ or mortar)

Manual test, on the files that tests/test_vtk_output writes:

  cmake --preset release && cmake --build --preset release --target test_vtk_output
  (cd build/release/tests && ./test_vtk_output)
  D=build/release/tests/vtk_output_files
  /usr/bin/python3 scripts/render_vtk.py --particles $D/particles.vtu --bonds $D/bonds.vtu \
      --broken $D/broken.vtu --contacts $D/contacts.vtu --out crack.png --view crack
  /usr/bin/python3 scripts/render_vtk.py --particles $D/particles.vtu --bonds $D/bonds.vtu \
      --broken $D/broken.vtu --contacts $D/contacts.vtu --out force.png --view force

Needs VTK's Python bindings (Debian: python3-vtk9, for /usr/bin/python3;
another python3 without them re-runs the script with /usr/bin/python3) and,
without a display, Xvfb (Debian: xvfb): Debian's VTK renders through X even
off screen, so when DISPLAY is unset the script starts its own Xvfb and
stops it at exit. scripts/install-deps.sh installs both.
"""
import argparse
import atexit
import os
import shutil
import subprocess
import sys
import time

try:
    import vtk
except ImportError:
    # A pyenv/venv python3 first on PATH lacks Debian's bindings; retry once.
    if os.path.exists("/usr/bin/python3") and sys.executable != "/usr/bin/python3" \
            and not os.environ.get("BDEM_RENDER_REEXEC"):
        os.environ["BDEM_RENDER_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit("render_vtk.py: needs VTK's Python bindings "
             "(Debian: apt-get install python3-vtk9, then run with /usr/bin/python3)")

MODES = {1: ("tension", (0.85, 0.10, 0.10)),
         2: ("shear", (0.10, 0.35, 0.90)),
         3: ("mixed", (0.95, 0.60, 0.05))}


def fail(message):
    sys.exit("render_vtk.py: " + message)


def start_xvfb():
    """Starts a private Xvfb when there is no display; returns its display."""
    if os.environ.get("DISPLAY") or not sys.platform.startswith("linux"):
        return None
    xvfb = shutil.which("Xvfb")
    if not xvfb:
        fail("no DISPLAY and no Xvfb: install xvfb (Debian: apt-get install xvfb) "
             "or run under xvfb-run -a")
    for number in range(99, 199):
        if os.path.exists(f"/tmp/.X{number}-lock") or os.path.exists(f"/tmp/.X11-unix/X{number}"):
            continue
        proc = subprocess.Popen([xvfb, f":{number}", "-screen", "0", "1280x1024x24",
                                 "-nolisten", "tcp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            if os.path.exists(f"/tmp/.X11-unix/X{number}") or proc.poll() is not None:
                break
            time.sleep(0.05)
        if proc.poll() is None:
            atexit.register(lambda: (proc.terminate(), proc.wait()))
            os.environ["DISPLAY"] = f":{number}"
            return f":{number}"
    fail("could not start Xvfb on displays :99 to :198")


def read_vtu(path, what):
    if not path:
        return None
    if not os.path.isfile(path):
        fail(f"{what} file {path}: not found")
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    errors = []
    observer = lambda obj, event: errors.append(event)
    reader.AddObserver("ErrorEvent", observer)
    reader.Update()
    grid = reader.GetOutput()
    if errors or grid is None:
        fail(f"{what} file {path}: VTK could not read it")
    return grid


def array(grid, name, where, path):
    data = grid.GetPointData() if where == "point" else grid.GetCellData()
    a = data.GetArray(name)
    if a is None:
        fail(f"{path}: no {where} array '{name}'")
    return a


def field_strings(grid, name):
    a = grid.GetFieldData().GetAbstractArray(name)
    if a is None:
        return []
    return [a.GetValue(k) for k in range(a.GetNumberOfValues())]


def typical_radius(particles, bounds_of):
    """Median particle radius; without particles 1/200 of the picture's size."""
    if particles is not None and particles.GetNumberOfPoints() > 0:
        r = particles.GetPointData().GetArray("radius")
        if r is not None:
            values = sorted(r.GetValue(k) for k in range(r.GetNumberOfTuples()))
            return values[len(values) // 2]
    b = bounds_of
    diag = ((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2) ** 0.5
    return diag / 200 if diag > 0 else 1.0


def union_bounds(grids):
    b = [float("inf"), -float("inf")] * 3
    for g in grids:
        if g is None or g.GetNumberOfPoints() == 0:
            continue
        gb = g.GetBounds()
        for k in range(3):
            b[2 * k] = min(b[2 * k], gb[2 * k])
            b[2 * k + 1] = max(b[2 * k + 1], gb[2 * k + 1])
    return b if b[0] <= b[1] else [0, 1, 0, 1, 0, 1]


def sample_actors(particles, opacity):
    """Translucent spheres (radius-scaled glyphs) and the bounding box."""
    actors = []
    n = particles.GetNumberOfPoints()
    if n == 0:
        return actors
    particles.GetPointData().SetActiveScalars("radius")
    sphere = vtk.vtkSphereSource()
    sphere.SetRadius(1.0)  # scaled by the radius array
    res = 10 if n < 5000 else 6 if n < 50000 else 4
    sphere.SetThetaResolution(res)
    sphere.SetPhiResolution(res)
    glyph = vtk.vtkGlyph3D()
    glyph.SetInputData(particles)
    glyph.SetSourceConnection(sphere.GetOutputPort())
    glyph.SetScaleModeToScaleByScalar()
    glyph.SetScaleFactor(1.0)
    glyph.OrientOff()
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(glyph.GetOutputPort())
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(0.6, 0.6, 0.6)
    actor.GetProperty().SetOpacity(opacity)
    actors.append(actor)

    outline = vtk.vtkOutlineFilter()
    outline.SetInputData(particles)
    omapper = vtk.vtkPolyDataMapper()
    omapper.SetInputConnection(outline.GetOutputPort())
    oactor = vtk.vtkActor()
    oactor.SetMapper(omapper)
    oactor.GetProperty().SetColor(0.2, 0.2, 0.2)
    actors.append(oactor)
    return actors


def add_legend(ren, entries, corner, size):
    """A legend box of (label, rgb) entries with sphere symbols, placed at
    `corner` (normalized viewport) with extent `size`."""
    legend = vtk.vtkLegendBoxActor()
    legend.SetNumberOfEntries(len(entries))
    symbol = vtk.vtkSphereSource()
    symbol.Update()
    for k, (label, rgb) in enumerate(entries):
        legend.SetEntry(k, symbol.GetOutput(), label, rgb)
    legend.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    legend.GetPositionCoordinate().SetValue(*corner)
    legend.GetPosition2Coordinate().SetValue(*size)
    legend.UseBackgroundOff()
    legend.BorderOff()
    ren.AddActor2D(legend)


def crack_scene(ren, args, particles, broken):
    path = args.broken
    n = broken.GetNumberOfPoints()
    mode = array(broken, "mode", "point", path) if n else None
    pair = broken.GetPointData().GetArray("phase_pair") if n else None
    names = field_strings(broken, "phase_pair_names")
    counts = {m: 0 for m in MODES}
    by_pair = {}
    for k in range(n):
        m = int(mode.GetValue(k))
        counts[m] = counts.get(m, 0) + 1
        if pair is not None:
            p = int(pair.GetValue(k))
            label = names[p] if p < len(names) else f"pair {p}"
            by_pair.setdefault(label, {}).setdefault(m, 0)
            by_pair[label][m] += 1

    if particles is not None:
        for a in sample_actors(particles, args.opacity):
            ren.AddActor(a)

    radius = 0.6 * typical_radius(particles, union_bounds([particles, broken]))
    if n:
        broken.GetPointData().SetActiveScalars("mode")
        sphere = vtk.vtkSphereSource()
        sphere.SetRadius(radius)
        sphere.SetThetaResolution(12)
        sphere.SetPhiResolution(12)
        glyph = vtk.vtkGlyph3D()
        glyph.SetInputData(broken)
        glyph.SetSourceConnection(sphere.GetOutputPort())
        glyph.SetScaleModeToDataScalingOff()
        glyph.SetColorModeToColorByScalar()
        glyph.OrientOff()
        lut = vtk.vtkLookupTable()
        lut.SetNumberOfTableValues(3)
        lut.SetTableRange(1, 3)
        for m, (_, rgb) in MODES.items():
            lut.SetTableValue(m - 1, *rgb, 1.0)
        lut.Build()
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(glyph.GetOutputPort())
        mapper.SetLookupTable(lut)
        mapper.SetScalarRange(1, 3)
        mapper.SetScalarModeToUsePointData()
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        ren.AddActor(actor)

    add_legend(ren, [(f"{label}: {counts.get(m, 0)}", rgb) for m, (label, rgb) in MODES.items()],
               (0.78, 0.80), (0.20, 0.16))

    lines = [f"cracks: {n} broken bonds"]
    for label, per_mode in sorted(by_pair.items()):
        parts = ", ".join(f"{MODES[m][0] if m in MODES else m} {c}" for m, c in sorted(per_mode.items()))
        lines.append(f"{label}: {parts}")
    summary = f"{n} broken bonds (" + ", ".join(
        f"{MODES[m][0]} {counts.get(m, 0)}" for m in MODES) + ")"
    return "\n".join(lines), summary


def line_set(grid, path, sign):
    """(x_a, x_b, signed force) per line cell of grid; sign turns the
    file's force into compression-positive force."""
    force = array(grid, "normal_force", "cell", path)
    pts = grid.GetPoints()
    out = []
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        if cell.GetNumberOfPoints() != 2:
            continue
        a, b = cell.GetPointId(0), cell.GetPointId(1)
        out.append((pts.GetPoint(a), pts.GetPoint(b), sign * force.GetValue(c)))
    return out


def force_scene(ren, args, particles, bonds, contacts):
    segments = []
    if bonds is not None:
        segments += line_set(bonds, args.bonds, -1.0)      # bonds: + tension in the file
    n_bonds = len(segments)
    if contacts is not None:
        segments += line_set(contacts, args.contacts, 1.0)  # contacts: repulsive >= 0
    n_contacts = len(segments) - n_bonds
    fmax = max((abs(f) for _, _, f in segments), default=0.0)
    if particles is not None and particles.GetNumberOfPoints() > 0:
        r_typ = typical_radius(particles, None)
    elif segments:
        # Without particles: half the median centre distance of the lines.
        lengths = sorted(sum((a[k] - b[k]) ** 2 for k in range(3)) ** 0.5 for a, b, _ in segments)
        r_typ = 0.5 * lengths[len(lengths) // 2] or 1.0
    else:
        r_typ = 1.0
    r_max = args.tube * r_typ
    r_min = 0.1 * r_max

    # Each line gets its own two points so that the tube radius (a point
    # scalar for vtkTubeFilter) is constant along it.
    points = vtk.vtkPoints()
    cells = vtk.vtkCellArray()
    force = vtk.vtkDoubleArray()
    force.SetName("force")
    width = vtk.vtkDoubleArray()
    width.SetName("width")
    for xa, xb, f in segments:
        if fmax > 0 and abs(f) < args.min_force * fmax:
            continue
        ia = points.InsertNextPoint(xa)
        ib = points.InsertNextPoint(xb)
        cells.InsertNextCell(2, [ia, ib])
        w = r_min + (r_max - r_min) * (abs(f) / fmax if fmax > 0 else 0.0)
        for _ in range(2):
            force.InsertNextValue(f)
            width.InsertNextValue(w)
    poly = vtk.vtkPolyData()
    poly.SetPoints(points)
    poly.SetLines(cells)
    poly.GetPointData().AddArray(force)
    poly.GetPointData().AddArray(width)
    poly.GetPointData().SetActiveScalars("width")

    if particles is not None:
        for a in sample_actors(particles, args.opacity * 0.5):
            ren.AddActor(a)
    if poly.GetNumberOfLines():
        tube = vtk.vtkTubeFilter()
        tube.SetInputData(poly)
        tube.SetVaryRadiusToVaryRadiusByAbsoluteScalar()
        tube.SetNumberOfSides(8)
        tube.CappingOn()
        ctf = vtk.vtkColorTransferFunction()
        top = fmax if fmax > 0 else 1.0
        ctf.AddRGBPoint(-top, 0.10, 0.30, 0.90)   # tension
        ctf.AddRGBPoint(0.0, 0.75, 0.75, 0.75)
        ctf.AddRGBPoint(top, 0.85, 0.05, 0.05)    # compression
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(tube.GetOutputPort())
        mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray("force")
        mapper.SetLookupTable(ctf)
        mapper.SetScalarRange(-top, top)
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        ren.AddActor(actor)
        bar = vtk.vtkScalarBarActor()
        bar.SetLookupTable(ctf)
        bar.SetTitle("force (N)\n+ compression")
        bar.SetVerticalTitleSeparation(12)
        bar.SetNumberOfLabels(5)
        bar.SetLabelFormat("%-#6.3g")
        bar.GetTitleTextProperty().SetColor(0, 0, 0)
        bar.GetLabelTextProperty().SetColor(0, 0, 0)
        bar.UnconstrainedFontSizeOn()  # else VTK shrinks the title to the bar width
        bar.GetTitleTextProperty().SetFontSize(16)
        bar.GetLabelTextProperty().SetFontSize(14)
        bar.SetPosition(0.84, 0.10)
        bar.SetWidth(0.12)
        bar.SetHeight(0.66)
        ren.AddActor2D(bar)
    title = f"force chains: {n_contacts} contacts, {n_bonds} bonds, max |F| {fmax:.3g} N"
    return title, title

PAIR_COLOURS = [(0.95, 0.55, 0.05), (0.10, 0.35, 0.90), (0.40, 0.70, 0.20), (0.70, 0.20, 0.70)]


def damage_scene(ren, args, particles, bonds):
    """Bonds with damage >= args.min_damage, one colour per phase pair."""
    path = args.bonds
    damage = array(bonds, "damage", "cell", path)
    pair = array(bonds, "phase_pair", "cell", path)
    names = field_strings(bonds, "phase_pair_names")
    pts = bonds.GetPoints()
    by_pair, totals = {}, {}
    for c in range(bonds.GetNumberOfCells()):
        p = int(pair.GetValue(c))
        totals[p] = totals.get(p, 0) + 1
        if damage.GetValue(c) < args.min_damage:
            continue
        cell = bonds.GetCell(c)
        by_pair.setdefault(p, []).append((pts.GetPoint(cell.GetPointId(0)), pts.GetPoint(cell.GetPointId(1))))
    if particles is not None:
        for a in sample_actors(particles, args.opacity * 0.5):
            ren.AddActor(a)
    entries = []
    lines = [f"bonds with damage >= {args.min_damage:g}"]
    for k, p in enumerate(sorted(totals)):
        label = names[p] if p < len(names) else f"pair {p}"
        rgb = PAIR_COLOURS[k % len(PAIR_COLOURS)]
        segs = by_pair.get(p, [])
        share = 100.0 * len(segs) / max(totals[p], 1)
        entries.append((f"{label}: {len(segs)} ({share:.1f} %)", rgb))
        lines.append(f"{label}: {len(segs)} of {totals[p]} ({share:.1f} %)")
        if not segs:
            continue
        points = vtk.vtkPoints()
        cells = vtk.vtkCellArray()
        for xa, xb in segs:
            cells.InsertNextCell(2, [points.InsertNextPoint(xa), points.InsertNextPoint(xb)])
        poly = vtk.vtkPolyData()
        poly.SetPoints(points)
        poly.SetLines(cells)
        tube = vtk.vtkTubeFilter()
        tube.SetInputData(poly)
        tube.SetRadius(args.tube * 0.5 * typical_radius(particles, union_bounds([particles, bonds])))
        tube.SetNumberOfSides(6)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(tube.GetOutputPort())
        mapper.ScalarVisibilityOff()
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().SetColor(*rgb)
        ren.AddActor(actor)
    add_legend(ren, entries, (0.62, 0.84), (0.36, 0.12))
    return "\n".join(lines), "; ".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--particles", help="particles .vtu (sample outline, radius scale)")
    parser.add_argument("--bonds", help="intact bonds .vtu")
    parser.add_argument("--broken", help="broken bonds .vtu")
    parser.add_argument("--contacts", help="contacts .vtu")
    parser.add_argument("--out", required=True, help="output PNG")
    parser.add_argument("--view", choices=["crack", "force", "damage"], required=True)
    parser.add_argument("--size", type=int, nargs=2, default=[1600, 1200], metavar=("W", "H"))
    parser.add_argument("--azimuth", type=float, default=-30.0, help="degrees about the z axis")
    parser.add_argument("--elevation", type=float, default=20.0, help="degrees above the x-y plane")
    parser.add_argument("--opacity", type=float, default=None,
                        help="particle opacity (default: 0.12, less for large samples)")
    parser.add_argument("--tube", type=float, default=0.35,
                        help="largest tube radius / median particle radius (force view)")
    parser.add_argument("--min-damage", type=float, default=0.5,
                        help="damage view: draw bonds with at least this damage")
    parser.add_argument("--min-force", type=float, default=0.0,
                        help="leave out lines below this fraction of the largest |force|")
    args = parser.parse_args()
    if args.view == "crack" and not args.broken:
        parser.error("--view crack needs --broken")
    if args.view == "force" and not (args.bonds or args.contacts):
        parser.error("--view force needs --bonds or --contacts")
    if args.view == "damage" and not args.bonds:
        parser.error("--view damage needs --bonds")

    particles = read_vtu(args.particles, "particles")
    if args.opacity is None:
        # About n^(1/3) spheres lie behind each other: keep the sum see-through.
        n = particles.GetNumberOfPoints() if particles is not None else 1
        args.opacity = min(0.12, 1.5 / max(n, 1) ** (1.0 / 3.0))
    if args.view == "crack":
        broken = read_vtu(args.broken, "broken bonds")
        scene = lambda ren: crack_scene(ren, args, particles, broken)
    elif args.view == "damage":
        bonds = read_vtu(args.bonds, "bonds")
        scene = lambda ren: damage_scene(ren, args, particles, bonds)
    else:
        bonds = read_vtu(args.bonds, "bonds")
        contacts = read_vtu(args.contacts, "contacts")
        scene = lambda ren: force_scene(ren, args, particles, bonds, contacts)

    start_xvfb()
    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    ren.SetUseDepthPeeling(1)  # correct order of the translucent spheres
    ren.SetMaximumNumberOfPeels(8)
    title, summary = scene(ren)
    text = vtk.vtkTextActor()
    text.SetInput(title)
    text.GetTextProperty().SetColor(0, 0, 0)
    text.GetTextProperty().SetFontSize(20)
    text.SetPosition(12, 12)
    ren.AddActor2D(text)

    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetAlphaBitPlanes(1)
    window.SetMultiSamples(0)
    window.AddRenderer(ren)
    window.SetSize(*args.size)

    # z is the cylinder (loading) axis: look from the side, z up.
    camera = ren.GetActiveCamera()
    camera.SetFocalPoint(0, 0, 0)
    camera.SetPosition(0, -1, 0)
    camera.SetViewUp(0, 0, 1)
    camera.Azimuth(args.azimuth)
    camera.Elevation(args.elevation)
    ren.ResetCamera()
    camera.Zoom(0.9)
    window.Render()

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(args.out)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    if not os.path.isfile(args.out) or os.path.getsize(args.out) == 0:
        fail(f"{args.out}: PNG not written")
    print(f"render_vtk.py: wrote {args.out} ({args.size[0]}x{args.size[1]}, {args.view}): {summary}")


if __name__ == "__main__":
    main()
