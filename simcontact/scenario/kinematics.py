"""Which kinematics a scene runs (``solver.kinematics``) and what the finite mode refuses.

``"small"`` (the default): small strain on the undeformed grid. ``"finite"``: the updated
Lagrangian mode of ``docs/finite-deformation.md`` -- every body runs on a moving mapped grid (a
block as the mapped grid of its rectangle), so what the mapped scheme does not do is refused for
every body, and what the moving grid does not do yet on top of it.
"""

from __future__ import annotations

from .models import Layer, Scenario


def is_finite(s: Scenario) -> bool:
    """Whether the scene runs in the finite-deformation mode."""
    return s.solver.kinematics == "finite"


def on_mapped_grid(s: Scenario, name: str) -> bool:
    """Whether bodies.<name> runs the mapped grid's scheme: a mapped body, or any 2D body of a
    finite scene (its grid moves)."""
    b = s.bodies[name]
    return b.kind == "mapped" or (is_finite(s) and not isinstance(b, Layer))


def finite_problems(s: Scenario) -> list[str]:
    """What ``solver.kinematics = "finite"`` cannot run in ``s`` (empty in a small-strain scene).
    A mapped body's own limits are checked with it (checks._check_mapped); a block of a finite
    scene gets the same ones here, named for the mode."""
    if not is_finite(s):
        return []
    why = 'solver.kinematics = "finite"'
    if s.dimension == 1:
        return [f'{why} is built for 2D plane-strain bodies; the scene has 1D layers (allowed: "small")']
    if s.axisymmetric:
        return [f'{why} is built for plane strain; geometry = "axisymmetric" with a moving grid is not built yet '
                '(allowed: kinematics = "small", or geometry = "plane_strain")']
    problems = []
    for name, body in s.bodies.items():
        key = f"bodies.{name}"
        if body.cells is not None and min(body.cells) < 3:
            problems.append(f"{key}.cells: {list(body.cells)} with {why}; allowed: at least 3 cells each way (a side "
                            "node's velocity is extrapolated from the two nodes inward of it)")
        for side, cond in body.sides.items():
            if cond.kind == "periodic":
                problems.append(f"{key}.sides.{side}.kind: 'periodic' is not available with {why} (the seam's "
                                "nodes would move with two bodies' worth of cells); allowed: free, velocity, "
                                "traction, symmetry")
        # every body runs on a moving mapped grid: what the moving grid does not carry yet (the
        # hardening returns' plastic work, side tables, probes are built for fixed cells)
        model = s.materials[body.material].flow_model
        if model not in ("elastic", "ideally plastic"):
            problems.append(f"materials.{body.material}: {model} is not available with {why} ({key} runs on a "
                            "moving mapped grid); allowed: an elastic or ideally plastic material")
        for side, cond in body.sides.items():
            if cond.kind in ("pressure", "traction_table"):
                problems.append(f"{key}.sides.{side}.kind: {cond.kind!r} is not available with {why}; allowed: "
                                "free, velocity, traction, symmetry")
        for pname, probe in s.output.probes.items():
            if probe.body == name:
                problems.append(f"output.probes.{pname}: probes are not available with {why} (the cells move); "
                                "allowed: no probes")
    for cname, c in s.contacts.items():
        if c.is_two_body:
            problems.append(f"contacts.{cname}: two-body contact is not available with {why}; allowed: rigid "
                            "dies with prescribed motion")
        elif (c.body in s.bodies and s.bodies[c.body].kind != "mapped"
              and getattr(s.dies.get(c.die), "rigid_body", None) is not None):
            problems.append(f"contacts.{cname}: a die with mass (dies.{c.die}.rigid_body) is not available with "
                            f"{why}; allowed: a die with prescribed motion")
    return problems
