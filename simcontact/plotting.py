"""Figures of a run (matplotlib): fields on the deformed bodies, contact traces, energies.

``simcontact plot RUN... --kind field --field yielding --times ...`` draws one row per run and
one column per time, like the paper's Fig. 3 (plastic zone on the deformed specimen).
"""

from __future__ import annotations

import tomllib
from contextlib import contextmanager
from pathlib import Path

from .extras import require

matplotlib = require("matplotlib", "simcontact plot")  # the `plot` extra
matplotlib.use("Agg")  # batch tool: never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .output.reader import open_run  # noqa: E402
from .scenario.models import CircleDie, PolygonDie, Scenario  # noqa: E402

DERIVED = ("mises", "plastic_zone")


@contextmanager
def _opened(runs: list[Path]):
    """The run files as DataTrees, closed when the plot is done (or fails)."""
    trees = []
    try:
        for r in runs:
            trees.append(open_run(r))
        yield trees
    finally:
        for t in trees:
            t.close()


def _field(ds, name: str) -> np.ndarray:
    """A body variable, or a derived one: ``mises`` (von Mises stress, Pa), ``plastic_zone``
    (1 where eps_p > 0, i.e. cells that have yielded at some time)."""
    if name == "mises":
        s11, s22, s33, s12 = (ds[k].values for k in ("s11", "s22", "s33", "s12"))
        return np.sqrt(0.5 * ((s11 - s22) ** 2 + (s22 - s33) ** 2 + (s33 - s11) ** 2) + 3 * s12**2)
    if name == "plastic_zone":
        return (ds["eps_p"].values > 0).astype(float)
    if name not in ds:
        raise ValueError(f"no variable {name!r} in this run (have: {', '.join(ds.data_vars)}, {', '.join(DERIVED)})")
    return ds[name].values.astype(float)


def _scenario(tree) -> Scenario:
    return Scenario.model_validate(tomllib.loads(tree.attrs["scenario_toml"]))


def _die_outline(die, t: float, n: int = 400, pose=None) -> tuple[np.ndarray, np.ndarray] | None:
    """World outline of a 2D die at time ``t`` (translation and rotation applied): its constant
    motion, or ``pose = (cx, cy, angle)`` read from the history (a table's or a die with mass)."""
    if isinstance(die, CircleDie):
        a = np.linspace(0, 2 * np.pi, n)
        pts = np.stack([die.center[0] + die.radius * np.cos(a), die.center[1] + die.radius * np.sin(a)])
        centre = die.center
    elif isinstance(die, PolygonDie):
        pts = np.array(die.vertices + [die.vertices[0]], float).T
        centre = tuple(pts[:, :-1].mean(axis=1))
    else:
        return None  # a half-plane has no outline worth drawing
    from .geometry.rigid_die import rotation_centre

    m = die.motion
    c0 = np.array(rotation_centre(die), float)[:, None]
    if pose is not None:
        c, th = np.array(pose[:2], float)[:, None], pose[2]
    else:
        c, th = c0 + np.array(m.velocity, float)[:, None] * t, m.angular_velocity * t
    rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    pts = c + rot @ (pts - c0)
    return pts[0], pts[1]


def _die_pose(tree, name: str, t: float):
    """``(cx, cy, angle)`` of die ``name`` at the history time nearest ``t``, or None when the
    history does not follow it (a die with constant motion)."""
    h = tree["history"].ds
    if f"{name}_x" not in h or f"{name}_y" not in h:
        return None
    k = int(np.argmin(np.abs(h.time.values - t)))
    return float(h[f"{name}_x"].values[k]), float(h[f"{name}_y"].values[k]), float(h[f"{name}_angle"].values[k])


#: fields that are never negative: a sequential colour map from their smallest value
NONNEGATIVE = ("mises", "eps_p")
SEQUENTIAL, DIVERGING = "viridis", "RdBu_r"


def _scaled(units: str) -> tuple[float, str]:
    """The factor and unit a field is drawn in: stresses in MPa, displacements in µm."""
    return {"Pa": (1e-6, "MPa"), "m": (1e6, "µm")}.get(units, (1.0, units))


def _units(ds, field: str) -> str:
    if field == "mises":
        return "Pa"
    if field == "plastic_zone":
        return "1"
    return str(ds[field].attrs.get("units", "")) if field in ds else ""


