#!/usr/bin/python3
"""Writes DXF floor plans the way architects' CAD programs write them, with ezdxf (Debian's
python3-ezdxf, an independent DXF writer), plus a ground-truth sidecar JSON per plan.

Usage: make_real_dxf.py OUTDIR [--only NAME] [--rotate DEG] [--scale-unit UNIT]
                        [--jitter MM] [--drop-wall N] [--seed S]

Every plan is a building of offices (or classrooms, wards, ...) on both sides of a corridor:

- walls as two face lines (LINEs), the union of the wall pieces, open at door jambs (no end caps
  at doors; the CAD "wall clean-up" joins T-junctions);
- doors as INSERTs of door blocks (swing arc + leaf), as plain ARC + LINE on a door layer, or
  bare gaps (openings);
- room boundaries as closed LWPOLYLINEs on a rooms layer with a TEXT name inside;
- furniture, chairs, sanitary details on their own layers (hundreds of small closed shapes),
  dimensions (DIMENSION entities with their anonymous blocks), hatching and text;
- $INSUNITS missing, 0, right, or wrong (drawn in mm, marked metres).

The sidecar NAME.json holds what a converter should find: the rooms (names, in metres), the
number of regions, that the graph is connected, and the unit the drawing is really drawn in.

Perturbations (for the property test; the sidecar then describes the perturbed drawing):
--rotate DEG rotates the whole drawing about the origin; --scale-unit UNIT redraws it in that
unit (mm, cm, m, in, ft) with $INSUNITS left as the plan says; --jitter MM moves every wall line
end by up to MM millimetres (seeded); --drop-wall N leaves out the N-th wall line (mod count).
"""

import argparse
import json
import math
import os
import random

import ezdxf

UNITS = {"mm": (0.001, 4), "cm": (0.01, 5), "m": (1.0, 6), "in": (0.0254, 1), "ft": (0.3048, 2)}


class Plan:
    """A building in metres: wall centre-line pieces with thickness, door openings, rooms."""

    def __init__(self):
        self.walls = []  # (x0, y0, x1, y1, thickness), axis-aligned
        self.doors = []  # dict: x, y (opening centre), axis 'x'|'y' (wall direction), w, t, kind, side
        self.rooms = []  # dict: name, ring (interior face), kind
        self.stairs = []  # rings


def corridor_building(length, depth, corridor, widths_south, widths_north, te=0.3, ti=0.15,
                      names=None, door_w=1.0, joins=(), stair_at_end=False):
    """A double-loaded corridor: rooms of the given widths south (y 0..depth) and north of a
    corridor (y depth..depth+corridor). Each room has a door into the corridor; `joins` lists
    (side, index) of rooms with a door to their east neighbour. Returns a Plan."""
    p = Plan()
    y_c0, y_c1 = depth, depth + corridor
    top = 2 * depth + corridor
    p.walls += [(0, 0, length, 0, te), (length, 0, length, top, te), (length, top, 0, top, te),
                (0, top, 0, 0, te)]
    p.walls += [(0, y_c0, length, y_c0, ti), (0, y_c1, length, y_c1, ti)]
    count = 0
    names = names or {}
    for side, widths, (y0, y1), y_door in (("S", widths_south, (0, y_c0), y_c0),
                                            ("N", widths_north, (y_c1, top), y_c1)):
        x = 0.0
        for i, w in enumerate(widths):
            x1 = length if i + 1 == len(widths) else x + w  # the last room fills the floor
            if i + 1 < len(widths):
                p.walls.append((x1, y0, x1, y1, ti))
            count += 1
            name = names.get((side, i), "%s %d.%02d" % ("Office", 1 if side == "S" else 2, i + 1))
            # Interior face of the room (walls' inner faces).
            lx = x + (te if i == 0 else ti) / 2
            rx = x1 - (te if i + 1 == len(widths) else ti) / 2
            by = y0 + (te if side == "S" else ti) / 2
            ty = y1 - (ti if side == "S" else te) / 2
            p.rooms.append({"name": name, "ring": [(lx, by), (rx, by), (rx, ty), (lx, ty)],
                            "kind": "room"})
            dx = x + min(1.2, 0.3 * w) + door_w / 2
            p.doors.append({"x": dx, "y": y_door, "axis": "x", "w": door_w, "t": ti,
                            "kind": "block", "side": -1 if side == "S" else 1})
            if (side, i) in joins and i + 1 < len(widths):
                p.doors.append({"x": x1, "y": y0 + (y1 - y0) / 2, "axis": "y", "w": 0.9, "t": ti,
                                "kind": "block", "side": 1})
            x = x1
    p.rooms.append({"name": names.get("corridor", "Corridor"),
                    "ring": [(te / 2, y_c0 + ti / 2), (length - te / 2, y_c0 + ti / 2),
                             (length - te / 2, y_c1 - ti / 2), (te / 2, y_c1 - ti / 2)],
                    "kind": "corridor"})
    # Entrances at both ends of the corridor (to the outside: no region beyond).
    for x in (0, length):
        p.doors.append({"x": x, "y": (y_c0 + y_c1) / 2, "axis": "y", "w": 1.2, "t": te,
                        "kind": "gap", "side": 1})
    return p


