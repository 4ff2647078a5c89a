//! The chief-deputy formation simulation (FIONA): station keeping, maneuvers, missions.
//!
//! Configs arrive as plain dicts built by the Python scenario layer, which has already
//! validated them with messages in the scenario's own field names; the core checks again.

use crate::convert::{state6, states_to_py, to_py_err};
use crate::py_propagation::force_model;
use formflight_core::actuators::{PwmSettings, ThrusterSettings};
use formflight_core::control::Lqr;
use formflight_core::guidance::ReferenceModel;
use formflight_core::nav::ekf::EkfTuning;
use formflight_core::nav::gps::GpsNoise;
use formflight_core::nav::outages::OutageSettings;
use formflight_core::nav::{ControlState, GpsEkfNavigation, NavSettings};
use formflight_core::relative::references::Formation;
use formflight_core::sim::formation_config::{
    FormationConfig, FormationSegment, PlannedBurn, SegmentSummary,
};
use formflight_core::sim::formation_sim::FormationSim;
use formflight_core::sim::phases::{evaluate_maneuvers, run_phases, Phase};
use formflight_core::{FfError, State6, Vec3};
use numpy::{PyReadonlyArray1, ToPyArray};
use pyo3::conversion::FromPyObjectOwned;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

#[derive(FromPyObject, Clone)]
#[pyo3(from_item_all)]
pub struct PyFormationConfig {
    mu: f64,
    radius_m: f64,
    zonal: Vec<f64>,
    drag: crate::py_propagation::DragSpec,
    onboard_zonal: Vec<f64>,
    step_s: f64,
    gnc_period_s: f64,
    prediction_step_s: f64,
    pwm_period_s: f64,
    thrust_window_s: f64,
    min_on_time_s: f64,
    thrust_n: f64,
    isp_s: f64,
    wet_mass_kg: f64,
    propellant_kg: f64,
    magnitude_sigma: f64,
    direction_sigma_rad: f64,
    slew_rate_rad_s: f64,
    firing_tolerance_rad: f64,
    attitude_prediction: bool,
    lqr_gain: Vec<f64>,
    record_period_s: f64,
    seed: u64,
    run: u64,
    navigation: Option<PyNavConfig>,
    /// Full truth forces (`[truth]`); None: the zonal truth.
    truth: Option<crate::py_truth::PyTruthConfig>,
}

/// GPS, outage and EKF settings (see formflight.fiona.navigation for units and defaults).
#[derive(FromPyObject, Clone)]
#[pyo3(from_item_all)]
pub struct PyNavConfig {
    abs_pos_sigma_m: f64,
    abs_vel_sigma_m_s: f64,
    rel_pos_sigma_m: f64,
    rel_vel_sigma_m_s: f64,
    outages: bool,
    outage_count_min: u32,
    outage_count_max: u32,
    outage_duration_min_s: f64,
    outage_duration_max_s: f64,
    warm_start_s: f64,
    slew_threshold_rad: f64,
    orbit_period_s: f64,
    chief_accel_psd: f64,
    deputy_accel_psd: f64,
    burn_error_sigma: f64,
    r_scale: f64,
    control_state: String,
    init_pos_sigma_m: f64,
    init_vel_sigma_m_s: f64,
    propagator_step_s: f64,
    horizon_s: f64,
    scheduled_outages: Vec<(f64, f64)>,
}

impl PyNavConfig {
    fn settings(&self) -> PyResult<NavSettings> {
        let control_state = match self.control_state.as_str() {
            "gps" => ControlState::Gps,
            "hybrid" => ControlState::Hybrid,
            "ekf" => ControlState::Ekf,
            other => {
                return Err(PyValueError::new_err(format!(
                    "navigation.control_state = {other:?}: must be \"gps\", \"hybrid\" or \"ekf\""
                )))
            }
        };
        Ok(NavSettings {
            noise: GpsNoise {
                abs_pos_m: self.abs_pos_sigma_m,
                abs_vel_m_s: self.abs_vel_sigma_m_s,
                rel_pos_m: self.rel_pos_sigma_m,
                rel_vel_m_s: self.rel_vel_sigma_m_s,
            },
            outages: OutageSettings {
                enabled: self.outages,
                count_min: self.outage_count_min,
                count_max: self.outage_count_max,
                duration_min_s: self.outage_duration_min_s,
                duration_max_s: self.outage_duration_max_s,
                warm_start_s: self.warm_start_s,
                orbit_period_s: self.orbit_period_s,
                slew_threshold_rad: self.slew_threshold_rad,
                antenna_mask_rad: None,
            },
            tuning: EkfTuning {
                chief_accel_psd: self.chief_accel_psd,
                deputy_accel_psd: self.deputy_accel_psd,
                accel_correlation: 0.0,
                burn_error_sigma: self.burn_error_sigma,
                r_scale: self.r_scale,
            },
            control_state,
            init_pos_sigma_m: self.init_pos_sigma_m,
            init_vel_sigma_m_s: self.init_vel_sigma_m_s,
            propagator_step_s: self.propagator_step_s,
            horizon_s: self.horizon_s,
            scheduled_outages: self.scheduled_outages.clone(),
        })
    }
}