def _colour_scale(field: str, values: list[np.ndarray]) -> tuple[str, float, float]:
    """One colour map and one range for every panel of ``field``: a diverging map symmetric
    about zero for a signed field (velocity, stress, displacement), else a sequential one."""
    finite = [v[np.isfinite(v)] for v in values]
    lo = min((float(v.min()) for v in finite if v.size), default=0.0)
    hi = max((float(v.max()) for v in finite if v.size), default=1.0)
    if field in NONNEGATIVE:
        return SEQUENTIAL, min(lo, 0.0), hi if hi > min(lo, 0.0) else min(lo, 0.0) + 1.0
    m = max(abs(lo), abs(hi)) or 1.0
    return DIVERGING, -m, m


def _suptitle(fig, text: str, width_in: float) -> None:
    """A figure title wrapped to the figure's width (one panel holds about 11 characters an inch
    at 10 pt)."""
    import textwrap

    fig.suptitle("\n".join(textwrap.wrap(text, max(20, int(width_in * 11)))), fontsize=10)


def _body_names(tree, body: str | None) -> list[str]:
    names = list(tree["bodies"].children)
    if body is None:
        return names
    if body not in names:
        raise ValueError(f"no body {body!r} in this run (bodies: {', '.join(names)})")
    return [body]


def _nearest(ds, t: float) -> int:
    return int(np.argmin(np.abs(ds.time.values - t)))


#: the fields that change sign in the mirror image about x = 0 (an x component of a vector; the
#: shear stress s_xy, in an axisymmetric run s_rz)
ODD_IN_X = ("v1", "s12", "u1")


def field_figure(runs: list[Path], trees, field: str | None, times: list[float] | None, deform: float = 1.0,
                 body: str | None = None, mirror: bool = False):
    """The figure of :func:`plot_fields` (a matplotlib Figure, not yet saved)."""
    names0 = _body_names(trees[0], body)
    first_ds = trees[0][f"bodies/{names0[0]}"].ds
    if field is None:
        field = "yielding" if "yielding" in first_ds else "mises"
    if times is None:
        t_all = first_ds.time.values
        times = list(t_all[np.linspace(0, t_all.size - 1, 4).astype(int)])
    binary = field in ("yielding", "plastic_zone")
    # every panel's bodies: (run, time) -> [(name, X, Y, values, time reached)]
    panels: dict[tuple[int, int], list] = {}
    extent = [np.inf, -np.inf, np.inf, -np.inf]
    for r, (path, tree) in enumerate(zip(runs, trees)):
        for name in _body_names(tree, body):
            ds = tree[f"bodies/{name}"].ds
            if "y" not in ds.dims:
                raise ValueError(f"{path}: bodies/{name} is 1D; plot 1D and 2D runs separately")
            has_u = "u1" in ds and "u2" in ds  # output.fields may leave the displacement out
            for c, t in enumerate(times):
                k = _nearest(ds, t)
                frame = ds.isel(time=k)
                moving = "cell_x" in ds and "time" in ds.cell_x.dims  # finite mode: the current centroids
                if moving:
                    X, Y = frame.cell_x.values, frame.cell_y.values
                elif "cell_x" in ds:  # a mapped body: its grid of centroids
                    X, Y = ds.cell_x.values, ds.cell_y.values
                else:
                    X, Y = np.meshgrid(ds.x.values, ds.y.values)
                if has_u and not moving:  # (a moving grid is already the deformed one)
                    X = X + deform * frame.u1.values
                    Y = Y + deform * frame.u2.values
                v = _field(frame, field)
                panels.setdefault((r, c), []).append((name, X, Y, v, float(ds.time.values[k])))
                if mirror:  # the other half of the meridian plane (x -> -x)
                    panels[r, c].append((None, -X, Y, -v if field in ODD_IN_X else v, float(ds.time.values[k])))
                x_lo = -X.max() if mirror else X.min()
                extent = [min(extent[0], x_lo), max(extent[1], X.max()), min(extent[2], Y.min()),
                          max(extent[3], Y.max())]
    units = _units(first_ds, field)
    factor, shown_units = _scaled(units)
    cmap, vmin, vmax = _colour_scale(field, [p[3] * factor for ps in panels.values() for p in ps])
    aspect = (extent[3] - extent[2] + 3e-3) / (extent[1] - extent[0] + 2e-3)
    panel = 4.2
    width = panel * len(times) + (1.2 if not binary else 0.0)
    fig, axes = plt.subplots(len(trees), len(times), squeeze=False, constrained_layout=True,
                             figsize=(width, (panel * aspect + 0.8) * len(trees) + 0.6))
    mesh = None
    for (r, c), bodies in panels.items():
        ax = axes[r, c]
        s = _scenario(trees[r])
        for name, X, Y, v, _ in bodies:
            if binary:
                ax.pcolormesh(X * 1e3, Y * 1e3, np.full_like(v, 0.15), cmap="Greys", vmin=0, vmax=1, shading="gouraud")
                ax.contourf(X * 1e3, Y * 1e3, v, levels=[0.5, 1.5], colors="none", hatches=["////"])
                ax.contour(X * 1e3, Y * 1e3, v, levels=[0.5], colors="C3", linewidths=0.8)
            else:
                mesh = ax.pcolormesh(X * 1e3, Y * 1e3, v * factor, shading="gouraud", cmap=cmap, vmin=vmin, vmax=vmax)
        t_reached = bodies[0][4]
        for dname, die in s.dies.items():
            outline = _die_outline(die, t_reached, pose=_die_pose(trees[r], dname, t_reached))
            if outline is not None:
                ax.plot(outline[0] * 1e3, outline[1] * 1e3, color="0.3", lw=1)
                if mirror:
                    ax.plot(-outline[0] * 1e3, outline[1] * 1e3, color="0.3", lw=1)
        if mirror:
            ax.axvline(0.0, color="0.5", lw=0.6, ls="--")  # the mirror line (the axis of a body of revolution)
        ax.set_xlim(extent[0] * 1e3 - 1, extent[1] * 1e3 + 1)
        ax.set_ylim(extent[2] * 1e3 - 1.5, extent[3] * 1e3 + 0.5)
        ax.set_aspect("equal")
        names = ", ".join(b[0] for b in bodies if b[0] is not None)
        ax.set_title(f"{_run_label(s, runs[r])}: {names}\nt = {t_reached * 1e6:.2f} µs", fontsize=9)
        # an axisymmetric run draws its (r, z) half-plane (mirrored: the meridian section)
        ax.set_xlabel("r (mm)" if s.axisymmetric else "x (mm)", fontsize=8)
        ax.set_ylabel("z (mm)" if s.axisymmetric else "y (mm)", fontsize=8)
        ax.tick_params(labelsize=7)
    if mesh is not None:  # one colour bar: every panel shares its limits
        label = f"{field} ({shown_units})" if shown_units and shown_units != "1" else field
        fig.colorbar(mesh, ax=axes, shrink=0.8, label=label)
    title = {"yielding": "plastic zone (hatched: yielding at this output)",
             "plastic_zone": "plastic zone (hatched: eps_p > 0)"}.get(field, field)
    deformed = (f"; displacements x {deform:g}" if "u1" in first_ds else "; undeformed (no u1, u2 in the file)")
    _suptitle(fig, title + deformed, width)
    return fig


