#!/usr/bin/env python3
"""build_peer.py PEER_DIR [to_mjcf.py options]: runs the MuJoCo peer builder
PEER_DIR/to_mjcf.py (../shared/bench/peers/ped50el/, not part of this repository) on this
checkout's generators.

The builder predates the FLEX_TORS dampers that h_ped50el puts on its fracture joints
(models/h_ped50el/make_model.py, restraint("FLEX_TORS", ...)): it reads every restraint's
components as (degree of freedom, characteristic) pairs, and a FLEX_TORS restraint's are
(attribute, value). The peer welds the fracture joints (they never release in MuJoCo), so
those dampers act on nothing there: they are left out of what the builder sees.

It also reads three values of models/e_ped50el/make_example.py as they were before the
scenario DEFINEs (CarSpeed, PedHeading, PedOffset, CarGap at the top of the deck): the
pedestrian's heading PED_YAW (an expression) and the car frame's starting x CAR_X0 (a
number; make_example.py now writes it as an expression of the DEFINEs). They are given
from the DEFINEs' defaults, with which the deck runs as committed. Everything else reaches
the builder unchanged.
"""
import importlib.util
import math
import sys
from pathlib import Path


def main(argv):
    if len(argv) < 1:
        sys.stderr.write(__doc__)
        return 2
    peer = Path(argv[0]) / "to_mjcf.py"
    if not peer.is_file():
        sys.stderr.write(f"build_peer.py: {peer}: no such file (the MuJoCo peer of e_ped50el)\n")
        return 1
    spec = importlib.util.spec_from_file_location("to_mjcf", peer)
    to_mjcf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(to_mjcf)
    load = to_mjcf.load_generators

    def load_without_dampers(repo):
        mm, ex = load(repo)
        mm.RESTRAINTS[:] = [r for r in mm.RESTRAINTS if r[0] != "FLEX_TORS"]
        heading = ex.DEFAULTS["PedHeading"]
        gap = float(ex.DEFAULTS["CarGap"])
        if not hasattr(ex, "PED_YAW"):
            ex.PED_YAW = heading
        # CAR_X0 = -(Y_HIP |sin(PedHeading)| + LEG_R + CarGap), as make_example.py writes it.
        yaw = float(eval(heading, {"__builtins__": {}}, {"pi": math.pi}))
        ex.CAR_X0 = -(float(mm.num(mm.Y_HIP)) * abs(math.sin(yaw)) + ex.LEG_R + gap)
        return mm, ex

    to_mjcf.load_generators = load_without_dampers
    return to_mjcf.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]) or 0)
