"""Simulation: the bodies as MuJoCo models, the episode read-outs, steps, perturbations and
the NumPy episode loop (the reference; engine/ holds the compiled one)."""
