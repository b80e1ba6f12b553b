"""A small report writer: the same content as ``report.md`` and a self-contained ``report.html``.

Content is a list of blocks: ``("h1"|"h2"|"p"|"code", text)``, ``("table", header, rows)``,
``("image", path, caption)``. Image paths are written relative to the report folder in the
Markdown; the HTML embeds the PNGs (base64 data URIs), so the page is one file.
"""
from __future__ import annotations

import base64
import cmath
import html
import math
import pathlib

__all__ = ["Report", "phase_deg"]


def phase_deg(z):
    """The phase of a process point in degrees in (-360, 0] (a lag, as ``RelayResult.phase``):
    the command line and the report print every phase this way, so that a point just past
    -180 degrees reads -181 in both, not +179 in one of them. NaN for a NaN point."""
    z = complex(z)
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        return math.nan
    deg = math.degrees(cmath.phase(z))
    return deg - 360.0 if deg > 0 else deg


def _fmt(x):
    if isinstance(x, float):
        return f"{x:.4g}"
    return "" if x is None else str(x)


class Report:
    def __init__(self, title):
        self.title = title
        self.blocks = []

    def h2(self, text):
        self.blocks.append(("h2", text))

    def p(self, text):
        self.blocks.append(("p", text))

    def code(self, text):
        self.blocks.append(("code", text))

    def table(self, header, rows):
        self.blocks.append(("table", list(header), [[_fmt(c) for c in r] for r in rows]))

    def image(self, path, caption=""):
        self.blocks.append(("image", pathlib.Path(path), caption))

    def markdown(self, folder):
        out = [f"# {self.title}", ""]
        for b in self.blocks:
            kind = b[0]
            if kind == "h2":
                out += [f"## {b[1]}", ""]
            elif kind == "p":
                out += [b[1], ""]
            elif kind == "code":
                out += ["```", b[1].rstrip("\n"), "```", ""]
            elif kind == "table":
                header, rows = b[1], b[2]
                out.append("| " + " | ".join(header) + " |")
                out.append("|" + "|".join("---" for _ in header) + "|")
                out += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
                out.append("")
            elif kind == "image":
                rel = _rel(b[1], folder)
                out += [f"![{b[2]}]({rel})", "", f"*{b[2]}*", ""]
        return "\n".join(out)

    def html(self, folder):
        e = html.escape
        out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">",
               f"<title>{e(self.title)}</title>",
               "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em}"
               "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
               "padding:0.2em 0.6em;text-align:right}th{background:#eee}img{max-width:100%}"
               "pre{background:#f6f6f6;padding:0.8em;overflow-x:auto}</style></head><body>",
               f"<h1>{e(self.title)}</h1>"]
        for b in self.blocks:
            kind = b[0]
            if kind == "h2":
                out.append(f"<h2>{e(b[1])}</h2>")
            elif kind == "p":
                out.append(f"<p>{e(b[1])}</p>")
            elif kind == "code":
                out.append(f"<pre>{e(b[1])}</pre>")
            elif kind == "table":
                out.append("<table><tr>" + "".join(f"<th>{e(h)}</th>" for h in b[1]) + "</tr>")
                out += ["<tr>" + "".join(f"<td>{e(c)}</td>" for c in r) + "</tr>" for r in b[2]]
                out.append("</table>")
            elif kind == "image":
                out.append(f"<figure><img src=\"{_data_uri(b[1], folder)}\" alt=\"{e(b[2])}\">"
                           f"<figcaption>{e(b[2])}</figcaption></figure>")
        out.append("</body></html>")
        return "\n".join(out)

    def write(self, folder):
        """Write ``report.md`` and ``report.html`` into ``folder``; returns both paths."""
        folder = pathlib.Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        md = folder / "report.md"
        ht = folder / "report.html"
        md.write_text(self.markdown(folder), encoding="utf-8")
        ht.write_text(self.html(folder), encoding="utf-8")
        return md, ht


def _rel(path, folder):
    path = pathlib.Path(path)
    try:
        return str(path.resolve().relative_to(pathlib.Path(folder).resolve()))
    except ValueError:
        return str(path)


def _data_uri(path, folder):
    """A PNG as a ``data:`` URI (the relative path if the file cannot be read)."""
    try:
        data = pathlib.Path(path).read_bytes()
    except OSError:
        return html.escape(_rel(path, folder))
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")
