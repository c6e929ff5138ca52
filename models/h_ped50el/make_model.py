#!/usr/bin/env python3
"""Builds the ellipsoid mid-size male pedestrian model (issue 4) from stated sources.

    python3 models/h_ped50el/make_model.py            # writes models/h_ped50el_{inc,usr}.xml
    python3 models/h_ped50el/make_model.py --check    # exit 1 if the committed files differ

Every number below carries the key of its source (SOURCES). The model is written in the
reference posture (seed S:6248-6251): standing erect, every joint at zero, all body frames
parallel to the model frame (x forward, y left, z up) with their origins at the joint
that carries them. The model frame's origin is on the floor, below the mid-point of the
hip joint centres; the user file places `Human_Attachment` there.

Sections: bodies (masses, centres of gravity, inertias), joints, locks, positioning
joints, outer surface, fracture switches, restraints, contacts, outputs and injury
criteria (SPEC.md is the working specification).
"""

import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
MODELS = HERE.parent
# The joint types of the deck language (degrees of freedom, primitives), written from the joint
# table in libcore by `manikin-deckref --joint-types` (a test keeps the file current).
JOINT_TYPES = {j["element"]: j for j in json.loads((MODELS / "joint_types.json").read_text())["joint_types"]}

SOURCES = {
    "T5.1": "seed Table 5.1, mid-size male: stature 1.74 m, weight 75.7 kg",
    "deLeva": "de Leva P. (1996) J Biomech 29(9):1223-1230, Table 4 (males): segment lengths, "
              "mass %, CoM %, radii of gyration %",
    "DC": "Drillis R, Contini R (1966) Body segment parameters, NYU TR 1166-03, as reproduced in "
          "Winter DA, Biomechanics and Motor Control of Human Movement, Fig. 4.1: ankle height "
          "0.039 H, shoulder (glenohumeral) height 0.818 H",
    "GEBOD": "GEBOD 50th-percentile adult male (ATB B.2/B.3 cards, reference/anthropometry): "
             "neck/head mass ratio, head CG above the head pivot, shoulder joint spacing",
    "RienerEdrich1999": "Riener R, Edrich T (1999) Identification of passive elastic joint moments in the lower "
                        "extremities. J Biomech 32:539-544: hip, knee, ankle double-exponential fits (as quoted in "
                        "public code; notes: passive_joint_sources.md)",
    "joint_rom": "typical adult ranges of motion, reference/anthropometry/joint_rom_reference.csv",
    "GEBOD-B4": "GEBOD 50th male joint cards B.4/B.5: stop angles, stop coefficients, viscous coefficient",
    "Demetropoulos1998": "Demetropoulos CK et al. (1998) SAE 983160: T12-L5 dynamic bending, shear, axial",
    "Yamamoto1989": "Yamamoto I et al. (1989) Spine 14(11):1256-60: lumbar axial rotation",
    "Panjabi2001": "Panjabi MM et al. (2001) Spine 26(24):2692-2700: cervical rotations at 1 N*m",
    "Kerrigan2003": "Kerrigan JR et al. (2003) SAE 2003-01-0895: knee, femur, tibia failure moments",
    "LLMS": "lower-limb model study: knee ligament failure at about 16 deg bending",
    "ReillyBurstein1975": "Reilly DT, Burstein AH (1975) J Biomech 8:393: cortical bone E and G",
    "seed": "the seed manual, chapter 5, cited by line as S:n",
    "EEVC": "EEVC knee shear 4 kN at 6 mm, as quoted by the seed (S:5854-5858)",
    "Kroell1971": "Kroell CK et al. (1971) SAE 710851: thorax force-deflection (reference/validation)",
    "Viano1989": "Viano DC (1989) SAE 892432: lateral hub impacts (SAFER catalogue)",
    "model": "modelling choice, reasoned in models/h_ped50el/README.md",
}

# ---------------------------------------------------------------------------- anthropometry

H = 1.74          # [m] stature (T5.1)
MASS = 75.7       # [kg] body weight, shoes included (T5.1; README: what the weight covers)
K = H / 1.741     # [-] de Leva's male reference subject stands 1741 mm (deLeva)

# de Leva (1996) Table 4, males: length [mm], mass [% body mass], CoM [% from the first
# end point], radii of gyration [% length] about the sagittal (x), transverse (y) and
# longitudinal axes.
DELEVA = {
    "head":        (203.3, 6.94, 59.76, 36.2, 37.6, 31.2),   # VERT-MIDG, neck mass included
    "upper_trunk": (170.7, 15.96, 29.99, 71.6, 45.4, 65.9),  # SUPR-XYPH
    "mid_trunk":   (215.5, 16.33, 45.02, 48.2, 38.3, 46.8),  # XYPH-OMPH
    "lower_trunk": (145.7, 11.17, 61.15, 61.5, 55.1, 58.7),  # OMPH-MIDH
    "upper_arm":   (281.7, 2.71, 57.72, 28.5, 26.9, 15.8),   # SJC-EJC
    "forearm":     (268.9, 1.62, 45.74, 27.6, 26.5, 12.1),   # EJC-WJC
    "hand":        (86.2, 0.61, 79.00, 62.8, 51.3, 40.1),    # WJC-MET3
    "thigh":       (422.2, 14.16, 40.95, 32.9, 32.9, 14.9),  # HJC-KJC
    "shank":       (434.0, 4.33, 44.59, 25.5, 24.9, 10.3),   # KJC-LMAL
    "foot":        (258.1, 1.37, 44.15, 25.7, 24.5, 12.4),   # HEEL-TTIP
}


def seg(name):
    """(length [m], mass [kg], CoM fraction, r_sag, r_trans, r_long [fractions of length])."""
    L, pct, com, rs, rt, rl = DELEVA[name]
    return L * 1e-3 * K, pct / 100.0 * MASS_ANATOMICAL, com / 100.0, rs / 100.0, rt / 100.0, rl / 100.0


# The shoes are extra bodies; the anatomical segments share the rest of the weight.
SHOE_MASS = 0.40  # [kg] each (model: a light walking shoe; README)
MASS_ANATOMICAL = MASS - 2 * SHOE_MASS
# Head and neck: de Leva's head includes the neck; GEBOD's 50th male has neck 1.025 kg and
# head 4.214 kg (gebod_50m_segments.csv), so the neck is 0.196 of the pair.
NECK_FRACTION = 1.025 / (1.025 + 4.214)  # GEBOD
HEAD_CG_ABOVE_OC = 1.93 * 0.0254  # [m] GEBOD: head pivot 1.93 in below the head CG
HEAD_CG_FORWARD_OF_OC = 0.83 * 0.0254  # [m] GEBOD: and 0.83 in behind it

# ---------------------------------------------------------------------------- landmarks
# Heights above the floor in the reference posture [m]; the trunk stands upright.
Z_ANKLE = 0.039 * H                                   # DC
Z_KNEE = Z_ANKLE + seg("shank")[0]                    # deLeva
Z_HIP = Z_KNEE + seg("thigh")[0]                      # deLeva (0.531 H; DC gives 0.530 H)
Z_OMPH = Z_HIP + seg("lower_trunk")[0]                # deLeva
Z_XYPH = Z_OMPH + seg("mid_trunk")[0]                 # deLeva
Z_SUPR = Z_XYPH + seg("upper_trunk")[0]               # deLeva
Z_CERV = Z_HIP + 603.3e-3 * K                         # deLeva: CERV-MIDH
Z_VERTEX = H                                          # T5.1
Z_SHOULDER = 0.818 * H                                # DC
Y_SHOULDER = 6.57 * 0.0254                            # GEBOD: shoulder joint 6.57 in from the mid-plane
Y_HIP = 0.085                                         # model: README (GEBOD's 0.054 is too narrow)
NECK_LENGTH = (2.51 + 1.46) * 0.0254                  # GEBOD: neck pivot to head pivot
Z_OC = Z_CERV + NECK_LENGTH
Z_LUMBAR = Z_OMPH + 0.25 * seg("mid_trunk")[0]        # model: lumbar joint a quarter up MPT
FOOT_LENGTH = seg("foot")[0]
X_HEEL = -0.2 * FOOT_LENGTH                           # model: heel behind the ankle (README)

# ---------------------------------------------------------------------------- mass properties


def _moments(w, L):
    """Mass-normalised mean and variance of the weights w on the grid [0, L] (Simpson)."""
    n = len(w) - 1
    h = L / n
    c = [1 if i in (0, n) else (4 if i % 2 else 2) for i in range(n + 1)]
    m0 = sum(ci * wi for ci, wi in zip(c, w))
    m1 = sum(ci * wi * i * h for i, (ci, wi) in enumerate(zip(c, w)))
    m2 = sum(ci * wi * (i * h) ** 2 for i, (ci, wi) in enumerate(zip(c, w)))
    mean = m1 / m0
    return mean, m2 / m0 - mean ** 2


def bone_slices(name, cuts, n=2000):
    """Splits a de Leva segment lying along s in [0, L] into the slices between `cuts`
    (fractions of L, 0 to 1), reproducing the segment's mass, CoM and all three principal
    moments. Each slice is a stack of elliptic cross-sections with second moments sx2
    (spread along x) and sy2 (along y), the same along the bone, so that
    I_long = m (sx2 + sy2), I_sag (about x) = J + m sy2, I_trans (about y) = J + m sx2,
    J the slice's own second moment along the bone; sx2 and sy2 follow from de Leva's long
    and sagittal-minus-transverse radii. The line density rho(s) ~ exp(beta s + gamma s^2)
    then carries the CoM and the remaining transverse moment (solved by Newton). Every
    slice satisfies the triangle inequality by construction. Returns per slice (mass
    [kg], CoM [m from the first end point], I_sag, I_trans, I_long [kg m^2] about its CoM)."""
    L, m, f, rs, rt, rl = seg(name)
    sy2 = 0.5 * ((rl * L) ** 2 + (rs ** 2 - rt ** 2) * L ** 2)
    sx2 = 0.5 * ((rl * L) ** 2 - (rs ** 2 - rt ** 2) * L ** 2)
    target = (f * L, (rt * L) ** 2 - sx2)  # mean and variance of the line density
    if sx2 <= 0 or sy2 <= 0 or target[1] <= 0:
        raise ValueError(f"{name}: de Leva's radii admit no such mass distribution")
    grid = [L * i / n for i in range(n + 1)]

    def residual(beta, gamma):
        w = [math.exp(beta * x + gamma * x * x) for x in grid]
        mean, var = _moments(w, L)
        return (mean - target[0]) / L, (var - target[1]) / L ** 2

    beta = gamma = 0.0
    for _ in range(100):
        r = residual(beta, gamma)
        if abs(r[0]) + abs(r[1]) < 1e-13:
            break
        e = 1e-6
        rb, rg = residual(beta + e / L, gamma), residual(beta, gamma + e / L ** 2)
        J = [[(rb[0] - r[0]) / (e / L), (rg[0] - r[0]) / (e / L ** 2)],
             [(rb[1] - r[1]) / (e / L), (rg[1] - r[1]) / (e / L ** 2)]]
        det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
        beta -= (J[1][1] * r[0] - J[0][1] * r[1]) / det
        gamma -= (-J[1][0] * r[0] + J[0][0] * r[1]) / det
    else:
        raise ValueError(f"{name}: the line density did not converge")
    w = [math.exp(beta * x + gamma * x * x) for x in grid]
    total = sum((w[i] + w[i + 1]) / 2 * (grid[i + 1] - grid[i]) for i in range(n))

    def integrate(s0, s1, p):
        # Trapezoid rule over the grid cells in [s0, s1] (cuts fall on grid points).
        i0, i1 = round(s0 / L * n), round(s1 / L * n)
        return sum((w[i] * grid[i] ** p + w[i + 1] * grid[i + 1] ** p) / 2 * (L / n) for i in range(i0, i1)) / total * m

    out = []
    for s0f, s1f in zip(cuts[:-1], cuts[1:]):
        s0, s1 = s0f * L, s1f * L
        mi = integrate(s0, s1, 0)
        ci = integrate(s0, s1, 1) / mi
        Ji = integrate(s0, s1, 2) - mi * ci ** 2
        out.append((mi, ci, Ji + mi * sy2, Ji + mi * sx2, mi * (sx2 + sy2)))
    return out