/// A simulation with the navigation the config asks for (perfect when none).
pub fn make_sim(
    cfg: &FormationConfig,
    nav: &Option<NavSettings>,
    c0: State6,
    d0: State6,
) -> Result<FormationSim, FfError> {
    match nav {
        None => FormationSim::new(cfg.clone(), c0, d0),
        Some(ns) => {
            let n = GpsEkfNavigation::new(
                ns.clone(),
                cfg.onboard_model.clone(),
                &c0,
                &d0,
                cfg.seed,
                cfg.run,
            )?;
            FormationSim::with_navigator(cfg.clone(), c0, d0, Box::new(n))
        }
    }
}

impl PyFormationConfig {
    pub fn nav_settings(&self) -> PyResult<Option<NavSettings>> {
        self.navigation.as_ref().map(|n| n.settings()).transpose()
    }

    pub fn build(&self) -> PyResult<FormationConfig> {
        let truth = force_model(self.mu, self.radius_m, self.zonal.clone(), self.drag)?;
        let onboard = force_model(self.mu, self.radius_m, self.onboard_zonal.clone(), None)?;
        Ok(FormationConfig {
            truth_model: truth,
            truth_world: self.truth.as_ref().map(|t| t.world()).transpose()?,
            onboard_model: onboard,
            step_s: self.step_s,
            gnc_period_s: self.gnc_period_s,
            prediction_step_s: self.prediction_step_s,
            pwm: PwmSettings {
                period_s: self.pwm_period_s,
                thrust_window_s: self.thrust_window_s,
                min_on_time_s: self.min_on_time_s,
            },
            thruster: ThrusterSettings {
                thrust_n: self.thrust_n,
                isp_s: self.isp_s,
                wet_mass_kg: self.wet_mass_kg,
                propellant_kg: self.propellant_kg,
                magnitude_sigma: self.magnitude_sigma,
                direction_sigma_rad: self.direction_sigma_rad,
            },
            slew_rate_rad_s: self.slew_rate_rad_s,
            firing_tolerance_rad: self.firing_tolerance_rad,
            initial_axis_hill: Vec3::from(
                formflight_core::actuators::attitude::DEFAULT_INITIAL_AXIS_HILL,
            ),
            attitude_dynamics: None,
            thruster_set: None,
            attitude_prediction: self.attitude_prediction,
            lqr: Lqr::from_row_major(&self.lqr_gain).map_err(to_py_err)?,
            record_period_s: self.record_period_s,
            seed: self.seed,
            run: self.run,
        })
    }
}

fn get<'py, T: FromPyObjectOwned<'py>>(
    d: &Bound<'py, PyDict>,
    key: &str,
    ctx: &str,
) -> PyResult<T> {
    match d.get_item(key)? {
        Some(v) => v.extract::<T>().map_err(|e| {
            let e: PyErr = e.into();
            PyValueError::new_err(format!("{ctx}.{key}: {e}"))
        }),
        None => Err(PyValueError::new_err(format!("{ctx}.{key}: missing"))),
    }
}

/// An optional number: absent or None gives None.
fn optional_f64(d: &Bound<'_, PyDict>, key: &str, ctx: &str) -> PyResult<Option<f64>> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => {
            Ok(Some(v.extract::<f64>().map_err(|e| {
                PyValueError::new_err(format!("{ctx}.{key}: {e}"))
            })?))
        }
        _ => Ok(None),
    }
}

