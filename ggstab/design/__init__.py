"""``ggstab design``: the lightest (or best) design that meets the requirements.

Floor above :mod:`ggstab.sweep`: candidates are sweep chunks evaluated by the one
assessment; :mod:`ggstab.design.search` samples the design box, filters the Pareto
front and polishes a single optimum with scipy's constrained minimizer.
"""
