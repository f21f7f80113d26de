"""What accuracy costs in time: error against exact solutions (or the finest run) versus grid,
scheme order and contact tolerance, next to wall time."""
