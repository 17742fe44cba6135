"""mkdocs hooks of the ggstab site (``hooks:`` in mkdocs.yml).

* The config and sweep spec references are generated from the pydantic schema
  (:mod:`reference`) into the page holding the marker ``<!-- config-reference -->`` or
  ``<!-- sweep-spec-reference -->``; without a marker anywhere, the reference is added at
  the end of ``config.md`` (the spec's: of ``sweep-spec.md`` if it exists), so a
  reference can never be left out.
* The benchmark recordings (``docs/benchmarks/*.txt``, written by
  ``python benchmarks/bench_x.py --record``) are put into the page holding
  ``<!-- benchmark-recordings -->``, one section per script.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import reference

DOCS = Path(__file__).resolve().parent.parent
ROOT = DOCS.parent
BENCHMARKS = ROOT / "benchmarks"
RECORDINGS = DOCS / "benchmarks"

CONFIG_MARKER = "<!-- config-reference -->"
SPEC_MARKER = "<!-- sweep-spec-reference -->"
BENCH_MARKER = "<!-- benchmark-recordings -->"

#: marker -> (generator, the page it goes to when no page holds the marker, the heading
#: it gets when added at the end of a page)
GENERATED = {
    CONFIG_MARKER: (reference.config_reference, "config.md", "Config reference"),
    SPEC_MARKER: (reference.spec_reference, "sweep-spec.md", "Sweep spec reference"),
}


def _holder(marker: str, docs_dir: Path) -> str:
    """Return the page (relative to docs/) that holds a marker, or its default page."""
    for page in sorted(docs_dir.rglob("*.md")):
        if marker in page.read_text(encoding="utf-8"):
            return page.relative_to(docs_dir).as_posix()
    default = GENERATED[marker][1]
    if marker == SPEC_MARKER and not (docs_dir / default).is_file():
        return GENERATED[CONFIG_MARKER][1]
    return default


def recordings() -> str:
    """Return the benchmark recordings as Markdown, one section per benchmark script."""
    out = []
    for script in sorted(BENCHMARKS.glob("bench_*.py")):
        doc = (script.read_text(encoding="utf-8").split('"""')[1]).strip()
        recorded = RECORDINGS / f"{script.stem}.txt"
        text = (
            recorded.read_text(encoding="utf-8")
            if recorded.is_file()
            else f"(not recorded: run python benchmarks/{script.name} --record)"
        )
        out += [
            f"## {script.stem}",
            "",
            doc.split("\n\n")[0].replace("\n", " "),
            "",
            f"`python benchmarks/{script.name}` — recorded:",
            "",
            "```text",
            text.rstrip(),
            "```",
            "",
        ]
    return "\n".join(out)


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    """Put the generated references and the recordings in place of their markers."""
    docs_dir = Path(config["docs_dir"])
    path = page.file.src_uri
    for marker, (generate, _, title) in GENERATED.items():
        if _holder(marker, docs_dir) != path:
            continue
        text = generate()
        markdown = (
            markdown.replace(marker, text)
            if marker in markdown
            else f"{markdown.rstrip()}\n\n## {title}\n\n{text}"
        )
    if BENCH_MARKER in markdown:
        markdown = markdown.replace(BENCH_MARKER, recordings())
    return markdown
