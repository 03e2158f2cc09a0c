#!/usr/bin/python3
"""Writes the DXF test drawings of tests/unit/sketch/dxf_pipeline_test.cpp with ezdxf, an
independent DXF writer (Debian's python3-ezdxf).

Usage: make_dxf.py OUTDIR

Most drawings show the same three-space plan, in metres unless said otherwise:

    y=6 +-----------------------------+
        |           corridor          |
    y=4 +--  --+---------------+--   -+     door A-C at x 1..2, door B-C at x 7..8.2
        |      |               |      |
        |  A   |       ...     |  B   |     (A: x 0..5, B: x 5..10, corridor: y 4..6)
    y=0 +------+---------------+------+

with a door between A and B in the wall x = 5 (y 1..1.9 as a gap, or y 3..4 against the
corridor wall, marked by a swing arc or a door block, where only the door symbol closes it).
"""

import math
import os
import sys

import ezdxf

WALL = "A-WALL"


def new_doc(insunits=6):
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = insunits
    for name in (WALL, "A-DOOR", "Stairs", "A-ANNO", "Walls"):
        if name not in doc.layers:
            doc.layers.new(name)
    return doc


def centre_line_walls(s=1.0, door_ab="gap"):
    """Wall centre lines of the three-space plan, as (x0, y0, x1, y1) in plan metres times s."""
    walls = [
        (0, 0, 10, 0), (10, 0, 10, 6), (10, 6, 0, 6), (0, 6, 0, 0),  # outline
        (0, 4, 1, 4), (2, 4, 7, 4), (8.2, 4, 10, 4),                  # corridor wall, 2 doors
    ]
    if door_ab == "gap":
        walls += [(5, 0, 5, 1), (5, 1.9, 5, 4)]
    else:  # an opening at y 3..4 that only a door symbol closes
        walls += [(5, 0, 5, 3)]
    return [tuple(v * s for v in w) for w in walls]


def add_lines(msp, walls, layer=WALL):
    for x0, y0, x1, y1 in walls:
        msp.add_line((x0, y0), (x1, y1), dxfattribs={"layer": layer})


def centre_lines(out):
    """Centre-line walls with door gaps, room names from TEXT and MTEXT, a stair outline in B."""
    doc = new_doc()
    msp = doc.modelspace()
    add_lines(msp, centre_line_walls())
    msp.add_text("Office 1", dxfattribs={"layer": "A-ANNO", "insert": (2.0, 2.0), "height": 0.3})
    msp.add_mtext("{\\fArial|b1;Meeting}\\PRoom", dxfattribs={"layer": "A-ANNO",
                                                            "insert": (6.0, 3.0)})
    msp.add_lwpolyline([(7, 1), (9, 1), (9, 3), (7, 3)], close=True,
                       dxfattribs={"layer": "Stairs"})
    doc.saveas(os.path.join(out, "centre_lines.dxf"))


def wall_solids(out, t=0.2, name="wall_solids.dxf", hatch=False):
    """The same plan with walls as closed outlines of thickness t (one rectangle per piece); with
    `hatch`, each rectangle is also filled by a solid HATCH on the wall layer."""
    doc = new_doc()
    msp = doc.modelspace()
    h = t / 2
    jambs = {(1, 4), (2, 4), (7, 4), (8.2, 4), (5, 1), (5, 1.9)}
    for x0, y0, x1, y1 in centre_line_walls():
        dx, dy = x1 - x0, y1 - y0
        n = math.hypot(dx, dy)
        ux, uy = dx / n, dy / n
        # Extend by half the thickness at ends that meet other walls, not at door jambs.
        e0 = 0 if (x0, y0) in jambs else h
        e1 = 0 if (x1, y1) in jambs else h
        ax, ay = x0 - ux * e0, y0 - uy * e0
        bx, by = x1 + ux * e1, y1 + uy * e1
        px, py = -uy * h, ux * h
        corners = [(ax + px, ay + py), (bx + px, by + py), (bx - px, by - py), (ax - px, ay - py)]
        msp.add_lwpolyline(corners, close=True, dxfattribs={"layer": "Walls"})
        if hatch:
            msp.add_hatch(color=8, dxfattribs={"layer": "Walls"}).paths.add_polyline_path(
                corners, is_closed=True)
    doc.saveas(os.path.join(out, name))