def plot_fields(runs: list[Path], field: str | None, times: list[float] | None, out: Path, deform: float = 1.0,
                body: str | None = None, mirror: bool = False) -> Path:
    """One row per run, one column per time: ``field`` on every deformed 2D body of the scene (or
    ``body`` alone), displacement x ``deform``, one colour scale for all panels.

    A 1D run (a layer) is drawn by :func:`plot_layer_fields` instead. ``field = None`` draws
    ``yielding`` (the cells returned to the yield surface since the previous output) of a 2D run
    with plasticity, else the von Mises stress. ``mirror``: every body is drawn with its mirror
    image about x = 0 too (an axisymmetric run's whole meridian section; v1, s12, u1 change sign).
    """
    with _opened(runs) as trees:  # closed again however the plot ends
        names = _body_names(trees[0], body)
        if "y" not in trees[0][f"bodies/{names[0]}"].ds.dims:
            fig = layer_figure(runs, trees, field, times, body)
        else:
            fig = field_figure(runs, trees, field, times, deform, body, mirror)
        fig.savefig(out, dpi=130)
        plt.close(fig)
        return out


LAYER_FIELDS = ("v1", "v2", "s11", "s12")


def layer_figure(runs: list[Path], trees, field: str | None, times: list[float] | None, body: str | None = None):
    """1D runs: one row per run, one column per field (``field``, or v1, v2, s11, s12), each
    field along x with one line per output time (colour: time, keyed by a colour bar) and every
    body of the scene (or ``body``) on the same axes."""
    fields = (field,) if field else LAYER_FIELDS
    fig, axes = plt.subplots(len(trees), len(fields), figsize=(3.8 * len(fields) + 1.0, 2.8 * len(trees) + 0.6),
                             squeeze=False, constrained_layout=True)
    cmap = plt.get_cmap(SEQUENTIAL)
    t_max = 0.0
    for r, (path, tree) in enumerate(zip(runs, trees)):
        names = _body_names(tree, body)
        label = _run_label(_scenario(tree), path)
        for name in names:
            ds = tree[f"bodies/{name}"].ds
            if "y" in ds.dims:
                raise ValueError(f"{path}: bodies/{name} is 2D; plot 1D and 2D runs separately")
            t_all = ds.time.values
            t_max = max(t_max, float(t_all[-1]))
            ks = (list(range(t_all.size)) if times is None else sorted({_nearest(ds, t) for t in times}))
            if times is None and len(ks) > 12:  # a readable number of lines
                ks = list(np.unique(np.linspace(0, t_all.size - 1, 12).astype(int)))
            for c, f in enumerate(fields):
                ax = axes[r, c]
                factor, shown = _scaled(_units(ds, f))
                for k in ks:
                    frame = ds.isel(time=k)
                    ax.plot(frame.x.values * 1e3, _field(frame, f) * factor, color=cmap(t_all[k] / max(t_all[-1], 1e-300)),
                            lw=0.9)
                ax.set_ylabel(f"{f} ({shown})" if shown and shown != "1" else f, fontsize=8)
        for c, f in enumerate(fields):
            ax = axes[r, c]
            ax.set_title(f"{label}: {', '.join(names)}", fontsize=9)
            ax.set_xlabel("x (mm, undeformed)", fontsize=8)
            ax.tick_params(labelsize=7)
    key = matplotlib.cm.ScalarMappable(norm=matplotlib.colors.Normalize(0, t_max * 1e6), cmap=cmap)
    fig.colorbar(key, ax=axes, shrink=0.8, label="t (µs)")
    _suptitle(fig, "fields across the layer (colour: time)", 3.8 * len(fields) + 1.0)
    return fig


