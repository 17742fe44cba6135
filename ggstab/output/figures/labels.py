"""Labels beside points that avoid each other, the points and the figure's other text.

A greedy placer in the spirit of the map-labelling heuristics of cartography (Imhof's
rules; Christensen, Marks and Shieber, "An empirical study of algorithms for
point-feature label placement", ACM Trans. Graph. 14, 1995): each label in turn takes
the best of a few dozen candidate positions around its point, on rings of growing
radius in eight directions. A candidate is scored by how much it overlaps what is
already placed (the markers, earlier labels, the region names), by how many sweep
cases it covers, and by its distance; it must stay inside the axes. A label set away
from its point (not on the first ring) gets a thin leader line to it, so a cluster of
spacecraft stays readable. Everything is measured in display units once the axes have
their final aspect; offsets are kept in points, so any dpi gives the same layout.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import RendererAgg
from numpy.typing import NDArray

#: Candidate directions, in order of preference: right and a little up (where a
#: reader looks first), left, the diagonals, then straight above and below.
DIRECTIONS = ((1, 0), (-1, 0), (1, 1), (-1, 1), (1, -1), (-1, -1), (0, 1), (0, -1))
#: Gaps (points) between a marker's edge and its label: the first ring touches the
#: marker, the others need a leader line.
RINGS_PT = (2.0, 12.0, 24.0, 40.0, 60.0, 85.0)
#: What a unit of each penalty costs: any overlap of text with text or a marker is
#: far worse than covering sweep cases (each counts, up to a cap: a label may sit on
#: a dense cloud rather than far from its point), then a longer leader.
_OVERLAP, _COVERED, _MAX_COVERED, _DISTANCE, _ORDER = 1000.0, 0.2, 12.0, 0.2, 0.5
#: A leader line crossing a label or a marker, per sample (of 12) inside one.
_CROSSED = 20.0
#: Any overlap at all with a label or marker costs more than the worst crossing.
_ANY_OVERLAP = 1000.0
#: Half-size (display units) of the boxes a placed leader line is kept clear with.
_LEADER_PX = 2.5
#: Sweep cases considered when scoring (a dense cloud is subsampled).
_MAX_SOFT = 3000


@dataclass(frozen=True)
class Label:
    """One label to place.

    Attributes
    ----------
    x, y : float
        The point, in data coordinates.
    text : str
        Shown as given (escape user text before).
    fontsize : float
    radius_pt : float
        The marker's radius in points, kept clear of every label.
    """

    x: float
    y: float
    text: str
    fontsize: float
    radius_pt: float


_BOX = {"boxstyle": "round,pad=0.15", "facecolor": "white", "alpha": 0.75, "linewidth": 0}


def place_labels(
    ax: Any,
    labels: Sequence[Label],
    soft: NDArray[np.float64] | None = None,
    zorder: float = 6.0,
    hard: NDArray[np.float64] | None = None,
    hard_radius_pt: float = 2.5,
) -> list[Any]:
    """Annotate each point with its label where it collides least; return the annotations.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        With its limits set; the texts already on it are avoided.
    labels : sequence of Label
        In order of importance (earlier labels get the better places).
    soft : ndarray, shape (n, 2), optional
        Data points better not covered (sweep cases).
    zorder : float, optional
    hard : ndarray, shape (m, 2), optional
        Data points of markers no label may cover (a curve's cases), each a disc of
        ``hard_radius_pt`` points.
    hard_radius_pt : float, optional

    Returns
    -------
    list of matplotlib.text.Annotation
    """
    if not labels:
        return []
    fig = ax.figure
    ax.apply_aspect()  # the final axes box: an equal aspect shrinks it at draw time
    width, height = fig.bbox.width, fig.bbox.height
    renderer = RendererAgg(int(np.ceil(width)), int(np.ceil(height)), fig.dpi)  # type: ignore[no-untyped-call]
    to_px = fig.dpi / 72.0
    frame = ax.bbox
    points = ax.transData.transform(np.array([(lab.x, lab.y) for lab in labels]))
    radii = np.array([lab.radius_pt * to_px for lab in labels])
    # Hard obstacles (x0, y0, x1, y1): every marker, and the texts already drawn.
    boxes = [(x - r, y - r, x + r, y + r) for (x, y), r in zip(points, radii, strict=True)] + [
        _extent(t, renderer) for t in ax.texts
    ]
    if hard is not None and len(hard):
        h = hard_radius_pt * to_px
        boxes += [
            (x - h, y - h, x + h, y + h)
            for x, y in ax.transData.transform(np.asarray(hard, dtype=np.float64))
        ]
    if soft is not None and len(soft):
        step = -(-len(soft) // _MAX_SOFT)
        soft_px = ax.transData.transform(np.asarray(soft, dtype=np.float64)[::step])
    else:
        soft_px = np.empty((0, 2))
    leaders: list[tuple[float, float, float, float]] = []  # boxes along leader lines
    out = []
    for lab, (px, py), r in zip(labels, points, radii, strict=True):
        w, h = _size(ax, lab, renderer)
        cx, cy, ring = _best(
            (px, py, r, w, h),
            frame,
            np.array(boxes, dtype=np.float64),
            np.array(leaders, dtype=np.float64).reshape(-1, 4),
            soft_px,
            to_px,
        )
        boxes.append((cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2))
        if ring > 0:  # later labels keep off this leader line: small boxes along it
            for f in np.linspace(0.0, 1.0, 16):
                lx, ly = px + (cx - px) * f, py + (cy - py) * f
                leaders.append(
                    (lx - _LEADER_PX, ly - _LEADER_PX, lx + _LEADER_PX, ly + _LEADER_PX)
                )
        arrow = (
            None
            if ring == 0
            else {
                "arrowstyle": "-",
                "color": "0.15",
                "linewidth": 0.6,
                "shrinkA": 0.0,
                "shrinkB": lab.radius_pt + 0.5,
            }
        )
        out.append(
            ax.annotate(
                lab.text,
                (lab.x, lab.y),
                xytext=((cx - px) / to_px, (cy - py) / to_px),
                textcoords="offset points",
                ha="center",
                va="center",
                fontsize=lab.fontsize,
                zorder=zorder,
                clip_on=True,
                bbox=_BOX,
                arrowprops=arrow,
            )
        )
    return out


def _extent(text: Any, renderer: Any) -> tuple[float, float, float, float]:
    box = text.get_window_extent(renderer)
    return (box.x0, box.y0, box.x1, box.y1)


def _size(ax: Any, lab: Label, renderer: Any) -> tuple[float, float]:
    # The label's box as it will be drawn: the text and its padded background.
    probe = ax.text(0, 0, lab.text, fontsize=lab.fontsize, bbox=_BOX)
    box = probe.get_window_extent(renderer)
    probe.remove()
    pad = 2 * 0.15 * lab.fontsize * ax.figure.dpi / 72.0
    return box.width + pad, box.height + pad


def _inside(
    x: NDArray[np.float64], y: NDArray[np.float64], boxes: NDArray[np.float64]
) -> NDArray[np.bool_]:
    # Whether each point (any shape) lies in any of the boxes (n, 4).
    return np.asarray(
        (
            (x[..., None] >= boxes[:, 0])
            & (x[..., None] <= boxes[:, 2])
            & (y[..., None] >= boxes[:, 1])
            & (y[..., None] <= boxes[:, 3])
        ).any(axis=-1),
        dtype=np.bool_,
    )


def _touching(
    x0: NDArray[np.float64],
    y0: NDArray[np.float64],
    x1: NDArray[np.float64],
    y1: NDArray[np.float64],
    boxes: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    # Overlap area with the boxes, and how many boxes overlap, per candidate box.
    ox = np.clip(
        np.minimum(x1[:, None], boxes[:, 2]) - np.maximum(x0[:, None], boxes[:, 0]), 0, None
    )
    oy = np.clip(
        np.minimum(y1[:, None], boxes[:, 3]) - np.maximum(y0[:, None], boxes[:, 1]), 0, None
    )
    area = ox * oy
    return area.sum(axis=1), (area > 0).sum(axis=1).astype(np.float64)


def _best(
    label: tuple[float, float, float, float, float],
    frame: Any,
    boxes: NDArray[np.float64],
    leaders: NDArray[np.float64],
    soft: NDArray[np.float64],
    to_px: float,
) -> tuple[float, float, int]:
    """Return the centre (display units) and ring of the best candidate box.

    ``label`` is the point (px, py), the marker's radius and the label's width and
    height, all in display units.
    """
    px, py, r, w, h = label
    cands = []
    for ring, gap in enumerate(RINGS_PT):
        d = r + gap * to_px
        for order, (dx, dy) in enumerate(DIRECTIONS):
            # The box's near edge (or corner) is d away from the point's centre.
            cx = px + dx * (d + w / 2)
            cy = py + dy * (d + h / 2) + (0.25 * h if dy == 0 else 0.0)
            cands.append((cx, cy, ring, order, d))
    c = np.array(cands)
    x0, y0 = c[:, 0] - w / 2, c[:, 1] - h / 2
    x1, y1 = c[:, 0] + w / 2, c[:, 1] + h / 2
    inside = (x0 >= frame.x0) & (x1 <= frame.x1) & (y0 >= frame.y0) & (y1 <= frame.y1)
    area, _ = _touching(x0, y0, x1, y1, boxes)
    overlap = area / (w * h)
    _, on_leaders = _touching(x0, y0, x1, y1, leaders)
    if len(soft):
        covered = (
            (soft[:, 0] >= x0[:, None])
            & (soft[:, 0] <= x1[:, None])
            & (soft[:, 1] >= y0[:, None])
            & (soft[:, 1] <= y1[:, None])
        ).sum(axis=1)
    else:
        covered = np.zeros(len(c))
    # A leader line (any ring but the first) should not run through another label or
    # marker: sample it from the marker's edge to the box's centre.
    t = np.linspace(0.0, 1.0, 12)[None, :]
    dist = np.hypot(c[:, 0] - px, c[:, 1] - py)[:, None]
    start = np.minimum(r * 1.5 / np.maximum(dist, 1e-9), 1.0)
    frac = start + (1.0 - start) * t
    sx = px + (c[:, 0:1] - px) * frac
    sy = py + (c[:, 1:2] - py) * frac
    # Samples inside the candidate's own box are its text, not a crossing.
    own = (sx >= x0[:, None]) & (sx <= x1[:, None]) & (sy >= y0[:, None]) & (sy <= y1[:, None])
    hit = _inside(sx, sy, boxes) & ~own
    crossed = np.where(c[:, 2] > 0, hit.sum(axis=1), 0)
    score = (
        _OVERLAP * overlap
        + np.where(overlap > 0, _ANY_OVERLAP, 0.0)
        + _CROSSED * (crossed + on_leaders)
        + np.minimum(_COVERED * covered, _MAX_COVERED)
        + _DISTANCE * c[:, 4] / to_px
        + _ORDER * c[:, 3]
        + np.where(inside, 0.0, 1e9)
    )
    i = int(np.argmin(score))
    return float(c[i, 0]), float(c[i, 1]), int(c[i, 2])