def whole_segment(name):
    """(mass, CoM from the first end point, I_sag, I_trans, I_long) of a de Leva segment."""
    L, m, f, rs, rt, rl = seg(name)
    return m, f * L, m * (rs * L) ** 2, m * (rt * L) ** 2, m * (rl * L) ** 2

# ---------------------------------------------------------------------------- bodies and joints

BODIES = []   # dicts: name, parent, joint, type, at (joint point), mass, com, inertia, source
SIDES = (("L", 1.0), ("R", -1.0))


def add(name, parent, joint, jtype, at, mass=0.0, com=None, inertia=(0, 0, 0), source="", orient=None, lock=False):
    BODIES.append(dict(name=name, parent=parent, joint=joint, type=jtype, at=tuple(at), mass=mass,
                       com=tuple(com if com is not None else at), inertia=tuple(inertia), source=source,
                       orient=orient, lock=lock))


def along(p0, direction, s):
    return tuple(p + d * s for p, d in zip(p0, direction))


def vertical_inertia(i_sag, i_trans, i_long):
    return (i_sag, i_trans, i_long)  # x sagittal axis, y transverse, z along the segment


# The trunk: the pelvis is de Leva's lower trunk (OMPH-MIDH).
m, c, i_s, i_t, i_l = whole_segment("lower_trunk")
add("Pelvis_bod", None, "Human_jnt", "FREE", (0, 0, Z_HIP), m, (0, 0, Z_OMPH - c), (i_s, i_t, i_l), "deLeva")
# The middle trunk (XYPH-OMPH) in two slices at the lumbar joint; the abdomen takes 30 % of
# the upper slice as a body sliding forward (model).
(mu, cu, su, tu, lu), (ml, cl, sl, tl, ll) = bone_slices("mid_trunk", [0.0, 0.75, 1.0])
ABDOMEN_SHARE = 0.30  # model
add("LumbarLow_bod", "Pelvis_bod", "TorsoLow-LumbarLow_jnt", "BRAC", (0, 0, Z_OMPH), ml, (0, 0, Z_XYPH - cl),
    (sl, tl, ll), "deLeva")
add("LumbarUp_bod", "LumbarLow_bod", "LumbarLow-LumbarUp_jnt", "SPHE", (0, 0, Z_LUMBAR), (1 - ABDOMEN_SHARE) * mu,
    (0, 0, Z_XYPH - cu), tuple((1 - ABDOMEN_SHARE) * v for v in (su, tu, lu)), "deLeva", orient="lumbar")
add("Abdomen_bod", "Pelvis_bod", "TorsoLow-Abdomen_jnt", "TRAN", (0, 0, Z_OMPH), ABDOMEN_SHARE * mu,
    (0.06, 0, Z_XYPH - cu), tuple(ABDOMEN_SHARE * v for v in (su, tu, lu)), "deLeva")
# The upper trunk (SUPR-XYPH): rib cage, thoracic spine and back, sternum, shoulder girdles.
m, c, i_s, i_t, i_l = whole_segment("upper_trunk")
z_upt = Z_SUPR - c
SHARES = {"Ribs_bod": 0.55, "TorsoUp_bod": 0.30, "Sternum_bod": 0.03, "Clavicle": 0.06}  # model
add("TorsoUp_bod", "LumbarUp_bod", "LumbarUp-TorsoUp_jnt", "FREE", (0, 0, Z_XYPH), SHARES["TorsoUp_bod"] * m,
    (-0.04, 0, z_upt), tuple(SHARES["TorsoUp_bod"] * v for v in (i_s, i_t, i_l)), "deLeva")
add("Ribs_bod", "TorsoUp_bod", "TorsoUp-Ribs_jnt", "FREE", (0, 0, z_upt), SHARES["Ribs_bod"] * m, (0.01, 0, z_upt),
    tuple(SHARES["Ribs_bod"] * v for v in (i_s, i_t, i_l)), "deLeva")
z_sternum = 0.5 * (Z_SUPR + Z_XYPH)
m_st = SHARES["Sternum_bod"] * m
add("Sternum_bod", "Ribs_bod", "Ribs-Sternum_jnt", "TRAN", (0.09, 0, z_sternum), m_st, (0.09, 0, z_sternum),
    (m_st * 0.17 ** 2 / 12, m_st * 0.17 ** 2 / 12, m_st * 0.03 ** 2 / 6), "deLeva")
for side, sy in SIDES:
    m_cl = SHARES["Clavicle"] * m
    sc = (0.03, sy * 0.02, Z_SUPR)
    add(f"Clavicle{side}_bod", "TorsoUp_bod", f"TorsoUp-Clavicle{side}_jnt", "UNIV_TRAN", sc, m_cl,
        (0.0, sy * 0.5 * (0.02 + Y_SHOULDER), Z_SUPR - 0.01),
        (m_cl * 0.15 ** 2 / 12, m_cl * 0.02 ** 2 / 2, m_cl * 0.15 ** 2 / 12), "deLeva")
# Neck and head: de Leva's head segment, split by GEBOD's neck share; the neck is a uniform
# cylinder (radius 0.05 m, model) cut at the mid-neck joint, each half with a thin load-cell
# slice (5 % of the neck) at its far end (model).
m_hn = seg("head")[1]
m_neck = NECK_FRACTION * m_hn
m_head = m_hn - m_neck


def neck_piece(share, z0, z1):
    mi = share * m_neck
    li = z1 - z0
    return mi, (0, 0, 0.5 * (z0 + z1)), (mi * (3 * 0.05 ** 2 + li ** 2) / 12, mi * (3 * 0.05 ** 2 + li ** 2) / 12,
                                         mi * 0.05 ** 2 / 2)


z_mid = Z_CERV + 0.5 * NECK_LENGTH
z_lc1 = Z_CERV + 0.05 * NECK_LENGTH
z_lc2 = Z_OC - 0.05 * NECK_LENGTH
for name, parent, joint, jtype, at, piece, lock in (
        ("NeckLowLC_bod", "TorsoUp_bod", "TorsoUp-NeckLow_jnt", "REVO", (0, 0, Z_CERV), (0.05, Z_CERV, z_lc1), True),
        ("NeckLow_bod", "NeckLowLC_bod", "NeckLowLC_jnt", "BRAC", (0, 0, z_lc1), (0.45, z_lc1, z_mid), False),
        ("NeckUpLC_bod", "NeckLow_bod", "NeckLow-NeckUp_jnt", "FREE", (0, 0, z_mid), (0.45, z_mid, z_lc2), False),
        ("NeckUp_bod", "NeckUpLC_bod", "NeckUp-Head_jnt", "FREE", (0, 0, z_lc2), (0.05, z_lc2, Z_OC), False)):
    mi, ci, ii = neck_piece(*piece)
    add(name, parent, joint, jtype, at, mi, ci, ii, "deLeva,GEBOD", orient="pitch" if jtype == "REVO" else None,
        lock=lock)
Lh, _, _, rs, rt, rl = seg("head")
add("Head_bod", "NeckUp_bod", "NeckUpLC_jnt", "BRAC", (0, 0, Z_OC), m_head,
    (HEAD_CG_FORWARD_OF_OC, 0, Z_OC + HEAD_CG_ABOVE_OC), (m_head * (rs * Lh) ** 2, m_head * (rt * Lh) ** 2,
                                                           m_head * (rl * Lh) ** 2), "deLeva,GEBOD")

# Arms, hanging at the sides (reference posture), each de Leva segment one body.
DOWN = (0.0, 0.0, -1.0)
for side, sy in SIDES:
    p = (0.0, sy * Y_SHOULDER, Z_SHOULDER)
    parent = f"Clavicle{side}_bod"
    for seg_name, body, joint, jtype, orient in (("upper_arm", f"ArmUp{side}_bod", f"Shoulder{side}_jnt", "UNIV", "pitch_roll"),
                                                 ("forearm", f"ArmLow{side}_bod", f"Elbow{side}_jnt", "UNIV", "yaw_pitch"),
                                                 ("hand", f"Hand{side}_bod", f"Wrist{side}_jnt", "UNIV", "yaw_roll")):
        m, c, i_s, i_t, i_l = whole_segment(seg_name)
        add(body, parent, joint, jtype, p, m, along(p, DOWN, c), (i_s, i_t, i_l), "deLeva", orient=orient)
        p = along(p, DOWN, seg(seg_name)[0])
        parent = body

# Legs: thigh and shank each split into 7 bodies at three bending joints; the load-cell (LC)
# bodies are thin slices (2 % of the bone, model). Femur joint 3 is at mid-shaft, the Hybrid
# III femur load cell (seed S:5870); joints 2 and 4 a quarter of the bone either side of it
# (model). Tibia joints 2 and 4 near the Hybrid III upper and lower tibia load cells, 0.2
# and 0.8 of the bone (model, pending the part 572 drawings), joint 3 at mid-shaft.
LC = 0.02
FEMUR_JOINTS = (0.25, 0.5, 0.75)   # model
TIBIA_JOINTS = (0.2, 0.5, 0.8)     # model


def bone(side, sy, seg_name, prefix, first_parent, first_joint, first_type, top, joints, first_orient=None):
    cuts = [0.0]
    for f in joints:
        cuts += [f, f + LC]
    cuts.append(1.0)
    slices = bone_slices(seg_name, cuts)
    L = seg(seg_name)[0]
    names = [f"{prefix}1{side}_bod"]
    for k in (2, 3, 4):
        names += [f"{prefix}{k}LC{side}_bod", f"{prefix}{k}{side}_bod"]
    parent, joint, jtype = first_parent, first_joint, first_type
    for i, (name, (mi, ci, i_s, i_t, i_l)) in enumerate(zip(names, slices)):
        at = along(top, DOWN, cuts[i] * L)
        lock = False
        if i > 0:
            k = (i + 1) // 2 + 1
            if i % 2 == 1:   # the locked load-cell joint into the LC slice
                joint, jtype, lock = f"{prefix}{k}LC{side}_jnt", "SPHE", True
            else:            # the bending joint out of it
                joint, jtype = f"{prefix}{k - 1}{side}-{prefix}{k}{side}_jnt", "SPHE"
        add(name, parent, joint, jtype, at, mi, along(top, DOWN, ci), (i_s, i_t, i_l), "deLeva", lock=lock,
            orient=first_orient if i == 0 else None)
        parent = name
    return parent