def plot_layer_fields(runs: list[Path], trees, field: str | None, times: list[float] | None, out: Path,
                      body: str | None = None) -> Path:
    """:func:`layer_figure`, saved to ``out``."""
    fig = layer_figure(runs, trees, field, times, body)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def contact_figure(runs: list[Path], trees, contact: str | None = None):
    """The figure of :func:`plot_contact`."""
    fig, axes = plt.subplots(len(trees), 2, figsize=(11, 2.8 * len(trees) + 0.4), squeeze=False,
                             constrained_layout=True)
    cmap = plt.get_cmap(SEQUENTIAL)
    t_max = 0.0
    for r, (path, tree) in enumerate(zip(runs, trees)):
        if "contacts" not in tree.children:
            raise ValueError(f"{path}: the run has no contact")
        names = list(tree["contacts"].children)
        name = contact or names[0]
        if name not in names:
            raise ValueError(f"{path}: no contact {name!r} (contacts: {', '.join(names)})")
        c = tree[f"contacts/{name}"].ds
        x = c.point_x.values if np.ptp(c.point_x.values) > 0 else c.point_y.values
        t = c.time.values
        t_max = max(t_max, float(t[-1]))
        for k in range(t.size):
            col = cmap(t[k] / max(t[-1], 1e-300))
            axes[r, 0].plot(x * 1e3, c.pressure.values[k] / 1e6, color=col, lw=0.8)
            axes[r, 1].plot(x * 1e3, c.shear.values[k] / 1e6, color=col, lw=0.8)
        label = _run_label(_scenario(tree), path)
        s = _scenario(tree)
        body = s.contacts[name].body if name in s.contacts else ""
        for ax, what in zip(axes[r], ("pressure", "shear")):
            ax.set_title(f"{label}: contacts.{name} on {body}", fontsize=9)
            ax.set_ylabel(f"{what} (MPa)", fontsize=8)
            ax.set_xlabel("contact point position (mm, undeformed)", fontsize=8)
            ax.tick_params(labelsize=7)
    key = matplotlib.cm.ScalarMappable(norm=matplotlib.colors.Normalize(0, t_max * 1e6), cmap=cmap)
    fig.colorbar(key, ax=axes, shrink=0.8, label="t (µs)")
    return fig


def plot_contact(runs: list[Path], out: Path, contact: str | None = None) -> Path:
    """Pressure and shear along the contact, one line per output time (colour: time, keyed by a
    colour bar), one row per run."""
    with _opened(runs) as trees:  # closed again however the plot ends
        fig = contact_figure(runs, trees, contact)
        fig.savefig(out, dpi=130)
        plt.close(fig)
        return out


