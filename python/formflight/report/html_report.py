"""One-page HTML report of a mission or a station-keeping run, readable from disk with no
server and small enough to mail: the summary table, the review sections (configuration and
provenance, navigation performance, burns, tracking error per Hill axis, propellant;
report/review_sections.py), an interactive 3D Hill-frame path (report/hill_viewer.py) and
the figures (embedded PNG).

The page checks itself on load: every figure decoded, the 3D path drawn, each review
section's table rows and figures counted, no script error; it writes the verdict into the
element #render-check (used by the browser tests).
"""

from __future__ import annotations

import html
from pathlib import Path

from formflight.io.atomic import atomic_write_text
from formflight.mission.conditions import requirement_caveats
from formflight.mission.table import (
    PAPER_TOTAL_DV_M_S,
    condition_lines,
    error_measure_of,
    fmt_pass,
    table_rows,
)
from formflight.report import review_sections as rs
from formflight.report.hill_viewer import script_json, viewer_html

_CHECK_JS = """
<script>
window.__errors = [];
window.addEventListener('error', function (e) { window.__errors.push(String(e.message)); });
window.addEventListener('load', function () {
  setTimeout(function () {
    var imgs = Array.prototype.slice.call(document.querySelectorAll('img.figure'));
    var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); }).length;
    var rows = document.querySelectorAll('table.summary tbody tr').length;
    var sections = {};
    document.querySelectorAll('section.review').forEach(function (s) {
      var im = Array.prototype.slice.call(s.querySelectorAll('img.figure'));
      sections[s.id] = {table_rows: s.querySelectorAll('tbody tr').length, figures: im.length,
                        broken_figures: im.filter(function (i) { return !(i.complete && i.naturalWidth > 0); }).length,
                        text_chars: s.textContent.length};
    });
    var el = document.getElementById('render-check');
    el.textContent = JSON.stringify({figures: imgs.length, broken_figures: bad, table_rows: rows, sections: sections, hill3d: window.__hill3d || null,
                                     errors: window.__errors});
  }, 500);
});
</script>
"""

_STYLE = """
<style>
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
table.summary, table.review { border-collapse: collapse; margin: 1em 0; }
table.summary th, table.summary td, table.review th, table.review td { border: 1px solid #bbb; padding: 4px 10px; text-align: right; }
table.summary td:first-child, table.summary th:first-child, table.review td:first-child, table.review th:first-child { text-align: left; }
table.summary td.measure, table.summary th.measure { text-align: left; }
table.review { font-size: 0.9em; }
table.review td, table.review th { text-align: left; }
div.scroll { max-height: 420px; overflow-y: auto; border: 1px solid #ddd; }
canvas#hill3d { border: 1px solid #ddd; cursor: grab; max-width: 100%; }
.controls label { margin-right: 0.3em; } .controls button { font-size: 0.8em; margin-right: 1em; }
img.figure { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
.warn { color: #a60; font-weight: bold; }
#render-check { display: none; }
</style>
"""


def _fmt(v, nd=4):
    return "&ndash;" if v is None else f"{v:.{nd}f}"


def _ratio(a, b):
    return None if a is None or not b else a / b


def _table_html(summary: dict) -> str:
    rows = []
    for p, (name, dv, err, pdv, perr) in zip(summary["phases"], table_rows(summary["phases"]), strict=True):
        rows.append(f"<tr><td>{html.escape(name)}</td><td>{_fmt(dv)}</td><td>{_fmt(pdv)}</td>"
                    f"<td>{_fmt(_ratio(dv, pdv), 2)}</td><td>{_fmt(err)}</td><td>{_fmt(perr)}</td>"
                    f"<td>{_fmt(_ratio(err, perr), 2)}</td><td class='measure'>{html.escape(error_measure_of(p))}</td></tr>")
    total = summary["total_dv_m_s"]
    rows.append(f"<tr><td>Total dV [m/s]</td><td>{_fmt(total, 3)}</td><td>{_fmt(PAPER_TOTAL_DV_M_S, 2)}</td>"
                f"<td>{_fmt(_ratio(total, PAPER_TOTAL_DV_M_S), 2)}</td><td></td><td></td><td></td><td></td></tr>")
    rows.append(f"<tr><td>dV budget [m/s]</td><td>{_fmt(summary['dv_budget_m_s'], 2)}</td><td>14.22</td>"
                "<td></td><td></td><td></td><td></td><td></td></tr>")
    head = ("<thead><tr><th>phase</th><th>dV [m/s]</th><th>paper dV</th><th>dV ratio</th><th>error [m]</th>"
            "<th>paper error</th><th>error ratio</th><th class='measure'>error measures</th></tr></thead>")
    return f'<table class="summary">{head}<tbody>{"".join(rows)}</tbody></table>'