for side, sy in SIDES:
    hip = (0.0, sy * Y_HIP, Z_HIP)
    last = bone(side, sy, "thigh", "LegUp", "Pelvis_bod", f"Hip{side}_jnt", "SPHE", hip, FEMUR_JOINTS)
    knee = (0.0, sy * Y_HIP, Z_KNEE)
    last = bone(side, sy, "shank", "LegLow", last, f"Knee{side}_jnt", "FREE", knee, TIBIA_JOINTS, "pitch")
    ankle = (0.0, sy * Y_HIP, Z_ANKLE)
    m, c, i_s, i_t, i_l = whole_segment("foot")
    foot_com = (X_HEEL + c, sy * Y_HIP, 0.4 * Z_ANKLE)  # model: CoM height 0.4 of the ankle's
    # The foot lies along x: its long axis is x, its transverse (medio-lateral) axis y.
    add(f"Foot{side}_bod", last, f"Ankle{side}_jnt", "SPHE", ankle, m, foot_com, (i_l, i_t, i_s), "deLeva",
        orient="yaw_roll")
    # The shoe: a separate body on a free joint (seed S:6036-6039), mass SHOE_MASS spread as
    # a box of the foot's length, 0.10 m wide and 0.03 m high (model).
    shoe_com = (X_HEEL + 0.5 * FOOT_LENGTH, sy * Y_HIP, 0.015)
    ms = SHOE_MASS
    add(f"Shoe{side}_bod", f"Foot{side}_bod", f"Foot{side}-Shoe{side}_jnt", "FREE", ankle, ms, shoe_com,
        (ms * (0.10 ** 2 + 0.03 ** 2) / 12, ms * (FOOT_LENGTH ** 2 + 0.03 ** 2) / 12,
         ms * (FOOT_LENGTH ** 2 + 0.10 ** 2) / 12), "model")

# ---------------------------------------------------------------------------- outer surface
# First stage: the ellipsoids the anthropometry of Table 5.1 is measured on, named as in
# Table 5.8 (seed S:6361-6421). Each: (name, body, centre in the model frame [m], semi-axes
# [m], degree, source). Sizes follow GEBOD's contact ellipsoids where they exist; where an
# extreme point defines a Table 5.1 dimension, the size is set from that target.
ELLIPSOIDS = []


def ell(name, body, centre, axes, degree=2, source="model"):
    ELLIPSOIDS.append((name, body, tuple(centre), tuple(axes), degree, source))


HEAD_AXES = (0.0994, 0.078, 0.115)  # GEBOD head breadths; height so that the top is the stature (T5.1)
ell("Head_ell", "Head_bod", (HEAD_CG_FORWARD_OF_OC, 0, Z_VERTEX - HEAD_AXES[2]), HEAD_AXES, 2, "GEBOD,T5.1")
ell("Neck_ell", "NeckUpLC_bod", (0, 0, z_mid), (0.05, 0.05, 0.6 * NECK_LENGTH), 2, "model")
ell("RibsAllLateral_ell", "Ribs_bod", (0.01, 0, z_upt), (0.12, 0.16, 0.15), 2, "GEBOD")
ell("AbdomenMidLateral_ell", "Abdomen_bod", (0.03, 0, 0.5 * (Z_OMPH + Z_XYPH)), (0.11, 0.15, 0.11), 2, "GEBOD")
# The pelvis reaches 0.104 m below the hip joints: the seat surface for the seated height
# 0.92 m (T5.1; SPEC.md 9.1).
SEAT_BELOW_HIP = 0.92 - (Z_VERTEX - Z_HIP)
ell("PelvisLateral_ell", "Pelvis_bod", (-0.02, 0, Z_HIP + 0.02), (0.12, 0.176, 0.02 + SEAT_BELOW_HIP), 4, "GEBOD,T5.1")
# The upper arms' outer sides span the shoulder (bideltoid) breadth 0.47 m (T5.1).
ARM_Y = 0.47 / 2 - Y_SHOULDER
for side, sy in SIDES:
    L_ua, L_fa = seg("upper_arm")[0], seg("forearm")[0]
    ell(f"Shoulder{side}_ell", f"Clavicle{side}_bod", (0, sy * (Y_SHOULDER - 0.02), Z_SHOULDER + 0.01), (0.06, 0.06, 0.05))
    ell(f"ArmUp{side}_ell", f"ArmUp{side}_bod", (0, sy * Y_SHOULDER, Z_SHOULDER - 0.5 * L_ua), (0.05, ARM_Y, 0.55 * L_ua),
        2, "GEBOD,T5.1")
    ell(f"ArmLow{side}_ell", f"ArmLow{side}_bod", (0, sy * Y_SHOULDER, Z_SHOULDER - L_ua - 0.5 * L_fa),
        (0.045, 0.045, 0.55 * L_fa), 2, "GEBOD")
    ell(f"Hand{side}_ell", f"Hand{side}_bod", (0, sy * Y_SHOULDER, Z_SHOULDER - L_ua - L_fa - 0.08), (0.025, 0.05, 0.09))
    ell(f"Hip{side}_ell", f"LegUp1{side}_bod", (0, sy * (Y_HIP + 0.03), Z_HIP - 0.02), (0.09, 0.08, 0.08))
    # Thigh and shank ellipsoids on the three (four) outer slices of each bone.
    L_t, L_s = seg("thigh")[0], seg("shank")[0]
    # The distal one's front-to-back half-depth is what the seated knee height leaves above
    # the knee joint: 0.54 m - shank - ankle height (T5.1).
    knee_depth = 0.54 - seg("shank")[0] - Z_ANKLE
    for k, (body, f0, f1, rx, ry) in enumerate(((f"LegUp2{side}_bod", 0.27, 0.5, 0.08, 0.08),
                                                (f"LegUp3{side}_bod", 0.52, 0.75, 0.065, 0.07),
                                                (f"LegUp4{side}_bod", 0.77, 1.0, knee_depth, 0.06))):
        ell(f"LegUp{k + 1}{side}_ell", body, (0, sy * Y_HIP, Z_HIP - 0.5 * (f0 + f1) * L_t),
            (rx, ry, 0.5 * (f1 - f0) * L_t + 0.02), 2, "GEBOD" if k < 2 else "GEBOD,T5.1")
    for k, (body, f0, f1, r) in enumerate(((f"LegLow1{side}_bod", 0.0, 0.2, 0.055), (f"LegLow2{side}_bod", 0.22, 0.5, 0.05),
                                           (f"LegLow3{side}_bod", 0.52, 0.8, 0.045), (f"LegLow4{side}_bod", 0.82, 1.0, 0.04))):
        ell(f"LegLow{k + 1}{side}_ell", body, (0, sy * Y_HIP, Z_KNEE - 0.5 * (f0 + f1) * L_s),
            (r, r, 0.5 * (f1 - f0) * L_s + 0.02), 2, "GEBOD")
    # Heel and toes carry the foot's sole (barefoot stature measured to them); the shoe
    # encloses the foot with a 0.02 m sole below it (model).
    ell(f"Heel{side}_ell", f"Foot{side}_bod", (X_HEEL + 0.04, sy * Y_HIP, 0.03), (0.04, 0.035, 0.03))
    ell(f"Toes{side}_ell", f"Foot{side}_bod", (X_HEEL + 0.20, sy * Y_HIP, 0.02), (0.06, 0.045, 0.02))
    ell(f"Shoe{side}_ell", f"Shoe{side}_bod", (X_HEEL + 0.5 * FOOT_LENGTH, sy * Y_HIP, 0.025),
        (0.5 * FOOT_LENGTH + 0.015, 0.055, 0.045), 2, "model")
SHOE_SOLE = 0.02  # [m] the shoes reach this far below the foot (model)

# The rest of Table 5.8's surfaces (seed S:6361-6421): torso sections, collar, the shoes'
# front and heel, and the inner soles (planes on the shoes, three points each).
ell("TorsoLowLateral_ell", "Pelvis_bod", (-0.01, 0, Z_HIP + 0.08), (0.11, 0.16, 0.09), 4, "GEBOD")
ell("Collar_ell", "TorsoUp_bod", (0.0, 0, Z_SUPR - 0.01), (0.07, 0.10, 0.04))
for side, sy in SIDES:
    # top at 1.51 m, under the face (a 0.12 m half-height reached into the neck, model)
    ell(f"TorsoUp{side}_ell", "Ribs_bod", (0.02, sy * 0.07, z_upt + 0.02), (0.11, 0.10, 0.09), 2, "GEBOD")
    ell(f"FrontShoe{side}_ell", f"Shoe{side}_bod", (X_HEEL + 0.8 * FOOT_LENGTH, sy * Y_HIP, 0.02),
        (0.07, 0.05, 0.035))
    ell(f"HeelShoe{side}_ell", f"Shoe{side}_bod", (X_HEEL + 0.05, sy * Y_HIP, 0.025), (0.06, 0.045, 0.045), 4)

# The inner surfaces that no Table 5.8 group names (64 ellipsoids in all, seed S:5806): the
# abdomen's upper and lower parts, the lumbar spine, the back, six rib layers a side (the
# rib-deflection points for the VC criteria), the sternum, the face and the feet (model
# sizes inside the outer ellipsoids above).
ell("AbdomenUp_ell", "Abdomen_bod", (0.05, 0, Z_XYPH - 0.04), (0.09, 0.13, 0.05))
ell("AbdomenLow_ell", "Abdomen_bod", (0.04, 0, Z_OMPH + 0.02), (0.09, 0.14, 0.06))
ell("LumbarLow_ell", "LumbarLow_bod", (-0.02, 0, 0.5 * (Z_OMPH + Z_LUMBAR)), (0.08, 0.12, 0.05))
ell("LumbarUp_ell", "LumbarUp_bod", (-0.02, 0, 0.5 * (Z_LUMBAR + Z_XYPH)), (0.08, 0.13, 0.09))
ell("TorsoUpBack_ell", "TorsoUp_bod", (-0.06, 0, z_upt + 0.02), (0.06, 0.14, 0.13))
for side, sy in SIDES:
    for k in range(1, 7):  # rib layers from the 4th rib (top) down to the 9th (model spacing 0.03 m)
        z = Z_SUPR - 0.05 - 0.03 * (k - 1)
        ell(f"Rib{k}{side}_ell", "Ribs_bod", (0.0, sy * 0.13, z), (0.08, 0.025, 0.02))
    ell(f"Foot{side}_ell", f"Foot{side}_bod", (X_HEEL + 0.5 * FOOT_LENGTH, sy * Y_HIP, 0.04), (0.11, 0.04, 0.035))
ell("Sternum_ell", "Sternum_bod", (0.09, 0, z_sternum), (0.02, 0.04, 0.08))
ell("Face_ell", "Head_bod", (HEAD_CG_FORWARD_OF_OC + 0.06, 0, Z_VERTEX - HEAD_AXES[2] - 0.03), (0.05, 0.06, 0.07))

# Inner soles: planes at the top of the shoe's sole, under the foot (z = 0 in the model
# frame, the foot's sole), normal up; corners along the shoe (model).
PLANES = []
for side, sy in SIDES:
    y0, y1 = sy * Y_HIP - 0.045, sy * Y_HIP + 0.045
    x0, x1 = X_HEEL, X_HEEL + FOOT_LENGTH
    PLANES.append((f"ShoeInrSole{side}_pln", f"Shoe{side}_bod", ((x0, y0, 0.0), (x1, y0, 0.0), (x0, y1, 0.0))))

# Contact groups, Table 5.8.
GROUPS = [("Head_gmb", ["Head_ell"]), ("Shoulders_gmb", ["Collar_ell", "ShoulderL_ell", "ShoulderR_ell"]),
          ("ThoraxLateral_gmb", ["RibsAllLateral_ell"]), ("AbdomenLateral_gmb", ["AbdomenMidLateral_ell"]),
          ("Pelvis_gmb", ["TorsoLowLateral_ell", "PelvisLateral_ell", "HipL_ell", "HipR_ell"]),
          ("TorsoUp_gmb", ["TorsoUpL_ell", "TorsoUpR_ell"])]