def wall_lines(out, t=0.2, name="wall_lines.dxf"):
    """The same plan with each wall as two parallel LINEs, open at the door jambs (no end caps):
    the doors are chords on both faces, with a thin face between them."""
    doc = new_doc()
    msp = doc.modelspace()
    h = t / 2
    jambs = {(1, 4), (2, 4), (7, 4), (8.2, 4), (5, 1), (5, 1.9)}
    for x0, y0, x1, y1 in centre_line_walls():
        dx, dy = x1 - x0, y1 - y0
        n = math.hypot(dx, dy)
        ux, uy = dx / n, dy / n
        e0 = 0 if (x0, y0) in jambs else h
        e1 = 0 if (x1, y1) in jambs else h
        ax, ay = x0 - ux * e0, y0 - uy * e0
        bx, by = x1 + ux * e1, y1 + uy * e1
        px, py = -uy * h, ux * h
        for s in (1, -1):
            msp.add_line((ax + s * px, ay + s * py), (bx + s * px, by + s * py),
                         dxfattribs={"layer": WALL})
        for (cx, cy), e in (((ax, ay), e0), ((bx, by), e1)):
            if e:
                msp.add_line((cx + px, cy + py), (cx - px, cy - py), dxfattribs={"layer": WALL})
    doc.saveas(os.path.join(out, name))


def bulges(out):
    """A 6 x 4 m room whose top side is a semicircle (bulge 1), area 24 + 4.5 pi m^2."""
    doc = new_doc()
    msp = doc.modelspace()
    msp.add_lwpolyline([(0, 0, 0), (6, 0, 0), (6, 4, 1), (0, 4, 0)], format="xyb", close=True,
                       dxfattribs={"layer": WALL})
    doc.saveas(os.path.join(out, "bulges.dxf"))


def nested_inserts(out):
    """Block ROOM (a 4 x 4 square on layer 0, base point at its centre) placed twice by block
    PAIR (at 0,0 and 6,0), which the model inserts on A-WALL at (10, 20) rotated 90 deg and
    scaled 2, and at (40, 20) mirrored (xscale -1)."""
    doc = new_doc()
    room = doc.blocks.new(name="ROOM", base_point=(2, 2))
    room.add_lwpolyline([(0, 0), (4, 0), (4, 4), (0, 4)], close=True, dxfattribs={"layer": "0"})
    pair = doc.blocks.new(name="PAIR")
    pair.add_blockref("ROOM", (0, 0), dxfattribs={"layer": "0"})
    pair.add_blockref("ROOM", (6, 0), dxfattribs={"layer": "0"})
    msp = doc.modelspace()
    msp.add_blockref("PAIR", (10, 20), dxfattribs={"layer": WALL, "xscale": 2, "yscale": 2,
                                                   "rotation": 90})
    msp.add_blockref("PAIR", (40, 20), dxfattribs={"layer": WALL, "xscale": -1})
    doc.saveas(os.path.join(out, "nested_inserts.dxf"))


def swing_arcs(out):
    """Door A-B against the corridor wall (hinge at 5,3), marked only by a swing arc on A-DOOR;
    the gap doors also carry arcs (already closed by the gap rule)."""
    doc = new_doc()
    msp = doc.modelspace()
    add_lines(msp, centre_line_walls(door_ab="symbol"))
    # Closed leaf along +y (to 5,4), open leaf along +x into B.
    msp.add_arc((5, 3), 1.0, 0, 90, dxfattribs={"layer": "A-DOOR"})
    msp.add_line((5, 3), (6, 3), dxfattribs={"layer": "A-DOOR"})
    msp.add_arc((1, 4), 1.0, 270, 360, dxfattribs={"layer": "A-DOOR"})
    doc.saveas(os.path.join(out, "swing_arcs.dxf"))


