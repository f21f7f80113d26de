"""Pure numerical kernels (numba, arrays and scalars only)."""