for side in "LR":
    GROUPS += [(f"ArmUp{side}_gmb", [f"ArmUp{side}_ell"]), (f"ArmLow{side}_gmb", [f"ArmLow{side}_ell", f"Hand{side}_ell"]),
               (f"LegUp{side}_gmb", [f"LegUp{k}{side}_ell" for k in (1, 2, 3)]),
               (f"LegLow{side}_gmb", [f"LegLow{k}{side}_ell" for k in (1, 2, 3, 4)]),
               (f"Shoe{side}_gmb", [f"Shoe{side}_ell", f"FrontShoe{side}_ell", f"HeelShoe{side}_ell"]),
               (f"FrontShoe{side}_gmb", [f"FrontShoe{side}_ell"]), (f"ShoeInrSole{side}_gmb", [f"ShoeInrSole{side}_pln"]),
               (f"Heel{side}_gmb", [f"Heel{side}_ell"]), (f"Toes{side}_gmb", [f"Toes{side}_ell"])]

# ---------------------------------------------------------------------------- fracture
# Femur joint 3 and tibia joints 2-4 are fracture joints (seed S:5892-5900): locked until
# the bending moment or the shear force at the joint, on its parent side, passes the levels
# of Table 5.3 (DEFINEs in the user file). Which components are compared is a switch of
# the user file (FRACTURE_COMP): by default the transverse resultants sqrt(Mx^2 + My^2) and
# sqrt(Fx^2 + Fy^2), a bone breaking whichever way it is bent (model, docs/models/h_ped50el.md);
# X and Y give the vendor's trigger, the lateral bending moment (about x) and the lateral
# shear force (along y) only (S:5968 names the levels ...Lat...; the vendor's deck reads
# COMP="X" for the moment, reference/madymo-xml-examples/02_CHILD_ped_scaled_inc_excerpt.xml).
# The lateral components are output as the seed's Table 5.9 signals in either case.
FRACTURE = [(f"LegUp3LC{s}_jnt", f"LegUp3{s}", "LegUp") for s in "LR"] + [
    (f"LegLow{k}LC{s}_jnt", f"LegLow{k}{s}", "LegLow") for s in "LR" for k in (2, 3, 4)]
FRACTURE_LEVELS = {  # Table 5.3, mid-size male: [N*m] and [N]
    "LegUpFractTorqueLat": 430.0, "LegUpFractForceLat": 6000.0,
    "LegLowFractTorqueLat": 285.0, "LegLowFractForceLat": 4000.0}
# The trigger components, text DEFINEs of the user file read by the trigger sensors' COMP
# (model): "XY" the transverse resultant (default), "X" / "Y" the vendor's lateral ones.
FRACTURE_COMP = {"FractTorqueComp": "XY", "FractForceComp": "XY"}
FRACTURE_LATERAL = {"Torque": "X", "Force": "Y"}  # the lateral components (seed Table 5.9)

# ---------------------------------------------------------------------------- restraints
# Joint resistance. Angles in the tables are [rad], loads [N*m] or [N]; each curve is a
# FUNCTION.XY extrapolated linearly beyond its last point (docs/theory/characteristics.md).
# Signs follow the joint coordinates of Table 5.7 (docs/models/h_ped50el.md).
DEG = math.pi / 180.0
LBF_IN = 0.45359237 * 9.80665 * 0.0254   # [N*m] one lbf*in
GEBOD_DAMP = 0.1 * LBF_IN / DEG          # [N*m*s/rad] GEBOD B.5 viscous coefficient 0.1 lbf*in*s/deg
# GEBOD B.4 joint-stop coefficients [lbf*in/deg^2] (flexure, torsion), read as the quadratic
# term of the torque beyond the stop angle (reference/anthropometry/README.md: field meaning
# not verified; the quadratic reading gives stop torques of the order of the ROM tests).
GEBOD_STOP = {"lumbar": (10.0, 10.0), "neck": (5.0, 10.0), "hip": (10.0, 0.8), "knee": (1.8, 0.0),
              "ankle": (7.0, 10.0), "shoulder": (10.0, 10.0), "elbow": (1.8, 0.0)}

FUNCTIONS = {}    # name -> (points, source)
LOADS = {}        # characteristic name -> (function or None, damping, hysteresis slope or None, source)


def curve(name, points, source):
    pts = sorted(points)
    for (x0, _), (x1, _) in zip(pts, pts[1:]):
        if not x1 > x0:
            raise ValueError(f"{name}: abscissae must increase ({x0}, {x1})")
    FUNCTIONS[name] = (pts, source)
    return name


def load(name, func, damp, source, hys=None):
    LOADS[name] = (func, damp, hys, source)
    return name


def rom_stop(name, neg_deg, pos_deg, coef, source):
    """Free between -neg_deg and +pos_deg; beyond each stop the torque rises as coef *
    (angle past the stop in deg)^2 [lbf*in] (GEBOD B.4 law), tabulated to 40 deg past it."""
    pts = []
    for k in (0.0, 5.0, 10.0, 20.0, 40.0):
        t = coef * k * k * LBF_IN
        pts.append(((pos_deg + k) * DEG, t))
        pts.append((-(neg_deg + k) * DEG, -t))
    if neg_deg == 0 and pos_deg == 0:
        pts.remove((-0.0, -0.0))
    return curve(name, pts, source)


def linear(name, slope, span, source):
    return curve(name, [(-span, -slope * span), (0.0, 0.0), (span, slope * span)], source)


def secant_tail(name, pos_pts, neg_pts, tail_factor, source):
    """Through measured points (x, load) on each side, then on with tail_factor times the
    last segment's slope (a stiffening beyond the tested range, model)."""
    pts = [(0.0, 0.0)]
    for side, sgn in ((pos_pts, 1.0), (neg_pts, -1.0)):
        prev = (0.0, 0.0)
        for x, y in side:
            pts.append((sgn * x, sgn * y))
        (xa, ya), (xb, yb) = ([(0.0, 0.0)] + side)[-2:]
        slope = (yb - ya) / (xb - xa)
        x_end = xb * 1.5
        pts.append((sgn * x_end, sgn * (yb + tail_factor * slope * (x_end - xb))))
    return curve(name, pts, source)


# Lumbar and thoracic spine. Demetropoulos et al. (1998), T12-L5 of 10 PMHS under dynamic
# bending (SAFER catalogue, commit c8d9b769): median peak extension 170 N*m at 15 deg,
# lateral bending 115 N*m at 15.5 deg (per-specimen peaks in SOURCES.md); their flexion
# curves are suspect (3-12 N*m) and flexion takes the lateral curve (model). The two spine
# joints of the model (lumbar, thoracic) act in series over that region, so each is twice
# as stiff (model). Axial rotation: Yamamoto et al. (1989), L1-S1 summed, 11.1 deg at 10 N*m
# (SAFER catalogue), doubled likewise. Beyond the tested range the slope triples (model).
SPINE = {
    "flex": curve("SpineFlex_fun", [(-30 * DEG, -2 * 680.0), (-15 * DEG, -2 * 170.0), (0, 0), (15.5 * DEG, 2 * 115.0),
                                    (31 * DEG, 2 * 115.0 * 4)], "Demetropoulos1998,model"),
    "lat": curve("SpineLat_fun", [(-31 * DEG, -2 * 460.0), (-15.5 * DEG, -2 * 115.0), (0, 0), (15.5 * DEG, 2 * 115.0),
                                  (31 * DEG, 2 * 460.0)], "Demetropoulos1998,model"),
    "axial": curve("SpineAxial_fun", [(-22.2 * DEG, -2 * 40.0), (-11.1 * DEG, -2 * 10.0), (0, 0), (11.1 * DEG, 2 * 10.0),
                                      (22.2 * DEG, 2 * 40.0)], "Yamamoto1989,model"),
}
# Thoracic-joint translations, Demetropoulos (1998) medians: compression 2.5 kN at 6.4 mm,
# tension 190 N at 2.5 mm, anterior shear 0.9 kN at 35 mm, posterior 2.0 kN at 34 mm,
# lateral 140 N at 12.5 mm; the slope quadruples beyond (model).
SPINE_TRA = {
    "ap": secant_tail("SpineShearAP_fun", [(0.035, 900.0)], [(0.034, 2000.0)], 4.0, "Demetropoulos1998,model"),
    "lat": secant_tail("SpineShearLat_fun", [(0.0125, 140.0)], [(0.0125, 140.0)], 4.0, "Demetropoulos1998,model"),
    "axial": secant_tail("SpineAxialTra_fun", [(0.0025, 190.0)], [(0.0064, 2500.0)], 4.0, "Demetropoulos1998,model"),
}
# Neck: Panjabi et al. (2001) segmental rotations at 1 N*m summed over C0-C2 (upper joint)
# and C2-C7 (lower joint); '+' read as flexion. Past 1 N*m the GEBOD neck stop law.
def neck_curve(name, pos_deg, neg_deg, coef):
    pts = [(0.0, 0.0)]
    for k in (0.0, 5.0, 10.0, 20.0, 40.0):
        t = 1.0 + coef * k * k * LBF_IN
        pts += [((pos_deg + k) * DEG, t), (-(neg_deg + k) * DEG, -t)]
    return curve(name, pts, "Panjabi2001,GEBOD")


NECK = {  # (flexion +, extension -), lateral, axial [deg at 1 N*m]
    "up": {"flex": (19.1, 31.9), "lat": (6.6, 9.0), "axial": (27.7, 36.9)},
    "low": {"flex": (21.7, 18.9), "lat": (17.3, 23.0), "axial": (12.3, 10.9)},
}
NECK_FUN = {(lvl, m): neck_curve(f"Neck{lvl.capitalize()}{m.capitalize()}_fun", a, b,
                                 GEBOD_STOP["neck"][1 if m == "axial" else 0])
            for lvl, d in NECK.items() for m, (a, b) in d.items()}
NECK_TRA = {"shear": linear("NeckShear_fun", 1.0e5, 0.01, "model"), "axial": linear("NeckAxial_fun", 2.0e5, 0.01, "model")}

# Long bones: bending stiffness k = EI / l of the bone length each joint stands for (a
# quarter of the femur, 0.3 of the tibia), EI from a cortical tube (femur 28/14 mm, tibia
# 24/12 mm outer/inner diameter, model) with E = 17 GPa and G = 3.3 GPa (Reilly & Burstein
# 1975). Kerrigan et al. (2003) failure moments (femur 382, tibia 291 N*m) then mean a
# surface strain of about 1.1-1.3 %, in the range of cortical bone.
E_BONE, G_BONE = 17.0e9, 3.3e9


def tube(do, di):
    return math.pi / 64 * (do ** 4 - di ** 4)


BONE = {}
for prefix, seg_name, (do, di), frac in (("LegUp", "thigh", (0.028, 0.014), 0.25), ("LegLow", "shank", (0.024, 0.012), 0.3)):
    l = frac * seg(seg_name)[0]
    I = tube(do, di)
    BONE[prefix] = (linear(f"{prefix}Bend_fun", E_BONE * I / l, 0.5, "ReillyBurstein1975,model"),
                    linear(f"{prefix}Tors_fun", G_BONE * 2 * I / l, 0.5, "ReillyBurstein1975,model"))
BONE_DAMP = 2.0   # [N*m*s/rad] model
FRACTURE_DAMP = 0.5  # [N*m*s/rad] the released fracture joint: 'free with minor damping' (seed S:5892-5900; value model)

