"""The mission summary beside the paper's Table 1 (Eyer et al. 2010)."""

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


def table_rows(phases: list[dict]) -> list[tuple]:
    """(name, dV column, error column, paper dV, paper error) per phase. Formations show
    dV per orbit and RMS tracking error; maneuvers their total dV and position overshoot,
    as the paper's table does."""
    out = []
    for p in phases:
        paper = PAPER_TABLE1.get(p["name"], (None, None))
        if p["kind"] == "formation":
            out.append((p["name"], p["dv_per_orbit_m_s"], p["rms_tracking_error_m"], *paper))
        else:
            out.append((p["name"], p["dv_m_s"], p["overshoot_m"], *paper))
    return out


def print_table(summary: dict, console=None) -> None:
    from rich.console import Console
    from rich.table import Table

    console = console or Console()
    t = Table(title=f"{summary['scenario']}: formflight beside Eyer et al. (2010), Table 1")
    for col in ("phase", "dV [m/s]", "paper dV", "error [m]", "paper error"):
        t.add_column(col, justify="right" if col != "phase" else "left")

    def f(v, nd=4):
        return "-" if v is None else f"{v:.{nd}f}"

    for name, dv, err, pdv, perr in table_rows(summary["phases"]):
        t.add_row(name, f(dv), f(pdv), f(err, 4), f(perr, 4))
    t.add_section()
    t.add_row("Total dV", f(summary["total_dv_m_s"], 3), f(PAPER_TOTAL_DV_M_S, 2), "", "")
    t.add_row("dV budget", f(summary["dv_budget_m_s"], 2), f(PAPER_BUDGET_M_S, 2), "", "")
    console.print(t)
    console.print("dV: per orbit for formations, total for maneuvers; error: RMS tracking error for "
                  "formations, arrival position error (overshoot) for maneuvers.")
    console.print(f"simulation {summary['wall_time_s']:.2f} s, maneuver optimization {summary['optimization_time_s']:.2f} s")
    for w in summary.get("warnings", []):
        console.print(f"[bold yellow]warning:[/] {w}")
