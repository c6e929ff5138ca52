#!/usr/bin/env python3
"""Writes the blunt-impact validation decks of the pedestrian model h_ped50el (seed Table 5.4).

    python3 models/validation/make_validation.py            # writes models/validation/v_<case>.xml
    python3 models/validation/make_validation.py --check    # exit 1 if the committed decks differ
    python3 models/validation/make_validation.py --out DIR  # write the decks into DIR instead
    python3 models/validation/make_validation.py --list     # one line per case

Each deck is the pedestrian of models/h_ped50el_usr.xml (system, Human_Attachment, positioning
joints, fracture DEFINEs and STATE.JOINTs, outputs: copied from the user file as it is when the
generator runs) plus an impactor: a rigid hub on a JOINT.TRAN to the reference space, aimed
along the test's line of impact, started INITIAL_CLEARANCE clear of the first surface it will
touch, with the test's mass and speed. See models/validation/README.md for each case, its set-up
and its sources.

What the decks depend on: the model's body, surface and contact-group names and the user
file's structure. The generator also reads the geometry of the include file (body frames,
ellipsoids) to aim the hub and to compute where along its path it first touches the body; a
change of the outer surface therefore makes the committed decks stale (`--check` says so) but
not wrong in kind: the hub then starts a little nearer or farther, and compare.py measures time
from first contact anyway.

Conventions: the model frame and the reference space are parallel (Human_Attachment_ori is a
rotation about z, zero in the user file); x forward, y left, z up. The struck side is the left
(+y): a lateral impactor travels along -y, an oblique one is turned forward by its angle, i.e.
it travels along (-sin a, -cos a, 0).
"""

import importlib.util
import json
import math
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
MODELS = HERE.parent
# The joint types of the deck language (degrees of freedom, primitives), written from the joint
# table in libcore by `manikin-deckref --joint-types` (a test keeps the file current).
JOINT_TYPES = {j["element"]: j for j in json.loads((MODELS / "joint_types.json").read_text())["joint_types"]}
INC = MODELS / "h_ped50el_inc.xml"
USR = MODELS / "h_ped50el_usr.xml"

# ---------------------------------------------------------------------------- sources

SOURCES = {
    "T5.4": "seed Table 5.4 (S:6079-6161; SPEC.md 2.4): test, subjects, impactor mass and speed",
    "Viano": "Viano DC (1989) Biomechanical responses and injuries in blunt lateral impact, SAE 892432",
    "SAFER": "SAFER HBM validation catalogue (github.com/saferhbm/validation, Apache-2.0), commit "
             "c6b2675d73fa6ff0f14363f0d31c77d22a121835, validation/Viano-1989-hub-impacts: notebook "
             "SAFER_11.0/Viano-1989.ipynb and SAFER_11.0/*/main.key (set-up of the Viano tests as that "
             "catalogue simulates them)",
    "model": "modelling choice, reasoned in models/validation/README.md",
    "assumed": "set-up not given in the seed and the paper not available to us: assumed, see README",
}

# The hub: a rigid cylinder of 150 mm diameter, 23.4 kg (SAFER notebook, set-up of the Viano
# tests; Viano 1989). Modelled as a hyper-ellipsoid of degree HUB_DEGREE with semi-axes
# (HUB_DEPTH/2, radius, radius): a flat face with rounded edges (model; README "Impactor").
# SAFER's FE hub is a 60 mm disc; here the solid is HUB_DEPTH deep along its axis because
# manikin-sim stops a run when a penetration passes the thinner solid's thickness (twice its
# smallest semi-axis, sim/src/contacts.cc): with a 60 mm disc that would end a thorax impact
# long before its peak. 150 mm makes the hub's thickness its diameter, as for a cylinder.
HUB_RADIUS = 0.075       # [m] SAFER, Viano
HUB_DEPTH = 0.15         # [m] model (see above)
HUB_DEGREE = 12          # [-] model: the face recedes 0.45 mm at 60 mm and 3.5 mm at 70 mm from its centre
HUB_FRICTION = 0.3       # [-] SAFER: fs = 0.3 between impactor and HBM
INITIAL_CLEARANCE = 0.005  # [m] model: gap along the path to the first surface the hub touches
OUTPUT_STEP = "1.0E-04"  # [s] seed S:450-463: output time step >= 1e-4 s recommended
START_DISTANCE = 1.0     # [m] the path is searched from this far out (any value clear of the body)
STRUCK_SIDE = "L"


@dataclass
class Case:
    key: str              # deck v_<key>.xml
    title: str
    reference: str
    region: str
    mass: float           # [kg]
    speed: str            # [m/s] as an expression (km/h / 3.6 where the seed gives km/h)
    speed_note: str
    oblique_deg: float    # [deg] forward of pure lateral
    aim: str              # landmark key, see aim_point()
    slaves: list          # the model's contact groups the hub can touch
    window: float         # [s] of response after first contact
    window_note: str
    setup_source: str     # SOURCES keys for the set-up
    data: str = ""        # "viano" or "" (no public data found)
    notes: list = field(default_factory=list)

    @property
    def speed_value(self):
        return float(eval(self.speed, {"__builtins__": {}}))


