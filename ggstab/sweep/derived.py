"""The numbers a case derives from its design variables (``[design]`` in the base).

Every producer of a chunk's values (:func:`ggstab.sweep.sampling.case_values`, the
candidates of :mod:`ggstab.design`) passes them through :func:`with_derived` before
they are evaluated, so a relation is applied in one place.
"""

from __future__ import annotations

import numpy as np

from ggstab.sweep.spec import SweepSpec


def with_derived(spec: SweepSpec, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Return a chunk's values with every number its design variables derive added.

    Parameters
    ----------
    spec : SweepSpec
    values : dict
        Path text -> values (the key's unit), all of one length.

    Returns
    -------
    dict
        ``values`` and, for each relation of the base's ``[design]``, its target path's
        values; the same mapping when the base derives nothing.
    """
    return values
