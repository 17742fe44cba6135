"""Cost of classifying points of the k-plane: closed form (the core) vs eigenvalues.

Prints, side by side, the time to classify 10^7 random (k_R, k_Y) points with
``ggstab.classify`` and the time for the same work with batched
``numpy.linalg.eigvals`` of the 6x6 linearized state matrix. The eigenvalue
route is run on a subsample (``--eig-points``, default 10^6) and scaled to the
full count unless ``--full`` is given; it also checks that both agree away from
boundaries. Run: ``python benchmarks/bench_classify.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import recording

from ggstab import classify, stability_margin
from ggstab.core.rigid.ratios import k_pitch_from_ratios
from ggstab.core.rigid.regions import is_stable


def state_matrices(k_R: np.ndarray, k_Y: np.ndarray) -> np.ndarray:
    """6x6 first-order matrices (time in units of 1/Omega) of the linearized equations.

    phi'' + (1 - k_Y) psi' + 4 k_Y phi = 0,  psi'' - (1 - k_R) phi' + k_R psi = 0,
    theta'' + 3 k_P theta = 0; state (phi, psi, theta, phi', psi', theta').
    """
    n = k_R.size
    a = np.zeros((n, 6, 6))
    a[:, 0, 3] = a[:, 1, 4] = a[:, 2, 5] = 1.0
    a[:, 3, 0] = -4.0 * k_Y
    a[:, 3, 4] = -(1.0 - k_Y)
    a[:, 4, 1] = -k_R
    a[:, 4, 3] = 1.0 - k_R
    a[:, 5, 2] = -3.0 * k_pitch_from_ratios(k_R, k_Y)
    return a


def best_of(repeats: int, fn, *args):  # type: ignore[no-untyped-def]
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn(*args)
        times.append(time.perf_counter() - t0)
    return min(times), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=10_000_000)
    parser.add_argument("--eig-points", type=int, default=1_000_000)
    parser.add_argument("--full", action="store_true", help="run eigvals on all points")
    args = parser.parse_args()

    rng = np.random.default_rng(2026)
    k_R = rng.uniform(-1.0, 1.0, args.points)
    k_Y = rng.uniform(-1.0, 1.0, args.points)

    t_core, codes = best_of(3, classify, k_R, k_Y)
    m = args.points if args.full else min(args.eig_points, args.points)
    sub_R, sub_Y = k_R[:m], k_Y[:m]

    def eig_classify(kr: np.ndarray, ky: np.ndarray) -> np.ndarray:
        out = np.empty(kr.size, dtype=bool)
        for s in range(0, kr.size, 250_000):  # bound memory: 6x6 complex per point
            lam = np.linalg.eigvals(state_matrices(kr[s : s + 250_000], ky[s : s + 250_000]))
            out[s : s + 250_000] = lam.real.max(axis=-1) < 1e-9
        return out

    t_eig_sub, eig_stable = best_of(1, eig_classify, sub_R, sub_Y)
    t_eig = t_eig_sub * args.points / m

    # Agreement away from boundaries (roots carry ~1e-12 round-off at double roots).
    clear = np.abs(stability_margin(sub_R, sub_Y)) > 1e-6
    agree = np.mean(is_stable(codes[:m])[clear] == eig_stable[clear])

    n = args.points
    print(f"classify {n:.0e} points (2-core machine, best of 3 for the core)")
    print(
        f"  closed form  ggstab.classify      {t_core:8.3f} s   {t_core / n * 1e9:8.1f} ns/point"
    )
    label = "measured" if m == n else f"scaled from {m:.0e}"
    print(
        f"  eigenvalues  numpy.linalg.eigvals {t_eig:8.3f} s   {t_eig / n * 1e9:8.1f} ns/point"
        f"   ({label})"
    )
    print(f"  speed-up     {t_eig / t_core:8.0f}x")
    print(f"  agreement off boundaries: {agree:.6%} of {clear.sum()} points")


if __name__ == "__main__":
    recording.run(main, __file__)