ARMS_EXCLUDED = ("the arms are not in the contact (SAFER: contact with the HBM skin without the arms), "
                 "so the hub passes through the hanging left arm")
TORSO = ["ThoraxLateral_gmb", "AbdomenLateral_gmb"]
CASES = [
    # Viano (1989), Table 5.4 rows 5-6: pelvis, lateral, centred on the greater trochanter (SAFER).
    *[Case(f"viano_pelvis_{v}", f"Viano (1989) pelvis lateral hub impact, {v} m/s", "Viano", "pelvis", 23.4, v,
           "T5.4; SAFER", 0.0, "trochanter", ["Pelvis_gmb", f"LegUp{STRUCK_SIDE}_gmb"], w,
           f"SAFER notebook: compared over 0-{w * 1000:g} ms", "T5.4,SAFER,Viano", "viano",
           [ARMS_EXCLUDED]) for v, w in (("5.2", 0.046), ("9.8", 0.0275))],
    # Viano (1989), rows 7-9: abdomen, 30 deg oblique, 75 mm below the xiphoid (SAFER).
    *[Case(f"viano_abdomen_{v}", f"Viano (1989) abdomen oblique (30 deg) hub impact, {v} m/s", "Viano", "abdomen",
           23.4, v, "T5.4; SAFER", 30.0, "xiphoid-75", ["AbdomenLateral_gmb", "ThoraxLateral_gmb", "Pelvis_gmb"],
           0.060, "SAFER notebook: compared over 0-60 ms", "T5.4,SAFER,Viano", "viano", [ARMS_EXCLUDED])
      for v in ("4.8", "6.8", "9.4")],
    # Viano (1989), rows 12-14: thorax, 30 deg oblique, at the xiphoid (SAFER). The seed lists
    # 4.3 / 6.7 / 9.3 m/s; the catalogue's data files are named 4.4 / 6.5 / 9.5 m/s, the speeds
    # used here so that model and data are the same condition.
    *[Case(f"viano_thorax_{v}", f"Viano (1989) thorax oblique (30 deg) hub impact, {v} m/s", "Viano", "thorax", 23.4,
           v, f"SAFER data files (seed T5.4: {s} m/s)", 30.0, "xiphoid", list(TORSO), 0.060,
           "SAFER notebook: compared over 0-60 ms", "T5.4,SAFER,Viano", "viano", [ARMS_EXCLUDED])
      for v, s in (("4.4", "4.3"), ("6.5", "6.7"), ("9.5", "9.3"))],
    # Bouquet (1994), rows 3-4: pelvis lateral, 23.4 kg. Impact location as Viano's (assumed).
    *[Case(f"bouquet_pelvis_{v}", f"Bouquet (1994) pelvis lateral impact, {v} m/s", "Bouquet (1994)", "pelvis", 23.4,
           v, "T5.4", 0.0, "trochanter", ["Pelvis_gmb", f"LegUp{STRUCK_SIDE}_gmb"], 0.050, "model",
           "T5.4,assumed", "", ["hub and impact location assumed as in Viano's pelvis tests", ARMS_EXCLUDED])
      for v in ("3.4", "6.6")],
    # Talantikite (1998), rows 10-11: thorax lateral, 12 kg at 5.3-8.5 m/s and 16 kg at 5.7-7.2 m/s:
    # one deck at each end of each range. Impact at the xiphoid level (assumed).
    *[Case(f"talantikite_thorax_{m}kg_{v}", f"Talantikite (1998) thorax lateral impact, {m} kg, {v} m/s",
           "Talantikite (1998)", "thorax", float(m), v, f"T5.4 (range {r} m/s: this end)", 0.0, "xiphoid",
           list(TORSO), 0.060, "model", "T5.4,assumed", "",
           ["hub geometry and impact height assumed (Viano's hub, xiphoid level)", ARMS_EXCLUDED])
      for m, v, r in (("12", "5.3", "5.3-8.5"), ("12", "8.5", "5.3-8.5"), ("16", "5.7", "5.7-7.2"),
                      ("16", "7.2", "5.7-7.2"))],
    # Meyer (1994), row 15: shoulder lateral, 23.4 kg, 5.5 m/s, at the shoulder joint (assumed).
    # Row 16 (static) is not an impact and has no deck.
    Case("meyer_shoulder_5.5", "Meyer (1994) shoulder lateral impact, 5.5 m/s", "Meyer (1994)", "shoulder", 23.4,
         "5.5", "T5.4", 0.0, "shoulder", ["Shoulders_gmb", f"ArmUp{STRUCK_SIDE}_gmb", "ThoraxLateral_gmb"], 0.060,
         "model", "T5.4,assumed", "", ["hub geometry and impact location assumed (Viano's hub, centred on the "
                                        "glenohumeral joint); here the upper arm is in the contact"]),
    # Kajzer et al. (1990), row 1: leg shear, 40 kg, 15 and 20 km/h; Kajzer et al. (1993), row 2:
    # leg bending, 40 kg, 16 and 20 km/h. Impact on the proximal tibia (shear) and the distal tibia
    # (bending), assumed.
    *[Case(f"kajzer_shear_{k}kph", f"Kajzer et al. (1990) leg shear impact, 40 kg, {k} km/h",
           "Kajzer et al. (1990); Yang et al. (1995)", "leg", 40.0, f"{k}/3.6", f"T5.4: {k} km/h", 0.0,
           "proximal_tibia", [f"LegLow{STRUCK_SIDE}_gmb", f"LegUp{STRUCK_SIDE}_gmb"], 0.050, "model",
           "T5.4,assumed", "", ["impactor face and impact location assumed: the Viano hub, centred one hub radius "
                                "below the knee joint centre (face from the joint line down the tibia)"])
      for k in ("15", "20")],
    *[Case(f"kajzer_bending_{k}kph", f"Kajzer et al. (1993) leg bending impact, 40 kg, {k} km/h",
           "Kajzer et al. (1993); Yang et al. (1995)", "leg", 40.0, f"{k}/3.6", f"T5.4: {k} km/h", 0.0,
           "distal_tibia", [f"LegLow{STRUCK_SIDE}_gmb", f"Shoe{STRUCK_SIDE}_gmb"], 0.050, "model",
           "T5.4,assumed", "", ["impactor face and impact location assumed: the Viano hub, centred one hub radius "
                                "above the ankle joint centre"])
      for k in ("16", "20")],
]

