"""ROSS's ``Rotor.run_rubbing`` on tests/data/ross/two_disk.toml, stored for tests/rotor/test_fe_ross.py.

Run with a Python that has ROSS (ross-rotordynamics 2.3.0; never a
dependency of rotorrub), from the repository root:

    /tmp/ross-venv/bin/python tests/data/ross_rub_reference.py

The case: a rub at node 3 (ROSS's ``n = 3``: shaft element 3, whose left
node is node 3), clearance 1e-5 m, contact stiffness 1e7 N/m, no contact
damping, **no friction**, and the two unbalances of two_disk.json, at
105 rad/s from rest, no gravity: three revolutions with ROSS's Newmark
scheme, pseudo-modal reduction to 24 modes (24 and 40 agree to 1e-4 h),
at STEPS and 2 STEPS fixed steps a revolution. Friction is left out
because ROSS's friction is not the tangential Coulomb force of
docs/model.md section 3 (``Rubbing.compute_rubbing_force`` applies
``f |F_normal|`` componentwise with the x sign flipped); without it both
laws are the same radial spring on the penetration. Three revolutions
only: the orbit rubs from the first and the motion is not periodic, so
small differences grow: ROSS at 1000 and 2000 steps a revolution (12
modes) are 1.8 h apart at the fourth revolution's sample (measured).

Writes tests/data/ross/two_disk_rub.json: per run, the steps per
revolution and the node's (x, y) / h once a revolution (t = T, 2T, 3T) and
the largest radius / h within each revolution (over ROSS's steps).
"""

import json
from pathlib import Path

import numpy as np
import ross as rs

HERE = Path(__file__).resolve().parent / "ross"
SPEED = 105.0
RUB = {"node": 3, "clearance": 1.0e-5, "stiffness": 1.0e7, "friction": 0.0}
UNBALANCES = [(2, 2e-4, 0.0), (4, 1e-4, np.pi / 3)]  # node, kg m, rad (two_disk.json's)
MODES = 24
STEPS = 8000
REVOLUTIONS = 3


def run(rotor, steps: int) -> dict:
    period = 2 * np.pi / SPEED
    t = np.arange(REVOLUTIONS * steps + 1) * (period / steps)
    res = rotor.run_rubbing(n=RUB["node"], distance=RUB["clearance"], contact_stiffness=RUB["stiffness"],
                            contact_damping=0.0, friction_coeff=RUB["friction"], torque=False,
                            node=[u[0] for u in UNBALANCES], unbalance_magnitude=[u[1] for u in UNBALANCES],
                            unbalance_phase=[u[2] for u in UNBALANCES], speed=SPEED, t=t,
                            model_reduction={"method": "pseudomodal", "num_modes": MODES})
    y = np.asarray(res.yout)
    d = rotor.number_dof
    x3, y3 = y[:, d * RUB["node"]] / RUB["clearance"], y[:, d * RUB["node"] + 1] / RUB["clearance"]
    r = np.hypot(x3[1:], y3[1:]).reshape(REVOLUTIONS, steps).max(axis=1)
    return {"steps_per_revolution": steps,
            "poincare": [[float(x3[k * steps]), float(y3[k * steps])] for k in range(1, REVOLUTIONS + 1)],
            "max_relative_radius": [float(v) for v in r]}


def main() -> None:
    rotor = rs.Rotor.load(str(HERE / "two_disk.toml"))
    out = {"ross_version": rs.__version__, "rotor": "two_disk.toml", "speed": SPEED, "rub": RUB,
           "unbalance": [{"node": n, "magnitude": m, "phase": p} for n, m, p in UNBALANCES],
           "gravity": 0.0, "num_modes": MODES, "revolutions": REVOLUTIONS,
           "runs": [run(rotor, STEPS), run(rotor, 2 * STEPS)]}
    (HERE / "two_disk_rub.json").write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
