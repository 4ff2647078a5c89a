"""The failed satellite both ways (Kimmich 2009, conclusion), in the two ways it fails:
it stops navigating (after a last -1 m/s along-track impulse), or its orbit decays (it
stops and deploys a panel: ballistic coefficient 2 kg/m^2 against the others' 80 under the
drag truth). Each followed blindly by chaser1 (the egalitarian field) and detected and
excluded by chaser1's residual monitor.

It asserts what the figures show: the monitor excludes the failed satellite within 300 s
of its failure in both cases, chaser1 then stays within 1.5 spacings of the lead and out
of the keep-out, while followed blindly it leaves the lead by more than 5 spacings.

Run:  python examples/cluster_failure_both_ways.py [output_dir]
      (docs/figures/ to regenerate cluster_failure_both_ways.png and cluster_failure_decay.png)
"""

from __future__ import annotations

from _common import out_dir
from formflight.cluster import run_cluster
from formflight.plotting.cluster_failure_figures import plot_failure_decay
from formflight.plotting.cluster_figures import detection_time_s, plot_failure_both_ways
from formflight.scenario import load_scenario

CASES = {"cluster_failure_both_ways.png": ("kimmich2009_failure", "kimmich2009_failure_monitored"),
         "cluster_failure_decay.png": ("kimmich2009_decay", "kimmich2009_decay_monitored")}


def main(out) -> dict[str, float]:
    times = {}
    for png, (blind_name, detected_name) in CASES.items():
        blind, detected = run_cluster(load_scenario(blind_name)), run_cluster(load_scenario(detected_name))
        f = detected.failure
        t_det = detection_time_s(detected, 1)
        assert t_det is not None and t_det - f.t_s <= 300.0, t_det
        d_blind, d_det = blind.pairwise_distances(), detected.pairwise_distances()
        k = int((detected.t_s < f.t_s).sum())
        assert d_blind[k:, 0, 1].max() > 5 * detected.spacing_m
        assert d_det[k:, 0, 1].max() < 1.5 * detected.spacing_m
        assert detected.min_distance_m > detected.keep_out_m
        if png == "cluster_failure_decay.png":
            plot_failure_decay(blind, detected, out / png)
        else:
            plot_failure_both_ways(blind, detected, out / png)
        times[detected_name] = t_det - f.t_s
        print(f"{detected_name}: excluded {t_det - f.t_s:.0f} s after the failure; chaser1 dV after it "
              f"{detected.dv_total_m_s[1] - detected.dv_cum_m_s[k, 1]:.1f} m/s detected, "
              f"{blind.dv_total_m_s[1] - blind.dv_cum_m_s[k, 1]:.1f} m/s blind; farthest from the lead "
              f"{d_det[k:, 0, 1].max():.0f} m detected, {d_blind[k:, 0, 1].max():.0f} m blind")
    return times


if __name__ == "__main__":
    main(out_dir())
