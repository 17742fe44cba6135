"""A body with a pitch wheel and ring dampers (a gyrostat): verdict, roots, modes, margin."""