fn vec3(v: [f64; 3]) -> Vec3 {
    Vec3::new(v[0], v[1], v[2])
}

fn parse_burns(list: &Bound<'_, PyList>, ctx: &str) -> PyResult<Vec<PlannedBurn>> {
    let mut out = Vec::with_capacity(list.len());
    for (k, item) in list.iter().enumerate() {
        let d = item.cast::<PyDict>()?;
        let c = format!("{ctx}[{k}]");
        out.push(PlannedBurn {
            start_s: get(d, "start_s", &c)?,
            duration_s: get(d, "duration_s", &c)?,
            direction_hill: vec3(get(d, "direction_hill", &c)?),
        });
    }
    Ok(out)
}

pub fn parse_phases(list: &Bound<'_, PyList>) -> PyResult<Vec<Phase>> {
    let mut out = Vec::with_capacity(list.len());
    for (k, item) in list.iter().enumerate() {
        let d = item.cast::<PyDict>()?;
        let ctx = format!("phases[{k}]");
        let kind: String = get(d, "kind", &ctx)?;
        let p = match kind.as_str() {
            "separation" => Phase::Separation {
                dv_chief_hill: vec3(get(d, "dv_chief_hill_m_s", &ctx)?),
                dv_deputy_hill: vec3(get(d, "dv_deputy_hill_m_s", &ctx)?),
                tip_off_rate_body_rad_s: match d.get_item("tip_off_rate_body_rad_s")? {
                    Some(v) => vec3(v.extract()?),
                    None => Vec3::zeros(),
                },
            },
            "coast" => Phase::Coast { duration_s: get(d, "duration_s", &ctx)? },
            "station_keeping" => {
                let formation = match get::<String>(d, "formation", &ctx)?.as_str() {
                    "ato" => Formation::Ato,
                    "pco" => Formation::Pco,
                    other => return Err(PyValueError::new_err(format!("{ctx}.formation = {other:?}: must be \"ato\" or \"pco\""))),
                };
                let reference = match get::<String>(d, "reference", &ctx)?.as_str() {
                    "circular" => ReferenceModel::Circular,
                    "elliptical" => ReferenceModel::Elliptical,
                    "elliptical_mean" => ReferenceModel::EllipticalMean,
                    other => return Err(PyValueError::new_err(format!("{ctx}.reference = {other:?}: must be \"circular\", \"elliptical\" or \"elliptical_mean\""))),
                };
                Phase::StationKeeping {
                    segment: FormationSegment {
                        formation,
                        d_m: get(d, "separation_m", &ctx)?,
                        alpha_rad: get(d, "phase_rad", &ctx)?,
                        reference,
                        duration_s: get(d, "duration_s", &ctx)?,
                        start_on_reference: get(d, "start_on_reference", &ctx)?,
                        handoff_saturation_ratio: optional_f64(d, "handoff_saturation_ratio", &ctx)?
                            .unwrap_or(f64::INFINITY),
                    },
                    settle_s: get(d, "settle_s", &ctx)?,
                }
            }
            "maneuver" => {
                let burns = d
                    .get_item("burns")?
                    .ok_or_else(|| PyValueError::new_err(format!("{ctx}.burns: missing")))?;
                Phase::Maneuver { burns: parse_burns(burns.cast::<PyList>()?, &format!("{ctx}.burns"))?, duration_s: get(d, "duration_s", &ctx)? }
            }
            other => {
                return Err(PyValueError::new_err(format!(
                    "{ctx}.kind = {other:?}: must be one of \"separation\", \"coast\", \"station_keeping\", \"maneuver\""
                )))
            }
        };
        out.push(p);
    }
    Ok(out)
}

pub fn summary_dict<'py>(py: Python<'py>, s: &SegmentSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("start_s", s.start_s)?;
    d.set_item("end_s", s.end_s)?;
    d.set_item("dv_m_s", s.dv_m_s)?;
    d.set_item("propellant_kg", s.propellant_kg)?;
    d.set_item("on_time_s", s.on_time_s)?;
    d.set_item("rms_tracking_error_m", s.rms_tracking_error_m)?;
    d.set_item("max_tracking_error_m", s.max_tracking_error_m)?;
    d.set_item("firings", s.firings)?;
    d.set_item("handed_off", s.handed_off)?;
    d.set_item("max_saturation_ratio", s.max_saturation_ratio)?;
    Ok(d)
}