# ---------------------------------------------------------------------------- small linear algebra


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def add(u, v):
    return [a + b for a, b in zip(u, v)]


def sub(u, v):
    return [a - b for a, b in zip(u, v)]


def scale(s, v):
    return [s * a for a in v]


def dot(u, v):
    return sum(a * b for a, b in zip(u, v))


def rot(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    return {"X": [[1, 0, 0], [0, c, -s], [0, s, c]], "Y": [[c, 0, s], [0, 1, 0], [-s, 0, c]],
            "Z": [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[axis]


IDENTITY = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]

# ---------------------------------------------------------------------------- reading the model


class ModelError(Exception):
    pass


def number_list(text, what):
    """The numbers of an attribute value. The model files write plain numbers; simple arithmetic
    with pi is accepted too; DEFINE references are not (the generator has no deck evaluator)."""
    if "#" in text:
        raise ModelError(f"{what}: '{text}' uses a DEFINE; the generator reads plain numbers only")
    out = []
    for tok in text.split():
        try:
            out.append(float(tok))
        except ValueError:
            if not all(ch in "0123456789.eE+-*/()^ pi" for ch in tok):
                raise ModelError(f"{what}: cannot read '{tok}'")
            out.append(float(eval(tok.replace("^", "**"), {"__builtins__": {}, "pi": math.pi, "PI": math.pi})))
    return out


def parse(path):
    parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
    try:
        return ET.parse(path, parser).getroot()
    except (OSError, ET.ParseError) as e:
        raise ModelError(f"{path}: {e}")


class Geometry:
    """Body frames, ellipsoids and groups of the model in the posture the user file sets, in
    reference-space coordinates."""

    def __init__(self, usr_root, inc_root):
        system = usr_root.find("SYSTEM.MODEL")
        if system is None:
            raise ModelError(f"{USR}: no SYSTEM.MODEL")
        self.system = system
        self.orients = {}
        for root in (system, inc_root):
            for o in root.iter("ORIENTATION.SUCCESSIVE_ROT"):
                r = IDENTITY
                for k in (1, 2, 3):
                    ang = o.get(f"R{k}")
                    if ang is not None:
                        default_axis = "XYZ"[k - 1]
                        r = matmul(r, rot(o.get(f"AXIS_{k}", default_axis), number_list(ang, o.get("NAME"))[0]))
                self.orients[o.get("NAME")] = r
        self.crdsys = {}
        for c in system.iter("CRDSYS_OBJECT.REF"):
            self.crdsys[c.get("NAME")] = (number_list(c.get("POS", "0 0 0"), c.get("NAME")),
                                          self.orients.get(c.get("ORIENT"), IDENTITY))
        self.joint_pos = {j.get("JOINT"): j for j in system.iter("INITIAL.JOINT_POS")}
        self.bodies = {b.get("NAME"): b for b in inc_root.iter("BODY.RIGID")}
        joints = [j for j in inc_root if isinstance(j.tag, str) and j.tag.startswith("JOINT.")]
        self.pose = {}  # body -> (p_W, R_W)
        pending = list(joints)
        while pending:
            progressed = False
            for j in list(pending):
                parent = j.find("CRDSYS_OBJECT_1.MB")
                if parent is not None and parent.get("BODY") not in self.pose:
                    continue
                self.pose[j.find("CRDSYS_OBJECT_2.MB").get("BODY")] = self._child_pose(j)
                pending.remove(j)
                progressed = True
            if not progressed:
                raise ModelError(f"{INC}: joints without a placed parent: {[j.get('NAME') for j in pending]}")
        self.ellipsoids = {}
        for e in inc_root.iter("SURFACE.ELLIPSOID"):
            c = e.find("CRDSYS_OBJECT_1.MB")
            p, r = self.pose[c.get("BODY")]
            pos = number_list(c.get("POS", "0 0 0"), e.get("NAME"))
            self.ellipsoids[e.get("NAME")] = dict(
                centre=add(p, matvec(r, pos)), R=matmul(r, self.orients.get(c.get("ORIENT"), IDENTITY)),
                axes=number_list(e.get("SEMI_AXIS"), e.get("NAME")),
                degree=number_list(e.get("DEGREE", "2"), e.get("NAME"))[0], char=e.get("CHAR"), body=c.get("BODY"))
        self.planes = {p.get("NAME") for p in inc_root.iter("SURFACE.PLANE")}
        self.groups = {g.get("NAME"): g.get("SURFACE_LIST").split() for g in inc_root.iter("GROUP_MB")}

    def _frame1(self, j):
        """(p_W, R_W) of a joint's frame 1."""
        ref = j.find("CRDSYS_OBJECT_1.REF")
        if ref is not None:
            p0, r0 = self.crdsys.get(ref.get("CRDSYS_REF"), ([0, 0, 0], IDENTITY)) if ref.get("CRDSYS_REF") \
                else ([0, 0, 0], IDENTITY)
            if ref.get("CRDSYS_REF") and ref.get("CRDSYS_REF") not in self.crdsys:
                raise ModelError(f"joint {j.get('NAME')}: coordinate system {ref.get('CRDSYS_REF')} is not in {USR}")
            pos = number_list(ref.get("POS", "0 0 0"), j.get("NAME"))
            return add(p0, matvec(r0, pos)), matmul(r0, self.orients.get(ref.get("ORIENT"), IDENTITY))
        mb = j.find("CRDSYS_OBJECT_1.MB")
        p, r = self.pose[mb.get("BODY")]
        pos = number_list(mb.get("POS", "0 0 0"), j.get("NAME"))
        return add(p, matvec(r, pos)), matmul(r, self.orients.get(mb.get("ORIENT"), IDENTITY))

    def _child_pose(self, j):
        p1, r1 = self._frame1(j)
        ip = self.joint_pos.get(j.get("NAME"))
        val = {k: (number_list(ip.get(k), j.get("NAME"))[0] if ip is not None and ip.get(k) is not None else 0.0)
               for k in ("D1", "D2", "D3", "R1", "R2", "R3")}
        if ip is not None and ip.get("ORIENT"):
            raise ModelError(f"INITIAL.JOINT_POS of {j.get('NAME')}: ORIENT is not read by the generator")
        # frame 1 moved by the joint's primitives (joint_types.json), in the order the motion is applied
        d, r = [0.0, 0.0, 0.0], IDENTITY
        for prim in JOINT_TYPES[j.tag]["primitives"]:
            kind, dofs = prim["primitive"], prim["dofs"]
            step_d, step_r = [0.0, 0.0, 0.0], IDENTITY
            if kind in ("FREE", "SPHERICAL"):  # translations (FREE) in the input frame, then R1 R2 R3
                rots = [val[k] for k in dofs if k.startswith("R")]
                step_r = matmul(matmul(rot("X", rots[0]), rot("Y", rots[1])), rot("Z", rots[2]))
                step_d = [val[k] for k in dofs if k.startswith("D")] or step_d
            elif kind.startswith("REVOLUTE_"):
                step_r = rot(kind[-1], val[dofs[0]])
            elif kind.startswith("PRISMATIC_"):
                step_d["XYZ".index(kind[-1])] = val[dofs[0]]
            d, r = add(d, matvec(r, step_d)), matmul(r, step_r)
        # frame 2 = frame 1 moved by the joint; the body follows from frame 2's place on it
        p2, r2 = add(p1, matvec(r1, d)), matmul(r1, r)
        c2 = j.find("CRDSYS_OBJECT_2.MB")
        o2 = self.orients.get(c2.get("ORIENT"), IDENTITY)
        rb = matmul(r2, transpose(o2))
        pb = sub(p2, matvec(rb, number_list(c2.get("POS", "0 0 0"), j.get("NAME"))))
        return pb, rb

    def origin(self, body):
        return self.pose[body][0]

    def cog(self, body):
        p, r = self.pose[body]
        return add(p, matvec(r, number_list(self.bodies[body].get("CENTRE_OF_GRAVITY", "0 0 0"), body)))

    def surfaces_of(self, groups):
        out = []
        for g in groups:
            if g not in self.groups:
                raise ModelError(f"{INC}: no contact group {g}")
            for s in self.groups[g]:
                if s in self.groups:
                    out += self.surfaces_of([s])
                elif s not in out:
                    out.append(s)
        return out


# ---------------------------------------------------------------------------- first contact

def support(ell, u):
    """max over the hyper-ellipsoid of u.x (docs/theory/contacts.md, support point)."""
    d = matvec(transpose(ell["R"]), u)
    n = ell["degree"]
    w = [a * x for a, x in zip(ell["axes"], d)]
    if n == 2:
        h = math.sqrt(sum(x * x for x in w))
    else:
        q = n / (n - 1)
        m = max(abs(x) for x in w)
        h = 0.0 if m == 0 else m * sum((abs(x) / m) ** q for x in w) ** (1 / q)
    return h + dot(u, ell["centre"])


def _fibonacci(n):
    g = math.pi * (3 - math.sqrt(5))
    for i in range(n):
        z = 1 - 2 * (i + 0.5) / n
        r = math.sqrt(1 - z * z)
        yield [r * math.cos(g * i), r * math.sin(g * i), z]


def _normalise(v):
    n = math.sqrt(dot(v, v))
    return [x / n for x in v]


def first_contact(hub, target, d):
    """Travel s of the hub along the unit vector d until it first touches `target`, or None if its
    path misses. The solids overlap when phi(u) = H_hub(u) + H_target(-u) >= 0 for every unit u
    (separating axis); moving the hub by s d adds s (u.d), so the first touch is
    s = max over u.d > 0 of -phi(u) / (u.d)."""
    def g(u):
        ud = dot(u, d)
        if ud <= 1e-9:
            return -math.inf
        return -(support(hub, u) + support(target, scale(-1, u))) / ud
    best = sorted(((g(u), u) for u in _fibonacci(3000)), key=lambda t: -t[0])[:4]
    results = []
    for val, u in best:
        step = 0.05
        while step > 1e-9:
            t1 = _normalise([u[1], -u[0], 0]) if abs(u[2]) < 0.9 else _normalise([0, u[2], -u[1]])
            t2 = [u[1] * t1[2] - u[2] * t1[1], u[2] * t1[0] - u[0] * t1[2], u[0] * t1[1] - u[1] * t1[0]]
            improved = False
            for a, b in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)):
                v = _normalise(add(u, add(scale(a * step, t1), scale(b * step, t2))))
                gv = g(v)
                if gv > val:
                    val, u, improved = gv, v, True
                    break
            if not improved:
                step *= 0.5
        results.append((val, u))
    val, u = max(results, key=lambda t: t[0])
    # A maximum at a direction nearly perpendicular to d is a separating axis the motion never
    # closes: the path misses the surface.
    if dot(u, d) < 0.02 or not math.isfinite(val):
        return None
    return val