# Passive moments of the leg in the sagittal plane from volunteers: Riener & Edrich (1999),
# double-exponential fits for relaxed subjects [N*m], angles in deg (hip flexion +, knee
# flexion +, ankle plantarflexion +), each moment positive towards its joint's positive
# angle. Used one joint at a time with the other two at the reference posture (0), less
# its value there, so that the reference posture is passive-neutral (model). Outside the
# fits' range (ankle 20 deg dorsi- to 40 deg plantarflexion, hip 30 deg extension to 90 deg
# flexion, knee 5 deg hyperextension to 130 deg) the curve goes on with its slope at the
# edge, and beyond the range of motion the GEBOD stop law adds on.
def riener_hip(h, k=0.0):
    return math.exp(1.4655 - 0.0034 * k - 0.0750 * h) - math.exp(1.3403 - 0.0226 * k + 0.0305 * h) + 8.072


def riener_knee(k, h=0.0, a=0.0):
    return (math.exp(1.800 - 0.0460 * a - 0.0352 * k + 0.0217 * h) - math.exp(-3.971 - 0.0004 * a + 0.0495 * k - 0.0128 * h)
            - 4.820 + math.exp(2.220 - 0.150 * k))


def riener_ankle(a, k=0.0):
    return math.exp(2.1016 - 0.0843 * a - 0.0176 * k) - math.exp(-7.9763 + 0.1949 * a + 0.0008 * k) - 1.792


def passive_curve(name, moment, sign, fit, rom, coef, source):
    """Restraint load [N*m] over the joint coordinate q [rad] from a passive moment M(angle
    [deg]) with angle = sign * q: load = -sign * (M(angle) - M(0)), continued linearly outside
    the fit range `fit` (deg, in the moment's angle) and with the GEBOD stop law (coef
    [lbf*in/deg^2]) beyond the range of motion `rom` (deg, same angle)."""
    m0 = moment(0.0)
    lo, hi = fit

    def m(x):
        xc = min(max(x, lo), hi)
        h = 1e-4
        slope = (moment(xc + h) - moment(xc - h)) / (2 * h)
        return moment(xc) - m0 + slope * (x - xc)
    pts = []
    for x in range(int(rom[0]) - 40, int(rom[1]) + 41, 5):
        stop = 0.0
        if x > rom[1]:
            stop = -coef * (x - rom[1]) ** 2 * LBF_IN
        elif x < rom[0]:
            stop = coef * (rom[0] - x) ** 2 * LBF_IN
        pts.append((sign * x * DEG, -sign * (m(x) + stop)))
    return curve(name, pts, source)


# Knee: shear 6.7e5 N/m in both directions (seed S:5854-5858: EEVC, 4 kN at 6 mm); lateral
# bending 134 N*m at 16 deg (Kerrigan et al. 2003 knee failure moment; the 16 deg ligament
# threshold of the LLMS study, SOURCES.md), linear and continued beyond; axial compression
# linear 5e6 N/m (model); flexion free from 5 deg hyperextension to 135 deg (joint_rom) with
# the GEBOD knee stop; torsion free to +-30 deg (model) with GEBOD's hip torsion stop.
KNEE = {"shear": linear("KneeShear_fun", 6.7e5, 0.006, "seed,EEVC"),
        "axial": linear("KneeAxial_fun", 5.0e6, 0.005, "model"),
        "lat": linear("KneeLat_fun", 134.0 / (16 * DEG), 16 * DEG, "Kerrigan2003,LLMS"),
        "flex": passive_curve("KneeFlex_fun", riener_knee, 1.0, (-5.0, 130.0), (-5.0, 135.0), GEBOD_STOP["knee"][0],
                              "RienerEdrich1999,joint_rom,GEBOD-B4"),
        "tors": rom_stop("KneeTors_fun", 30.0, 30.0, GEBOD_STOP["hip"][1], "model,GEBOD")}

# Ranges of motion (reference/anthropometry/joint_rom_reference.csv, AAOS-style typical
# adult values) with the GEBOD stop law of the joint class, per joint coordinate of Table
# 5.7: (negative-side stop, positive-side stop) in deg for the left side; the right side
# mirrors roll and yaw.
ROM = {
    # hip: R1 roll right = abduction of the left leg, R2 pitch down = extension, R3 yaw left = external (left)
    "Hip": [(30, 45, "hip", 0, "x"), (120, 30, "hip", 0, "y"), (45, 45, "hip", 1, "z")],
    # ankle: R1 yaw left (model +-30), R2 roll right = eversion of the left foot, R3 pitch down = plantarflexion
    "Ankle": [(30, 30, "ankle", 1, "z"), (35, 15, "ankle", 0, "x"), (20, 50, "ankle", 0, "y")],
    # shoulder: R1 pitch down = extension, R2 roll right = abduction of the left arm
    "Shoulder": [(180, 60, "shoulder", 0, "y"), (40, 180, "shoulder", 0, "x")],
    # elbow: R1 yaw left = forearm rotation (pronation/supination 80/80), R2 pitch down = hyperextension
    "Elbow": [(80, 80, "elbow", 1, "z"), (150, 5, "elbow", 0, "y")],
    # wrist: R1 yaw left = axial (model +-30), R2 roll right = radial/ulnar deviation (20/30: 25 each way)
    "Wrist": [(30, 30, "elbow", 0, "z"), (25, 25, "elbow", 0, "x")],
}
GEBOD_STOP["elbow"] = (1.8, 1.8)  # GEBOD gives the elbow no torsion stop (a pin); the flexure coefficient (model)
JOINT_ROM_FUN = {}
for j, comps in ROM.items():
    for k, (neg, pos, cls, which, axis) in enumerate(comps, 1):
        for side in "LR":
            # roll (x) and yaw (z) of the right side mirror the left side's stops
            a, b = (pos, neg) if side == "R" and axis in "xz" else (neg, pos)
            src = "joint_rom,GEBOD" + (",model" if j == "Wrist" or (j == "Ankle" and k == 1) else "")
            if (j, k) == ("Hip", 2):    # R2 pitch down = extension: hip flexion = -R2
                JOINT_ROM_FUN[(j, side, k)] = passive_curve(f"{j}{side}R{k}_fun", riener_hip, -1.0, (-30.0, 90.0),
                                                            (-30.0, 120.0), GEBOD_STOP[cls][which],
                                                            "RienerEdrich1999,joint_rom,GEBOD-B4")
            elif (j, k) == ("Ankle", 3):  # R3 pitch down = plantarflexion
                JOINT_ROM_FUN[(j, side, k)] = passive_curve(f"{j}{side}R{k}_fun", riener_ankle, 1.0, (-20.0, 40.0),
                                                            (-20.0, 50.0), GEBOD_STOP[cls][which],
                                                            "RienerEdrich1999,joint_rom,GEBOD-B4")
            else:
                JOINT_ROM_FUN[(j, side, k)] = rom_stop(f"{j}{side}R{k}_fun", a, b, GEBOD_STOP[cls][which], src)

def write_ranges_of_motion(w):
    """RANGE_OF_MOTION of the positioning joints (Table 5.7), the same ranges as the
    restraints' stops above: the checker warns of an INITIAL.JOINT_POS outside them, and
    manikin-jntpos of a settled posture outside them."""
    w.comment("Ranges of motion of the positioning joints (joint_rom, the restraints' stops): positions "
              "outside are warnings")
    rows = []
    for j, comps in ROM.items():
        for k, (neg, pos, cls, which, axis) in enumerate(comps, 1):
            for side in "LR":
                a, b = (pos, neg) if side == "R" and axis in "xz" else (neg, pos)
                src = "joint_rom" + (", model" if j == "Wrist" or (j == "Ankle" and k == 1) else "")
                rows.append((f"{j}{side}_jnt", f"R{k}", -a, b, src))
    for side in "LR":
        rows.append((f"Knee{side}_jnt", "R1", -5.0, 135.0, "joint_rom"))        # flexion positive
        rows.append((f"Knee{side}_jnt", "R3", -30.0, 30.0, "model"))            # torsion
    for joint, dof, lo, hi, src in rows:
        w.empty("RANGE_OF_MOTION", [("JOINT", joint), ("DOF", dof), ("MIN", num(lo * DEG)), ("MAX", num(hi * DEG)),
                                    ("SOURCE", src)])


# Torso internals (model): the abdomen slides on the pelvis, the rib cage and sternum deflect
# against the spine, the clavicles move on the upper torso. Sternum: the mean force of the
# eight Kroell (1971) PMHS at 20/40/60 mm (3.3/3.3/3.6 kN, reference/validation/arcgen_kroell1971,
# derived here) as the loading curve, unloading with the plastic-set model.
SOFT = {
    "abdomen": linear("AbdomenTra_fun", 2.0e4, 0.05, "model"),
    "sternum": curve("SternumTra_fun", [(-0.05, -3.3e4), (0.0, 0.0), (0.02, 3260.0), (0.04, 3310.0), (0.06, 3560.0),
                                        (0.09, 6000.0)], "Kroell1971,model"),
    "ribs_tra": linear("RibsTra_fun", 5.0e4, 0.05, "model"),
    "ribs_rot": linear("RibsRot_fun", 2.0e3, 0.3, "model"),
    "clav_rot": rom_stop("ClavicleRot_fun", 20.0, 20.0, GEBOD_STOP["shoulder"][0], "model,GEBOD"),
    "clav_tra": linear("ClavicleTra_fun", 5.0e4, 0.02, "model"),
    "shoe_tra": linear("FootShoeTra_fun", 2.0e5, 0.01, "model"),
    "shoe_rot": linear("FootShoeRot_fun", 200.0, 0.3, "model"),
}
ROT_DAMP = GEBOD_DAMP   # every rotational joint restraint unless stated
TRA_DAMP = 200.0        # [N*s/m] translational joint restraints (model)

RESTRAINTS = []   # (tag, name, joint, components [(dof, char)] or FLEX_TORS [(attribute, value)], extra)


def restraint(tag, name, joint, comps, frames=None):
    RESTRAINTS.append((tag, name, joint, comps, frames))


def lc(func, damp, source, hys=None):
    return load(func.replace("_fun", "_char"), func, damp, source, hys)


for j, (lvl, tra) in (("LumbarLow-LumbarUp_jnt", ("lumbar", False)), ("LumbarUp-TorsoUp_jnt", ("lumbar", True))):
    # lumbar orientation: R1 yaw (axial), R2 pitch (flexion +), R3 roll (lateral); thoracic: R1 roll, R2 pitch, R3 yaw
    rot = ([("R1", SPINE["axial"]), ("R2", SPINE["flex"]), ("R3", SPINE["lat"])] if not tra else
           [("R1", SPINE["lat"]), ("R2", SPINE["flex"]), ("R3", SPINE["axial"])])
    comps = [(d, lc(f, ROT_DAMP, "Demetropoulos1998")) for d, f in rot]
    if tra:
        comps = [("D1", lc(SPINE_TRA["ap"], TRA_DAMP, "")), ("D2", lc(SPINE_TRA["lat"], TRA_DAMP, "")),
                 ("D3", lc(SPINE_TRA["axial"], TRA_DAMP, ""))] + comps
    restraint("SIX_DOF", j.replace("_jnt", "_res"), j, comps)
for j, lvl in (("NeckLow-NeckUp_jnt", "low"), ("NeckUp-Head_jnt", "up")):
    comps = [("D1", lc(NECK_TRA["shear"], 100.0, "")), ("D2", lc(NECK_TRA["shear"], 100.0, "")),
             ("D3", lc(NECK_TRA["axial"], 100.0, "")),
             ("R1", lc(NECK_FUN[(lvl, "lat")], ROT_DAMP, "")), ("R2", lc(NECK_FUN[(lvl, "flex")], ROT_DAMP, "")),
             ("R3", lc(NECK_FUN[(lvl, "axial")], ROT_DAMP, ""))]
    restraint("SIX_DOF", j.replace("_jnt", "_res"), j, comps)
