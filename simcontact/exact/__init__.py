"""Exact solutions used as oracles in tests and in accuracy studies."""
