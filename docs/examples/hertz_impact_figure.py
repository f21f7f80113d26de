"""The contact force of sphere-impact runs against Hertz's (docs/hertz-impact.md).

Usage: ``python docs/examples/hertz_impact_figure.py OUT.png RUN.h5 [RUN.h5 ...]``: one line per
run (labelled by its grid), the exact Hertz history of the first run's scene dashed, and below
the difference run - Hertz.
"""

import math
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from simcontact.exact.hertz import contact_modulus, sphere_impact
from simcontact.output.reader import open_run

out, runs = sys.argv[1], sys.argv[2:]
fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True, constrained_layout=True,
                                  gridspec_kw={"height_ratios": [2, 1]})
exact = None
for path in runs:
    tree = open_run(path)
    scene = tomllib.loads(tree.attrs["scenario_toml"])
    (body,) = scene["bodies"].values()
    (cname,) = scene["contacts"]
    if exact is None:
        m = scene["materials"][body["material"]]
        r = body["shape"]["radius"]
        exact = sphere_impact(m["density"] * 4.0 / 3.0 * math.pi * r ** 3, -body["initial_velocity"][1], r,
                              contact_modulus(m["youngs_modulus"], m["poissons_ratio"]))
    h = tree["history"].ds
    t, f = h.time.values, h[f"{cname}_force_y"].values
    label = f"{body['cells'][0]} x {body['cells'][1]} cells"
    top.plot(t * 1e6, f / 1e3, label=label)
    bottom.plot(t * 1e6, (f - exact.force(t)) / exact.peak_force * 100, label=label)
t = np.linspace(0.0, 1.05 * exact.contact_time, 600)
top.plot(t * 1e6, exact.force(t) / 1e3, "k--", label="Hertz (exact)")
top.set_ylabel("contact force (kN)")
top.set_title(f"sphere on a rigid flat at {exact.speed:g} m/s: t_c = {exact.contact_time * 1e6:.2f} us, "
              f"F_m = {exact.peak_force / 1e3:.3f} kN", fontsize=9)
top.legend(fontsize=8)
bottom.axhline(0.0, color="k", lw=0.5)
bottom.set_ylabel("run - Hertz (% of F_m)")
bottom.set_xlabel("time (us)")
for ax in (top, bottom):
    ax.grid(alpha=0.3)
fig.savefig(out, dpi=130)
print(f"wrote {out}")