restraint("JOINT", "TorsoLow-Abdomen_res", "TorsoLow-Abdomen_jnt", [("Q1", lc(SOFT["abdomen"], TRA_DAMP, ""))])
restraint("JOINT", "Ribs-Sternum_res", "Ribs-Sternum_jnt", [("Q1", lc(SOFT["sternum"], TRA_DAMP, "", hys=1.0e6))])
restraint("SIX_DOF", "TorsoUp-Ribs_res", "TorsoUp-Ribs_jnt",
          [(d, lc(SOFT["ribs_tra"], TRA_DAMP, "")) for d in ("D1", "D2", "D3")] +
          [(d, lc(SOFT["ribs_rot"], ROT_DAMP, "")) for d in ("R1", "R2", "R3")])
for side in "LR":
    restraint("JOINT", f"TorsoUp-Clavicle{side}_res", f"TorsoUp-Clavicle{side}_jnt",
              [("Q1", lc(SOFT["clav_rot"], ROT_DAMP, "")), ("Q2", lc(SOFT["clav_rot"], ROT_DAMP, "")),
               ("Q3", lc(SOFT["clav_tra"], TRA_DAMP, ""))])
    for j, n in (("Hip", 3), ("Ankle", 3), ("Shoulder", 2), ("Elbow", 2), ("Wrist", 2)):
        restraint("JOINT", f"{j}{side}_res", f"{j}{side}_jnt",
                  [(f"Q{k}", lc(JOINT_ROM_FUN[(j, side, k)], ROT_DAMP, "")) for k in range(1, n + 1)])
    # knee (pitch orientation): D1 lateral (model y), D2 fore-aft, D3 axial; R1 flexion, R2 lateral bending, R3 torsion
    restraint("SIX_DOF", f"Knee{side}_res", f"Knee{side}_jnt",
              [("D1", lc(KNEE["shear"], TRA_DAMP, "")), ("D2", lc(KNEE["shear"], TRA_DAMP, "")),
               ("D3", lc(KNEE["axial"], TRA_DAMP, "")), ("R1", lc(KNEE["flex"], ROT_DAMP, "")),
               ("R2", lc(KNEE["lat"], ROT_DAMP, "")), ("R3", lc(KNEE["tors"], ROT_DAMP, ""))])
    restraint("SIX_DOF", f"Foot{side}-Shoe{side}_res", f"Foot{side}-Shoe{side}_jnt",
              [(d, lc(SOFT["shoe_tra"], TRA_DAMP, "")) for d in ("D1", "D2", "D3")] +
              [(d, lc(SOFT["shoe_rot"], ROT_DAMP, "")) for d in ("R1", "R2", "R3")])
    # bending joints: Cardan restraints (R1 about x, R2 about y: bending; R3 about z: torsion)
    for prefix in ("LegUp", "LegLow"):
        bend, tors = BONE[prefix]
        for k in (1, 2, 3):
            j = f"{prefix}{k}{side}-{prefix}{k + 1}{side}_jnt"
            restraint("CARDAN", j.replace("_jnt", "_res"), j,
                      [("R1", lc(bend, BONE_DAMP, "")), ("R2", lc(bend, BONE_DAMP, "")), ("R3", lc(tors, BONE_DAMP, ""))])
for joint, label, bone_name in FRACTURE:
    # Acts only once the STATE.JOINT has released the locked load-cell joint. A flexion-
    # torsion restraint damps the bending rate whatever its direction: a Cardan restraint
    # (the vendor's) reaches gimbal lock when the broken bone folds 90 deg about y, as a
    # frontal impact does, and its damping E^-T E^-1 grows as 1/cos^2 beyond what the
    # light load-cell body and the time step bear (model, docs/models/h_ped50el.md).
    restraint("FLEX_TORS", joint.replace("_jnt", "_res"), joint, [("DAMP_COEF", FRACTURE_DAMP)])

# ---------------------------------------------------------------------------- contact
# Contact characteristics of the model's surfaces: force [N] against penetration [m],
# loading curve, hysteresis model 1 (unloading slope HYS_SLOPE), damping [N*s/m]. The
# pelvis and thorax curves are fitted to Viano (1989)'s hub impacts with the decks of
# models/validation (peak force and its time at every speed, docs/models/h_ped50el.md):
# pelvis 65 kN/m to 0.1 m, four times as steep beyond, damping 300 N*s/m; thorax soft
# first, stiffening from 0.08 m, damping 150 N*s/m. The abdomen curve was inside Viano's
# ranges as first estimated (F = v sqrt(k m) with the body's effective mass); the others
# are model values.
CONTACT_CHARS = {  # name: (points, hysteresis slope, damping, source)
    "PelvisLateral": ([(0.05, 3250.0), (0.10, 6500.0), (0.15, 19500.0)], 1.0e6, 300.0, "Viano1989"),
    "ThoraxLateral": ([(0.04, 500.0), (0.08, 1500.0), (0.12, 4000.0), (0.14, 12000.0)], 5.0e5, 150.0, "Viano1989"),
    "AbdomenLateral": ([(0.03, 800.0), (0.06, 2000.0), (0.09, 4500.0), (0.12, 8000.0)], 5.0e5, 300.0, "Viano1989,model"),
    "Shoulder": ([(0.02, 1000.0), (0.04, 3000.0), (0.06, 7000.0)], 5.0e5, 300.0, "model"),
    "Torso": ([(0.03, 1000.0), (0.06, 2500.0), (0.09, 5000.0), (0.12, 9000.0)], 5.0e5, 300.0, "model"),
    "Head": ([(0.005, 2500.0), (0.01, 7000.0), (0.02, 20000.0)], 2.0e6, 200.0, "model"),
    "Face": ([(0.005, 1500.0), (0.01, 4000.0), (0.02, 12000.0)], 1.0e6, 200.0, "model"),
    "Leg": ([(0.01, 500.0), (0.02, 1500.0), (0.04, 5000.0), (0.06, 12000.0)], 5.0e5, 200.0, "model"),
    "Arm": ([(0.01, 300.0), (0.02, 900.0), (0.04, 3000.0), (0.06, 8000.0)], 3.0e5, 100.0, "model"),
    "Shoe": ([(0.005, 500.0), (0.01, 2000.0), (0.02, 8000.0)], 1.0e6, 200.0, "model"),
    "FootInShoe": ([(0.005, 1000.0), (0.01, 3000.0), (0.02, 10000.0)], 1.0e6, 200.0, "model"),
}


DAMP_RAMP = [(0.0, 0.0), (0.005, 1.0), (1.0, 1.0)]  # [m] -> [-]: damping amplification (model)


def contact_char_of(name):
    for prefix, char in (("PelvisLateral", "PelvisLateral"), ("TorsoLowLateral", "PelvisLateral"), ("Hip", "PelvisLateral"),
                         ("RibsAllLateral", "ThoraxLateral"), ("AbdomenMid", "AbdomenLateral"), ("Shoulder", "Shoulder"),
                         ("Collar", "Shoulder"), ("Head", "Head"), ("Face", "Face"), ("Neck", "Torso"),
                         ("LegUp", "Leg"), ("LegLow", "Leg"), ("ArmUp", "Arm"), ("ArmLow", "Arm"), ("Hand", "Arm"),
                         ("FrontShoe", "Shoe"), ("HeelShoe", "Shoe"), ("Shoe", "Shoe"), ("Heel", "FootInShoe"),
                         ("Toes", "FootInShoe"), ("Foot", "FootInShoe")):
        if name.startswith(prefix):
            return char + "_chr"
    return "Torso_chr"


# Self contacts inside the model (topology as seed §5.1; friction 0.3 for skin and
# clothing on each other, 0.9 for the foot in the shoe: model). COMBINED: both surfaces'
# characteristics in series. The arms against the body use the arm's characteristic alone
# (MASTER): the torso's lateral characteristics are whole-torso responses to a 150 mm
# impactor (Viano1989), and in series with the arm's they let a hand sink 10 cm into the
# ribs under 2 kN, deeper than the hand is thick, where the contact geometry no longer
# holds (it stopped the scaled large male's e_ped50el run at 0.15 s).
SELF_CONTACTS = [  # (name, master groups, slave groups, type, friction)
    ("Face-TorsoUp", ["Head_gmb"], ["TorsoUp_gmb"], "COMBINED", 0.3),
    ("LegL-LegR", ["LegLowL_gmb", "LegUpL_gmb", "ShoeL_gmb"], ["LegLowR_gmb", "LegUpR_gmb", "ShoeR_gmb"], "COMBINED", 0.3),
    ("ArmL-ArmR", ["ArmLowL_gmb", "ArmUpL_gmb"], ["ArmLowR_gmb", "ArmUpR_gmb"], "COMBINED", 0.3)]
for side, other in (("L", "R"), ("R", "L")):
    SELF_CONTACTS += [
        (f"LegLow{side}-Body", [f"LegLow{side}_gmb", f"Shoe{side}_gmb"],
         ["AbdomenLateral_gmb", "Pelvis_gmb", "ThoraxLateral_gmb", "Head_gmb"], "COMBINED", 0.3),
        (f"Arm{side}-Body", [f"ArmLow{side}_gmb", f"ArmUp{side}_gmb"],
         ["AbdomenLateral_gmb", "LegUpL_gmb", "LegUpR_gmb", "Pelvis_gmb", "ShoeL_gmb", "ShoeR_gmb", "ThoraxLateral_gmb",
          "Head_gmb"], "MASTER", 0.3),
        (f"ShoeInrSole{side}-Heel{side}", [f"ShoeInrSole{side}_gmb"], [f"Heel{side}_gmb"], "SLAVE", 0.9),
        (f"ShoeInrSole{side}-Toes{side}", [f"ShoeInrSole{side}_gmb"], [f"Toes{side}_gmb"], "SLAVE", 0.9)]

# ---------------------------------------------------------------------------- output
# Table 5.9 (seed S:6427-6657): body signals, load cells, fracture triggers; Table 5.10
# directional load cells and Table 5.11 criteria as INJURY elements.
BODY_OUTPUTS = [  # (name, body, point in the model frame, signal, axes, filter)
    ("HeadCG_lvl", "Head_bod", None, "LIN_VEL", "REF_SPACE", "CFC180"),
    ("HeadCG_lds", "Head_bod", None, "LIN_DISP", "REF_SPACE", "CFC180"),
    ("Sternum_lds", "Sternum_bod", "origin", "LIN_DISP", "REF_SPACE", "CFC180"),
    ("Pelvis_pos", "Pelvis_bod", "origin", "LIN_POS", "REF_SPACE", "CFC180"),
    ("HeadCG_lac", "Head_bod", None, "LIN_ACC", "OBJECT_1", "CFC1000"),
    ("Sternum_lac", "Sternum_bod", "origin", "LIN_ACC", "OBJECT_1", "CFC1000"),
    ("TorsoUp_lac", "TorsoUp_bod", None, "LIN_ACC", "OBJECT_1", "CFC1000"),
    ("TorsoLow_lac", "Pelvis_bod", None, "LIN_ACC", "OBJECT_1", "CFC1000")]
for side in "LR":
    BODY_OUTPUTS += [(f"Knee{side}_pos", f"LegUp4{side}_bod", "knee", "LIN_POS", "REF_SPACE", "CFC180"),
                     (f"Foot{side}_pos", f"Foot{side}_bod", None, "LIN_POS", "REF_SPACE", "CFC180"),
                     (f"LegUp2{side}_lac", f"LegUp2{side}_bod", None, "LIN_ACC", "OBJECT_1", "CFC1000"),
                     (f"LegLow3{side}_lac", f"LegLow3{side}_bod", None, "LIN_ACC", "OBJECT_1", "CFC1000")]