# ---------------------------------------------------------------------------- aiming

def aim_point(geo, case):
    """(point on the line of impact [m, reference space], note): the line is horizontal, in the
    direction of travel, through this point."""
    s = STRUCK_SIDE
    if case.aim == "trochanter":
        p = geo.origin(f"LegUp1{s}_bod")
        return [p[0], 0.0, p[2]], ("the greater trochanter (SAFER: impactor centred on it), taken at the height and "
                                   f"x of the hip joint centre (origin of LegUp1{s}_bod): the trochanter's tip lies "
                                   "about level with the femoral head centre (model)")
    if case.aim in ("xiphoid", "xiphoid-75"):
        z = geo.origin("TorsoUp_bod")[2]
        c = geo.cog("Ribs_bod")
        below = 0.075 if case.aim == "xiphoid-75" else 0.0
        what = "75 mm below the xiphoid (SAFER)" if below else "the xiphoid level (SAFER: centre of the impactor " \
                                                               "aligned with the xiphoid process)"
        return [c[0], 0.0, z - below], (f"{what}; the xiphoid is the origin of TorsoUp_bod (make_model.py: "
                                        "LumbarUp-TorsoUp_jnt at de Leva's XYPH); the line passes through the "
                                        "vertical through the centre of gravity of Ribs_bod (SAFER rotates the "
                                        "impactor about the thorax CG, main.key)")
    if case.aim == "shoulder":
        p = geo.origin(f"ArmUp{s}_bod")
        return [p[0], 0.0, p[2]], f"the glenohumeral joint centre (origin of ArmUp{s}_bod) (assumed)"
    if case.aim == "proximal_tibia":
        p = geo.origin(f"LegLow1{s}_bod")
        return [p[0], p[1], p[2] - HUB_RADIUS], (f"one hub radius below the knee joint centre (origin of "
                                                 f"LegLow1{s}_bod) (assumed)")
    if case.aim == "distal_tibia":
        p = geo.origin(f"Foot{s}_bod")
        return [p[0], p[1], p[2] + HUB_RADIUS], (f"one hub radius above the ankle joint centre (origin of "
                                                 f"Foot{s}_bod) (assumed)")
    raise KeyError(case.aim)


