"""The review sections of report.html: configuration and provenance, navigation
performance, the burn table, tracking error per Hill axis, propellant and mass. Each is a
<section class="review"> whose tables and figures the page's self-check counts."""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path

import numpy as np

from formflight.gravity import STANDARD_GRAVITY_M_S2
from formflight.report import review_data as rd
from formflight.report import review_figures as rf

# Rows of the burn table written out one by one; the rest is summarized per phase.
MAX_BURN_ROWS = 150


def _e(v) -> str:
    return html.escape(str(v))


def _num(v, nd: int = 4) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "&ndash;"
    return f"{v:.{nd}g}" if isinstance(v, float) else _e(v)


def table(head: list[str] | None, rows: list[list[str]], cls: str = "review") -> str:
    """A table; head None: rows of (label, value) without a header row.

    Parameters
    ----------
    head : list of str or None
        Header cells (HTML, placed as given), or None for no header row.
    rows : list of list of str
        The body's cells, row by row (HTML, placed as given: escape text first).
    cls : str
        The table's class attribute (the page's style sheet knows "review" and "summary").

    Returns
    -------
    str
        The ``<table>`` element.

    Examples
    --------
    >>> from formflight.report.review_sections import table
    >>> table(["key", "value"], [["seed", "3"]])
    '<table class="review"><thead><tr><th>key</th><th>value</th></tr></thead><tbody><tr><td>seed</td><td>3</td></tr></tbody></table>'
    """
    if head is None:
        return f'<table class="{cls}"><tbody>' + "".join(
            "<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows) + "</tbody></table>"
    h = "".join(f"<th>{c}</th>" for c in head)
    b = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    return f'<table class="{cls}"><thead><tr>{h}</tr></thead><tbody>{b}</tbody></table>'


def png(path: Path, alt: str) -> str:
    """A PNG file embedded in the page (a base64 data URI), as a ``<figure>``.

    Parameters
    ----------
    path : pathlib.Path
        The PNG file to embed (read whole).
    alt : str
        The image's alternative text (escaped here).

    Returns
    -------
    str
        The ``<figure>`` element holding an ``<img class="figure">``, the class the page's
        self-check counts.
    """
    data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
    return f'<figure><img class="figure" alt="{_e(alt)}" src="data:image/png;base64,{data}"></figure>'


def section(sid: str, title: str, body: str) -> str:
    """A review section: ``<section class="review">`` with its id, its heading and its body.

    Parameters
    ----------
    sid : str
        The element id, under which the page's self-check reports the section (placed as
        given).
    title : str
        The heading's text (escaped here).
    body : str
        The section's HTML (placed as given).

    Returns
    -------
    str
        The ``<section>`` element.
    """
    return f'<section class="review" id="{sid}"><h2>{_e(title)}</h2>{body}</section>'


class RunView:
    """What the sections read: the history, the firing log, the summary's phase rows (a
    station-keeping run is one formation phase), the scenario and the orbital period.

    Also derived: each record's phase row and maneuver flag, the deputy's thrust, wet, dry
    and propellant mass, and the dV budget (the summary's, else the scenario's, else the
    rocket equation's from the propellant).

    Parameters
    ----------
    summary : dict
        The run's summary (``summary.json``): a mission's has ``"phases"``; a station-keeping
        run's ``"separation_m"`` and ``"formation"`` name its one phase.
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,) (``phase_row`` gives each record's
        summary row; all records are row 0 without it).
    firings : dict of str to numpy.ndarray
        The firing log (see `review_data.burn_log`).
    scenario : StationKeepingScenario or MissionScenario
        The scenario run.
    """

    def __init__(self, summary: dict, history: dict, firings: dict, scenario):
        self.summary, self.history, self.firings, self.scenario = summary, history, firings, scenario
        self.period_s = scenario.chief.period_s()
        if "phases" in summary:
            self.phases = summary["phases"]
        else:
            name = f"{summary.get('separation_m', 0):g} m {str(summary.get('formation', '')).upper()}"
            self.phases = [{"name": name, "kind": "formation"}]
        n = len(history["t_s"])
        self.rows = np.asarray(history.get("phase_row", np.zeros(n)), dtype=float).astype(int)
        self.maneuver = np.isin(self.rows, [k for k, p in enumerate(self.phases) if p["kind"] != "formation"])
        self.thrust_n, self.wet_kg, self.prop_kg = rd.vehicle(scenario)
        self.dry_kg = self.wet_kg - self.prop_kg
        budget = summary.get("dv_budget_m_s") or getattr(scenario, "dv_budget_m_s", None)
        if budget is None and self.dry_kg > 0:
            budget = scenario.thruster.isp_s * STANDARD_GRAVITY_M_S2 * math.log(self.wet_kg / self.dry_kg)
        self.dv_budget_m_s = budget

    def formations(self) -> list[tuple[str, np.ndarray]]:
        """The formation phases and the records each was flown in.

        Returns
        -------
        list of tuple of (str, numpy.ndarray)
            Each formation phase's name and boolean mask over the records, shape (N,), in
            phase order.
        """
        return [(p["name"], self.rows == k) for k, p in enumerate(self.phases) if p["kind"] == "formation"]


def provenance_section(v: RunView) -> str:
    """The configuration and provenance section (id ``provenance``).

    The formflight version, scenario, kind, seed, description and chief orbit (semi-major
    axis [km], eccentricity, inclination [deg], period [s]); the caveats of
    `review_data.caveats`; every setting that differs from the scenario defaults; and the
    noise and error sizes of the truth and onboard models.

    Parameters
    ----------
    v : RunView
        The run.

    Returns
    -------
    str
        The section's HTML.
    """
    import formflight

    sc, s = v.scenario, v.summary
    ident = [["formflight version", _e(formflight.__version__)], ["scenario", _e(s.get("scenario", sc.name))],
             ["kind", _e(sc.kind)], ["seed", _e(s.get("seed"))], ["description", _e(sc.description or "")],
             ["chief orbit", _e(f"a = {sc.chief.semi_major_axis_m() / 1000:.3f} km, e = {sc.chief.e:g}, "
                                f"i = {sc.chief.inc_deg:g} deg, period {v.period_s:.1f} s")]]
    diff = rd.non_default_settings(sc)
    diff_rows = [[f"<code>{_e(k)}</code>", _e(val)] for k, val in diff.items()]
    noise = [[f"<code>{_e(k)}</code>", _e(val), _e(d)] for k, val, d in rd.noise_and_errors(sc)]
    cav = "".join(f'<li class="warn">{_e(c)}</li>' for c in rd.caveats(sc))
    body = (table(None, ident) + (f"<ul>{cav}</ul>" if cav else "")
            + f"<h3>Settings that differ from the scenario defaults ({len(diff_rows)})</h3>"
            + (table(["key", "value"], diff_rows) if diff_rows else "<p>none: every setting is the default</p>")
            + "<h3>Noise and error sizes, truth and onboard models</h3>" + table(["key", "value", "meaning"], noise))
    return section("provenance", "Configuration and provenance", body)


def navigation_section(v: RunView, out_dir: Path) -> str:
    """The navigation performance section (id ``navigation``).

    RMS relative position error per ECI axis [cm] and the share of samples inside the
    filter's +-3 sigma, the NEES table (samples, mean, expected mean, chi-square bounds,
    share inside) and the figure of `review_figures.navigation_figure`. With perfect
    navigation a note says there is nothing to show, and no figure is written.

    Parameters
    ----------
    v : RunView
        The run.
    out_dir : pathlib.Path
        Folder the figure is written to, as ``review_navigation.png``.

    Returns
    -------
    str
        The section's HTML.
    """
    st = rd.navigation_stats(v.history)
    if st is None:
        return section("navigation", "Navigation performance",
                       '<p class="note">Perfect navigation (navigation.mode = "perfect"): the controller used '
                       "the true relative state, so there is no estimation error or filter covariance to show.</p>")
    rows = [[f"ECI {a}", _num(100 * st.rms_err_m[a], 3), f"{100 * st.within_3sigma[a]:.2f} %"] for a in rd.AXES]
    lo, hi = st.nees_bounds
    nees = table(["samples", "mean NEES", "expected mean", f"{100 * rd.NEES_PROBABILITY:.0f} % bounds",
                  "samples inside"],
                 [[str(st.nees_samples), _num(st.nees_mean, 4), str(rd.NEES_DOF), f"{lo:.2f} &ndash; {hi:.2f}",
                   f"{100 * st.nees_inside:.1f} % (consistent: {100 * rd.NEES_PROBABILITY:.0f} %)"]])
    fig = rf.navigation_figure(v.history, v.period_s, out_dir / "review_navigation.png")
    body = ("<p>Error of the relative position estimate (deputy &minus; chief) in ECI axes, against the "
            "filter's own standard deviation; a consistent Gaussian filter keeps 99.73 % of samples inside "
            f"&plusmn;3&sigma;. NEES over the filter's {rd.NEES_DOF} states (chief and deputy position and "
            "velocity) against the chi-square bounds of one run.</p>"
            + table(["axis", "RMS error [cm]", "inside ±3σ"], rows) + nees + png(fig, "navigation performance"))
    return section("navigation", "Navigation performance", body)


def burn_section(v: RunView) -> str:
    """The burns section (id ``burns``): the firing log in the chief's Hill frame.

    The number of firings, total on-time [s] and nominal dV [m/s]; per phase the firings,
    on-time [s], dV [m/s] and the median and largest angle between the thrust as fired and
    the command [deg]; then a burn table of at most `MAX_BURN_ROWS` rows: every maneuver
    burn, and formation firings evenly spread over the run in the rows left. A run with no
    firing gets one sentence saying so.

    Parameters
    ----------
    v : RunView
        The run.

    Returns
    -------
    str
        The section's HTML.
    """
    b = rd.burn_log(v.history, v.firings, v.thrust_n)
    if b.t_start_s.size == 0:
        return section("burns", "Burns", "<p>No firing in this run.</p>")
    per_phase = []
    for k, p in enumerate(v.phases):
        m = b.phase_row == k
        if not m.any():
            continue
        ang = b.angle_deg[m]
        fin = ang[np.isfinite(ang)]
        per_phase.append([_e(p["name"]), str(int(m.sum())), _num(float(b.on_time_s[m].sum()), 5),
                          _num(float(b.dv_m_s[m].sum()), 4),
                          _num(float(np.median(fin)) if fin.size else None, 3),
                          _num(float(fin.max()) if fin.size else None, 3)])
    # Every maneuver burn, then formation firings spread evenly over the run.
    man = np.flatnonzero(np.isin(b.phase_row, [k for k, p in enumerate(v.phases) if p["kind"] != "formation"]))
    rest = np.setdiff1d(np.arange(b.t_start_s.size), man)
    room = max(MAX_BURN_ROWS - man.size, 0)
    pick = rest[np.unique(np.linspace(0, rest.size - 1, min(room, rest.size)).astype(int))] if rest.size and room else []
    show = np.sort(np.concatenate([man[:MAX_BURN_ROWS], np.asarray(pick, dtype=int)]))
    detail = [[_num(float(b.t_start_s[i]), 7), _num(float(b.on_time_s[i]), 4),
               ", ".join(f"{c:+.3f}" for c in b.dir_hill[i]), _num(float(b.angle_deg[i]), 3),
               f"{b.dv_m_s[i] * 1000:.3f}", _e(v.phases[int(b.phase_row[i])]["name"])] for i in show]
    body = (f"<p>{b.t_start_s.size} firings, total on-time {b.on_time_s.sum():.1f} s, nominal &Delta;V "
            f"{b.dv_m_s.sum():.4f} m/s (thrust {v.thrust_n * 1000:g} mN &times; on-time / mass at the start). "
            "Direction: the thrust as fired, in the chief's Hill frame (x radial, y along-track, z orbit normal); "
            "angle: between it and the commanded direction (pointing lag plus the drawn direction error).</p>"
            + table(["phase", "firings", "on-time [s]", "ΔV [m/s]", "median angle [deg]", "max angle [deg]"], per_phase)
            + f"<h3>Burn table ({len(show)} of {b.t_start_s.size} firings: every maneuver burn, formation firings "
              "evenly spread)</h3>"
            + '<div class="scroll">'
            + table(["start [s]", "on-time [s]", "direction (Hill x, y, z)", "angle to command [deg]",
                     "ΔV [mm/s]", "phase"], detail) + "</div>")
    return section("burns", "Burns", body)


def tracking_section(v: RunView, out_dir: Path) -> str:
    """The tracking error per Hill axis section (id ``tracking-axes``).

    Per formation the RMS of deputy minus reference per Hill axis [m], after its first orbit
    and over all of it (`review_data.tracking_rms_by_axis`), and the figure of
    `review_figures.tracking_axes_figure`.

    Parameters
    ----------
    v : RunView
        The run.
    out_dir : pathlib.Path
        Folder the figure is written to, as ``review_tracking_axes.png``.

    Returns
    -------
    str
        The section's HTML.
    """
    rms = rd.tracking_rms_by_axis(v.history, v.formations(), v.period_s)
    rows = [[_e(r.name)] + [_num(r.rms_after_entry_m[a], 4) for a in rd.AXES]
            + [_num(r.rms_all_m[a], 4) for a in rd.AXES] for r in rms]
    head = (["formation"] + [f"{rd.HILL_AXIS_NAMES[a]} after entry [m]" for a in rd.AXES]
            + [f"{rd.HILL_AXIS_NAMES[a]} all [m]" for a in rd.AXES])
    fig = rf.tracking_axes_figure(v.history, v.maneuver, v.period_s, out_dir / "review_tracking_axes.png")
    body = ("<p>RMS of deputy minus reference per Hill axis; &ldquo;after entry&rdquo; skips each formation's "
            "first orbit (the summary's convention), &ldquo;all&rdquo; counts every sample of the formation.</p>"
            + table(head, rows) + png(fig, "tracking error per Hill axis"))
    return section("tracking-axes", "Tracking error per Hill axis", body)


def propellant_section(v: RunView, out_dir: Path) -> str:
    """The propellant and mass section (id ``propellant``).

    Propellant at the start, used (wet mass minus the last recorded mass) and left [g], the
    dV used and the dV budget [m/s], and the figure of `review_figures.propellant_figure`.

    Parameters
    ----------
    v : RunView
        The run.
    out_dir : pathlib.Path
        Folder the figure is written to, as ``review_propellant.png``.

    Returns
    -------
    str
        The section's HTML.
    """
    m = np.asarray(v.history["mass_kg"], dtype=float)
    used = v.wet_kg - float(m[-1])
    rows = [["propellant at the start [g]", f"{1000 * v.prop_kg:.2f}"], ["propellant used [g]", f"{1000 * used:.3f}"],
            ["propellant left [g]", f"{1000 * (m[-1] - v.dry_kg):.2f}"],
            ["ΔV used [m/s]", f"{float(v.history['dv_m_s'][-1]):.4f}"],
            ["ΔV budget [m/s]", _num(v.dv_budget_m_s, 4)]]
    fig = rf.propellant_figure(v.history, v.dry_kg, v.dv_budget_m_s, v.period_s, out_dir / "review_propellant.png")
    return section("propellant", "Propellant and mass", table(None, rows) + png(fig, "propellant and mass"))