/// Everything a finished (or failed) run hands back to Python.
pub struct RunOutput {
    pub history: std::collections::BTreeMap<String, Vec<f64>>,
    pub firings: std::collections::BTreeMap<String, Vec<f64>>,
    pub summaries: Vec<SegmentSummary>,
    pub error: Option<FfError>,
}

pub fn fly(sim: Result<FormationSim, FfError>, phases: &[Phase]) -> RunOutput {
    match sim {
        Err(e) => RunOutput {
            history: Default::default(),
            firings: Default::default(),
            summaries: vec![],
            error: Some(e),
        },
        Ok(mut sim) => {
            let (summaries, error) = run_phases(&mut sim, phases);
            RunOutput {
                history: sim.history.clone().into_map(),
                firings: sim.firings.clone().into_map(),
                summaries,
                error,
            }
        }
    }
}

pub fn output_to_py<'py>(py: Python<'py>, out: RunOutput) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let h = PyDict::new(py);
    for (k, v) in &out.history {
        h.set_item(k, v.to_pyarray(py))?;
    }
    let f = PyDict::new(py);
    for (k, v) in &out.firings {
        f.set_item(k, v.to_pyarray(py))?;
    }
    let s = PyList::empty(py);
    for x in &out.summaries {
        s.append(summary_dict(py, x)?)?;
    }
    d.set_item("history", h)?;
    d.set_item("firings", f)?;
    d.set_item("phases", s)?;
    d.set_item("error", out.error.map(|e| e.to_string()))?;
    Ok(d)
}

/// The built settings, navigation and initial states of a call.
pub fn setup(
    config: &PyFormationConfig,
    chief0: &PyReadonlyArray1<f64>,
    deputy0: &PyReadonlyArray1<f64>,
) -> PyResult<(FormationConfig, Option<NavSettings>, State6, State6)> {
    Ok((
        config.build()?,
        config.nav_settings()?,
        state6("chief0", chief0)?,
        state6("deputy0", deputy0)?,
    ))
}

/// Fly `phases` from chief0 and deputy0 (ECI, (6,)); returns {"history", "firings",
/// "phases", "error"}. A mid-run failure keeps what was recorded and sets "error".
#[pyfunction]
fn run_formation<'py>(
    py: Python<'py>,
    config: PyFormationConfig,
    chief0: PyReadonlyArray1<f64>,
    deputy0: PyReadonlyArray1<f64>,
    phases: Bound<'py, PyList>,
) -> PyResult<Bound<'py, PyDict>> {
    let (cfg, nav, c0, d0) = setup(&config, &chief0, &deputy0)?;
    let ph = parse_phases(&phases)?;
    let out = py.detach(|| fly(make_sim(&cfg, &nav, c0, d0), &ph));
    output_to_py(py, out)
}

/// Per candidate: final relative state (Hill, (N, 6)), dV (N,) [m/s], error message.
type Candidates<'py> = (
    Bound<'py, numpy::PyArray2<f64>>,
    Bound<'py, numpy::PyArray1<f64>>,
    Vec<Option<String>>,
);

/// Final relative state (Hill, (N, 6)) and dV (N,) of candidate burn plans flown from the
/// same initial states, in parallel with the GIL released. Errors give NaN rows and the
/// message in the returned list. `axis_eci` (3,): the thrust axis each flight starts
/// with; None: turned onto its first burn.
#[pyfunction]
#[pyo3(signature = (config, chief0, deputy0, candidates, duration_s, axis_eci=None))]
fn evaluate_maneuver_batch<'py>(
    py: Python<'py>,
    config: PyFormationConfig,
    chief0: PyReadonlyArray1<f64>,
    deputy0: PyReadonlyArray1<f64>,
    candidates: Bound<'py, PyList>,
    duration_s: f64,
    axis_eci: Option<PyReadonlyArray1<f64>>,
) -> PyResult<Candidates<'py>> {
    let axis0 = crate::convert::direction3("axis_eci", axis_eci.as_ref())?;
    let cfg = config.build()?;
    let c0 = state6("chief0", &chief0)?;
    let d0 = state6("deputy0", &deputy0)?;
    let mut cands = Vec::with_capacity(candidates.len());
    for (k, c) in candidates.iter().enumerate() {
        cands.push(parse_burns(
            c.cast::<PyList>()?,
            &format!("candidates[{k}]"),
        )?);
    }
    let cfg = formflight_core::sim::phases::unrecorded_config(&cfg, duration_s);
    let res = py.detach(|| {
        evaluate_maneuvers(
            || FormationSim::new(cfg.clone(), c0, d0),
            &cands,
            duration_s,
            axis0,
        )
    });
    let mut states = Vec::with_capacity(res.len());
    let mut dvs = Vec::with_capacity(res.len());
    let mut errs = Vec::with_capacity(res.len());
    for r in res {
        match r {
            Ok((x, dv)) => {
                states.push(x);
                dvs.push(dv);
                errs.push(None);
            }
            Err(e) => {
                states.push(State6::repeat(f64::NAN));
                dvs.push(f64::NAN);
                errs.push(Some(e.to_string()));
            }
        }
    }
    Ok((states_to_py(py, &states), dvs.to_pyarray(py), errs))
}

