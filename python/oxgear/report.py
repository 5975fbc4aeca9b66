"""A small report writer: headings, paragraphs, tables and figures rendered to
Markdown and to a self-contained HTML page (figures as PNG files next to it)."""

from __future__ import annotations

import html
import os
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class _Block:
    kind: str
    payload: object


def _axes_info(fig) -> list[dict]:
    out = []
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            continue
        legend = ax.get_legend()
        # Axes sharing x (stacked panels) carry the label on the bottom one only.
        xlabel = ax.get_xlabel() or next(
            (s.get_xlabel() for s in ax.get_shared_x_axes().get_siblings(ax) if s.get_xlabel()),
            "",
        )
        out.append(
            {
                "xlabel": xlabel,
                "ylabel": ax.get_ylabel(),
                "title": ax.get_title(),
                "lines": len(ax.lines),
                "legend": [t.get_text() for t in legend.get_texts()] if legend else [],
            }
        )
    return out


def _td(text: str) -> str:
    """A table cell; numbers are right-aligned."""
    try:
        float(text)
        cls = " class='n'"
    except ValueError:
        cls = ""
    return f"<td{cls}>{html.escape(text)}</td>"


def _fmt(x) -> str:
    if isinstance(x, float):
        return f"{x:.6g}"
    return str(x)


@dataclass
class Report:
    """Collects a report's content; :meth:`write` renders it into ``out_dir``."""

    out_dir: Path
    title: str
    blocks: list[_Block] = field(default_factory=list)
    #: Per figure written: its file and, per axes, the labels, title and legend
    #: entries (what a legibility check reads).
    figures: list[dict] = field(default_factory=list)

    def __post_init__(self):
        self.out_dir = Path(self.out_dir)
        (self.out_dir / "figures").mkdir(parents=True, exist_ok=True)

    def heading(self, text: str, level: int = 2) -> None:
        self.blocks.append(_Block("heading", (level, text)))

    def paragraph(self, text: str) -> None:
        self.blocks.append(_Block("paragraph", text))

    def bullets(self, items: list[str]) -> None:
        self.blocks.append(_Block("bullets", list(items)))

    def table(self, header: list[str], rows: list[list], caption: str | None = None) -> None:
        self.blocks.append(_Block("table", (header, [[_fmt(c) for c in r] for r in rows], caption)))

    def figure(self, fig, name: str, caption: str) -> Path:
        """Saves a matplotlib figure as figures/<name>.png (atomically) and closes it."""
        import matplotlib.pyplot as plt

        path = self.out_dir / "figures" / f"{name}.png"
        tmp = path.with_suffix(".tmp.png")
        fig.savefig(tmp, dpi=130)
        os.replace(tmp, path)
        self.figures.append({"file": f"figures/{name}.png", "axes": _axes_info(fig)})
        plt.close(fig)
        self.blocks.append(_Block("figure", (f"figures/{name}.png", caption)))
        return path

    # -- rendering ------------------------------------------------------------------
    def markdown(self) -> str:
        out = [f"# {self.title}", ""]
        for b in self.blocks:
            if b.kind == "heading":
                level, text = b.payload
                out += ["#" * level + " " + text, ""]
            elif b.kind == "paragraph":
                out += [b.payload, ""]
            elif b.kind == "bullets":
                out += [f"* {item}" for item in b.payload] + [""]
            elif b.kind == "table":
                header, rows, caption = b.payload
                if caption:
                    out += [f"*{caption}*", ""]
                out.append("| " + " | ".join(header) + " |")
                out.append("|" + "---|" * len(header))
                out += ["| " + " | ".join(r) + " |" for r in rows]
                out.append("")
            elif b.kind == "figure":
                src, caption = b.payload
                out += [f"![{caption}]({src})", "", f"*{caption}*", ""]
        return "\n".join(out)

    def html(self) -> str:
        e = html.escape
        parts = [
            "<!DOCTYPE html><html><head><meta charset='utf-8'>",
            f"<title>{e(self.title)}</title>",
            "<style>body{font-family:sans-serif;max-width:60em;margin:auto;padding:1em}"
            "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #aaa;"
            "padding:.2em .6em;text-align:left}td.n{text-align:right}th{background:#eee}"
            "figure{margin:1em 0}img{max-width:100%}figcaption{font-style:italic}</style>",
            "</head><body>",
            f"<h1>{e(self.title)}</h1>",
        ]
        for b in self.blocks:
            if b.kind == "heading":
                level, text = b.payload
                parts.append(f"<h{level}>{e(text)}</h{level}>")
            elif b.kind == "paragraph":
                parts.append(f"<p>{e(b.payload)}</p>")
            elif b.kind == "bullets":
                parts.append("<ul>" + "".join(f"<li>{e(i)}</li>" for i in b.payload) + "</ul>")
            elif b.kind == "table":
                header, rows, caption = b.payload
                parts.append("<table>")
                if caption:
                    parts.append(f"<caption>{e(caption)}</caption>")
                parts.append("<tr>" + "".join(f"<th>{e(h)}</th>" for h in header) + "</tr>")
                for r in rows:
                    parts.append("<tr>" + "".join(_td(c) for c in r) + "</tr>")
                parts.append("</table>")
            elif b.kind == "figure":
                src, caption = b.payload
                parts.append(
                    f"<figure><img src='{e(src)}' alt='{e(caption)}'>"
                    f"<figcaption>{e(caption)}</figcaption></figure>"
                )
        parts.append("</body></html>")
        return "\n".join(parts)

    def write(self) -> tuple[Path, Path]:
        """Writes report.md and report.html (atomically); returns their paths."""
        paths = []
        for name, text in (("report.md", self.markdown()), ("report.html", self.html())):
            path = self.out_dir / name
            tmp = path.with_suffix(path.suffix + ".tmp")
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, path)
            paths.append(path)
        return paths[0], paths[1]
