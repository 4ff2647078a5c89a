"""The mission summary beside the paper's Table 1 (Eyer et al. 2010): the ratio to the
paper per row, the conditions the run used and the mission requirements, pass or fail."""

from __future__ import annotations

# Table 1 of the paper: dV per orbit [m/s] and tracking (formations) or overshoot
# (maneuvers) error [m], keyed by phase name.
PAPER_TABLE1 = {
    "Separation": (0.1017, 6.81),
    "1000 m ATO": (0.0595, 0.236),
    "ATO -> ATO": (0.0880, 3.68),
    "500 m ATO": (0.0299, 0.127),
    "ATO -> PCO": (0.1204, 3.29),
    "50 m PCO": (0.0138, 0.110),
    "PCO -> PCO": (0.0849, 3.49),
    "100 m PCO": (0.0275, 0.0165),
}
PAPER_TOTAL_DV_M_S = 6.93
PAPER_BUDGET_M_S = 14.22


def _ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def with_paper(phases: list[dict]) -> list[dict]:
    """Copies of the per-phase rows with the paper's Table 1 row and the ratios to it.

    Parameters
    ----------
    phases : list of dict
        The run's rows (`run_mission`): ``name``, ``kind``, ``dv_m_s``,
        ``dv_per_orbit_m_s``, ``rms_tracking_error_m``, ``overshoot_m``.

    Returns
    -------
    list of dict
        Each row with ``paper_dv_m_s`` and ``paper_error_m`` (None for a phase the paper
        does not list), ``dv_ratio`` and ``error_ratio`` (formflight / paper; the dV per
        orbit for formations, the total for maneuvers, as the paper's table has them).
    """
    out = []
    for p, (_, dv, err, pdv, perr) in zip(phases, table_rows(phases), strict=True):
        out.append({**p, "paper_dv_m_s": pdv, "paper_error_m": perr, "dv_ratio": _ratio(dv, pdv),
                    "error_ratio": _ratio(err, perr)})
    return out


def table_rows(phases: list[dict]) -> list[tuple]:
    """(name, dV column, error column, paper dV, paper error) per phase. Formations show
    dV per orbit and RMS tracking error; maneuvers their total dV and position overshoot,
    as the paper's table does.

    Parameters
    ----------
    phases : list of dict
        The run's rows (``summary["phases"]``).

    Returns
    -------
    list of tuple
        One (str, float or None, float or None, float or None, float or None) per phase.
    """
    out = []
    for p in phases:
        paper = PAPER_TABLE1.get(p["name"], (None, None))
        if p["kind"] == "formation":
            out.append((p["name"], p["dv_per_orbit_m_s"], p["rms_tracking_error_m"], *paper))
        else:
            out.append((p["name"], p["dv_m_s"], p["overshoot_m"], *paper))
    return out


def condition_lines(conditions: dict) -> list[tuple[str, str]]:
    """(label, text) per condition of the run, for the printed table and the report.

    Parameters
    ----------
    conditions : dict
        ``summary["conditions"]`` (`mission_conditions`).

    Returns
    -------
    list of tuple of (str, str)
        The chief orbit, the reference rule per formation, the two maneuver corrections,
        the statistics window per formation, the truth model and the GPS outage model.
    """
    c = conditions

    def per_phase(d):
        return "; ".join(f"{k}: {v}" for k, v in d.items())

    return [
        ("chief orbit", f"e = {c['chief_e']:.4g}, perigee {c['perigee_altitude_m'] / 1e3:.1f} km, "
                        f"apogee {c['apogee_altitude_m'] / 1e3:.1f} km"),
        ("reference rule (model)", per_phase(c["reference"])),
        ("mid-course correction", c["midcourse_correction"]),
        ("aim-point correction", c["aim_point_correction"]),
        ("tracking statistics", per_phase(c["statistics_window"])),
        ("station-keeping hand-off", c.get("handoff", "-")),
        ("truth model", c["truth_model"]),
        ("GPS outages", c.get("gps_outages", "-")),
    ]


def outage_line(st: dict) -> str:
    """One sentence on the run's GPS outages beside the paper's STK figures.

    Parameters
    ----------
    st : dict
        ``summary["gps_outages"]`` (`formflight.mission.gps_outages.outage_statistics`).

    Returns
    -------
    str
        The sentence.
    """
    lo, hi = st["paper_per_orbit"]
    dlo, dhi = st["paper_duration_s"]
    if not st["count"]:
        return f"GPS outages: none (paper, STK: {lo}-{hi} per orbit, {dlo:g}-{dhi:g} s)"
    return (f"GPS outages: {st['per_orbit']:.1f} per orbit, {st['duration_min_s']:.0f}-{st['duration_max_s']:.0f} s "
            f"(median {st['duration_median_s']:.0f} s, warm start included), "
            f"{100 * st['fraction_without_data']:.0f} % of the time without data "
            f"(paper, STK: {lo}-{hi} per orbit, {dlo:g}-{dhi:g} s)")


