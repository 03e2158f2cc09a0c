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


def wall_solids(out, t=0.2, name="wall_solids.dxf"):
    """The same plan with walls as closed outlines of thickness t (one rectangle per piece)."""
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
        msp.add_lwpolyline([(ax + px, ay + py), (bx + px, by + py), (bx - px, by - py),
                            (ax - px, ay - py)], close=True, dxfattribs={"layer": "Walls"})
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


def units(out):
    """The plan in millimetres, once with a right header ($INSUNITS 4) and once with a wrong one
    ($INSUNITS 6, metres)."""
    for name, code in (("units_mm.dxf", 4), ("wrong_units.dxf", 6)):
        doc = new_doc(insunits=code)
        add_lines(doc.modelspace(), centre_line_walls(s=1000.0))
        doc.saveas(os.path.join(out, name))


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
    units(out)


if __name__ == "__main__":
    main()
