"""Wave limiters phi(theta) of the high-resolution correction (named table, LeVeque's forms).

``theta`` is the ratio of the upwind face's wave strength to this face's. ``phi = 1`` would be
Lax–Wendroff (oscillatory at jumps); ``phi = 0`` the first-order Godunov scheme.
"""

from numba import njit


@njit(cache=True)
def minmod(theta):
    return max(0.0, min(1.0, theta))


@njit(cache=True)
def mc(theta):
    """Monotonized central (van Leer's MC)."""
    return max(0.0, min(0.5 * (1.0 + theta), 2.0, 2.0 * theta))


@njit(cache=True)
def superbee(theta):
    return max(0.0, min(1.0, 2.0 * theta), min(2.0, theta))


@njit(cache=True)
def van_leer(theta):
    return (theta + abs(theta)) / (1.0 + abs(theta))


# The sweeps take the limiter as a code, not as a function: numba cannot cache a kernel that
# receives another compiled function as an argument (it recompiled in every process).
LIMITER_CODES = {"minmod": 0, "mc": 1, "superbee": 2, "van_leer": 3}


@njit(cache=True, inline="always")
def limit(code, theta):
    """``phi(theta)`` of the limiter with ``LIMITER_CODES`` code ``code``."""
    if code == 1:
        return mc(theta)
    if code == 0:
        return minmod(theta)
    if code == 2:
        return superbee(theta)
    return van_leer(theta)
