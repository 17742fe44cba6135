"""The eccentric-orbit charts of ``map --plane eccentricity``, read from their artists."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.contour import ContourSet
from matplotlib.figure import Figure

from ggstab.core.eccentric.chart import PitchChart, pitch_chart
from ggstab.output.figures.eccentric_chart import pitch_chart_figure


def _contour_vertices(fig: Figure) -> np.ndarray:
    sets = [c for c in fig.axes[0].collections if isinstance(c, ContourSet)]
    assert sets, "no amplitude contours drawn"
    return np.concatenate(
        [np.asarray(p.vertices).reshape(-1, 2) for c in sets for p in c.get_paths()]
    )


@pytest.fixture(scope="module")
def linear_chart() -> PitchChart:
    # About θ = 0 the first-order amplitude 2e/|3k_P − 1| is defined for every k_P,
    # the negative half included: a chart that would draw contours there unmasked.
    return pitch_chart(np.linspace(-1.0, 1.0, 41), np.linspace(0.0, 0.4, 21), periodic=False)


@pytest.fixture(scope="module")
def periodic_chart() -> PitchChart:
    return pitch_chart(np.linspace(-0.6, 0.6, 25), np.linspace(0.0, 0.2, 9))


@pytest.mark.parametrize(
    ("about", "chart"), [("zero", "linear_chart"), ("periodic", "periodic_chart")]
)
def test_no_libration_contour_inside_the_unstable_k_p_below_zero(
    about: str, chart: str, request: pytest.FixtureRequest
) -> None:
    c: PitchChart = request.getfixturevalue(chart)
    vertices = _contour_vertices(pitch_chart_figure(c, about=about))
    assert vertices[:, 0].min() >= 0.0
    # The contours are still there where k_P > 0 (the test is not passed by drawing none).
    assert vertices[:, 0].max() > 0.3


def test_the_masked_chart_keeps_its_cells(linear_chart: PitchChart) -> None:
    # Only the contours are masked: the cells of k_P < 0 are still drawn (unstable, red).
    fig = pitch_chart_figure(linear_chart, about="zero")
    (image,) = fig.axes[0].images
    rgba = np.asarray(image.get_array())
    assert rgba.shape[:2] == (linear_chart.e.size, linear_chart.k_P.size)
    negative = linear_chart.k_P < 0
    assert np.all(rgba[:, negative] == rgba[0, 0])  # one colour: unstable everywhere there


def test_the_eccentric_plane_footnote_cites_the_docs_page() -> None:
    from ggstab.core.eccentric import PlaneCode
    from ggstab.output.figures.eccentric_chart import eccentric_plane_figure

    centres = np.linspace(-0.9, 0.9, 4)
    codes = np.full((4, 4), PlaneCode.STABLE, dtype=np.int8)
    fig = eccentric_plane_figure(
        centres, centres, codes, 0.1, k_y_range=(-1.0, 1.0), k_r_range=(-1.0, 1.0)
    )
    (note,) = fig.texts
    assert "(docs: commands/map)" in note.get_text()
    assert "README" not in note.get_text()