LOAD_CELLS = [  # (prefix, joint, force filter, torque filter, SELECT_OBJECT, naming style)
    ("TorsoLowLumbarLow", "TorsoLow-LumbarLow_jnt", "CFC1000", "CFC1000", "CHILD", "torso"),
    ("NeckLow", "NeckLowLC_jnt", "CFC1000", "CFC600", "CHILD", "neck"),
    ("NeckUp", "NeckUpLC_jnt", "CFC1000", "CFC600", "CHILD", "neck")] + [
    (f"LegUp3{s}", f"LegUp3LC{s}_jnt", "CFC600", "CFC600", "PARENT", "leg") for s in "LR"] + [
    (f"LegLow{k}{s}", f"LegLow{k}LC{s}_jnt", "CFC600", "CFC600", "PARENT", "leg") for s in "LR" for k in (2, 3, 4)]
CHEST_DEPTH = 2 * 0.12  # [m] VC: the model's own chest depth, 2 x RibsAllLateral_ell's x semi-axis (model)

# ---------------------------------------------------------------------------- XML

# Joint-frame orientations that give R1, R2, R3 the motions of Table 5.7 (seed S:6282-6348;
# roll right = +x, pitch down = +y, yaw left = +z of the model frame). The other joints
# keep unrotated frames: R1 roll right, R2 pitch down, R3 yaw left.
ORIENTS = {
    "pitch": ("Z", "pi/2", None, None),             # T1 REVO, knee: R1 pitch down, (R2 roll left, R3 yaw left)
    "pitch_roll": ("Z", "pi/2", "X", "pi"),         # shoulder UNIV: R1 pitch down, R2 roll right
    "yaw_pitch": ("Y", "-pi/2", None, None),        # elbow UNIV: R1 yaw left, R2 pitch down
    "yaw_roll": ("Y", "-pi/2", "X", "-pi/2"),       # wrist UNIV, ankle: R1 yaw left, R2 roll right, (R3 pitch down)
    "lumbar": ("Y", "pi/2", None, None),            # lower lumbar: R1 yaw right, R2 pitch down, R3 roll right
}


def num(v):
    v = 0.0 if abs(v) < 1e-15 else v
    return f"{v:.9g}"


def vec(v):
    return " ".join(num(x) for x in v)


class Writer:
    def __init__(self):
        self.lines = []

    def open(self, tag, attrs=(), depth=1, close=False):
        pad = "   " * depth
        self.lines.append(f"{pad}<{tag}")
        for k, v in attrs:
            self.lines.append(f'{pad}   {k}="{v}"')
        self.lines.append(f"{pad}/>" if close else f"{pad}   >")

    def close(self, tag, depth=1):
        self.lines.append(f"{'   ' * depth}</{tag}>")

    def empty(self, tag, attrs=(), depth=1):
        self.open(tag, attrs, depth, close=True)

    def comment(self, text, depth=1):
        self.lines.append(f"{'   ' * depth}<!-- {text} -->")


HEADER = """<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!DOCTYPE {root} SYSTEM "mtd_3d.dtd">
<!--
  {what}
  Generated by models/h_ped50el/make_model.py from the sources listed there and in
  models/h_ped50el/README.md; edit the generator, not this file.
-->
"""


def origin(name):
    for b in BODIES:
        if b["name"] == name:
            return b["at"]
    raise KeyError(name)


def rel(p, o):
    return tuple(a - b for a, b in zip(p, o))


def write_table(w, name, points, source, depth=1):
    w.open("FUNCTION.XY", [("NAME", name), ("DESCRIPTION", f"source: {source}")], depth)
    w.open("TABLE", [("TYPE", "XY_PAIR")], depth + 1)
    w.lines.append("<![CDATA[")
    w.lines.append("|        XI              YI        |")
    for x, y in points:
        w.lines.append(f"   {num(x):>16} {num(y):>16}")
    w.lines.append("]]>")
    w.close("TABLE", depth + 1)
    w.close("FUNCTION.XY", depth)


def write_restraints(w):
    w.comment("Restraints: spine and neck six-dof, knees six-dof, joints with ranges of motion, bone bending (Cardan), "
              "broken bones (flexion-torsion damping)")
    for i, (tag, name, joint, comps, _) in enumerate(RESTRAINTS, 1):
        b = next(x for x in BODIES if x["joint"] == joint)
        full = "RESTRAINT." + tag
        if tag == "JOINT":
            attrs = [("ID", i), ("NAME", name), ("JOINT", joint)] + [(f"{q}_CHAR", c) for q, c in comps]
            w.empty(full, attrs)
        elif tag == "SIX_DOF":
            w.open(full, [("ID", i), ("NAME", name), ("JOINT", joint)])
            for dof, c in comps:
                w.empty("COMP_SIX_DOF", [("DOF_TYPE", dof), ("LOAD_TYPE", dof), ("CHAR", c)], 2)
            w.close(full)
        else:  # CARDAN or FLEX_TORS at the joint point, frames parallel to the bodies
            attrs = [(k, num(v)) for k, v in comps] if tag == "FLEX_TORS" else [(f"{r}_CHAR", c) for r, c in comps]
            w.open(full, [("ID", i), ("NAME", name)] + attrs)
            w.empty("CRDSYS_OBJECT_1.MB", [("BODY", b["parent"]), ("POS", vec(rel(b["at"], origin(b["parent"]))))], 2)
            w.empty("CRDSYS_OBJECT_2.MB", [("BODY", b["name"]), ("POS", "0 0 0")], 2)
            w.close(full)
    for i, (name, (func, damp, hys, source)) in enumerate(LOADS.items(), 1):
        attrs = [("ID", i), ("NAME", name)]
        if func:
            attrs.append(("LOAD_FUNC", func))
        if hys:
            attrs += [("HYS_MODEL", "1"), ("HYS_SLOPE", num(hys))]
        attrs.append(("DAMP_COEF", num(damp)))
        w.empty("CHARACTERISTIC.LOAD", attrs)
    for name, (points, source) in FUNCTIONS.items():
        write_table(w, name, points, source)


def write_contacts(w):
    w.comment("Contact characteristics of the surfaces and the self contacts")
    for i, (name, (points, hys, damp, source)) in enumerate(CONTACT_CHARS.items(), 1):
        w.empty("CHARACTERISTIC.CONTACT", [("ID", i), ("NAME", f"{name}_chr"), ("DESCRIPTION", f"source: {source}"),
                                           ("CONTACT_MODEL", "FORCE"), ("LOAD_FUNC", f"{name}Contact_fun"),
                                           ("HYS_MODEL", "1"), ("HYS_SLOPE", num(hys)), ("DAMP_COEF", num(damp)),
                                           ("DAMP_AMP_FUNC", "DampRamp_fun")])
        write_table(w, f"{name}Contact_fun", [(0.0, 0.0)] + points, source)
    write_table(w, "DampRamp_fun", DAMP_RAMP, "model: contact damping ramped in over the first 5 mm")
    for i, (name, master, slave, kind, fric) in enumerate(SELF_CONTACTS, 1):
        w.open("CONTACT.MB_MB", [("ID", i), ("NAME", name), ("MASTER_SURFACE", " ".join(master)),
                                 ("SLAVE_SURFACE", " ".join(slave)), ("FRIC_COEF", num(fric)), ("INITIAL_TYPE", "CORRECT")])
        w.empty("CONTACT_FORCE.CHAR", [("CONTACT_TYPE", kind)], 2)
        w.close("CONTACT.MB_MB")


