"""Monte Carlo campaigns: dispersed runs from one root seed, serially, on local threads or
on a Dask cluster, resumable, with statistics and plots (see docs/montecarlo.md)."""

from formflight.montecarlo.campaign import (
    CampaignResult,
    execute_run,
    read_runs,
    run_campaign,
)
from formflight.montecarlo.campaign_dir import (
    CampaignIncomplete,
    CampaignLocked,
    CampaignMismatch,
    campaign_status,
)
from formflight.montecarlo.dask_runs import NoDaskWorkers, SchedulerUnreachable
from formflight.montecarlo.dispersions import draw, run_seeds

__all__ = ["CampaignIncomplete", "CampaignLocked", "CampaignMismatch", "campaign_status", "CampaignResult", "NoDaskWorkers",
           "SchedulerUnreachable", "execute_run", "read_runs", "run_campaign", "draw", "run_seeds"]
