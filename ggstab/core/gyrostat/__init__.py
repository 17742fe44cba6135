"""A body with a pitch wheel and ring dampers (a gyrostat): its roots, modes and margin."""
