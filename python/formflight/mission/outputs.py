"""Everything a mission run writes: summary.json, Parquet histories, PNG figures and
report.html."""

from __future__ import annotations

from pathlib import Path

from formflight.io.results import write_json
from formflight.io.tables import write_table


def write_mission_outputs(result, out_dir: str | Path, scenario=None) -> dict[str, Path]:
    """Write a mission run's files into `out_dir` (created if missing).

    ``summary.json``, ``history.parquet`` and ``firings.parquet`` (with the ECI and Hill
    frame definitions and the scenario name in their metadata), the PNG figures
    (`formflight.plotting.mission_figures.all_figures`) and ``report.html``.

    Parameters
    ----------
    result : MissionResult
        The run (`run_mission`).
    out_dir : str or pathlib.Path
        The directory.
    scenario : MissionScenario, optional
        The scenario, for the report's provenance.

    Returns
    -------
    dict of str to pathlib.Path
        ``summary``, ``history``, ``firings``, ``report`` and each figure's key to its file.

    Examples
    --------
    >>> files = write_mission_outputs(run_mission(ff.load("canx45")), "out/canx45")  # doctest: +SKIP
    """
    from formflight.plotting.mission_figures import all_figures
    from formflight.report.html_report import write_report

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary = result.summary()
    files = {"summary": write_json(out / "summary.json", summary)}
    meta = {"frame_eci": "Earth-centred inertial", "frame_hill": "chief Hill frame: x radial, z orbit normal, y = z x x",
            "scenario": result.scenario.name or "mission"}
    files["history"] = write_table(out / "history.parquet", result.history, metadata=meta)
    files["firings"] = write_table(out / "firings.parquet", result.firings, metadata=meta)
    figs = all_figures(result, out)
    captions = {
        "Deputy path in the Hill frame, whole mission (Fig. 16)": figs["hill_path"],
        "Tracking error and cumulative dV": figs["tracking_dv"],
        "Attitude target vectors over one orbit, ATO and PCO (Figs. 11-12)": figs["attitude_targets"],
        "GPS outage timeline": figs["outages"],
    }
    files.update(figs)
    files["report"] = write_report(out / "report.html", summary, captions, result.history, firings=result.firings,
                                   scenario=scenario)
    return files