def _conditions_html(summary: dict) -> str:
    """The conditions and the requirements sections of a mission report (empty for a
    summary written before they were recorded)."""
    out = []
    if summary.get("conditions"):
        rows = [[html.escape(k), html.escape(v)] for k, v in condition_lines(summary["conditions"])]
        out.append(rs.section("conditions", "Conditions of this run",
                              "<p>The choices where formflight's own scenario (canx45) and the paper's "
                              "conditions (canx45_paper) differ; docs/validation.md isolates each one's effect.</p>"
                              + rs.table(["condition", "value"], rows)))
    if summary.get("requirements"):
        rows = []
        for q in summary["requirements"]:
            m = "&ndash;" if q["measured"] is None else f"{q['measured']:.4g} {html.escape(q['unit'])}"
            verdict = fmt_pass(q["passed"])
            cls = "" if q["passed"] else ' class="warn"'
            rows.append([html.escape(q["requirement"]), html.escape(q["limit"]), m, f"<span{cls}>{verdict}</span>"])
        out.append(rs.section("requirements", "Mission requirements",
                              "<p>Eyer et al. (2010), sections 1-2: sub-metre control, relative navigation "
                              "to 10 cm, the 14.22 m/s of the propellant.</p>"
                              + rs.table(["requirement", "limit", "measured", "verdict"], rows)
                              + "".join(f'<p class="warn">{html.escape(c)}</p>'
                                        for c in requirement_caveats(summary.get("conditions") or {}))))
    return "".join(out)


def _station_keeping_table(summary: dict) -> str:
    keys = [("formation", "formation"), ("separation_m", "separation [m]"), ("reference", "reference"),
            ("orbits", "orbits"), ("navigation", "navigation"), ("dv_m_s", "dV [m/s]"),
            ("dv_per_orbit_m_s", "dV per orbit [m/s]"),
            ("rms_tracking_error_m", "RMS tracking error after the first orbit [m]"),
            ("max_tracking_error_m", "max tracking error [m]"), ("propellant_used_kg", "propellant used [kg]"),
            ("firings", "firings"), ("handoffs", "hand-offs")]
    def cell(v):
        return f"{v:.5g}" if isinstance(v, float) else html.escape(str(v))

    rows = "".join(f"<tr><td>{html.escape(label)}</td><td>{cell(summary.get(k))}</td></tr>"
                   for k, label in keys if k in summary)
    return f'<table class="summary"><thead><tr><th>figure</th><th>value</th></tr></thead><tbody>{rows}</tbody></table>'


def _review(summary: dict, history: dict, firings: dict | None, scenario, out_dir: Path) -> list[str]:
    if scenario is None:
        return ["<p class='warn'>No scenario given: the configuration, navigation, burn, tracking and "
                "propellant sections are left out.</p>"]
    v = rs.RunView(summary, history, firings or {}, scenario)
    return [rs.provenance_section(v), rs.navigation_section(v, out_dir), rs.burn_section(v),
            rs.tracking_section(v, out_dir), rs.propellant_section(v, out_dir),
            rs.section("hill-path", "Deputy path in the chief's Hill frame (interactive)",
                       "<p>Drag to turn, wheel to zoom; the boxes show or hide a phase and the view refits to "
                       "what is shown. All three axes share one scale.</p>" + viewer_html(history, v.phases))]


def write_report(path: Path, summary: dict, figures: dict[str, Path], history: dict, *,
                 firings: dict | None = None, scenario=None) -> Path:
    """Write the report atomically; `figures` maps a caption to a PNG file. With the
    scenario (and the firing log) the review sections are written too.

    Parameters
    ----------
    path : pathlib.Path
        The HTML file to write (a str is taken too); the review sections' figures are
        written in its folder.
    summary : dict
        The run's summary (``summary.json``). A mission's (it has ``"phases"``) gives the
        per-phase table against the paper, from ``"seed"``, ``"wall_time_s"``,
        ``"optimization_time_s"``, ``"total_dv_m_s"`` and ``"dv_budget_m_s"``; a
        station-keeping run's gives a table of those of its keys that the report knows.
        Each of its ``"warnings"`` is printed; the whole is embedded as JSON.
    figures : dict of str to pathlib.Path
        Caption to PNG file, embedded in this order after the review sections.
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,), read by the review sections and the
        3D Hill-frame path.
    firings : dict of str to numpy.ndarray or None
        The firing log, for the burn section; None is an empty log.
    scenario : StationKeepingScenario or MissionScenario or None
        The scenario run; None leaves the review sections and the 3D path out, with a
        paragraph saying so.

    Returns
    -------
    pathlib.Path
        `path`.
    """
    path = Path(path)
    mission = "phases" in summary
    name = html.escape(str(summary.get("scenario", "")))
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'>", f"<title>formflight: {name}</title>",
             _STYLE, _CHECK_JS, "</head><body>",
             f"<h1>formflight {'mission' if mission else 'station-keeping'} report: {name}</h1>"]
    if mission:
        parts += [f"<p>Seed {summary['seed']}; simulation {summary['wall_time_s']:.2f} s; maneuver optimization "
                  f"{summary['optimization_time_s']:.2f} s. Formations: dV per orbit and RMS tracking error; maneuvers: "
                  "total dV and arrival position error (overshoot); ratio: formflight / paper. "
                  "Paper: Eyer et al. (2010), Table 1.</p>",
                  _table_html(summary), _conditions_html(summary)]
    else:
        parts += [f"<p>Seed {summary.get('seed')}; simulation {summary.get('wall_time_s', float('nan')):.2f} s.</p>",
                  _station_keeping_table(summary)]
    for w in summary.get("warnings", []):
        parts.append(f'<p class="warn">warning: {html.escape(w)}</p>')
    parts += _review(summary, history, firings, scenario, path.parent)
    for caption, p in figures.items():
        parts.append(f"<h2>{html.escape(caption)}</h2>")
        parts.append(rs.png(p, caption))
    parts.append('<div id="render-check"></div>')
    parts.append(f"<script type='application/json' id='summary-json'>{script_json(summary, allow_nan=True)}</script>")
    parts.append("</body></html>")
    atomic_write_text(path, "\n".join(parts))
    return path
