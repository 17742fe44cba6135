"""Linear stability of a rigid body in a circular orbit.

Ratios, conditions, roots, regions, the classifier, the exact region geometry, the
margin and the orientation search. Conventions: the Conventions of docs/theory.md
(Schaub and Junkins' naming).
"""