def direction(case):
    a = math.radians(case.oblique_deg)
    return [-math.sin(a), -math.cos(a), 0.0]


def hub_start(geo, case):
    """(start centre, first surface, the aim note, per-surface first-contact travels)."""
    d = direction(case)
    aim, note = aim_point(geo, case)
    p0 = sub(aim, scale(START_DISTANCE, d))
    # the hub's axes: x along d, y horizontal, z up (Hub_ori is a rotation about z)
    yaw = math.atan2(d[1], d[0])
    hub = dict(centre=p0, R=rot("Z", yaw), axes=[HUB_DEPTH / 2, HUB_RADIUS, HUB_RADIUS], degree=HUB_DEGREE)
    travels = {}
    for sname in geo.surfaces_of(case.slaves):
        if sname in geo.planes:
            continue  # the hub never meets the inner-sole planes from outside
        s = first_contact(hub, geo.ellipsoids[sname], d)
        if s is not None:
            travels[sname] = s
    if not travels:
        raise ModelError(f"{case.key}: the hub's path misses every surface of {' '.join(case.slaves)}")
    first = min(travels, key=travels.get)
    start = add(p0, scale(travels[first] - INITIAL_CLEARANCE, d))
    return start, first, note, travels


# ---------------------------------------------------------------------------- writing

def num(v):
    """A number to the micrometre (m) or millionth, without trailing zeros."""
    v = 0.0 if abs(v) < 5e-7 else v
    return f"{v:.6f}".rstrip("0").rstrip(".")


