"""Attitude motion of a spacecraft in orbit: kinematics, the nonlinear equations of
motion and the linearized system, vectorized over a batch axis."""