def error_measure_of(p: dict) -> str:
    """What the row's error column measures.

    Parameters
    ----------
    p : dict
        A per-phase row (``error_measure``, ``kind``).

    Returns
    -------
    str
        The row's ``error_measure``, or for older summaries without it "RMS tracking
        error" (formations) or "arrival position error" (maneuvers).

    Examples
    --------
    >>> error_measure_of({"kind": "reconfiguration"})
    'arrival position error'
    """
    return p.get("error_measure") or ("RMS tracking error" if p["kind"] == "formation" else "arrival position error")


def short_measure(p: dict) -> str:
    """The printed table's few words for `error_measure_of` (the summary keeps the sentence).

    Parameters
    ----------
    p : dict
        A per-phase row.

    Returns
    -------
    str
        The shortened measure.

    Examples
    --------
    >>> short_measure({"kind": "formation",
    ...                "error_measure": "RMS tracking error after entry (first 1 orbit(s) left out)"})
    'RMS after entry (first 1 orbit(s))'
    """
    m = error_measure_of(p)
    if m.startswith("RMS tracking error after entry"):
        return "RMS after entry" + m[len("RMS tracking error after entry"):].replace(" left out", "")
    return m.replace("RMS tracking error over all orbits", "RMS over all orbits").replace("arrival position", "arrival")


def fmt_pass(passed) -> str:
    """The verdict word of a requirement.

    Parameters
    ----------
    passed : bool or None
        The requirement's ``passed``.

    Returns
    -------
    str
        "pass", "FAIL" or "not measured" (None).

    Examples
    --------
    >>> fmt_pass(True), fmt_pass(False), fmt_pass(None)
    ('pass', 'FAIL', 'not measured')
    """
    return "not measured" if passed is None else "pass" if passed else "FAIL"


def print_table(summary: dict, console=None) -> None:
    """Print the mission table beside Table 1, the conditions and the requirements.

    Parameters
    ----------
    summary : dict
        The run's summary (``summary.json``).
    console : rich.console.Console, optional
        Where to print (default: a new console on stdout).
    """
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    if console is None:
        console = Console()
        if not console.is_terminal:  # a pipe or a file: wide enough for every column
            console = Console(width=160)
    if summary.get("conditions"):
        c = Table(title="conditions of this run")
        c.add_column("condition")
        c.add_column("value")
        for label, text in condition_lines(summary["conditions"]):
            c.add_row(label, text)
        console.print(c)
    t = Table(title=f"{summary['scenario']}: formflight beside Eyer et al. (2010), Table 1")
    for col in ("phase", "dV [m/s]", "paper dV [m/s]", "dV ratio", "error [m]", "paper error [m]", "error ratio",
                "error measures"):
        # escape: "[m/s]" would be read as markup.
        t.add_column(escape(col), justify="left" if col in ("phase", "error measures") else "right")

    def f(v, nd=4):
        return "-" if v is None else f"{v:.{nd}f}"

    for p, (name, dv, err, pdv, perr) in zip(summary["phases"], table_rows(summary["phases"]), strict=True):
        t.add_row(name, f(dv), f(pdv), f(_ratio(dv, pdv), 2), f(err, 4), f(perr, 4), f(_ratio(err, perr), 2),
                  short_measure(p))
    t.add_section()
    t.add_row("Total dV", f(summary["total_dv_m_s"], 3), f(PAPER_TOTAL_DV_M_S, 2),
              f(_ratio(summary["total_dv_m_s"], PAPER_TOTAL_DV_M_S), 2), "", "", "", "")
    t.add_row("dV budget", f(summary["dv_budget_m_s"], 2), f(PAPER_BUDGET_M_S, 2), "", "", "", "", "")
    console.print(t)
    console.print("dV: per orbit for formations, total for maneuvers; ratio: formflight / paper.")
    if summary.get("requirements"):
        r = Table(title="mission requirements")
        for col in ("requirement", "limit", "measured", "verdict"):
            r.add_column(col)
        for q in summary["requirements"]:
            m = "-" if q["measured"] is None else f"{q['measured']:.4g} {q['unit']}"
            r.add_row(q["requirement"], q["limit"], m, fmt_pass(q["passed"]))
        console.print(r)
        from formflight.mission.conditions import requirement_caveats

        for caveat in requirement_caveats(summary.get("conditions") or {}):
            console.print(caveat)
    if summary.get("gps_outages"):
        console.print(outage_line(summary["gps_outages"]))
    console.print(f"simulation {summary['wall_time_s']:.2f} s, maneuver optimization {summary['optimization_time_s']:.2f} s")
    for w in summary.get("warnings", []):
        console.print(f"[bold yellow]warning:[/] {w}")
