"""Compare results with a baseline: an earlier ``--format json`` output of the same command.

``check``: bodies are matched by source path, then (for those left) by spacecraft
name; each current record gains a ``baseline`` entry (verdict, margin and mode
frequencies before and after), and bodies of the baseline that are gone are listed
as vanished. ``sweep``: the stable fraction, the lower end of its 95 % interval, the
worst-case margin and the boundary crossings before and after.

With a largest allowed margin drop, a drop of more than it, a verdict that got
worse (or, for a sweep, a stable fraction or interval end that fell by more than
it, or a crossing that appeared) is a failure, listed in ``failures`` with the body,
the old and new values and the change. The baseline is read and validated by
:func:`ggstab.config.baseline.read_baseline`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ggstab.config.baseline import Baseline, Record
from ggstab.output.io.text import markdown

#: Relative change of a frequency below which it is reported as unchanged (the
#: same config analysed twice gives the same bits; this absorbs printing round-off).
FREQUENCY_RTOL = 1e-9


# --- check ---------------------------------------------------------------------------


def verdict(r: Record) -> str:
    """Return a record's verdict in words: ``error``, ``unstable``, ``critical``, ``stable``.

    A stable body held only gyroscopically (energy dissipation would destabilize it)
    is ``stable (gyroscopic only)``.
    """
    if r.get("error") is not None:
        return "error"
    if not r.get("stable"):
        critical = r.get("region") == "critical" or r.get("stability") == "critical"
        return "critical" if critical else "unstable"
    return "stable (gyroscopic only)" if r.get("stability") == "gyroscopic" else "stable"


_RANK = {"unstable": 0, "critical": 1, "stable (gyroscopic only)": 2, "stable": 3}


def _worse(old: Record, new: Record) -> bool:
    a, b = verdict(old), verdict(new)
    if b == "error":
        return a != "error"
    if a == "error":
        return False
    if "stability" not in old or "stability" not in new:  # a baseline of before issue 9
        a, b = a.replace(" (gyroscopic only)", ""), b.replace(" (gyroscopic only)", "")
    return _RANK[b] < _RANK[a]


def _change(old: float | None, new: float | None) -> float | None:
    if old is None or new is None:
        return None
    change = float(new) - float(old)
    return change if math.isfinite(change) else None


def _g(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.4g}"


def _body(r: Record) -> str:
    return r["source"] if r.get("name") is None else f"{r['source']} ({r['name']})"


def _frequencies(old: Record, new: Record) -> list[Record]:
    before = {m["name"]: m.get("frequency_over_omega") for m in old.get("modes") or []}
    out = []
    for m in new.get("modes") or []:
        if m["name"] not in before:
            continue
        a, b = before[m["name"]], m.get("frequency_over_omega")
        change = _change(a, b)
        if change is None and a is None and b is None:
            continue
        changed = change is None or abs(change) > FREQUENCY_RTOL * max(abs(a), abs(b), 1e-300)
        out.append({"mode": m["name"], "from": a, "to": b, "change": change, "changed": changed})
    return out


def _compare_body(
    old: Record, new: Record, matched_by: str, max_drop: float | None
) -> dict[str, Any]:
    worse = _worse(old, new)
    margin_change = _change(old.get("margin"), new.get("margin"))
    frequencies = _frequencies(old, new)
    failures = []
    if max_drop is not None and worse:
        failures.append(
            f"{_body(new)}: verdict got worse: {verdict(old)} -> {verdict(new)} "
            f"(margin {_g(old.get('margin'))} -> {_g(new.get('margin'))})"
        )
    elif max_drop is not None and margin_change is not None and -margin_change > max_drop:
        failures.append(
            f"{_body(new)}: margin fell from {_g(old['margin'])} to {_g(new['margin'])} "
            f"({margin_change:+.4g}; at most {max_drop:g} allowed)"
        )
    same = (
        verdict(old) == verdict(new)
        and margin_change in (0.0, None)
        and old.get("margin") == new.get("margin")
        and not any(f["changed"] for f in frequencies)
        and old.get("name") == new.get("name")
        and old["source"] == new["source"]
    )
    return {
        "status": "unchanged" if same else "changed",
        "matched_by": matched_by,
        "source": old["source"],
        "name": old.get("name"),
        "verdict": {"from": verdict(old), "to": verdict(new), "worse": worse},
        "margin": {"from": old.get("margin"), "to": new.get("margin"), "change": margin_change},
        "frequencies": frequencies,
        "failures": failures,
    }


@dataclass(frozen=True)
class CheckComparison:
    """Records with their ``baseline`` entries, the vanished bodies and the failures."""

    records: list[Record]
    vanished: list[Record]
    max_drop: float | None
    path: str

    @property
    def failures(self) -> list[str]:
        """Every failure message, in record order."""
        return [f for r in self.records for f in r["baseline"]["failures"]]

    def document(self) -> Record:
        """Return the top-level ``baseline`` entry of the JSON document."""
        return {
            "file": self.path,
            "max_margin_drop": self.max_drop,
            "vanished": [{"source": v["source"], "name": v.get("name")} for v in self.vanished],
            "failed": bool(self.failures),
        }


def compare_check(
    baseline: Baseline, records: Sequence[Record], max_drop: float | None = None
) -> CheckComparison:
    """Compare check records with a baseline, body by body.

    Parameters
    ----------
    baseline : Baseline
        From :func:`read_baseline` (schema ``ggstab.check/1``).
    records : sequence of dict
        The current run's records, in order.
    max_drop : float, optional
        Largest allowed margin drop; with it, a larger drop or a worse verdict is a
        failure.

    Returns
    -------
    CheckComparison
        Copies of ``records``, each with a ``baseline`` entry: ``status`` (``new``,
        ``changed``, ``unchanged``), ``matched_by`` (``source`` or ``name``), the
        baseline's ``source`` and ``name``, ``verdict``, ``margin``, ``frequencies``
        and ``failures``.
    """
    used: set[int] = set()
    match: dict[int, tuple[int, str]] = {}
    for how in ("source", "name"):
        # Baseline bodies by source (or name), in order: one pass, however many files.
        by_key: dict[Any, list[int]] = {}
        for k, old in enumerate(baseline.records):
            if k not in used and old.get(how) is not None:
                by_key.setdefault(old[how], []).append(k)
        for n, r in enumerate(records):
            candidates = by_key.get(r.get(how)) if n not in match else None
            if candidates:
                found = candidates.pop(0)
                used.add(found)
                match[n] = (found, how)
    left = [k for k in range(len(baseline.records)) if k not in used]
    out = []
    for n, r in enumerate(records):
        if n in match:
            k, how = match[n]
            entry = _compare_body(baseline.records[k], r, how, max_drop)
        else:
            entry = {
                "status": "new",
                "matched_by": None,
                "source": None,
                "name": None,
                "verdict": {"from": None, "to": verdict(r), "worse": False},
                "margin": {"from": None, "to": r.get("margin"), "change": None},
                "frequencies": [],
                "failures": [],
            }
        out.append({**r, "baseline": entry})
    # A leftover baseline body whose file is checked now is a duplicate (the file was
    # given twice then), not a body that vanished.
    checked = {r.get("source") for r in records}
    vanished = [
        baseline.records[k] for k in left if baseline.records[k].get("source") not in checked
    ]
    return CheckComparison(out, vanished, max_drop, baseline.path)


def change_line(r: Record) -> str | None:
    """Return a plain line saying how a compared record changed (None when it did not).

    Parameters
    ----------
    r : dict
        A record from :attr:`CheckComparison.records`.

    Returns
    -------
    str or None
    """
    b = r["baseline"]
    if b["status"] == "new":
        return f"{_body(r)}: new ({b['verdict']['to']}, margin {_g(r.get('margin'))})"
    if b["status"] == "unchanged":
        return None
    parts = []
    if b["source"] != r["source"] or b["name"] != r.get("name"):
        parts.append(f"was {_body(b)}")
    v, m = b["verdict"], b["margin"]
    if v["from"] != v["to"]:
        parts.append(f"verdict {v['from']} -> {v['to']}")
    if m["change"] is not None and m["change"] != 0.0:
        parts.append(f"margin {_g(m['from'])} -> {_g(m['to'])} ({m['change']:+.4g})")
    moved = [f for f in b["frequencies"] if f["changed"]]
    if moved:
        parts.append(
            "frequencies "
            + ", ".join(f"{f['mode']} {_g(f['from'])} -> {_g(f['to'])}" for f in moved)
            + " (x orbit rate)"
        )
    return f"{_body(r)}: " + "; ".join(parts or ["changed"])


def change_lines(c: CheckComparison) -> list[str]:
    """Return one plain line per body that changed, appeared or vanished (none if all same)."""
    lines = [line for r in c.records if (line := change_line(r)) is not None]
    lines += [f"{_body(v)}: vanished (in the baseline, not checked now)" for v in c.vanished]
    return lines


def check_markdown(c: CheckComparison) -> str:
    """Return a Markdown table of the changes since the baseline (user text escaped)."""
    out = [
        f"### Changes since the baseline {markdown(c.path)}",
        "",
        "| File | Spacecraft | Change | Verdict | Margin | Change of margin |",
        "|---|---|---|---|---:|---:|",
    ]
    for r in c.records:
        b = r["baseline"]
        v, m = b["verdict"], b["margin"]
        kind = "FAILED" if b["failures"] else b["status"]
        if b["status"] != "new" and (b["source"] != r["source"] or b["name"] != r.get("name")):
            kind += f" (was {markdown(_body(b))})"
        shown = v["to"] if v["from"] in (None, v["to"]) else f"{v['from']} → {v['to']}"
        same = m["from"] is None or m["change"] in (0.0, None)
        margin = _g(m["to"]) if same else f"{_g(m['from'])} → {_g(m['to'])}"
        delta = "" if m["change"] in (0.0, None) else f"{m['change']:+.4g}"
        name = "" if r.get("name") is None else markdown(r["name"])
        out.append(f"| {markdown(r['source'])} | {name} | {kind} | {shown} | {margin} | {delta} |")
    for v in c.vanished:
        name = "" if v.get("name") is None else markdown(v["name"])
        out.append(
            f"| {markdown(v['source'])} | {name} | vanished | {verdict(v)} "
            f"| {_g(v.get('margin'))} | |"
        )
    if c.failures:
        out += ["", *[f"- **failed:** {markdown(f)}" for f in c.failures]]
    return "\n".join(out) + "\n"


# --- sweep ---------------------------------------------------------------------------


def _pair_crossings(old: list[Record], new: list[Record]) -> list[Record]:
    """Pair the crossings of two sweeps by (from, to) regions, in order along the sweep.

    Only crossings along the same parameters pair: one at another path (a parameter
    renamed or replaced) is new, and the baseline's is vanished.
    """
    out: list[Record] = []
    unused = list(old)

    def same(o: Record, c: Record) -> bool:
        return (o["from"], o["to"]) == (c["from"], c["to"]) and set(o["at"]) == set(c["at"])

    for c in new:
        found = next((o for o in unused if same(o, c)), None)
        if found is None:
            out.append({"from": c["from"], "to": c["to"], "status": "new", "at": c["at"]})
            continue
        unused.remove(found)
        moved = {
            k: {"from": found["at"].get(k), "to": v, "change": _change(found["at"].get(k), v)}
            for k, v in c["at"].items()
        }
        status = (
            "moved"
            if any(m["change"] not in (0.0, None) for m in moved.values())
            else ("unchanged")
        )
        out.append({"from": c["from"], "to": c["to"], "status": status, "at": moved})
    out += [
        {"from": o["from"], "to": o["to"], "status": "vanished", "at": o["at"]} for o in unused
    ]
    return out


def _lower(r: Record) -> float | None:
    ci = r.get("stable_fraction_ci95")
    return None if ci is None else ci[0]


def _worst(r: Record) -> float | None:
    # With a wheel or a damping the worst case is the fastest-growing one, and its rigid
    # margin does not measure the damped verdict: not compared.
    w = r.get("worst_case")
    return None if w is None or "stability" in w else w.get("margin")


def compare_sweep(baseline: Baseline, record: Record, max_drop: float | None = None) -> Record:
    """Return a sweep record with its ``baseline`` entry.

    Parameters
    ----------
    baseline : Baseline
        From :func:`read_baseline` (schema ``ggstab.sweep/2``, or ``/1``).
    record : dict
        The current sweep's summary record.
    max_drop : float, optional
        Largest allowed drop of the stable fraction, of the lower end of its 95 %
        interval and of the worst-case margin; with it, a larger drop or a crossing
        that appeared is a failure.

    Returns
    -------
    dict
        A copy of ``record`` with ``baseline``: the baseline's ``file``, ``source``,
        ``name`` and ``cases``, ``stable_fraction``, ``stable_fraction_ci95_lower``,
        ``worst_margin`` (each ``from``, ``to``, ``change``), ``requirement_met``,
        ``crossings`` (``new``, ``vanished``, ``moved``, ``unchanged``) and ``failures``.
    """
    old = baseline.records[0]
    values = {
        "stable_fraction": (old.get("stable_fraction"), record.get("stable_fraction")),
        "stable_fraction_ci95_lower": (_lower(old), _lower(record)),
        "worst_margin": (_worst(old), _worst(record)),
    }
    entry: Record = {
        "file": baseline.path,
        "source": old.get("source"),
        "name": old.get("name"),
        "cases": {"from": old.get("cases"), "to": record.get("cases")},
        "requirement_met": {
            "from": (old.get("requirement") or {}).get("met"),
            "to": record["requirement"]["met"],
        },
    }
    failures = []
    words = {
        "stable_fraction": "stable fraction",
        "stable_fraction_ci95_lower": "lower end of the stable fraction's 95 % interval",
        "worst_margin": "worst-case margin",
    }
    for key, (a, b) in values.items():
        change = _change(a, b)
        entry[key] = {"from": a, "to": b, "change": change}
        if max_drop is not None and change is not None and -change > max_drop:
            failures.append(
                f"{record['source']} ({record['name']}): {words[key]} fell from {_g(a)} to "
                f"{_g(b)} ({change:+.4g}; at most {max_drop:g} allowed)"
            )
    crossings = _pair_crossings(old.get("crossings") or [], record.get("crossings") or [])
    entry["crossings"] = crossings
    if max_drop is not None:
        for c in crossings:
            if c["status"] == "new":
                at = ", ".join(f"{k} = {_g(v)}" for k, v in c["at"].items())
                failures.append(
                    f"{record['source']} ({record['name']}): a new crossing "
                    f"{c['from']} -> {c['to']} at {at}"
                )
    entry["max_margin_drop"] = max_drop
    entry["failures"] = failures
    return {**record, "baseline": entry}


def sweep_lines(record: Record) -> list[str]:
    """Return plain lines describing a sweep's changes since its baseline."""
    b = record["baseline"]
    lines = [f"baseline {b['file']}: {b['cases']['from']} cases then, {b['cases']['to']} now"]
    for key, label in (
        ("stable_fraction", "stable fraction"),
        ("stable_fraction_ci95_lower", "lower 95 % bound"),
        ("worst_margin", "worst-case margin"),
    ):
        v = b[key]
        if v["from"] is None and v["to"] is None:
            continue
        delta = "" if v["change"] is None else f" ({v['change']:+.4g})"
        lines.append(f"{label}: {_g(v['from'])} -> {_g(v['to'])}{delta}")
    lines += [line for _, line in crossing_lines(record)]
    lines += [f"FAILED: {f}" for f in b["failures"]]
    return lines


def crossing_lines(record: Record) -> list[tuple[Record, str]]:
    """Return each crossing that changed since the baseline, with its line in words.

    New, vanished and moved crossings (``moved``: where along each parameter it was and
    is); unchanged ones are left out. Every format (table, Markdown, GitHub
    annotations) says them in these words.
    """
    out = []
    for c in record["baseline"]["crossings"]:
        if c["status"] == "unchanged":
            continue
        if c["status"] == "moved":
            at = ", ".join(f"{k} {_g(m['from'])} -> {_g(m['to'])}" for k, m in c["at"].items())
        else:
            at = ", ".join(f"{k} = {_g(v)}" for k, v in c["at"].items())
        out.append((c, f"crossing {c['from']} -> {c['to']} {c['status']}: {at}"))
    return out
