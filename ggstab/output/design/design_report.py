"""The design report for people (rich), read from the JSON record of :mod:`.design_json`.

The optimum first, in the spacecraft's own terms: each design variable's value within
its bounds, each objective, and every requirement's value, limit and slack with the
binding ones marked; then the Pareto front (a few of its designs, spread along it),
how the answer was found and what it cost; last, the verdict, naming the active
requirements, or, when nothing is feasible, the binding ones.
"""

from __future__ import annotations

import math
from typing import Any

from rich import box
from rich.console import Console
from rich.table import Table
from rich.text import Text

from ggstab.design.result import ACTIVE_RTOL
from ggstab.output.io.text import rich_text, shortened, visible

#: Designs of the front shown in the table (spread along it, both ends included).
FRONT_ROWS = 10


def _g(x: float | None) -> str:
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.6g}"


def _plural(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _labels(r: dict[str, Any]) -> dict[str, str]:
    return {o["name"]: o["label"] for o in r["problem"]["objectives"]}


#: Widest header of a front's column: a path keeps its end (the component and the key).
HEADER_CHARS = 24


def _header(text: str) -> Text:
    """Return a front column's header: a component's path without its common prefix."""
    short = text.removeprefix("spacecraft.components.")
    return rich_text(shortened(short, HEADER_CHARS, keep_end=True))


def _spread(n: int, k: int) -> list[int]:
    """Return up to ``k`` indices of ``range(n)``, evenly spread, both ends included."""
    if n <= k:
        return list(range(n))
    return sorted({round(i * (n - 1) / (k - 1)) for i in range(k)})


def _variables_table(r: dict[str, Any], design: dict[str, Any]) -> Table:
    t = Table(box=box.SIMPLE_HEAD, pad_edge=False, title="Design variables", title_justify="left")
    t.add_column("variable")
    t.add_column("value", justify="right")
    t.add_column("low", justify="right")
    t.add_column("high", justify="right")
    t.add_column("base", justify="right")
    t.add_column("")
    for v in r["problem"]["variables"]:
        value = design["variables"].get(v["path"])
        t.add_row(
            rich_text(v["path"]),
            _g(value),
            _g(v["low"]),
            _g(v["high"]),
            _g(v["base_value"]),
            _bound(value, v["low"], v["high"]),
        )
    return t


def _bound(value: float | None, low: float, high: float) -> str:
    """Say when a value sits on its bound (within ACTIVE_RTOL of the box): widen it."""
    if value is None:
        return ""
    near = ACTIVE_RTOL * (high - low)
    if value <= low + near:
        return "at low"
    return "at high" if value >= high - near else ""


def _objectives_table(r: dict[str, Any], design: dict[str, Any]) -> Table:
    t = Table(box=box.SIMPLE_HEAD, pad_edge=False, title="Objectives", title_justify="left")
    t.add_column("objective")
    t.add_column("sense")
    t.add_column("value", justify="right")
    for o in r["problem"]["objectives"]:
        t.add_row(rich_text(o["label"]), o["sense"], _g(design["objectives"].get(o["name"])))
    return t


def _slacks_table(design: dict[str, Any], title: str) -> Table:
    t = Table(box=box.SIMPLE_HEAD, pad_edge=False, title=title, title_justify="left")
    t.add_column("requirement")
    t.add_column("value", justify="right")
    t.add_column("limit", justify="right")
    t.add_column("slack", justify="right")
    t.add_column("unit")
    t.add_column("")
    for s in design["slacks"]:
        flag = Text("NOT MET", style="bold red") if not s["met"] else Text("met")
        if s["active"]:
            flag = Text.assemble(flag, ", ", ("active", "bold"))
        t.add_row(s["name"], _g(s["value"]), _g(s["limit"]), _g(s["slack"]), s["unit"], flag)
    return t


def _closest_table(r: dict[str, Any]) -> Table:
    """Nothing feasible: each requirement's best over the candidates, and where."""
    t = Table(
        box=box.SIMPLE_HEAD,
        pad_edge=False,
        title="Closest: each requirement's best among the candidates, alone",
        title_justify="left",
    )
    t.add_column("requirement", no_wrap=True)
    t.add_column("best", justify="right")
    t.add_column("limit", justify="right")
    t.add_column("slack", justify="right")
    t.add_column("unit")
    t.add_column("at")
    for c in r["closest"]:
        best = c["best"]
        if best is None:
            t.add_row(c["name"], "—", _g(c["limit"]), "—", c["unit"], "no candidate judged")
            continue
        at = Text(", ").join(
            Text.assemble(_header(p), f" = {_g(v)}") for p, v in best["variables"].items()
        )
        t.add_row(c["name"], _g(best["value"]), _g(c["limit"]), _g(best["slack"]), c["unit"], at)
    return t


def _front_table(r: dict[str, Any]) -> Table:
    front = r["front"]
    shown = _spread(len(front), FRONT_ROWS)
    more = "" if len(shown) == len(front) else f", {len(shown)} of them shown"
    t = Table(
        box=box.SIMPLE_HEAD,
        pad_edge=False,
        title=f"Pareto front ({_plural(len(front), 'design')}{more})",
        title_justify="left",
    )
    labels = _labels(r)
    names = [o["name"] for o in r["problem"]["objectives"]]
    paths = [v["path"] for v in r["problem"]["variables"]]
    for name in names:
        t.add_column(_header(labels[name]), justify="right", no_wrap=True)
    for path in paths:
        if path not in names:
            t.add_column(_header(path), justify="right", no_wrap=True)
    t.add_column("active")
    for i in shown:
        d = front[i]
        cells = [_g(d["objectives"].get(n)) for n in names]
        cells += [_g(d["variables"].get(p)) for p in paths if p not in names]
        t.add_row(*cells, ", ".join(d["active"]) or "—")
    return t


def verdict_line(r: dict[str, Any]) -> str:
    """Return the report's last line: feasible (and what binds the optimum) or not."""
    if r["feasible"]:
        active = r["optimum"]["active"]
        sits = f"; active: {', '.join(active)}" if active else "; no requirement is active"
        return f"FEASIBLE: the optimum meets every requirement{sits}"
    binding = r["binding"]
    if binding == ["valid"]:
        return (
            "NOT FEASIBLE: no candidate is a body (each has a number a config refuses, "
            "as a length <= 0 or beyond its range): narrow the variables' box"
        )
    names = ", ".join(binding) if binding else "none named"
    return f"NOT FEASIBLE: no design meets every requirement; binding: {names}"


def report_lines(r: dict[str, Any]) -> list[str]:
    """Return the report's closing lines (method, effort, verdict), user text made visible."""
    c = r["candidates"]
    counts = [_plural(c["sampled"], "candidate") + " sampled"]
    if c.get("invalid"):
        counts.append(f"{c['invalid']} invalid (a number a config refuses: no body)")
    if c["feasible"] is not None:
        counts.append(f"{c['feasible']} feasible")
    if r["front"]:
        counts.append(
            f"{c['on_front'] if c['on_front'] is not None else len(r['front'])} on the front"
        )
    draws = r["problem"]["uncertainty_samples"]
    effort = f"{_plural(r['evaluations'], 'case')} evaluated"
    if draws > 1 and r["evaluations"] >= c["sampled"] * draws:
        # (Fewer: the draws move the simulation's start only, assessed once a candidate.)
        effort += f" ({draws} draws per candidate)"
    if r["simulated"]:
        effort += f", {r['simulated']} simulated"
    return [
        f"Method: {visible(r['method'])}",
        f"Candidates: {', '.join(counts)}; {effort}",
        verdict_line(r),
    ]


def render_design(r: dict[str, Any], console: Console) -> None:
    """Print a design record as a rich report.

    Parameters
    ----------
    r : dict
        From :func:`~ggstab.output.design.design_json.design_result_record`.
    console : rich.console.Console
    """
    title = Text.assemble((visible(r["name"]), "bold"), " — ", visible(r["source"]))
    console.rule(title, align="left", style="dim")
    optimum = r["optimum"]
    if optimum is not None:
        several = len(r["problem"]["objectives"]) > 1
        first = r["problem"]["objectives"][0]["label"]
        heading = f"Optimum: the front's best in {first}" if several else "Optimum"
        console.print(rich_text(heading, "bold"))
        console.print(_variables_table(r, optimum))
        console.print(_objectives_table(r, optimum))
        console.print(_slacks_table(optimum, "Requirements at the optimum"))
    if r["front"]:
        console.print(_front_table(r))
    if r.get("closest"):
        console.print(_closest_table(r))
    lines = report_lines(r)
    for line in lines[:-1]:
        console.print(Text(line))
    style = "bold green" if r["feasible"] else "bold red"
    console.print(Text(lines[-1], style=style))
