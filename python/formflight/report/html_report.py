"""One-page HTML report: the summary table, the figures (embedded PNG) and an interactive
3D Hill-frame path (plotly, library inlined), readable from disk with no server.

The page checks itself on load: every figure decoded, the 3D plot drawn, no script error;
it writes the verdict into the element #render-check (used by the browser test).
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import numpy as np

from formflight.io.atomic import atomic_write_text
from formflight.mission.table import PAPER_TOTAL_DV_M_S, table_rows

_CHECK_JS = """
<script>
window.__errors = [];
window.addEventListener('error', function (e) { window.__errors.push(String(e.message)); });
window.addEventListener('load', function () {
  setTimeout(function () {
    var imgs = Array.prototype.slice.call(document.querySelectorAll('img.figure'));
    var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); }).length;
    var plots = document.querySelectorAll('.js-plotly-plot .main-svg').length;
    var rows = document.querySelectorAll('table.summary tbody tr').length;
    var el = document.getElementById('render-check');
    el.textContent = JSON.stringify({figures: imgs.length, broken_figures: bad, plotly_svgs: plots,
                                     table_rows: rows, errors: window.__errors});
  }, 500);
});
</script>
"""

_STYLE = """
<style>
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
table.summary { border-collapse: collapse; margin: 1em 0; }
table.summary th, table.summary td { border: 1px solid #bbb; padding: 4px 10px; text-align: right; }
table.summary td:first-child, table.summary th:first-child { text-align: left; }
img.figure { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
.warn { color: #a60; font-weight: bold; }
#render-check { display: none; }
</style>
"""


def _fmt(v, nd=4):
    return "&ndash;" if v is None else f"{v:.{nd}f}"


def _table_html(summary: dict) -> str:
    rows = []
    for name, dv, err, pdv, perr in table_rows(summary["phases"]):
        rows.append(f"<tr><td>{html.escape(name)}</td><td>{_fmt(dv)}</td><td>{_fmt(pdv)}</td>"
                    f"<td>{_fmt(err)}</td><td>{_fmt(perr)}</td></tr>")
    rows.append(f"<tr><td>Total dV [m/s]</td><td>{_fmt(summary['total_dv_m_s'], 3)}</td>"
                f"<td>{_fmt(PAPER_TOTAL_DV_M_S, 2)}</td><td></td><td></td></tr>")
    rows.append(f"<tr><td>dV budget [m/s]</td><td>{_fmt(summary['dv_budget_m_s'], 2)}</td><td>14.22</td><td></td><td></td></tr>")
    head = ("<thead><tr><th>phase</th><th>dV [m/s]</th><th>paper dV</th><th>error [m]</th>"
            "<th>paper error</th></tr></thead>")
    return f'<table class="summary">{head}<tbody>{"".join(rows)}</tbody></table>'


def _png(path: Path, alt: str) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
    return f'<figure><img class="figure" alt="{html.escape(alt)}" src="data:image/png;base64,{data}"></figure>'


def _hill_path_3d(history: dict, phases: list, max_points: int = 20000) -> str:
    import plotly.graph_objects as go

    idx = history["phase_row"].astype(int)
    traces = []
    for k, p in enumerate(phases):
        m = np.flatnonzero(idx == k)
        if len(m) == 0:
            continue
        m = m[:: max(1, len(m) * len(phases) // max_points)]
        traces.append(go.Scatter3d(x=history["rel_pos_hill_x_m"][m], y=history["rel_pos_hill_y_m"][m],
                                   z=history["rel_pos_hill_z_m"][m], mode="lines", name=p["name"], line=dict(width=2)))
    fig = go.Figure(traces)
    fig.update_layout(height=600, margin=dict(l=0, r=0, t=30, b=0), title="Deputy in the chief's Hill frame",
                      scene=dict(xaxis_title="x radial [m]", yaxis_title="y along-track [m]", zaxis_title="z normal [m]"))
    return fig.to_html(full_html=False, include_plotlyjs=True, div_id="hill-path-3d")


def write_report(path: Path, summary: dict, figures: dict[str, Path], history: dict) -> Path:
    """Write the mission report (HTML) atomically.

    Parameters
    ----------
    path : pathlib.Path
        The .html file.
    summary : dict
        The mission's summary.json content.
    figures : dict of str to pathlib.Path
        Caption to PNG file, embedded in the page.
    history : dict
        The history columns the interactive 3D plot draws (numpy arrays by name).

    Returns
    -------
    pathlib.Path
        `path`.
    """
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
             f"<title>formflight: {html.escape(summary['scenario'])}</title>", _STYLE, _CHECK_JS, "</head><body>",
             f"<h1>formflight mission report: {html.escape(summary['scenario'])}</h1>",
             f"<p>Seed {summary['seed']}; simulation {summary['wall_time_s']:.2f} s; maneuver optimization "
             f"{summary['optimization_time_s']:.2f} s. Formations: dV per orbit and RMS tracking error; maneuvers: "
             "total dV and arrival position error (overshoot). Paper: Eyer et al. (2010), Table 1.</p>",
             _table_html(summary)]
    for w in summary.get("warnings", []):
        parts.append(f'<p class="warn">warning: {html.escape(w)}</p>')
    parts.append("<h2>Hill-frame path (interactive)</h2>")
    try:
        parts.append(_hill_path_3d(history, summary["phases"]))
    except ImportError:
        # plotly is the optional `report` extra; the rest of the report needs only matplotlib.
        parts.append("<p class='warn'>The interactive 3D path needs plotly: pip install 'formflight[report]'.</p>")
    for caption, p in figures.items():
        parts.append(f"<h2>{html.escape(caption)}</h2>")
        parts.append(_png(p, caption))
    parts.append('<div id="render-check"></div>')
    parts.append(f"<script type='application/json' id='summary-json'>{html.escape(json.dumps(summary))}</script>")
    parts.append("</body></html>")
    atomic_write_text(path, "\n".join(parts))
    return Path(path)
