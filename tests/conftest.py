import os

# One BLAS thread per test process, set before numpy is first imported (no pytest plugin
# imports it; subprocesses and xdist workers inherit it). The fits (ggstab.numerics.growth,
# tones) make thousands of small SVDs (2000 x 20), for which OpenBLAS's threads only
# wait for each other: 0.5 s a call instead of 2 ms on a busy 2-core machine, and
# pytest-xdist already runs one worker per core.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, max_examples=200, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


@pytest.fixture(autouse=True)
def _not_on_a_runner(monkeypatch: pytest.MonkeyPatch) -> None:
    # Run under GitHub Actions, every check would append to the job's real summary
    # page and write annotation paths relative to its workspace.
    monkeypatch.delenv("GITHUB_STEP_SUMMARY", raising=False)
    monkeypatch.delenv("GITHUB_WORKSPACE", raising=False)