def include_file():
    w = Writer()
    w.lines.append(HEADER.format(root="MADYMO_INCLUDE", what="Ellipsoid mid-size male pedestrian, include file: "
                                 "bodies, joints, restraints, surfaces, contacts, fracture, output.").rstrip("\n"))
    w.lines.append('<MADYMO_INCLUDE\n   RELEASE="R7.6"\n   >')
    w.comment("Bodies: reference posture, frames parallel to the model frame at the joint that carries them")
    for i, b in enumerate(BODIES, 1):
        c = rel(b["com"], b["at"])
        ixx, iyy, izz = b["inertia"]
        w.empty("BODY.RIGID", [("ID", i), ("NAME", b["name"]), ("MASS", num(b["mass"])),
                               ("CENTRE_OF_GRAVITY", vec(c)), ("INERTIA", f"{num(ixx)} {num(iyy)} {num(izz)} 0 0 0")])
    used = sorted({b["orient"] for b in BODIES if b["orient"]})
    for i, key in enumerate(used, 1):
        a1, r1, a2, r2 = ORIENTS[key]
        attrs = [("ID", i), ("NAME", f"{key}_jnt_ori"), ("AXIS_1", a1), ("R1", r1)]
        if a2:
            attrs += [("AXIS_2", a2), ("R2", r2)]
        w.empty("ORIENTATION.SUCCESSIVE_ROT", attrs)
    for i, b in enumerate(BODIES, 1):
        tag = "JOINT." + b["type"]
        w.open(tag, [("ID", i), ("NAME", b["joint"])])
        orient = [("ORIENT", f"{b['orient']}_jnt_ori")] if b["orient"] else []
        if b["parent"] is None:
            w.empty("CRDSYS_OBJECT_1.REF", [("CRDSYS_REF", "Human_Attachment")], 2)
        else:
            w.empty("CRDSYS_OBJECT_1.MB", [("BODY", b["parent"]), ("POS", vec(rel(b["at"], origin(b["parent"]))))] + orient, 2)
        w.empty("CRDSYS_OBJECT_2.MB", [("BODY", b["name"]), ("POS", "0 0 0")] + orient, 2)
        w.close(tag)
    for b in BODIES:
        if b["lock"]:
            w.empty("INITIAL.JOINT_STATUS", [("JOINT", b["joint"]), ("STATUS", "LOCK")])
    write_restraints(w)
    write_ranges_of_motion(w)
    for i, (name, body, centre, axes, degree, source) in enumerate(ELLIPSOIDS, 1):
        w.open("SURFACE.ELLIPSOID", [("ID", i), ("NAME", name), ("SEMI_AXIS", vec(axes)), ("DEGREE", degree),
                                     ("CHAR", contact_char_of(name))])
        w.empty("CRDSYS_OBJECT_1.MB", [("BODY", body), ("POS", vec(rel(centre, origin(body))))], 2)
        w.close("SURFACE.ELLIPSOID")
    for i, (name, body, points) in enumerate(PLANES, 1):
        o = origin(body)
        w.empty("SURFACE.PLANE", [("ID", len(ELLIPSOIDS) + i), ("NAME", name), ("BODY", body)] +
                [(f"POINT_{k + 1}", vec(rel(p, o))) for k, p in enumerate(points)] + [("CHAR", "FootInShoe_chr")])
    for i, (name, members) in enumerate(GROUPS, 1):
        w.empty("GROUP_MB", [("ID", i), ("NAME", name), ("SURFACE_LIST", " ".join(members))])
    write_contacts(w)
    w.comment("Fracture joints: lateral bending moment (x) and shear force (y), parent side (Table 5.9)")
    w.comment("Triggers: the components of the user file's #FractTorqueComp / #FractForceComp, against Table 5.3")
    for joint, label, bone in FRACTURE:
        side = label[-1]
        base = label[:-1]
        for quantity, signal in (("Torque", "TORQUE"), ("Force", "FORCE")):
            w.empty("SENSOR.JOINT_CONSTRAINT", [("NAME", f"{base}{quantity}Lat{side}_snsr"), ("JOINT", joint),
                                                ("SIGNAL_TYPE", signal), ("SELECT_OBJECT", "PARENT"),
                                                ("COMP", FRACTURE_LATERAL[quantity])])
            w.empty("SENSOR.JOINT_CONSTRAINT", [("NAME", f"{base}Fract{quantity}{side}_snsr"), ("JOINT", joint),
                                                ("SIGNAL_TYPE", signal), ("SELECT_OBJECT", "PARENT"),
                                                ("COMP", f"#Fract{quantity}Comp")])
            for sign, op in (("Pos", "GE"), ("Neg", "LE")):
                w.empty("SWITCH.SENSOR", [("NAME", f"{base}Fract{quantity}{sign}{side}_swi"),
                                          ("SENSOR", f"{base}Fract{quantity}{side}_snsr"),
                                          ("LEVEL", f"#{bone}Fract{quantity}Lat{sign}"), ("LOGIC_OPERATOR", op)])
        expr = " OR ".join(f"{base}Fract{q}{sg}{side}_swi" for q in ("Torque", "Force") for sg in ("Pos", "Neg"))
        w.empty("SWITCH.LOGIC", [("NAME", f"{base}LC{side}Trigger_swi"), ("LOGIC_EXPRESSION", expr)])
        w.open("SWITCH.MULTI_PORT", [("NAME", f"{base}LC{side}Fract_swi")])
        w.empty("PORT", [("SEQ_NR", 1), ("SWITCH", f"{base}LC{side}Trigger_swi")], 2)
        w.close("SWITCH.MULTI_PORT")
    w.comment("Output, Table 5.9")
    for name, body, point, signal, axes, filt in BODY_OUTPUTS:
        b = next(x for x in BODIES if x["name"] == body)
        pos = rel(b["com"], b["at"]) if point is None else (0, 0, 0) if point == "origin" else (0, 0, -seg("thigh")[0] * 0.23)
        attrs = [("NAME", name), ("SIGNAL_TYPE", signal), ("CRDSYS", axes), ("FILTER", filt)]
        if signal == "LIN_ACC":
            attrs += [("CORRECT_AX", "ON")]
        w.open("OUTPUT_BODY", attrs)
        w.empty("CRDSYS_OBJECT_1.MB", [("BODY", body), ("POS", vec(pos))], 2)
        w.close("OUTPUT_BODY")
    w.open("OUTPUT_BODY_REL", [("NAME", "Sternum_dvl"), ("SIGNAL_TYPE", "DIST_VEL"), ("FILTER", "CFC180")])
    w.empty("POINT_OBJECT_1.MB", [("BODY", "Sternum_bod"), ("POS", "0 0 0")], 2)
    w.empty("POINT_OBJECT_2.MB", [("BODY", "TorsoUp_bod"), ("POS", vec(rel((-0.09, 0, z_sternum), origin("TorsoUp_bod"))))], 2)
    w.close("OUTPUT_BODY_REL")
    for prefix, joint, f_filter, t_filter, _, _ in LOAD_CELLS:
        for sig, filt in (("Force", f_filter), ("Torque", t_filter)):
            w.empty("OUTPUT_JOINT_CONSTRAINT", [("NAME", f"{prefix}_{sig}"), ("JOINT", joint), ("SIGNAL_TYPE", sig.upper()),
                                                ("FILTER", filt)])
    for joint, label, bone in FRACTURE:
        side, base = label[-1], label[:-1]
        for quantity in ("Torque", "Force"):
            w.empty("OUTPUT_SENSOR", [("NAME", f"{base}{side}_{quantity}Lat"), ("SENSOR", f"{base}{quantity}Lat{side}_snsr"),
                                      ("FILTER", "CFC600")])
        for quantity in ("Torque", "Force"):
            w.empty("OUTPUT_SENSOR", [("NAME", f"{base}{side}_Fract{quantity}"),
                                      ("SENSOR", f"{base}Fract{quantity}{side}_snsr"), ("FILTER", "CFC600")])
        w.empty("OUTPUT_SWITCH", [("NAME", f"{base}LC{side}Fract_control"), ("SWITCH_LIST", f"{base}LC{side}Fract_swi")])
    w.comment("Injury criteria, Tables 5.10 and 5.11 (PEAK and INJURY files)")
    for prefix, joint, _, _, select, style in LOAD_CELLS:
        sep = {"torso": ("_", ""), "neck": ("", ""), "leg": ("_", "_")}[style]
        for kind, out, parts in (("F", "Force", (("RES", "R"), ("X_SHEAR", "X"), ("Y_SHEAR", "Y"), ("Z_AXIAL", "Z"))),
                                 ("M", "Torque", (("RES", "R"), ("X_ROLL", "X"), ("Y_PITCH", "Y"), ("Z_YAW", "Z")))):
            for suffix, comp in parts:
                name = f"{prefix}{sep[0]}{kind}{suffix}" if suffix == "RES" else f"{prefix}{sep[1]}{kind}{suffix}"
                w.empty("INJURY.LOAD_CELL", [("NAME", name), ("OUTPUT_LOAD", f"{prefix}_{out}"), ("SELECT_OBJECT", select),
                                             ("COMP", comp)])
    w.empty("INJURY.HIC", [("NAME", "HIC_inj"), ("OUTPUT_ACC", "HeadCG_lac"), ("TIME_WINDOW", "0.015")])
    for kind, tag in (("Con", "INJURY.CONTIGUOUS_3MS"), ("Cum", "INJURY.CUMULATIVE_3MS")):
        for body in ("HeadCG", "TorsoUp"):
            w.empty(tag, [("NAME", f"{kind}3ms{body}_inj"), ("OUTPUT_ACC", f"{body}_lac")])
    w.empty("INJURY.VC", [("NAME", "VCSternum_inj"), ("OUTPUT_DISP", "Sternum_dvl"), ("CHEST_DEPTH", num(CHEST_DEPTH))])
    w.lines.append("</MADYMO_INCLUDE>")
    return "\n".join(w.lines) + "\n"


# Positioning joints of Table 5.7 (seed S:6282-6348), in the user file.
POSITIONING = ["Human_jnt", "LumbarLow-LumbarUp_jnt", "LumbarUp-TorsoUp_jnt", "TorsoUp-NeckLow_jnt",
               "NeckLow-NeckUp_jnt", "NeckUp-Head_jnt"] + [
    f"{j}{s}_jnt" for s in "LR" for j in ("Hip", "Knee", "Ankle", "Shoulder", "Elbow", "Wrist")]


# The delivered neutral standing posture (model): the arms hang 8 deg out from the body so
# that the forearms clear the hips (in the erect reference posture they overlap the pelvis
# ellipsoid), the elbows bent 10 deg. Everything else stays at zero.
STANDING = {"ShoulderL_jnt": (("R1", "0"), ("R2", "8*pi/180")), "ShoulderR_jnt": (("R1", "0"), ("R2", "-8*pi/180")),
            "ElbowL_jnt": (("R1", "0"), ("R2", "-10*pi/180")), "ElbowR_jnt": (("R1", "0"), ("R2", "-10*pi/180"))}


def pedestrian_system(w, sys_id=1, name="Pedestrian_50th", position=(0.0, 0.0), yaw="0", include="h_ped50el_inc.xml",
                      extra=None):
    """The user file's SYSTEM.MODEL: the model placed with `Human_Attachment` at `position`
    (x, y on the floor) turned by `yaw` about z; also used by the example decks. `extra(w)`
    writes more elements into the system before it closes."""
    w.open("SYSTEM.MODEL", [("ID", sys_id), ("NAME", name)])
    w.comment("Fracture levels, Table 5.3 (mid-size male); the Neg levels are compared with LE", 2)
    for name, value in FRACTURE_LEVELS.items():
        w.empty("DEFINE", [("VAR_NAME", name + "Pos"), ("VALUE", num(value))], 2)
        w.empty("DEFINE", [("VAR_NAME", name + "Neg"), ("VALUE", num(-value))], 2)
    w.comment("Fracture trigger components (Manikin): XY compares the transverse resultants", 2)
    w.comment("sqrt(Mx^2+My^2) and sqrt(Fx^2+Fy^2) with the levels above (a bone breaks whichever", 2)
    w.comment("way it is bent); X and Y give the vendor's lateral-only trigger", 2)
    for name, value in FRACTURE_COMP.items():
        w.empty("DEFINE", [("VAR_NAME", name), ("VALUE", value)], 2)
    w.empty("ORIENTATION.SUCCESSIVE_ROT", [("NAME", "Human_Attachment_ori"), ("AXIS_1", "Z"), ("R1", yaw)], 2)
    w.comment("The shoes' soles stand on z = 0: the model frame's origin is lifted by the sole", 2)
    w.empty("CRDSYS_OBJECT.REF", [("NAME", "Human_Attachment"), ("POS", vec((position[0], position[1], SHOE_SOLE))),
                                  ("ORIENT", "Human_Attachment_ori")], 2)
    w.empty("INCLUDE", [("FILE", include)], 2)
    for j in POSITIONING:
        b = next(b for b in BODIES if b["joint"] == j)
        attrs = [("JOINT", j)]
        if j in STANDING:
            attrs += [(k, v) for k, v in STANDING[j]]
            w.empty("INITIAL.JOINT_POS", attrs, 2)
            continue
        dofs = JOINT_TYPES["JOINT." + b["type"]]["dofs"]
        if j == "Human_jnt":
            # every degree of freedom of the root joint: the hips at their height, the rest at zero
            attrs += [(d, num(Z_HIP) if d == "D3" else "0") for d in dofs]
        else:
            attrs += [(d, "0") for d in dofs if d.startswith("R")]
        w.empty("INITIAL.JOINT_POS", attrs, 2)
    w.comment("Fracture: disable these to keep the legs intact", 2)
    for joint, label, bone in FRACTURE:
        w.empty("STATE.JOINT", [("JOINT_LIST", joint), ("SWITCH", f"{label[:-1]}LC{label[-1]}Fract_swi")], 2)
    if extra:
        extra(w)
    w.close("SYSTEM.MODEL")


def user_file():
    w = Writer()
    w.lines.append(HEADER.format(root="MADYMO", what="Ellipsoid mid-size male pedestrian, user file: the model "
                                 "standing on the floor in a neutral posture.").rstrip("\n"))
    w.lines.append('<MADYMO\n   RELEASE="R7.6"\n   >')
    w.open("CONTROL_ANALYSIS.TIME", [("TIME_START", "0"), ("TIME_END", "0.1"), ("TIME_STEP", "1.0E-05"),
                                     ("INT_MTH", "EULER")], close=True)
    w.open("CONTROL_OUTPUT", [("TIME_STEP", "1.0E-04"), ("TIME_STEP_ANI", "1.0E-03")])
    w.empty("TIME_HISTORY_MB", [("BODY_OUTPUT_LIST", "ALL"), ("BODY_REL_OUTPUT_LIST", "ALL"),
                                ("JOINT_CONSTRAINT_OUTPUT_LIST", "ALL"), ("SENSOR_OUTPUT_LIST", "ALL"),
                                ("SWITCH_OUTPUT_LIST", "ALL"), ("INJURY_LIST", "ALL")], 2)
    w.close("CONTROL_OUTPUT")
    pedestrian_system(w)
    w.lines.append("</MADYMO>")
    return "\n".join(w.lines) + "\n"


def main(argv):
    files = {MODELS / "h_ped50el_inc.xml": include_file(), MODELS / "h_ped50el_usr.xml": user_file()}
    if "--check" in argv:
        stale = [p.name for p, text in files.items() if not p.exists() or p.read_text() != text]
        if stale:
            print("make_model.py: out of date: " + ", ".join(stale) + " (run models/h_ped50el/make_model.py)")
            return 1
        print("make_model.py: the committed model files are what the generator writes")
        return 0
    for p, text in files.items():
        p.write_text(text)
        print(f"wrote {p.relative_to(MODELS.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