ENERGY_TERMS = (("kinetic_energy", "-"), ("strain_energy", "--"), ("plastic_work", ":"), ("friction_work", "-."),
                ("external_work", (0, (5, 1, 1, 1))))


def energy_figure(runs: list[Path], trees):
    """The figure of :func:`plot_energy`: every run on one axes (colour: run, line style: term),
    and each run's balance E(t) + dissipated - external - E(0), zero for a scheme that creates
    no energy."""
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    units = ""
    for i, (path, tree) in enumerate(zip(runs, trees)):
        h = tree["history"].ds
        t = h.time.values * 1e6
        colour = f"C{i}"
        label = _run_label(_scenario(tree), path) + (f" ({Path(path).name})" if len(runs) > 1 else "")
        for name, style in ENERGY_TERMS:
            ax.plot(t, h[name].values, color=colour, ls=style, lw=1.1, label=f"{label}: {name.replace('_', ' ')}")
        total = (h.kinetic_energy + h.strain_energy + h.plastic_work + h.friction_work - h.external_work).values
        for name in h.data_vars:  # the dies with mass
            if name.endswith("_kinetic_energy") and name != "kinetic_energy":
                ax.plot(t, h[name].values, color=colour, ls=(0, (1, 1)), lw=1.1,
                        label=f"{label}: {name.replace('_', ' ')}")
                total = total + h[name].values
        ax.plot(t, total - total[0], color=colour, lw=2.0, alpha=0.6, label=f"{label}: balance - E(0)")
        units = str(h.kinetic_energy.attrs.get("units", ""))
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("t (µs)")
    ax.set_ylabel(f"energy ({units})" if units else "energy")
    ax.set_title("energies; balance = kinetic + strain + dissipated - external work, less its initial value",
                 fontsize=9, wrap=True)
    ax.legend(fontsize=6, ncol=max(1, len(runs)), loc="best")
    return fig


def plot_energy(runs: list[Path], out: Path) -> Path:
    """Energy histories of every run on one axes, with each run's energy balance relative to its
    initial energy."""
    with _opened(runs) as trees:  # closed again however the plot ends
        fig = energy_figure(runs, trees)
        fig.savefig(out, dpi=130)
        plt.close(fig)
        return out


def default_history_variables(tree) -> list[str]:
    """What ``--kind history`` draws when no ``--field`` is given: each die with mass's velocity
    and contact force, else the total contact force."""
    h = tree["history"].ds
    dies = [n.removesuffix("_kinetic_energy") for n in h.data_vars
            if n.endswith("_kinetic_energy") and n != "kinetic_energy"]
    out = []
    for d in dies:
        out += [v for v in (f"{d}_vx", f"{d}_vy", f"{d}_force_x", f"{d}_force_y") if v in h]
    return out or ["contact_force_x", "contact_force_y"]


def plot_history(runs: list[Path], variables: list[str] | None, out: Path) -> Path:
    """One panel per history variable against time, one line per run (default
    :func:`default_history_variables` of the first run)."""
    with _opened(runs) as trees:  # closed again however the plot ends
        names = variables or default_history_variables(trees[0])
        for path, tree in zip(runs, trees):
            h = tree["history"].ds
            missing = [n for n in names if n not in h]
            if missing:
                raise ValueError(f"{path}: no history variable {', '.join(missing)} (have: {', '.join(h.data_vars)})")
        cols = min(len(names), 2)
        rows = (len(names) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 2.8 * rows + 0.3), squeeze=False,
                                 constrained_layout=True)
        for i, name in enumerate(names):
            ax = axes[i // cols, i % cols]
            for path, tree in zip(runs, trees):
                h = tree["history"].ds
                ax.plot(h.time.values * 1e6, h[name].values, lw=1.0, label=_run_label(_scenario(tree), path))
            h0 = trees[0]["history"].ds[name]
            ax.set_title(f"{name} ({h0.attrs.get('units', '')})", fontsize=9)
            ax.set_xlabel("t (µs)", fontsize=8)
            ax.tick_params(labelsize=7)
            if len(runs) > 1:
                ax.legend(fontsize=7)
        for j in range(len(names), rows * cols):
            axes[j // cols, j % cols].set_visible(False)
        fig.savefig(out, dpi=130)
        plt.close(fig)
        return out


def _first_body(tree) -> str:
    return next(iter(tree["bodies"].children))


def _run_label(s: Scenario, path: Path) -> str:
    fr = [c.friction for c in s.contacts.values()]
    return f"{s.name}" + (f", f = {fr[0]:g}" if len(fr) == 1 else "")