def vec(v):
    return " ".join(num(x) for x in v)


_spec = importlib.util.spec_from_file_location("make_model", Path(__file__).resolve().parent.parent / "h_ped50el" /
                                               "make_model.py")
_mm = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_mm)


class Writer(_mm.Writer):
    """The model generator's writer, with attribute escaping, wrapped comments and copies
    of user-file elements."""

    def open(self, tag, attrs=(), depth=1, close=False):
        super().open(tag, [(k, escape(str(v))) for k, v in attrs], depth, close)

    def comment(self, text, depth=1):
        pad = "   " * depth
        body = text.replace("--", "-")  # "--" may not appear inside an XML comment
        if "\n" not in body and len(pad) + len(body) + 9 > 100:
            body = wrap(body, 96 - len(pad))
        if "\n" in body:
            self.lines.append(f"{pad}<!--")
            for ln in body.splitlines():
                self.lines.append(f"{pad}  {ln}" if ln else "")
            self.lines.append(f"{pad}-->")
        else:
            self.lines.append(f"{pad}<!-- {body} -->")

    def copy(self, e, depth, rename=None):
        """An element of the user file, as written there (attribute order kept)."""
        if e.tag is ET.Comment:
            self.comment(e.text.strip(), depth)
            return
        attrs = [(k, rename(e, k, v) if rename else v) for k, v in e.attrib.items()]
        kids = list(e)
        if not kids:
            self.empty(e.tag, attrs, depth)
            return
        self.open(e.tag, attrs, depth)
        for k in kids:
            self.copy(k, depth + 1, rename)
        self.close(e.tag, depth)


def escape(s):
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def wrap(text, width=92, indent=""):
    words, lines, cur = text.split(), [], ""
    for w in words:
        if cur and len(cur) + 1 + len(w) > width:
            lines.append(indent + cur)
            cur = w
        else:
            cur = f"{cur} {w}" if cur else w
    if cur:
        lines.append(indent + cur)
    return "\n".join(lines)