/// Many independent runs (e.g. a Monte Carlo campaign) in parallel with the GIL released.
/// Each item is (config, chief0, deputy0, phases); returns one output dict per run.
#[pyfunction]
#[pyo3(signature = (runs, threads=None))]
fn run_formation_batch<'py>(
    py: Python<'py>,
    runs: Bound<'py, PyList>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    let mut items = Vec::with_capacity(runs.len());
    for (k, r) in runs.iter().enumerate() {
        let (cfg, c0, d0, ph): (
            PyFormationConfig,
            PyReadonlyArray1<f64>,
            PyReadonlyArray1<f64>,
            Bound<'py, PyList>,
        ) = r
            .extract()
            .map_err(|e| PyValueError::new_err(format!("runs[{k}]: {e}")))?;
        items.push((
            cfg.build()?,
            cfg.nav_settings()?,
            state6("chief0", &c0)?,
            state6("deputy0", &d0)?,
            parse_phases(&ph)?,
        ));
    }
    let work = || -> Vec<RunOutput> {
        items
            .par_iter()
            .map(|(c, n, c0, d0, ph)| fly(make_sim(c, n, *c0, *d0), ph))
            .collect()
    };
    let outs = py.detach(|| match threads {
        Some(n) if n > 0 => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(|p| p.install(work))
            .map_err(|e| e.to_string()),
        _ => Ok(work()),
    });
    let outs = outs.map_err(|e| PyValueError::new_err(format!("threads: {e}")))?;
    let list = PyList::empty(py);
    for o in outs {
        list.append(output_to_py(py, o)?)?;
    }
    Ok(list)
}

/// The reference state (Hill, (6,)) a formation starts from for a chief state: exactly
/// what the station-keeping phase tracks at its first tick. `reference` is "circular"
/// or "elliptical", `formation` "ato" or "pco".
#[pyfunction]
#[pyo3(signature = (formation, separation_m, phase_rad, reference, chief, mu))]
fn formation_reference_state<'py>(
    py: Python<'py>,
    formation: &str,
    separation_m: f64,
    phase_rad: f64,
    reference: &str,
    chief: PyReadonlyArray1<f64>,
    mu: f64,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let f = Formation::from_name(formation).map_err(to_py_err)?;
    let model = match reference {
        "circular" => ReferenceModel::Circular,
        "elliptical" => ReferenceModel::Elliptical,
        "elliptical_mean" => ReferenceModel::EllipticalMean,
        other => {
            return Err(PyValueError::new_err(format!(
                "reference = {other:?}: must be \"circular\", \"elliptical\" or \"elliptical_mean\""
            )))
        }
    };
    let c = state6("chief", &chief)?;
    let tr = formflight_core::guidance::ReferenceTracker::new(
        f,
        model,
        separation_m,
        phase_rad,
        &c,
        mu,
        5.0,
    )
    .map_err(to_py_err)?;
    let x = tr.state(&c).map_err(to_py_err)?;
    Ok(crate::convert::state_to_py(py, &x))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(formation_reference_state, m)?)?;
    m.add_function(wrap_pyfunction!(run_formation, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_maneuver_batch, m)?)?;
    m.add_function(wrap_pyfunction!(run_formation_batch, m)?)?;
    Ok(())
}