def door_blocks(out):
    """Door A-B as an INSERT of block DOOR (arc + leaf on layer 0, hinge at the base point, closed
    along +x, open along +y) on A-DOOR, rotated 90 deg so the closed leaf runs along +y."""
    doc = new_doc()
    door = doc.blocks.new(name="DOOR")
    door.add_arc((0, 0), 1.0, 0, 90, dxfattribs={"layer": "0"})
    door.add_line((0, 0), (0, 1), dxfattribs={"layer": "0"})
    msp = doc.modelspace()
    add_lines(msp, centre_line_walls(door_ab="symbol"))
    # Rotated 90 deg: closed leaf (local +x) along world +y, open leaf along world -x (into A).
    msp.add_blockref("DOOR", (5, 3), dxfattribs={"layer": "A-DOOR", "rotation": 90})
    doc.saveas(os.path.join(out, "door_blocks.dxf"))


def door_block_on_wall(out):
    """As door_blocks, but the block is called DOOR_900 and inserted on the wall layer A-WALL (a
    common shortcut): its name, not its layer, makes it a door."""
    doc = new_doc()
    door = doc.blocks.new(name="DOOR_900")
    door.add_arc((0, 0), 1.0, 0, 90, dxfattribs={"layer": "0"})
    door.add_line((0, 0), (0, 1), dxfattribs={"layer": "0"})
    msp = doc.modelspace()
    add_lines(msp, centre_line_walls(door_ab="symbol"))
    msp.add_blockref("DOOR_900", (5, 3), dxfattribs={"layer": WALL, "rotation": 90})
    doc.saveas(os.path.join(out, "door_block_on_wall.dxf"))


def units(out):
    """The plan in millimetres, once with a right header ($INSUNITS 4) and once with a wrong one
    ($INSUNITS 6, metres); and in centimetres with a unitless header ($INSUNITS 0)."""
    for name, code in (("units_mm.dxf", 4), ("wrong_units.dxf", 6)):
        doc = new_doc(insunits=code)
        add_lines(doc.modelspace(), centre_line_walls(s=1000.0))
        doc.saveas(os.path.join(out, name))
    doc = new_doc(insunits=0)  # unitless header, centimetre coordinates
    add_lines(doc.modelspace(), centre_line_walls(s=100.0))
    doc.saveas(os.path.join(out, "units_cm_unitless.dxf"))


def curves(out):
    """Rooms bounded by curves, on A-WALL:
    - a 6 x 4 m room whose top is a cubic SPLINE through control points (6,4) (4,6) (2,6) (0,4)
      (a Bezier: x = 6 - 6t, y = 4 + 6t - 6t^2, so the room is 24 + 6 = 30 m^2);
    - a full ELLIPSE centred at (20, 2), semi-axes 4 and 2 (8 pi m^2);
    - the upper half of an ellipse centred at (30, 0), semi-axes 3 and 1.5, closed by a line
      (2.25 pi m^2);
    - the same half ellipse centred at (40, 0) with extrusion -z: mirrored, it lies below y = 0;
    - a circle of radius 2 around (50, 0) made of an ARC with extrusion -z (OCS centre (-50, 0),
      the upper half in the world) and a plain ARC (the lower half), split by a line at y = 0
      into two rooms of 2 pi m^2;
    - a room whose top is a SPLINE given by fit points only: (70,4) (67,5) (63,5) (60,4)."""
    doc = new_doc()
    msp = doc.modelspace()
    a = {"layer": WALL}
    add_lines(msp, [(0, 4, 0, 0), (0, 0, 6, 0), (6, 0, 6, 4)])
    msp.add_open_spline([(6, 4), (4, 6), (2, 6), (0, 4)], degree=3, dxfattribs=a)
    msp.add_ellipse((20, 2), major_axis=(4, 0), ratio=0.5, dxfattribs=a)
    msp.add_ellipse((30, 0), major_axis=(3, 0), ratio=0.5, start_param=0, end_param=math.pi,
                    dxfattribs=a)
    msp.add_line((27, 0), (33, 0), dxfattribs=a)
    msp.add_ellipse((40, 0), major_axis=(3, 0), ratio=0.5, start_param=0, end_param=math.pi,
                    dxfattribs={"layer": WALL, "extrusion": (0, 0, -1)})
    msp.add_line((37, 0), (43, 0), dxfattribs=a)
    msp.add_arc((-50, 0), 2, 0, 180, dxfattribs={"layer": WALL, "extrusion": (0, 0, -1)})
    msp.add_arc((50, 0), 2, 180, 360, dxfattribs=a)
    msp.add_line((48, 0), (52, 0), dxfattribs=a)
    add_lines(msp, [(60, 4, 60, 0), (60, 0, 70, 0), (70, 0, 70, 4)])
    msp.add_spline([(70, 4), (67, 5), (63, 5), (60, 4)], dxfattribs=a)
    doc.saveas(os.path.join(out, "curves.dxf"))


