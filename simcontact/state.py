"""Named indices of the state components stored per cell.

The state of a body is one float64 array ``q`` of shape ``(NQ, nx)`` in 1D and
``(NQ, ny, nx)`` in 2D (C order, ``x`` fastest). Velocities in m/s, stresses in Pa.
In 1D (plane waves along x) ``S22`` and ``S33`` follow ``lam * v1_x``; in 2D plane
strain ``S33`` follows ``lam * (v1_x + v2_y)``.
"""

V1 = 0  # velocity along x (the layer's normal direction in 1D), m/s
V2 = 1  # velocity along y (the layer's tangential direction in 1D), m/s
S11 = 2  # normal stress sigma_xx, Pa
S22 = 3  # normal stress sigma_yy, Pa
S12 = 4  # shear stress sigma_xy, Pa
S33 = 5  # out-of-plane normal stress sigma_zz, Pa
NQ = 6

NAMES = ("v1", "v2", "s11", "s22", "s12", "s33")