def deck(case, geo, usr_root):
    d = direction(case)
    start, first, aim_note, travels = hub_start(geo, case)
    delay = INITIAL_CLEARANCE / case.speed_value
    t_end = math.ceil((delay + case.window) * 1000 - 1e-9) / 1000
    analysis = usr_root.find("CONTROL_ANALYSIS.TIME")
    step = analysis.get("TIME_STEP")
    method = analysis.get("INT_MTH", "EULER")
    system_name = geo.system.get("NAME")
    slaves_missing_char = [s for s in geo.surfaces_of(case.slaves) if s in geo.ellipsoids and
                           not geo.ellipsoids[s]["char"]]

    w = Writer()
    w.lines.append('<?xml version="1.0" encoding="UTF-8" standalone="no"?>')
    w.lines.append('<!DOCTYPE MADYMO SYSTEM "mtd_3d.dtd">')
    head = [f"Validation deck v_{case.key}: {case.title}.",
            f"Test: {SOURCES.get(case.reference, case.reference)}; seed Table 5.4 (models/h_ped50el/SPEC.md 2.4).",
            "Generated by models/validation/make_validation.py from models/h_ped50el_usr.xml (copied: the "
            "pedestrian system, Human_Attachment, positioning, fracture) and the geometry of "
            "models/h_ped50el_inc.xml (to aim the hub); edit the generator, not this file. Set-up, sources "
            "and the choices made: models/validation/README.md.",
            f"Subject: the pedestrian in the user file's posture, free-floating, no gravity (model; SAFER: "
            f"no gravity in its Viano simulations): the impact lasts about {case.window * 1000:g} ms.",
            f"Impactor: {case.mass:g} kg at {case.speed} m/s (speed: {case.speed_note}), a rigid hub of "
            f"{2 * HUB_RADIUS * 1000:g} mm diameter ({HUB_DEPTH * 1000:g} mm deep solid) on a JOINT.TRAN "
            f"along the line of impact, "
            + ("travelling along -y (pure lateral, struck side left)" if case.oblique_deg == 0 else
               f"turned {case.oblique_deg:g} deg forward of pure lateral (from the left side and the front)")
            + f". Aimed at {aim_note}.",
            f"First contact: {first}, after {INITIAL_CLEARANCE * 1000:g} mm of travel ({delay * 1000:.2f} ms).",
            "Run: manikin-sim models/validation/v_" + case.key + ".xml -o build/validation/v_" + case.key +
            "; the hub's signals are in hub.*.csv (lac: acceleration in hub axes, x = travel; jps/jvl: D1 travel "
            "and speed; cntfrc: contact force on the body; frc: guide reaction). "
            "Compare: python3 models/validation/compare.py build/validation build/validation/report."]
    head += [f"Note: {n}." for n in case.notes]
    if slaves_missing_char:
        head.append("NOT RUNNABLE YET: the contact uses the model's characteristics (CONTACT_TYPE SLAVE), and these "
                    "surfaces have no CHAR in the include file: " + " ".join(slaves_missing_char) + ".")
    w.lines.append("<!--\n" + "\n\n".join(wrap(h, 92, "  ") for h in head) + "\n-->")
    w.lines.append('<MADYMO\n   RELEASE="R7.6"\n   >')
    w.lines.append("   <RUNID>\n<![CDATA[" + f"v_{case.key}: {case.title}" + "]]>\n   </RUNID>")
    w.open("CONTROL_ANALYSIS.TIME", [("TIME_START", "0"), ("TIME_END", "#EndTime"), ("TIME_STEP", step),
                                     ("INT_MTH", method)])
    w.comment(f"Time step and method as in the user file. End: first contact ({delay * 1000:.2f} ms) plus "
              f"{case.window * 1000:g} ms of response ({case.window_note}), rounded up to 1 ms. "
              "manikin-sim's end-time option overrides it (docs/tools/manikin-sim.md)", 2)
    w.empty("DEFINE", [("VAR_NAME", "EndTime"), ("VALUE", num(t_end))], 2)
    w.close("CONTROL_ANALYSIS.TIME")

    # Output: the user file's lists, and the hub's signals in their own files (hub.*.csv).
    w.open("CONTROL_OUTPUT", [("TIME_STEP", OUTPUT_STEP), ("TIME_STEP_ANI", "1.0E-03")])
    for e in usr_root.find("CONTROL_OUTPUT"):
        w.copy(e, 2)
    w.comment("The impactor's signals (compare.py reads these files)", 2)
    w.empty("TIME_HISTORY_MB", [("NAME", "Hub_thm"), ("FILENAME", "hub"),
                                ("BODY_OUTPUT_LIST", "/Impactor/Hub_lac /Impactor/Hub_lps"),
                                ("JOINT_CONSTRAINT_OUTPUT_LIST", "/Impactor/Hub_frc"),
                                ("JOINT_DOF_OUTPUT_LIST", "/Impactor/Hub_jps /Impactor/Hub_jvl")], 2)
    w.empty("TIME_HISTORY_CONTACT", [("NAME", "Hub_thc"), ("FILENAME", "hub"), ("CONTACT_OUTPUT_LIST", "Hub_cnt")], 2)
    w.close("CONTROL_OUTPUT")

    # The pedestrian: the user file's system, element by element, with the include path made
    # relative to this folder.
    def rename(e, k, v):
        return "../h_ped50el_inc.xml" if e.tag == "INCLUDE" and k == "FILE" else v
    w.comment("The pedestrian: models/h_ped50el_usr.xml's system as it stands, with the include path "
              "from this folder")
    w.copy(geo.system, 1, rename)

    # The impactor.
    w.open("SYSTEM.MODEL", [("ID", 2), ("NAME", "Impactor")])
    w.comment(f"Mass {case.mass:g} kg and speed: {case.speed_note}. Radius of the hub: SAFER notebook (Viano's hub). "
              "Depth along the axis and degree: model (a flat face with rounded edges; the depth keeps the solver's "
              "pass-through check clear, make_validation.py). Oblique angle: forward of pure lateral", 2)
    w.empty("DEFINE", [("VAR_NAME", "HubMass"), ("VALUE", num(case.mass))], 2)
    w.empty("DEFINE", [("VAR_NAME", "HubSpeed"), ("VALUE", case.speed)], 2)
    w.empty("DEFINE", [("VAR_NAME", "HubRadius"), ("VALUE", num(HUB_RADIUS))], 2)
    w.empty("DEFINE", [("VAR_NAME", "HubDepth"), ("VALUE", num(HUB_DEPTH))], 2)
    w.empty("DEFINE", [("VAR_NAME", "HubDegree"), ("VALUE", num(HUB_DEGREE))], 2)
    w.empty("DEFINE", [("VAR_NAME", "HubOblique"), ("VALUE", f"{case.oblique_deg:g}*pi/180")], 2)
    w.comment("A solid cylinder's inertia (it does not matter on a TRAN joint); x is the hub's axis", 2)
    w.empty("BODY.RIGID", [("ID", 1), ("NAME", "Hub_bod"), ("MASS", "#HubMass"), ("CENTRE_OF_GRAVITY", "0 0 0"),
                           ("INERTIA", "#HubMass*#HubRadius^2/2 #HubMass*(3*#HubRadius^2+#HubDepth^2)/12 "
                                       "#HubMass*(3*#HubRadius^2+#HubDepth^2)/12 0 0 0")], 2)
    w.comment("x along the line of travel: -y turned forward (towards -x) by the oblique angle", 2)
    w.empty("ORIENTATION.SUCCESSIVE_ROT", [("ID", 1), ("NAME", "Hub_ori"), ("AXIS_1", "Z"),
                                           ("R1", "-pi/2-#HubOblique")], 2)
    w.comment(f"The hub's centre at the start: on the line of impact through ({vec(aim_point(geo, case)[0])}), "
              f"{INITIAL_CLEARANCE * 1000:g} mm of travel before it touches {first} (make_validation.py computes "
              "the first touch from the include file's ellipsoids)", 2)
    w.open("JOINT.TRAN", [("ID", 1), ("NAME", "Hub_jnt")], 2)
    w.empty("CRDSYS_OBJECT_1.REF", [("POS", vec(start)), ("ORIENT", "Hub_ori")], 3)
    w.empty("CRDSYS_OBJECT_2.MB", [("BODY", "Hub_bod"), ("POS", "0 0 0")], 3)
    w.close("JOINT.TRAN", 2)
    w.empty("INITIAL.JOINT_VEL", [("JOINT", "Hub_jnt"), ("V1", "#HubSpeed")], 2)
    w.open("SURFACE.ELLIPSOID", [("ID", 1), ("NAME", "Hub_ell"), ("SEMI_AXIS", "#HubDepth/2 #HubRadius #HubRadius"),
                                 ("DEGREE", "#HubDegree")], 2)
    w.empty("CRDSYS_OBJECT_1.MB", [("BODY", "Hub_bod"), ("POS", "0 0 0")], 3)
    w.close("SURFACE.ELLIPSOID", 2)
    w.empty("GROUP_MB", [("ID", 1), ("NAME", "Hub_gmb"), ("SURFACE_LIST", "Hub_ell")], 2)
    w.open("OUTPUT_BODY", [("NAME", "Hub_lac"), ("SIGNAL_TYPE", "LIN_ACC"), ("CRDSYS", "OBJECT_1")], 2)
    w.empty("CRDSYS_OBJECT_1.MB", [("BODY", "Hub_bod"), ("POS", "0 0 0")], 3)
    w.close("OUTPUT_BODY", 2)
    w.open("OUTPUT_BODY", [("NAME", "Hub_lps"), ("SIGNAL_TYPE", "LIN_POS"), ("CRDSYS", "REF_SPACE")], 2)
    w.empty("CRDSYS_OBJECT_1.MB", [("BODY", "Hub_bod"), ("POS", "0 0 0")], 3)
    w.close("OUTPUT_BODY", 2)
    w.empty("OUTPUT_JOINT_DOF", [("NAME", "Hub_jps"), ("SIGNAL_TYPE", "POS"), ("JOINT_LIST", "Hub_jnt")], 2)
    w.empty("OUTPUT_JOINT_DOF", [("NAME", "Hub_jvl"), ("SIGNAL_TYPE", "VEL"), ("JOINT_LIST", "Hub_jnt")], 2)
    w.empty("OUTPUT_JOINT_CONSTRAINT", [("NAME", "Hub_frc"), ("JOINT", "Hub_jnt"), ("SIGNAL_TYPE", "FORCE")], 2)
    w.close("SYSTEM.MODEL")

    # The contact: the hub against the model's contact groups, with the model's characteristics.
    w.comment(f"Hub against {' '.join(case.slaves)}: the force comes from the model's characteristics "
              f"(CONTACT_TYPE SLAVE); friction {HUB_FRICTION:g} as SAFER (fs). "
              + ("Arms left out as SAFER does" if case.region in ("pelvis", "abdomen", "thorax") else
                 "Groups the hub reaches at this location"))
    w.open("CONTACT.MB_MB", [("ID", 1), ("NAME", "Hub-Body"), ("MASTER_SURFACE", "/Impactor/Hub_gmb"),
                             ("SLAVE_SURFACE", " ".join(f"/{system_name}/{g}" for g in case.slaves)),
                             ("FRIC_COEF", num(HUB_FRICTION))])
    w.empty("CONTACT_FORCE.CHAR", [("CONTACT_TYPE", "SLAVE")], 2)
    w.close("CONTACT.MB_MB")
    w.empty("OUTPUT_CONTACT", [("NAME", "Hub_cnt"), ("CONTACT_LIST", "Hub-Body"), ("SUM", "ON")])
    w.lines.append("</MADYMO>")
    return "\n".join(w.lines) + "\n", slaves_missing_char


