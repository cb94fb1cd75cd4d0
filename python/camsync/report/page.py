"""What every report shares: figures saved atomically, HTML pages and tables, the provenance
of a run."""

from __future__ import annotations

import html
from pathlib import Path

import matplotlib.pyplot as plt

from ..outputs import atomic_path

DPI = 110


def save_figure(fig, out: Path, name: str) -> str:
    fig.tight_layout()
    with atomic_path(out / name) as partial:
        fig.savefig(partial, dpi=DPI)
    plt.close(fig)
    return name


def html_table(rows: list[tuple[str, str]]) -> str:
    body = "\n".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>" for k, v in rows)
    return f"<table>\n{body}\n</table>\n"


def html_page(title: str, summary: list[tuple[str, str]], images: list[str], note: str = "",
              warning: list[str] | None = None, provenance: list[tuple[str, str]] | None = None,
              captions: dict[str, str] | None = None, warning_title: str = "Not reliable.", extra: str = "") -> str:
    """The report's page: a banner when unreliable, the summary table, each figure with its caption
    (how to read it), extra (the page's own HTML, such as a player), and where the result came
    from."""
    captions = captions or {}
    figures = "\n".join(f'<figure><img src="{html.escape(name)}" alt="{html.escape(name)}">'
                        f'<figcaption>{html.escape(captions.get(name, ""))}</figcaption></figure>' for name in images)
    banner = "" if not warning else (
        f'<div class="banner"><strong>{html.escape(warning_title)}</strong> ' + html.escape("; ".join(warning))
        + "</div>\n")
    origin = "" if not provenance else "<h2>Where it came from</h2>\n" + html_table(provenance)
    return (f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            "<style>body{font-family:sans-serif;margin:2em;max-width:1400px}"
            "th{text-align:left;padding-right:1em;vertical-align:top}img{max-width:100%}"
            "figure{margin:1.5em 0}figcaption{color:#333;max-width:1100px;margin-top:0.3em}"
            ".banner{background:#fde2e1;border:2px solid #c0392b;padding:0.8em;margin:1em 0}</style></head>\n"
            f"<body><h1>{html.escape(title)}</h1>\n{banner}{html_table(summary)}"
            f"<p>{html.escape(note)}</p>\n{extra}{figures}\n{origin}</body></html>\n")


def provenance(files, command: str, seconds: float) -> list[tuple[str, str]]:
    """Rows of where a result came from: each input file (role, path) with its SHA-256, the
    command, and the run time."""
    import hashlib

    rows = []
    for role, path in files:
        if path is None:
            continue
        digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()
        rows.append((role, f"{path} (sha256 {digest[:16]}...)"))
    return rows + [("command", command), ("run time", f"{seconds:.2f} s")]