def wall_face_lines(plan, jitter_rng=None, jitter=0.0, open_jambs=False):
    """The outline of the union of all wall pieces minus the door openings, as maximal
    axis-aligned segments, computed on the grid of all piece and opening coordinates. With
    `open_jambs`, the end caps at door jambs are left out (two face lines, open at the door)."""
    rects = []
    for x0, y0, x1, y1, t in plan.walls:
        h = t / 2
        rects.append((min(x0, x1) - h, min(y0, y1) - h, max(x0, x1) + h, max(y0, y1) + h))
    holes = []
    for d in plan.doors:
        h = d["t"] / 2 + 0.001
        if d["axis"] == "x":
            holes.append((d["x"] - d["w"] / 2, d["y"] - h, d["x"] + d["w"] / 2, d["y"] + h))
        else:
            holes.append((d["x"] - h, d["y"] - d["w"] / 2, d["x"] + h, d["y"] + d["w"] / 2))
    xs = sorted({round(v, 6) for r in rects + holes for v in (r[0], r[2])})
    ys = sorted({round(v, 6) for r in rects + holes for v in (r[1], r[3])})

    def solid(i, j):
        if i < 0 or j < 0 or i >= len(xs) - 1 or j >= len(ys) - 1:
            return False
        cx, cy = (xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2
        inside = lambda r: r[0] < cx < r[2] and r[1] < cy < r[3]
        return any(inside(r) for r in rects) and not any(inside(r) for r in holes)

    grid = [[solid(i, j) for j in range(len(ys) - 1)] for i in range(len(xs) - 1)]
    at = lambda i, j: grid[i][j] if 0 <= i < len(xs) - 1 and 0 <= j < len(ys) - 1 else False
    segs = []
    # Horizontal boundary edges at ys[j], merged along x.
    for j in range(len(ys)):
        run = None
        for i in range(len(xs) - 1):
            edge = at(i, j) != at(i, j - 1)
            if edge and run is None:
                run = i
            if (not edge or i == len(xs) - 2) and run is not None:
                end = i + 1 if edge else i
                segs.append(((xs[run], ys[j]), (xs[end], ys[j])))
                run = None
    for i in range(len(xs)):
        run = None
        for j in range(len(ys) - 1):
            edge = at(i, j) != at(i - 1, j)
            if edge and run is None:
                run = j
            if (not edge or j == len(ys) - 2) and run is not None:
                end = j + 1 if edge else j
                segs.append(((xs[i], ys[run]), (xs[i], ys[end])))
                run = None
    if open_jambs:
        def on_jamb(a, b):
            for h in holes:
                for x in (h[0], h[2]):
                    if abs(a[0] - x) < 1e-6 and abs(b[0] - x) < 1e-6 and h[1] - 1e-6 <= min(a[1], b[1]) and max(a[1], b[1]) <= h[3] + 1e-6:
                        return True
                for y in (h[1], h[3]):
                    if abs(a[1] - y) < 1e-6 and abs(b[1] - y) < 1e-6 and h[0] - 1e-6 <= min(a[0], b[0]) and max(a[0], b[0]) <= h[2] + 1e-6:
                        return True
            return False
        segs = [s for s in segs if not on_jamb(*s)]
    if jitter_rng is not None and jitter > 0:
        moved = {}

        def jit(pt):
            if pt not in moved:
                moved[pt] = (pt[0] + jitter_rng.uniform(-jitter, jitter),
                             pt[1] + jitter_rng.uniform(-jitter, jitter))
            return moved[pt]
        # Shared corners move together half of the time, apart otherwise (sloppy drafting).
        segs = [(jit(a) if jitter_rng.random() < 0.5 else
                 (a[0] + jitter_rng.uniform(-jitter, jitter), a[1] + jitter_rng.uniform(-jitter, jitter)),
                 jit(b)) for a, b in segs]
    return segs


class Writer:
    """ezdxf document with a plan-metres -> drawing-units transform (rotation, unit)."""

    def __init__(self, unit, insunits, rotate_deg=0.0, version="R2010"):
        self.doc = ezdxf.new(version)
        self.k = 1.0 / UNITS[unit][0]
        self.rot = math.radians(rotate_deg)
        self.rot_deg = rotate_deg
        if insunits is None:
            del self.doc.header["$INSUNITS"]
        else:
            self.doc.header["$INSUNITS"] = insunits
        self.msp = self.doc.modelspace()

    def layer(self, name):
        if name not in self.doc.layers:
            self.doc.layers.new(name)
        return name

    def P(self, p):
        c, s = math.cos(self.rot), math.sin(self.rot)
        return ((c * p[0] - s * p[1]) * self.k, (s * p[0] + c * p[1]) * self.k)

    def line(self, layer, a, b):
        self.msp.add_line(self.P(a), self.P(b), dxfattribs={"layer": self.layer(layer)})

    def poly(self, layer, pts, closed=True):
        self.msp.add_lwpolyline([self.P(p) for p in pts], close=closed,
                                dxfattribs={"layer": self.layer(layer)})

    def circle(self, layer, c, r):
        self.msp.add_circle(self.P(c), r * self.k, dxfattribs={"layer": self.layer(layer)})

    def arc(self, layer, c, r, a0, a1):
        self.msp.add_arc(self.P(c), r * self.k, a0 + self.rot_deg, a1 + self.rot_deg,
                         dxfattribs={"layer": self.layer(layer)})

    def text(self, layer, s, p, h=0.25):
        self.msp.add_text(s, dxfattribs={"layer": self.layer(layer), "insert": self.P(p),
                                         "height": h * self.k, "rotation": self.rot_deg})

    def mtext(self, layer, s, p, h=0.25):
        self.msp.add_mtext(s, dxfattribs={"layer": self.layer(layer), "insert": self.P(p),
                                          "char_height": h * self.k, "rotation": self.rot_deg})

    def door_block(self, name):
        """A unit door block (1 drawing unit wide): leaf (0,0)-(0,1), swing arc 0..90 deg, drawn
        on layer 0 so that it takes the INSERT's layer."""
        if name not in self.doc.blocks:
            blk = self.doc.blocks.new(name)
            blk.add_line((0, 0), (0, 1), dxfattribs={"layer": "0"})
            blk.add_arc((0, 0), 1, 0, 90, dxfattribs={"layer": "0"})
        return name

    def insert(self, layer, block, p, scale_m, angle_deg, mirror=False):
        s = scale_m * self.k
        self.msp.add_blockref(block, self.P(p), dxfattribs={
            "layer": self.layer(layer), "xscale": s, "yscale": -s if mirror else s,
            "rotation": angle_deg + self.rot_deg})

    def dim(self, layer, a, b, off):
        d = self.msp.add_linear_dim(base=self.P((a[0], a[1] - off)), p1=self.P(a), p2=self.P(b),
                                    angle=self.rot_deg, dxfattribs={"layer": self.layer(layer)})
        d.render()


def draw_doors(w, plan, layer, style):
    """Door symbols: style 'block' (INSERT of a unit door block), 'arc' (ARC + LINE)."""
    for d in plan.doors:
        if d["kind"] != "block":
            continue
        t = d["t"] / 2
        width = d["w"]
        if d["axis"] == "x":  # wall along x: hinge at the west jamb, on the face of `side`
            hinge = (d["x"] - width / 2, d["y"] + d["side"] * t)
            angle, mirror = 0.0, d["side"] < 0
        else:
            hinge = (d["x"] + d["side"] * t, d["y"] - width / 2)
            angle, mirror = 90.0, d["side"] > 0
        if style == "block":
            w.insert(layer, w.door_block("TUER_1"), hinge, width, angle, mirror)
        else:
            c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
            m = -1 if mirror else 1
            leaf = (hinge[0] - s * width * m, hinge[1] + c * width * m)
            closed = (hinge[0] + c * width, hinge[1] + s * width)
            w.line(layer, hinge, leaf)
            a0 = math.degrees(math.atan2(closed[1] - hinge[1], closed[0] - hinge[0]))
            a1 = math.degrees(math.atan2(leaf[1] - hinge[1], leaf[0] - hinge[0]))
            if m < 0:
                a0, a1 = a1, a0
            w.arc(layer, hinge, width, a0, a1)


def furnish(w, plan, rng, layers, per_room=1.0):
    """Desks, chairs, cabinets inside each room, as closed polylines (and circles), `per_room`
    times the usual amount."""
    count = 0
    for room in plan.rooms:
        if room["kind"] != "room":
            continue
        (x0, y0), _, (x1, y1), _ = room["ring"]
        n = max(1, int(round(per_room * (x1 - x0) * (y1 - y0) / 6.0)))
        for _ in range(n):
            dw, dd = rng.choice([(1.6, 0.8), (1.4, 0.7), (1.2, 0.6)])
            if x1 - x0 < dw + 0.6 or y1 - y0 < dd + 1.4:
                continue
            x = rng.uniform(x0 + 0.3, x1 - dw - 0.3)
            y = rng.uniform(y0 + 0.3, y1 - dd - 1.1)
            w.poly(layers["desk"], [(x, y), (x + dw, y), (x + dw, y + dd), (x, y + dd)])
            cx = x + dw / 2
            w.poly(layers["chair"], [(cx - 0.25, y + dd + 0.15), (cx + 0.25, y + dd + 0.15),
                                     (cx + 0.25, y + dd + 0.65), (cx - 0.25, y + dd + 0.65)])
            w.circle(layers["chair"], (cx, y + dd + 0.4), 0.18)
            count += 3
        # A cabinet against the inner face of the wall: touches it, as drawn.
        if x1 - x0 > 2.0:
            w.poly(layers["desk"], [(x1 - 1.2, y1 - 0.4), (x1, y1 - 0.4), (x1, y1), (x1 - 1.2, y1)])
            count += 1
    return count


def sanitary(w, room, layer):
    """Toilets and basins along one wall of `room`."""
    (x0, y0), _, (x1, y1), _ = room["ring"]
    x = x0 + 0.3
    while x + 0.5 < x1 - 0.3:
        w.poly(layer, [(x, y1 - 0.7), (x + 0.4, y1 - 0.7), (x + 0.4, y1), (x, y1)])
        w.circle(layer, (x + 0.2, y1 - 0.45), 0.18)
        w.poly(layer, [(x + 0.05, y0), (x + 0.45, y0), (x + 0.45, y0 + 0.35), (x + 0.05, y0 + 0.35)])
        x += 0.9


def hatch_walls(w, plan, layer):
    """ANSI31 hatch patterns over the exterior wall pieces (boundary = the piece)."""
    for x0, y0, x1, y1, t in plan.walls[:4]:
        h = t / 2
        r = (min(x0, x1) - h, min(y0, y1) - h, max(x0, x1) + h, max(y0, y1) + h)
        hatch = w.msp.add_hatch(dxfattribs={"layer": w.layer(layer)})
        hatch.set_pattern_fill("ANSI31", scale=0.02 * w.k)
        hatch.paths.add_polyline_path([w.P(p) for p in [(r[0], r[1]), (r[2], r[1]), (r[2], r[3]),
                                                        (r[0], r[3])]], is_closed=True)


BUILDINGS = {}


def building(fn):
    BUILDINGS[fn.__name__] = fn
    return fn


@building
def office_mm_nounits(args, rng):
    """University office floor: mm, $INSUNITS missing, door blocks, A-AREA room polygons."""
    names = {("N", 2): "Meeting 2.03", ("S", 5): "WC", "corridor": "Corridor 1"}
    plan = corridor_building(36.0, 5.5, 2.2, [4.5, 4.5, 3.6, 4.5, 4.5, 3.0, 5.4, 6.0],
                             [4.5, 4.5, 9.0, 4.5, 4.5, 4.5, 4.0], names=names,
                             joins={("S", 0), ("N", 3)})
    w = Writer(args.scale_unit or "mm", None, args.rotate)
    return plan, w, {"walls": "A-WALL", "doors": "A-DOOR", "rooms": "A-AREA",
                     "names": "A-AREA-IDEN", "desk": "A-FURN", "chair": "A-FURN-CHAR",
                     "sanitary": "P-SANR-FIXT", "dims": "A-ANNO-DIMS", "hatch": "A-WALL-PATT",
                     "text": "A-ANNO-TEXT"}, "block", "mm"


@building
def school_cm_units0(args, rng):
    """School floor with German layer names: cm, $INSUNITS 0, classrooms, Raumpolygon."""
    names = {("S", i): "Klasse %d" % (101 + i) for i in range(5)}
    names.update({("N", i): "Klasse %d" % (111 + i) for i in range(4)})
    names.update({("N", 4): "WC Damen", ("N", 5): "WC Herren", "corridor": "Flur"})
    plan = corridor_building(48.0, 7.5, 3.0, [9.0, 9.0, 9.0, 9.0, 12.0],
                             [9.0, 9.0, 9.0, 9.0, 6.0, 6.0], names=names, door_w=1.0)
    w = Writer(args.scale_unit or "cm", 0, args.rotate)
    return plan, w, {"walls": "Wände", "doors": "Türen", "rooms": "Raumpolygon",
                     "names": "Raumstempel", "desk": "Möbel", "chair": "Stühle",
                     "sanitary": "Sanitär", "dims": "Bemaßung", "hatch": "Schraffur",
                     "text": "Beschriftung"}, "block", "cm"


@building
def hospital_mm_marked_m(args, rng):
    """Hospital ward with French layers, drawn in mm but $INSUNITS = 6 (metres); doors drawn as
    ARC + LINE on the door layer, not blocks."""
    names = {("S", i): "Chambre %d" % (1 + i) for i in range(7)}
    names.update({("N", i): "Chambre %d" % (11 + i) for i in range(5)})
    names.update({("N", 5): "Soins", ("N", 6): "Sanitaires", "corridor": "Couloir"})
    plan = corridor_building(42.0, 6.0, 2.6, [6.0] * 7, [6.0] * 5 + [7.0, 5.0], names=names,
                             door_w=1.2)
    w = Writer(args.scale_unit or "mm", 6, args.rotate)
    return plan, w, {"walls": "MURS", "doors": "PORTES", "rooms": "Locaux", "names": "Locaux",
                     "desk": "MOBILIER", "chair": "MOBILIER-CHAISES", "sanitary": "SANITAIRE",
                     "dims": "COTATION", "hatch": "HACHURES", "text": "TEXTE"}, "arc", "mm"


@building
def lab_ft(args, rng):
    """US lab floor in feet ($INSUNITS 2, right), rooms layer "ROOMS" with room numbers."""
    names = {("S", i): "Lab %d" % (101 + i) for i in range(4)}
    names.update({("N", i): "Office %d" % (121 + i) for i in range(6)})
    names["corridor"] = "Hall 100"
    plan = corridor_building(30.48, 7.3, 2.44, [7.62] * 4, [5.08] * 6, names=names, door_w=0.91,
                             te=0.3, ti=0.13)
    w = Writer(args.scale_unit or "ft", 2, args.rotate)
    return plan, w, {"walls": "WALLS", "doors": "DOORS", "rooms": "ROOMS", "names": "ROOM-NUMBERS",
                     "desk": "FURNITURE", "chair": "CHAIRS", "sanitary": "PLUMBING",
                     "dims": "DIMENSIONS", "hatch": "HATCH", "text": "TEXT"}, "block", "ft"


@building
def factory_furniture(args, rng):
    """Factory offices and a production hall, metres, with thousands of furniture polylines on
    their layers and small machine outlines drawn on the wall layer itself (shape, not name)."""
    names = {("S", 0): "Werkstatt", ("S", 1): "Halle", ("S", 2): "Lager"}
    names.update({("N", i): "Büro %d" % (1 + i) for i in range(8)})
    names["corridor"] = "Gang"
    plan = corridor_building(60.0, 14.0, 2.5, [15.0, 30.0, 15.0], [7.5] * 8, names=names)
    w = Writer(args.scale_unit or "m", 6, args.rotate)
    return plan, w, {"walls": "Wand", "doors": "Tuer", "rooms": "Raum", "names": "Raum",
                     "desk": "Einrichtung", "chair": "Stuhl", "sanitary": "Sanitaer",
                     "dims": "Bemassung", "hatch": "Schraffur", "text": "Text"}, "block", "m"


def write(name, args):
    rng = random.Random(args.seed * 7919 + sum(map(ord, name)))
    plan, w, layers, door_style, unit = BUILDINGS[name](args, rng)
    for room in plan.rooms:
        w.poly(layers["rooms"], room["ring"])
        (x0, y0), _, (x1, y1), _ = room["ring"]
        w.text(layers["names"], room["name"], ((x0 + x1) / 2 - 1.0, (y0 + y1) / 2))
    segs = wall_face_lines(plan, random.Random(args.seed), args.jitter / 1000.0,
                           open_jambs=door_style == "arc")
    if args.drop_wall is not None and segs:
        del segs[args.drop_wall % len(segs)]
    for a, b in segs:
        w.line(layers["walls"], a, b)
    draw_doors(w, plan, layers["doors"], door_style)
    per_room = 4.0 if name == "factory_furniture" else 1.0
    furniture = furnish(w, plan, rng, layers, per_room)
    if name == "factory_furniture":
        # Machines drawn on the wall layer: small closed outlines free in the hall.
        hall = next(r for r in plan.rooms if r["name"] == "Halle")
        (x0, y0), _, (x1, y1), _ = hall["ring"]
        for i in range(60):
            x = x0 + 1.0 + (i % 12) * 2.3
            y = y0 + 1.0 + (i // 12) * 2.4
            w.poly(layers["walls"], [(x, y), (x + 1.2, y), (x + 1.2, y + 0.9), (x, y + 0.9)])
    for room in plan.rooms:
        if room["name"].startswith(("WC", "Sanit")):
            sanitary(w, room, layers["sanitary"])
    xs = [p[0] for r in plan.rooms for p in r["ring"]]
    w.dim(layers["dims"], (min(xs), -0.15), (max(xs), -0.15), 1.5)
    hatch_walls(w, plan, layers["hatch"])
    w.mtext(layers["text"], "Grundriss EG\\PMaßstab 1:100", (0.0, -4.0), 0.5)
    w.doc.saveas(os.path.join(args.out, name + ".dxf"))
    truth = {
        "file": name + ".dxf",
        "unit": args.scale_unit or unit,
        "metres_per_unit": UNITS[args.scale_unit or unit][0],
        "rooms": [{"name": r["name"], "area_m2": round(
            (r["ring"][1][0] - r["ring"][0][0]) * (r["ring"][2][1] - r["ring"][1][1]), 3),
            "kind": r["kind"], "ring": [[round(v, 4) for v in q] for q in r["ring"]]}
            for r in plan.rooms],
        "regions": len(plan.rooms),
        "regions_tolerance": 0 if args.drop_wall is None else 2,
        "connected": True,
        "furniture_shapes": furniture,
        "layers": layers,
    }
    with open(os.path.join(args.out, name + ".json"), "w", encoding="utf-8") as f:
        json.dump(truth, f, indent=1, ensure_ascii=False, sort_keys=True)
        f.write("\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--only")
    ap.add_argument("--rotate", type=float, default=0.0)
    ap.add_argument("--scale-unit", choices=sorted(UNITS))
    ap.add_argument("--jitter", type=float, default=0.0)
    ap.add_argument("--drop-wall", type=int)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name in sorted(BUILDINGS):
        if args.only is None or args.only == name:
            write(name, args)


if __name__ == "__main__":
    main()
