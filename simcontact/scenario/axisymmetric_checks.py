"""What an axisymmetric scene (``geometry = "axisymmetric"``) must satisfy, and what it does not
do yet; each problem one line starting with the dotted key it is about."""

from __future__ import annotations

from .models import Layer, Scenario

#: the side loads the axisymmetric scheme builds (each face weighted by 2 pi r)
AXISYMMETRIC_SIDE_KINDS = ("free", "velocity", "traction", "symmetry", "periodic")


def check_axisymmetric(s: Scenario) -> list[str]:
    """The problems of an axisymmetric scene (empty for plane strain)."""
    if not s.axisymmetric:
        return []
    if s.dimension == 1:
        return ["geometry: 'axisymmetric' needs 2D bodies (the (r, z) half-plane); a 1D layer is plane only; "
                "allowed: 'plane_strain', or blocks / mapped bodies"]
    from ..geometry.axis import AXIS_RTOL, axis_sides_of, body_size, smallest_radius

    problems = []
    for name, b in s.bodies.items():
        key = f"bodies.{name}"
        if isinstance(b, Layer):  # mixed scenes have their own message
            continue
        r_min = smallest_radius(b)
        if r_min < -AXIS_RTOL * body_size(b):
            where = f"origin x = {b.origin[0]:g} m" if b.kind == "block" else f"a node at x = {r_min:g} m"
            problems.append(f"{key}: the body crosses the axis ({where}); in an axisymmetric scene x is the "
                            "radius r; allowed: x >= 0 everywhere (a side on x = 0 is the axis)")
            continue
        for side in axis_sides_of(b):
            if side in b.sides:
                problems.append(f"{key}.sides.{side}: this side lies on the axis r = 0, whose condition "
                                "(v_r = 0, s_rz = 0) is set automatically; allowed: no condition on it")
            for cname, c in s.contacts.items():
                if (c.body, c.side) == (name, side) or (c.other_body, c.other_side) == (name, side):
                    problems.append(f"contacts.{cname}: {key} side {side} lies on the axis r = 0; allowed: a "
                                    "contact on a side off the axis")
        for side, cond in b.sides.items():
            if cond.kind not in AXISYMMETRIC_SIDE_KINDS:
                problems.append(f"{key}.sides.{side}.kind: {cond.kind!r} is not available in an axisymmetric "
                                f"scene; allowed: {', '.join(AXISYMMETRIC_SIDE_KINDS)}")
            elif cond.kind == "periodic" and side in ("left", "right"):
                problems.append(f"{key}.sides.{side}.kind: periodic along r is not an axisymmetric body; "
                                "allowed: periodic bottom and top (along z)")
        if b.initial_velocity[0] != 0.0:
            problems.append(f"{key}.initial_velocity: [{b.initial_velocity[0]:g}, {b.initial_velocity[1]:g}] "
                            "has a radial part, which a body of revolution cannot have on its axis; allowed: "
                            "[0, v_z]")
        if b.initial_wave is not None:
            problems.append(f"{key}.initial_wave: a plane wave is not axisymmetric; allowed: no initial_wave "
                            "in an axisymmetric scene")
        model = s.materials[b.material].flow_model if b.material in s.materials else "elastic"
        if model not in ("elastic", "ideally plastic"):
            problems.append(f"materials.{b.material}: {model} is not available in an axisymmetric scene "
                            f"({key}): its plastic work is summed with one cell volume; allowed: an elastic or "
                            "ideally plastic material")
    if s.solver.order == 2 and s.solver.unsplit:
        problems.append("solver.unsplit: true is not available in an axisymmetric scene; allowed: false (the "
                        "split second-order scheme)")
    if s.solver.order == 2 and s.solver.reconstruction == "mc_thinc_bvd":
        problems.append("solver.reconstruction: 'mc_thinc_bvd' is not available in an axisymmetric scene (its "
                        "sub-cell side faces are not weighted by r); allowed: 'mc' or 'auto' (which takes MC there)")
    for cname, c in s.contacts.items():
        if c.is_two_body:
            problems.append(f"contacts.{cname}: two-body contact is not available in an axisymmetric scene "
                            "(its force exchange is per unit depth, not weighted by 2 pi r); allowed: a rigid "
                            "die against a body")
    for dname, d in s.dies.items():
        key = f"dies.{dname}"
        if d.rigid_body is not None:
            problems.append(f"{key}.rigid_body: a die with mass is not available in an axisymmetric scene; "
                            "allowed: a die with prescribed motion")
        m = d.motion
        if m.table is not None:
            if any(v[0] != 0.0 for v in (m.table.velocity or [])) or any(v[0] != 0.0 for v in (m.table.displacement or [])) \
                    or m.table.rotates:
                problems.append(f"{key}.motion.table: a die of an axisymmetric scene moves along the axis only; "
                                "allowed: x parts 0, no rotation")
        elif m.velocity[0] != 0.0 or m.angular_velocity != 0.0:
            problems.append(f"{key}.motion: velocity [{m.velocity[0]:g}, {m.velocity[1]:g}] m/s, angular "
                            f"velocity {m.angular_velocity:g} rad/s; a die of an axisymmetric scene moves along "
                            "the axis only; allowed: velocity [0, v_z], angular_velocity 0")
    return problems
