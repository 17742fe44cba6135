"""Physics-free numerics: the batched DOP853 integrator, the RK4 stepper, tone and growth fits."""
