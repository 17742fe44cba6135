"""Attitude motion of a spacecraft in orbit, vectorized over a batch axis.

Kinematics, the nonlinear equations of motion and the linearized system.
"""
