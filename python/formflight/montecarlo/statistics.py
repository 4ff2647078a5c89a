"""End of a campaign: the table of per-run figures, summary statistics and plots."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from formflight.io.results import write_json
from formflight.io.tables import write_table

PERCENTILES = (5, 50, 95)
MAX_HISTOGRAMS = 16


def campaign_table(records: list[dict]) -> dict[str, np.ndarray]:
    """Columns over runs: run, seed, ok, wall_time_s, disp.*, fig.* (NaN where a run failed).

    Parameters
    ----------
    records : list of dict
        Run records (`read_runs`).

    Returns
    -------
    dict of str to numpy.ndarray
        Column name to values, one per run.
    """
    disp = sorted({k for r in records for k in r["dispersions"]})
    figs = sorted({k for r in records for k in r["figures"]})
    cols: dict[str, np.ndarray] = {
        "run": np.array([r["run"] for r in records], dtype=np.int64),
        "seed": np.array([r["seed"] for r in records], dtype=np.uint64),
        "ok": np.array([r["status"] == "ok" for r in records], dtype=bool),
        "wall_time_s": np.array([r["wall_time_s"] for r in records], dtype=float),
    }
    for k in disp:
        cols["disp." + k] = np.array([r["dispersions"].get(k, np.nan) for r in records], dtype=float)
    for k in figs:
        cols["fig." + k] = np.array([r["figures"].get(k, np.nan) for r in records], dtype=float)
    return cols


def describe(values: np.ndarray) -> dict[str, float]:
    """Summary statistics of the finite values.

    Parameters
    ----------
    values : numpy.ndarray
        Values, shape (N,).

    Returns
    -------
    dict of str to float
        ``n``, ``mean``, ``std`` (ddof 1), ``min``, ``max`` and the percentiles (only ``n``
        when no value is finite).
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return {"n": 0}
    p = np.percentile(v, PERCENTILES)
    out = {"n": int(len(v)), "mean": float(v.mean()), "std": float(v.std(ddof=1)) if len(v) > 1 else 0.0,
           "min": float(v.min()), "max": float(v.max())}
    out.update({f"p{q}": float(x) for q, x in zip(PERCENTILES, p)})
    return out


def envelope(records: list[dict]) -> tuple[np.ndarray, dict[str, np.ndarray]] | None:
    """Percentile bands over runs of the per-run envelope series.

    Parameters
    ----------
    records : list of dict
        Run records (`read_runs`).

    Returns
    -------
    tuple or None
        (t_s (N,) [s], {band name: values (N,)}), or None without a successful run.
    """
    series = [r for r in records if r["status"] == "ok" and r["envelope"]]
    if not series:
        return None
    n = min(len(r["envelope"]) for r in series)
    t = np.asarray(series[0]["envelope_t_s"][:n])
    y = np.array([r["envelope"][:n] for r in series], dtype=float)
    bands = {f"p{q}": np.percentile(y, q, axis=0) for q in PERCENTILES}
    bands["max"] = y.max(axis=0)
    bands["mean"] = y.mean(axis=0)
    return t, bands


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def plot_campaign(out_dir: Path, cols: dict[str, np.ndarray], env, envelope_column: str | None) -> list[str]:
    """Histograms of the figures over runs and the envelope bands, as PNGs in plots/.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.
    cols : dict of str to numpy.ndarray
        The campaign table (`campaign_table`).
    env : tuple or None
        The envelope bands (`envelope`).
    envelope_column : str or None
        Name of the enveloped quantity, for the axis label.

    Returns
    -------
    list of str
        Files written, relative to out_dir.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plots = Path(out_dir) / "plots"
    plots.mkdir(exist_ok=True)
    written = []
    figs = [k for k in cols if k.startswith("fig.")]
    # max > min, not std > 0: the std of a constant column can round to a tiny positive value,
    # which leaves no range for the bins.
    spread = [k for k in figs if np.isfinite(cols[k]).sum() > 1
              and np.nanmax(cols[k]) > np.nanmin(cols[k])]
    for k in (spread or figs[:4])[:MAX_HISTOGRAMS]:
        v = cols[k][np.isfinite(cols[k])]
        if len(v) == 0:
            continue
        fig, ax = plt.subplots(figsize=(5, 3.2))
        ax.hist(v, bins=min(30, max(5, len(v) // 4)), color="#3b6ea5")
        ax.set_xlabel(k[4:])
        ax.set_ylabel("runs")
        ax.set_title(f"{k[4:]} over {len(v)} runs", fontsize=9)
        fig.tight_layout()
        name = f"hist_{_slug(k[4:])}.png"
        fig.savefig(plots / name, dpi=90)
        plt.close(fig)
        written.append(f"plots/{name}")
    if env is not None:
        t, bands = env
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.fill_between(t, bands["p5"], bands["p95"], alpha=0.35, label="5-95 %")
        ax.plot(t, bands["p50"], lw=1.2, label="median")
        ax.plot(t, bands["max"], lw=0.8, ls="--", label="max")
        ax.set_xlabel("t_s")
        ax.set_ylabel(envelope_column or "value")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(plots / "envelope.png", dpi=90)
        plt.close(fig)
        written.append("plots/envelope.png")
    return written


def finalize_campaign(out_dir: Path, records: list[dict], nominal: dict) -> dict:
    """Write campaign.parquet, statistics.json and plots/ from the run records.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.
    records : list of dict
        Run records (`read_runs`).
    nominal : dict
        The nominal scenario.

    Returns
    -------
    dict
        The statistics written to statistics.json.
    """
    from formflight.runners import get_runner
    from formflight.scenario import validate_scenario

    out_dir = Path(out_dir)
    cols = campaign_table(records)
    write_table(out_dir / "campaign.parquet", cols)
    env = envelope(records)
    model = validate_scenario(nominal)
    env_col = get_runner(model.kind).envelope_column_for(model)
    stats = {
        "runs": len(records), "ok": int(cols["ok"].sum()), "failed": int((~cols["ok"]).sum()),
        "errors": {str(r["run"]): r["error"] for r in records if r["status"] != "ok"},
        "figures": {k[4:]: describe(v[cols["ok"]]) for k, v in cols.items() if k.startswith("fig.")},
        "dispersions": {k[5:]: describe(v) for k, v in cols.items() if k.startswith("disp.")},
        "wall_time_s": describe(cols["wall_time_s"]),
    }
    if env is not None:
        t, bands = env
        stats["envelope"] = {"column": env_col, "t_s": t.tolist(), **{k: v.tolist() for k, v in bands.items()}}
    stats["plots"] = plot_campaign(out_dir, cols, env, env_col)
    write_json(out_dir / "statistics.json", stats)
    return stats
