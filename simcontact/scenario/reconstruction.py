"""Which reconstruction each body's second-order update uses (``solver.reconstruction``).

``"mc"``: the limited corrections of ``solver.limiter`` everywhere. ``"mc_thinc_bvd"``:
MUSCL(MC)-THINC-BVD on the P waves and the sub-cell release at die contacts and free sides, on
every body (the validation refuses it where it is not built). ``"auto"`` (the default):
THINC-BVD exactly where the measurements favour it -- on the bodies that touch a rigid die, in a
split order-2 scene with the MC limiter, on grid (not mapped) bodies; MC everywhere else. There
the release at the contact is what the smeared P wave gets wrong (rebound error 4.3 % at 20
cells across H with MC, 3.5e-7 with THINC-BVD, docs/accuracy.md); a body that touches no die
gains little and pays 2-3x MC's cost per cell-step.
"""

from __future__ import annotations

from .kinematics import on_mapped_grid
from .models import Scenario

THINC_BVD = "mc_thinc_bvd"


def _auto_applies(s: Scenario) -> bool:
    """Whether the scheme has THINC-BVD at all: order 2, split, MC as its linear candidate."""
    sv = s.solver
    return sv.order == 2 and not sv.unsplit and sv.limiter == "mc"


def touches_rigid_die(s: Scenario, body: str) -> bool:
    """Whether a contact puts one of the body's sides against a die."""
    return any(not c.is_two_body and c.body == body for c in s.contacts.values())


def uses_thinc_bvd(s: Scenario, body: str) -> bool:
    """Whether bodies.<body> runs THINC-BVD with the sub-cell release (see the module docstring)."""
    sv = s.solver
    if sv.order != 2 or sv.reconstruction == "mc":
        return False
    if sv.reconstruction == THINC_BVD:
        return True
    return (_auto_applies(s) and not on_mapped_grid(s, body) and not s.axisymmetric
            and touches_rigid_die(s, body))


def auto_reason(s: Scenario, body: str) -> str:
    """The plan's words for what ``"auto"`` chose for the body ('' unless auto at order 2)."""
    sv = s.solver
    if sv.order != 2 or sv.reconstruction != "auto":
        return ""
    if uses_thinc_bvd(s, body):
        return 'solver.reconstruction = "auto": the body touches a rigid die, whose release THINC-BVD keeps sharp'
    if not touches_rigid_die(s, body):
        why = "the body touches no rigid die"
    elif on_mapped_grid(s, body):
        why = ("THINC-BVD is not built for moving grids" if s.bodies[body].kind != "mapped"
               else "THINC-BVD is not built for mapped grids")
    elif s.axisymmetric:
        why = "THINC-BVD's sub-cell side faces are not built for axisymmetric scenes"
    elif sv.unsplit:
        why = "THINC-BVD is not built for the unsplit scheme"
    else:
        why = f"THINC-BVD takes MC as its linear candidate, not {sv.limiter}"
    return f'solver.reconstruction = "auto": {sv.limiter}, {why}'