def hatches(out):
    """A 10 x 6 m room drawn only as a solid HATCH on A-WALL with two polyline loops (the wall
    solid: outer 0..10 x 0..6, inner 0.2..9.8 x 0.2..5.8); a HATCH with an edge loop (lines and an
    arc) on Stairs inside it (the room is a stairwell); a HATCH on A-FLOR-PATT (a floor pattern,
    no role) across the room, which changes nothing."""
    doc = new_doc()
    doc.layers.new("A-FLOR-PATT")
    msp = doc.modelspace()
    wall = msp.add_hatch(color=1, dxfattribs={"layer": WALL})
    wall.paths.add_polyline_path([(0, 0), (10, 0), (10, 6), (0, 6)], is_closed=True)
    wall.paths.add_polyline_path([(0.2, 0.2), (9.8, 0.2), (9.8, 5.8), (0.2, 5.8)], is_closed=True)
    stairs = msp.add_hatch(color=2, dxfattribs={"layer": "Stairs"})
    edges = stairs.paths.add_edge_path()
    edges.add_line((6, 1), (8, 1))
    edges.add_arc((8, 2), 1, -90, 90, ccw=True)
    edges.add_line((8, 3), (6, 3))
    edges.add_line((6, 3), (6, 1))
    floor = msp.add_hatch(color=3, dxfattribs={"layer": "A-FLOR-PATT"})
    floor.paths.add_polyline_path([(-1, 2.9), (11, 2.9), (11, 3.1), (-1, 3.1)], is_closed=True)
    doc.saveas(os.path.join(out, "hatches.dxf"))


def dimensions(out):
    """The centre-line plan with linear and aligned DIMENSIONs on the wall layer (their
    anonymous *D blocks hold lines and arrowheads on layer 0): the graph must not change."""
    doc = new_doc()
    msp = doc.modelspace()
    add_lines(msp, centre_line_walls())
    dim = msp.add_linear_dim(base=(2.5, 2.0), p1=(0, 1.0), p2=(5, 1.0),
                             dxfattribs={"layer": WALL})
    dim.render()
    dim = msp.add_aligned_dim(p1=(5, 0.5), p2=(10, 3.5), distance=0.5, dxfattribs={"layer": WALL})
    dim.render()
    doc.saveas(os.path.join(out, "dimensions.dxf"))


def duplicate_vertices(out):
    """A closed LWPOLYLINE room 4 x 4 m that also repeats its first vertex at the end and doubles
    a corner, and an open POLYLINE room 3 x 3 m at x 10 closed by repeating its first vertex."""
    doc = new_doc()
    msp = doc.modelspace()
    msp.add_lwpolyline([(0, 0), (4, 0), (4, 0), (4, 4), (0, 4), (0, 0)], close=True,
                       dxfattribs={"layer": WALL})
    msp.add_polyline2d([(10, 0), (13, 0), (13, 3), (10, 3), (10, 0)], dxfattribs={"layer": WALL})
    doc.saveas(os.path.join(out, "duplicate_vertices.dxf"))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_dxf.py OUTDIR")
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    centre_lines(out)
    wall_solids(out)
    wall_lines(out)
    for t in (0.2, 0.4, 0.6):  # thick walls: wall_solids_40.dxf is t = 0.4 m
        wall_solids(out, t, "wall_solids_%02d.dxf" % round(100 * t))
        wall_lines(out, t, "wall_lines_%02d.dxf" % round(100 * t))
    bulges(out)
    nested_inserts(out)
    swing_arcs(out)
    door_blocks(out)
    door_block_on_wall(out)
    units(out)
    curves(out)
    hatches(out)
    wall_solids(out, 0.2, "hatched_walls.dxf", hatch=True)
    dimensions(out)
    duplicate_vertices(out)


if __name__ == "__main__":
    main()
