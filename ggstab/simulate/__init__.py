"""Nonlinear simulation: integrating the core's equations of motion and judging the result.

The equations of motion live in :mod:`ggstab.core.motion` (pure numpy, vectorized over
a batch of spacecraft); this layer holds the integrator, the measurements taken from
trajectories and the verdict against linear theory.
"""