def build(out_dir=HERE):
    usr_root, inc_root = parse(USR), parse(INC)
    geo = Geometry(usr_root, inc_root)
    decks, warnings = {}, []
    for case in CASES:
        text, missing = deck(case, geo, usr_root)
        decks[Path(out_dir) / f"v_{case.key}.xml"] = text
        if missing:
            warnings.append(f"v_{case.key}.xml: no CHAR on {' '.join(missing)} (the deck is rejected until the "
                            "model's contact characteristics are in)")
    return decks, warnings


def main(argv):
    if "--list" in argv:
        for c in CASES:
            print(f"v_{c.key}.xml  {c.title}  [{c.region}; data: {c.data or 'none'}]")
        return 0
    out_dir = Path(argv[argv.index("--out") + 1]) if "--out" in argv else HERE
    try:
        decks, warnings = build(out_dir)
    except ModelError as e:
        print(f"make_validation.py: error: {e}", file=sys.stderr)
        return 2
    for wmsg in dict.fromkeys(warnings):
        print(f"make_validation.py: warning: {wmsg}", file=sys.stderr)
    if "--check" in argv:
        stale = [p.name for p, text in decks.items() if not p.exists() or p.read_text() != text]
        extra = sorted(p.name for p in Path(out_dir).glob("v_*.xml") if p not in decks)
        if stale or extra:
            msg = []
            if stale:
                msg.append("out of date: " + ", ".join(stale))
            if extra:
                msg.append("not written by the generator: " + ", ".join(extra))
            print("make_validation.py: " + "; ".join(msg) + " (run models/validation/make_validation.py)")
            return 1
        print(f"make_validation.py: the {len(decks)} committed decks are what the generator writes")
        return 0
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    for p, text in decks.items():
        p.write_text(text)
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
