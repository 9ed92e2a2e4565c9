//! `gearwear._core`: the gearwear core as Python functions (PyO3) over NumPy arrays. Each
//! function takes the scenario as its full TOML text (the Python package's `Scenario` keeps it),
//! validates it with the core's messages, releases the GIL while the core computes, and
//! returns plain dicts of floats, lists and NumPy arrays (moved, not copied), which the Python
//! package wraps into small result classes. Units are SI unless a key says otherwise.
//!
//! Errors: bad input raises `gearwear.InputError` (a `ValueError`) with the core's message and,
//! where the core names one, the scenario key in its `field` attribute; a run that fails for
//! another reason raises `RuntimeError`; Ctrl-C during a long run raises `KeyboardInterrupt`
//! (the run stops at its next unit of work).

use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use gearwear_core::pipeline::{GearwearError, SimulationReport, ValidScenario, ValidTrain};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use gearwear_core::pipeline::{Sweep, SweepOptions, record_states, rig_sweep_options};
use gearwear_core::rig::{RigSettings, Shaft};
use gearwear_core::signal::Recording;
use gearwear_core::signal::analysis::{
    AnalysisSettings, AngleSource, TachoOptions, analyse_recording,
};
use gearwear_core::signal::report::TsaSettings;
use gearwear_core::signal::train::GearTrain;
use gearwear_core::{Scenario, ScenarioError};

create_exception!(
    _core,
    InputError,
    PyValueError,
    "Bad input: the core's message; `field` names the scenario key when there is one."
);

/// How often a long run looks for Ctrl-C.
const SIGNAL_POLL: std::time::Duration = std::time::Duration::from_millis(20);

/// The scenario key an error names, if any.
fn field_of(e: &GearwearError) -> Option<String> {
    match e {
        GearwearError::Scenario(s) => match s {
            ScenarioError::UnknownKey(k, _) => Some(k.clone()),
            ScenarioError::BadValue { key, .. } => Some(key.clone()),
            ScenarioError::Invalid(p) => p.first().map(|p| p.field.clone()),
            _ => None,
        },
        _ => None,
    }
}

/// The core's error as a Python exception: `InputError` (with `field`) for bad input,
/// `RuntimeError` for a failed run.
fn to_py(py: Python<'_>, e: GearwearError) -> PyErr {
    // a train where one pair is computed: the Python way out, not the CLI's
    let e = match e {
        GearwearError::Scenario(ScenarioError::Train { stages }) => input(format!(
            "the scenario is a gear train of {stages} stages and this computes one pair: use simulate_train or rig_train for the whole train, or Scenario.stage(k) (k from 1 to {stages}) for one stage as a pair at its own speed and torque"
        )),
        e => e,
    };
    if e.is_input_error() {
        let err = InputError::new_err(python_words(&e.to_string()));
        let field = field_of(&e);
        // the attribute is set on the instance; a failure to set it leaves the message
        let _ = err.value(py).setattr("field", field);
        err
    } else {
        PyRuntimeError::new_err(python_words(&e.to_string()))
    }
}

/// The CLI's flags the core's messages may name, with the keyword argument of the Python
/// functions that sets the same thing.
const FLAG_KEYWORDS: &[(&str, &str)] = &[
    ("band-limit", "band_limit="),
    ("fs", "fs="),
    ("nominal-rpm", "nominal_rpm="),
    ("ppr", "ppr="),
    ("pulses", "pulses="),
    ("samples-per-rev", "samples_per_rev="),
    ("shaft", "shaft="),
    ("speed-range", "speed_range="),
    ("speed-shaft", "speed_shaft="),
    ("tach-col", "tach="),
    ("tacho-band", "tacho_band="),
    ("tacho-harmonic", "tacho_harmonic="),
    ("tacho-mesh", "tacho_mesh="),
    ("tacho-search-pct", "tacho_search_pct="),
    ("teeth", "teeth="),
    ("train", "train="),
];

/// `msg` with each CLI flag of [`FLAG_KEYWORDS`] (a whole `--word`, and `--word VALUE` as
/// `word=VALUE`) written as its Python keyword argument; other text as it is.
fn python_words(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut rest = msg;
    while let Some(i) = rest.find("--") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 2..];
        let len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(after.len());
        let flag = after[..len].trim_end_matches('-');
        match FLAG_KEYWORDS.iter().find(|(f, _)| *f == flag) {
            Some((_, kw)) => {
                out.push_str(kw);
                rest = &after[flag.len()..];
                // `--flag 1500` reads `flag=1500`
                if let Some(v) = rest.strip_prefix(' ')
                    && v.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '.')
                    && !v.starts_with("--")
                {
                    rest = v;
                }
            }
            None => {
                out.push_str("--");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// The messages of the core's warnings, for a result's `warnings` list (the CLI's flags they
/// name written as the Python keywords, [`python_words`]).
fn messages(w: &[gearwear_core::Warning]) -> Vec<String> {
    w.iter().map(|w| python_words(&w.message)).collect()
}

fn input(msg: impl Into<String>) -> GearwearError {
    GearwearError::Input(msg.into())
}

/// The scenario of `toml`, validated as one pair.
fn valid(toml: &str) -> Result<(Scenario, ValidScenario), GearwearError> {
    let s = Scenario::from_toml_str(toml)?;
    let v = s.validate()?;
    Ok((s, v))
}

/// Stage `k` (1-based) of the scenario `toml` as a one-pair scenario at its operating point:
/// its full TOML.
#[pyfunction]
fn stage_toml(py: Python<'_>, toml: &str, k: i64) -> PyResult<String> {
    let build = || -> Result<String, GearwearError> {
        let s = Scenario::from_toml_str(toml)?;
        let n = s.stage_count();
        let st = usize::try_from(k)
            .ok()
            .and_then(|k| k.checked_sub(1))
            .and_then(|i| s.stage_scenario(i))
            .ok_or_else(|| input(format!("stage {k}: the scenario has stages 1 to {n}")))?;
        Ok(st.to_toml_string())
    };
    build().map_err(|e| to_py(py, e))
}

/// Builds a scenario: the preset `preset` (default "default") or the TOML text `toml`, then
/// each (key, value) of `set` in order (dotted keys in SI units, as `gearwear --set`); returns
/// the full TOML of the validated scenario.
#[pyfunction]
#[pyo3(signature = (preset=None, toml=None, set=Vec::new()))]
fn scenario_toml(
    py: Python<'_>,
    preset: Option<&str>,
    toml: Option<&str>,
    set: Vec<(String, String)>,
) -> PyResult<String> {
    let build = || -> Result<String, GearwearError> {
        let mut s = match (toml, preset) {
            (Some(t), _) => Scenario::from_toml_str(t)?,
            (None, Some(p)) => Scenario::preset(p)?,
            (None, None) => Scenario::default(),
        };
        for (k, v) in &set {
            s.set(k.trim(), v)?;
        }
        s.validate_whole()?;
        Ok(s.to_toml_string())
    };
    build().map_err(|e| to_py(py, e))
}

/// The names of the presets with their sources.
#[pyfunction]
fn presets() -> Vec<(String, String)> {
    gearwear_core::scenario::PRESETS
        .iter()
        .map(|p| (p.name.to_string(), (p.build)().source))
        .collect()
}

/// The healthy pair's mesh stiffness (potential-energy method) over one mesh period, its
/// summary [N/m], the contact ratio and ISO 6336-1's c_γα·b [N/m].
#[pyfunction]
#[pyo3(signature = (scenario, points=None))]
fn tvms<'py>(py: Python<'py>, scenario: &str, points: Option<u32>) -> PyResult<Bound<'py, PyDict>> {
    let toml = scenario.to_string();
    let r = py
        .detach(move || -> Result<_, GearwearError> {
            let mut s = Scenario::from_toml_str(&toml)?;
            if let Some(n) = points {
                s.numerics.tvms_points = n;
            }
            gearwear_core::stiffness_report(&s)
        })
        .map_err(|e| to_py(py, e))?;
    let d = PyDict::new(py);
    let m = r.mesh;
    d.set_item("contact_ratio", m.contact_ratio)?;
    d.set_item("period_rad", m.period_rad)?;
    d.set_item("hertz_n_per_m", m.hertz_n_per_m)?;
    d.set_item("angle_rad", m.angle_rad.into_pyarray(py))?;
    d.set_item("k_n_per_m", m.k_n_per_m.into_pyarray(py))?;
    d.set_item(
        "pairs_in_contact",
        m.pairs_in_contact
            .into_iter()
            .map(u32::from)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    let sm = PyDict::new(py);
    sm.set_item("single_min", m.summary.single_min)?;
    sm.set_item("single_max", m.summary.single_max)?;
    sm.set_item("double_min", m.summary.double_min)?;
    sm.set_item("double_max", m.summary.double_max)?;
    sm.set_item("mean", m.summary.mean)?;
    d.set_item("summary", sm)?;
    d.set_item("iso6336_c_gamma_alpha_n_per_m", r.iso.c_gamma_alpha_n_per_m)?;
    d.set_item("warnings", messages(&r.warnings))?;
    Ok(d)
}

/// Archard wear of both flanks at the pinion revolutions `revs`: per checkpoint the depth
/// along each flank [m] at its radius [m] and the worn mesh stiffness [N/m].
#[pyfunction]
fn wear<'py>(py: Python<'py>, scenario: &str, revs: Vec<f64>) -> PyResult<Bound<'py, PyDict>> {
    let (_, v) = valid(scenario).map_err(|e| to_py(py, e))?;
    // Ctrl-C stops the run at its next wear step (KeyboardInterrupt)
    let r = interruptible(py, |stop| v.wear_run_unless(&revs, stop))?;
    let cps = PyList::empty(py);
    for c in r.checkpoints {
        let cp = PyDict::new(py);
        cp.set_item("revolutions", c.revolutions)?;
        for (name, f) in [("pinion", c.pinion), ("gear", c.gear)] {
            let fl = PyDict::new(py);
            fl.set_item("max_depth_m", f.max_depth_m)?;
            fl.set_item("max_at_radius_m", f.max_at_radius_m)?;
            fl.set_item("roll", f.roll.into_pyarray(py))?;
            fl.set_item("radius_m", f.radius_m.into_pyarray(py))?;
            fl.set_item("depth_m", f.depth_m.into_pyarray(py))?;
            cp.set_item(name, fl)?;
        }
        cp.set_item("k_mesh_mean_n_per_m", c.geometric.summary.mean)?;
        cp.set_item("angle_rad", c.geometric.angle_rad.into_pyarray(py))?;
        cp.set_item("k_n_per_m", c.geometric.k_n_per_m.into_pyarray(py))?;
        cp.set_item("tangent_mean_n_per_m", c.loaded.tangent.mean)?;
        cp.set_item("static_te_mean_m", c.loaded.mean_transmission_error_m)?;
        cp.set_item("static_te_ptp_m", c.loaded.transmission_error_ptp_m)?;
        cps.append(cp)?;
    }
    let d = PyDict::new(py);
    d.set_item("checkpoints", cps)?;
    d.set_item("warnings", messages(&r.warnings))?;
    Ok(d)
}

/// Runs `work` with the GIL released, on a worker thread; this thread looks for Ctrl-C
/// every [`SIGNAL_POLL`] and, when it comes, sets the flag `work` is given, so the worker
/// stops at its next slice of work (`Ok(None)`), and raises `KeyboardInterrupt`.
fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> Result<Option<T>, GearwearError> + Send,
) -> PyResult<T> {
    interruptible_with_progress(py, None, |stop, _| work(stop))
}

/// A Python callable told `(done, total)` as a long run goes.
struct Progress {
    callback: Py<PyAny>,
    total: usize,
}

/// [`interruptible`] that also counts: `work` adds each finished unit to the counter it is
/// given, and `progress`'s callable is called with `(done, total)` from this thread when the
/// count changed (at most every [`SIGNAL_POLL`], and once at the end). An exception the
/// callable raises stops the run as Ctrl-C does and is raised.
fn interruptible_with_progress<T: Send>(
    py: Python<'_>,
    progress: Option<Progress>,
    work: impl FnOnce(&AtomicBool, &AtomicUsize) -> Result<Option<T>, GearwearError> + Send,
) -> PyResult<T> {
    let stop = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let outcome = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::channel();
            let (stop, done) = (&stop, &done);
            scope.spawn(move || {
                let _ = tx.send(work(stop, done));
            });
            let mut interrupted = None;
            let mut told = 0usize;
            let mut tell = |n: usize| -> PyResult<()> {
                match &progress {
                    Some(p) if n != told => {
                        told = n;
                        Python::attach(|py| p.callback.call1(py, (n, p.total)).map(|_| ()))
                    }
                    _ => Ok(()),
                }
            };
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(result) => {
                        if interrupted.is_none()
                            && result.as_ref().is_ok_and(|r| r.is_some())
                            && let Err(e) = tell(done.load(Ordering::Relaxed))
                        {
                            interrupted = Some(e);
                        }
                        return (result, interrupted);
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if interrupted.is_none() {
                            let checked = Python::attach(|py| py.check_signals())
                                .and_then(|()| tell(done.load(Ordering::Relaxed)));
                            if let Err(e) = checked {
                                // stop the worker at its next slice, then wait for it
                                stop.store(true, Ordering::Relaxed);
                                interrupted = Some(e);
                            }
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        return (
                            Err(GearwearError::Failed("the run's worker stopped".into())),
                            interrupted,
                        );
                    }
                }
            }
        })
    });
    match outcome {
        (_, Some(e)) => Err(e),
        (Ok(Some(r)), None) => Ok(r),
        (Ok(None), None) => Err(PyRuntimeError::new_err("the run was stopped")),
        (Err(e), None) => Err(to_py(py, e)),
    }
}

/// Runs the wear + dynamics `sweep` as the CLI does (the states on all cores), stoppable by
/// Ctrl-C ([`interruptible`]).
fn run_sweep(py: Python<'_>, sweep: Sweep) -> PyResult<SimulationReport> {
    interruptible(py, move |stop| sweep.finish_parallel_unless(stop))
}

/// Wear checkpoints at `revs` through the 8-DOF dynamics: per checkpoint the time signals
/// (time [s], ÿ_g and ÿ_p [m/s²], DTE [m], mesh force [N], mesh stiffness [N/m], pinion angle
/// [rad]), the amplitude spectrum of ÿ_g (Hann window; frequency [Hz], amplitude [m/s²]), the
/// mesh harmonics 1×–5× of ÿ_g and ÿ_p [m/s²] and their RMS; the mesh frequency and
/// the natural frequencies [Hz]. `duration` [s] and `fs` [Hz] override the scenario's kept
/// time and output rate.
#[pyfunction]
#[pyo3(signature = (scenario, revs, duration=None, fs=None))]
fn simulate<'py>(
    py: Python<'py>,
    scenario: &str,
    revs: Vec<f64>,
    duration: Option<f64>,
    fs: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let (_, v) = valid(scenario).map_err(|e| to_py(py, e))?;
    let sweep = Sweep::new(
        &v,
        &SweepOptions {
            revolutions: revs,
            duration_s: duration,
            output_rate_hz: fs,
        },
    )
    .map_err(|e| to_py(py, e))?;
    let r = run_sweep(py, sweep)?;
    let cps = PyList::empty(py);
    for st in r.states {
        let cp = PyDict::new(py);
        cp.set_item("revolutions", st.revolutions)?;
        cp.set_item("harmonics_gear_y", st.harmonics_gear_y.into_pyarray(py))?;
        cp.set_item("harmonics_pinion_y", st.harmonics_pinion_y.into_pyarray(py))?;
        cp.set_item("rms_gear_y", st.rms_gear_y)?;
        cp.set_item("rms_pinion_y", st.rms_pinion_y)?;
        cp.set_item("solver", st.solver.solver)?;
        if let Some(p) = &st.solver.periodic {
            let d = PyDict::new(py);
            d.set_item("iterations", p.iterations)?;
            d.set_item("jacobians", p.jacobians)?;
            d.set_item("steps", p.steps)?;
            d.set_item("residual", p.residual)?;
            d.set_item("floquet_max", p.floquet_max)?;
            d.set_item("mesh_cycles", p.mesh_cycles)?;
            d.set_item("period_s", p.period_s)?;
            cp.set_item("periodic", d)?;
        } else {
            cp.set_item("periodic", py.None())?;
        }
        cp.set_item("solver_note", st.solver.fallback.clone())?;
        let g = st.signals;
        // the amplitude spectrum of ÿ_g (Hann window), as the CLI's CSV export
        let (freq, amp) = gearwear_core::signal::spectrum::amplitude_spectrum(
            &g.accel_gear_y,
            g.sample_rate_hz,
            gearwear_core::signal::spectrum::Window::Hann,
        );
        cp.set_item("spectrum_frequency_hz", freq.into_pyarray(py))?;
        cp.set_item("spectrum_gear_y", amp.into_pyarray(py))?;
        cp.set_item("sample_rate_hz", g.sample_rate_hz)?;
        cp.set_item("contact_loss_fraction", g.contact_loss_fraction)?;
        cp.set_item("time_s", g.time_s.into_pyarray(py))?;
        cp.set_item("pinion_angle_rad", g.pinion_angle_rad.into_pyarray(py))?;
        cp.set_item("accel_gear_y", g.accel_gear_y.into_pyarray(py))?;
        cp.set_item("accel_pinion_y", g.accel_pinion_y.into_pyarray(py))?;
        cp.set_item("dte_m", g.dte_m.into_pyarray(py))?;
        cp.set_item("mesh_force_n", g.mesh_force_n.into_pyarray(py))?;
        cp.set_item("k_mesh_n_per_m", g.k_mesh_n_per_m.into_pyarray(py))?;
        cps.append(cp)?;
    }
    let d = PyDict::new(py);
    d.set_item("mesh_frequency_hz", r.mesh_frequency_hz)?;
    d.set_item(
        "natural_frequencies_hz",
        r.modes
            .iter()
            .map(|m| m.frequency_hz)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("checkpoints", cps)?;
    d.set_item("warnings", messages(&r.warnings))?;
    Ok(d)
}

/// The virtual rig's settings from the Python keywords (checked by the core).
#[allow(clippy::too_many_arguments)]
fn rig_settings(
    fs: f64,
    length_revs: f64,
    fluctuation: f64,
    fluctuation_hz: f64,
    snr_db: Option<f64>,
    ppr: usize,
    shaft: &str,
    seed: u64,
    housing: bool,
) -> Result<RigSettings, GearwearError> {
    let base = if housing {
        RigSettings::default()
    } else {
        RigSettings::default().direct()
    };
    Ok(RigSettings {
        sample_rate_hz: fs,
        revolutions: length_revs,
        speed_fluctuation: fluctuation,
        fluctuation: gearwear_core::rig::Fluctuation::Sine {
            frequency_hz: fluctuation_hz,
        },
        snr_db,
        pulses_per_rev: ppr,
        shaft: match shaft {
            "pinion" => Shaft::Pinion,
            "gear" => Shaft::Gear,
            other => {
                return Err(input(format!(
                    "shaft `{other}`: give \"pinion\" or \"gear\""
                )));
            }
        },
        seed,
        ..base
    })
}

/// Virtual-rig recordings of the wear checkpoints at `revs`: per checkpoint the accelerometer
/// signal [m/s²] and the tach [V] at `fs` [Hz], `length_revs` revolutions of the tach shaft,
/// with speed fluctuation (peak fraction, sine at `fluctuation_hz`), noise at `snr_db` (None:
/// none), `ppr` pulses a revolution of `shaft`, through a generic housing and sensor
/// (`housing=False`: the bearing acceleration itself).
#[pyfunction]
#[pyo3(signature = (scenario, revs, fs=50_000.0, length_revs=60.0, fluctuation=0.02, fluctuation_hz=1.0, snr_db=Some(10.0), ppr=1, shaft="pinion", seed=2009, housing=true))]
#[allow(clippy::too_many_arguments)]
fn rig<'py>(
    py: Python<'py>,
    scenario: &str,
    revs: Vec<f64>,
    fs: f64,
    length_revs: f64,
    fluctuation: f64,
    fluctuation_hz: f64,
    snr_db: Option<f64>,
    ppr: usize,
    shaft: &str,
    seed: u64,
    housing: bool,
) -> PyResult<Bound<'py, PyList>> {
    let (s, v) = valid(scenario).map_err(|e| to_py(py, e))?;
    let settings = rig_settings(
        fs,
        length_revs,
        fluctuation,
        fluctuation_hz,
        snr_db,
        ppr,
        shaft,
        seed,
        housing,
    )
    .map_err(|e| to_py(py, e))?;
    let teeth = [v.pair().pinion.teeth, v.pair().gear.teeth];
    // as `gearwear rig`: simulated at twice the rig's rate at least
    let sweep =
        Sweep::new(&v, &rig_sweep_options(&s, &revs, &settings)).map_err(|e| to_py(py, e))?;
    let report = run_sweep(py, sweep)?;
    let out = PyList::empty(py);
    let mut noise = settings.noise_sigma;
    for st in &report.states {
        // one sensor: the later checkpoints keep the first one's noise level
        let set = RigSettings {
            noise_sigma: noise,
            ..settings.clone()
        };
        let r = py
            .detach(|| gearwear_core::rig::record(&st.signals, teeth, &set))
            .map_err(|e| to_py(py, e.into()))?;
        if noise.is_none() && settings.snr_db.is_some() {
            noise = Some(r.noise_sigma);
        }
        let d = PyDict::new(py);
        d.set_item("revolutions", st.revolutions)?;
        d.set_item("sample_rate_hz", r.recording.sample_rate)?;
        d.set_item("vibration", r.recording.vibration.into_pyarray(py))?;
        d.set_item("tach", r.recording.tach.map(|t| t.into_pyarray(py)))?;
        d.set_item("pulses_per_rev", r.pulses_per_rev)?;
        d.set_item("shaft_teeth", r.shaft_teeth)?;
        d.set_item("mean_speed_rpm", r.mean_speed_rpm)?;
        d.set_item("noise_sigma", r.noise_sigma)?;
        d.set_item("first_pulse_shaft_angle_rad", r.first_pulse_shaft_angle_rad)?;
        out.append(d)?;
    }
    Ok(out)
}

/// A 1-D float array as a vector (a view read once; no copy kept).
fn vec_of(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().to_vec(),
    }
}

/// Time synchronous averaging of `vibration` sampled at `fs` [Hz] (time 0 at its first
/// sample): the shaft angle from the `tach` waveform (`ppr` pulses a revolution of the averaged
/// shaft), from `pulses` (times [s] on the same clock), or without either from a mesh line near
/// `nominal_rpm`. The gear on the averaged shaft has `teeth`, or the recorded train is `train`
/// ("32:80,48:64"), the averaged shaft `shaft` (1-based or a name) and the shaft of the nominal
/// speed `speed_shaft`. Returns the average, its order spectrum and difference signal (unit of
/// the signal), the mesh harmonics, the indicators, every shaft's speed, every mesh's order and
/// the tacholess estimate's quality. The tacholess options (`tacho_mesh` 1-based, `tacho_harmonic`,
/// `tacho_band` [orders], `tacho_search_pct` [%]) and `band_limit` (a fraction of the sample
/// rate, "none", or None for the default) are the CLI's `--tacho-…` and `--band-limit`;
/// `speed_range` (low, high) [rpm] searches the speed without a nominal (`--speed-range`).
#[pyfunction]
#[pyo3(signature = (vibration, fs, tach=None, pulses=None, ppr=1, teeth=None, train=None, shaft=None, speed_shaft=None, nominal_rpm=None, samples_per_rev=None, tacho_mesh=None, tacho_harmonic=None, tacho_band=None, tacho_search_pct=3.0, band_limit=None, speed_range=None))]
#[allow(clippy::too_many_arguments)]
fn tsa<'py>(
    py: Python<'py>,
    vibration: PyReadonlyArray1<'py, f64>,
    fs: f64,
    tach: Option<PyReadonlyArray1<'py, f64>>,
    pulses: Option<PyReadonlyArray1<'py, f64>>,
    ppr: usize,
    teeth: Option<u32>,
    train: Option<&str>,
    shaft: Option<&str>,
    speed_shaft: Option<&str>,
    nominal_rpm: Option<f64>,
    samples_per_rev: Option<usize>,
    tacho_mesh: Option<usize>,
    tacho_harmonic: Option<u32>,
    tacho_band: Option<f64>,
    tacho_search_pct: f64,
    band_limit: Option<Bound<'py, PyAny>>,
    speed_range: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let bad = |m: String| to_py(py, input(m));
    if let Some((lo, hi)) = speed_range {
        if nominal_rpm.is_some() {
            return Err(bad(format!(
                "nominal_rpm= and speed_range=({lo}, {hi}): give one, not both (speed_range= searches the speed when it is not known)"
            )));
        }
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return Err(bad(format!(
                "speed_range=({lo}, {hi}): give (low, high) in rpm with 0 < low < high, e.g. (600, 4000)"
            )));
        }
    }
    let train: GearTrain = match (train, teeth) {
        (Some(t), Some(z)) => {
            return Err(bad(format!(
                "teeth={z} and train={t:?}: give one, not both (teeth= is the gear on the averaged shaft of a one-stage train, train= every stage's teeth)"
            )));
        }
        (Some(t), None) => t
            .parse()
            .map_err(|e: String| bad(format!("train={t:?}: {e}")))?,
        (None, Some(z)) => GearTrain::gear(z),
        (None, None) => return Err(bad("give teeth= or train=".into())),
    };
    train.check().map_err(|e| bad(format!("train: {e}")))?;
    if !(fs.is_finite() && fs > 0.0) {
        return Err(bad(format!(
            "fs={fs}: the sample rate must be a finite number > 0 Hz"
        )));
    }
    let rec = Recording {
        sample_rate: fs,
        start_time: 0.0,
        vibration: vec_of(&vibration),
        tach: tach.as_ref().map(vec_of),
    };
    if rec.vibration.is_empty() {
        return Err(bad("vibration: the array is empty".into()));
    }
    let pulse_times = pulses.as_ref().map(vec_of);
    if let Some(m) = tacho_mesh
        && (m == 0 || m > train.stages.len())
    {
        return Err(bad(format!(
            "tacho_mesh={m}: the train has {} stage{} (1 to {})",
            train.stages.len(),
            if train.stages.len() == 1 { "" } else { "s" },
            train.stages.len()
        )));
    }
    if !(tacho_search_pct.is_finite() && tacho_search_pct > 0.0 && tacho_search_pct <= 30.0) {
        return Err(bad(format!(
            "tacho_search_pct={tacho_search_pct}: give a range in (0, 30] %"
        )));
    }
    let band_limit_default = band_limit.is_none();
    let band_limit = match &band_limit {
        None => TsaSettings::default().band_limit,
        Some(b) => match b.extract::<f64>() {
            Ok(v) if !b.is_instance_of::<pyo3::types::PyBool>() => Some(v),
            _ if b
                .extract::<String>()
                .is_ok_and(|t| t.trim().eq_ignore_ascii_case("none")) =>
            {
                None
            }
            _ => {
                return Err(bad(format!(
                    "band_limit={}: give a fraction of the sample rate in (0, 0.5], \"none\", or None for the default",
                    b.repr().map_or_else(|_| "?".into(), |r| r.to_string())
                )));
            }
        },
    };
    let index = |what: &str, v: Option<&str>| -> PyResult<usize> {
        v.map_or(Ok(0), |v| {
            train
                .shaft_index(v)
                .map_err(|e| to_py(py, input(format!("{what}: {e}"))))
        })
    };
    let shaft = index("shaft", shaft)?;
    let speed_shaft = index("speed_shaft", speed_shaft)?;
    let settings = AnalysisSettings {
        train,
        shaft,
        speed_shaft,
        nominal_rpm,
        speed_range_rpm: speed_range,
        tacho: TachoOptions {
            mesh: tacho_mesh.map(|m| m - 1),
            harmonic: tacho_harmonic,
            band_orders: tacho_band,
            search: tacho_search_pct / 100.0,
        },
        tsa: TsaSettings {
            samples_per_rev,
            band_limit,
            band_limit_raise: band_limit_default,
            ..TsaSettings::default()
        },
    };
    let source = AngleSource::choose(
        pulse_times.as_deref(),
        rec.tach.is_some(),
        nominal_rpm.is_some() || speed_range.is_some(),
        ppr,
    )
    .ok_or_else(|| {
        bad("no tach and no pulses: give tach=, pulses=, or nominal_rpm= (or speed_range=) for the tacholess estimate".into())
    })?;
    // the signal itself last: the arguments' own mistakes first
    rec.check().map_err(|e| bad(e.to_string()))?;
    let a = py
        .detach(|| analyse_recording(&rec, source, &settings, None).map_err(GearwearError::from))
        .map_err(|e| to_py(py, e))?;
    let r = a.tsa;
    let d = PyDict::new(py);
    d.set_item("revolutions_averaged", r.revolutions_averaged)?;
    d.set_item("samples_per_rev", r.samples_per_rev)?;
    let sp = PyDict::new(py);
    sp.set_item("mean", r.speed_rpm.mean)?;
    sp.set_item("min", r.speed_rpm.min)?;
    sp.set_item("max", r.speed_rpm.max)?;
    d.set_item("speed_rpm", sp)?;
    let sigma: Vec<f64> = r
        .mesh_harmonics_sigma
        .iter()
        .map(|s| s.unwrap_or(f64::NAN))
        .collect();
    d.set_item("mesh_harmonics", r.mesh_harmonics.into_pyarray(py))?;
    d.set_item("mesh_harmonics_sigma", sigma.into_pyarray(py))?;
    // the CLI JSON's keys (rms, crest_factor, fm4, …): one name for each indicator everywhere
    let ind = PyDict::new(py);
    if let Ok(serde_json::Value::Object(m)) = serde_json::to_value(&r.indicators) {
        for (name, v) in m {
            ind.set_item(name, v.as_f64())?;
        }
    }
    d.set_item("indicators", ind)?;
    d.set_item("average", r.average.into_pyarray(py))?;
    d.set_item("orders", r.orders.into_pyarray(py))?;
    d.set_item("difference", r.parts.difference.into_pyarray(py))?;
    d.set_item("difference_rms", a.difference_rms)?;
    let shafts = PyList::empty(py);
    for s in a.shafts {
        let x = PyDict::new(py);
        x.set_item("name", s.name)?;
        x.set_item("speed_rpm", s.speed_rpm)?;
        x.set_item("order", s.order)?;
        x.set_item("averaged", s.averaged)?;
        shafts.append(x)?;
    }
    d.set_item("shafts", shafts)?;
    let meshes = PyList::empty(py);
    for m in a.meshes {
        let x = PyDict::new(py);
        x.set_item("stage", m.stage)?;
        x.set_item("teeth", m.teeth())?;
        x.set_item("frequency_hz", m.frequency_hz)?;
        x.set_item("order", m.order)?;
        x.set_item("synchronous", m.synchronous)?;
        x.set_item("harmonics", m.harmonics.map(|h| h.to_vec()))?;
        meshes.append(x)?;
    }
    d.set_item("meshes", meshes)?;
    match a.tacho {
        Some(t) => {
            let x = PyDict::new(py);
            x.set_item("line_snr_db", t.line_snr_db)?;
            x.set_item("phase_residual_rad", t.phase_residual_rad)?;
            x.set_item("carrier_hz", t.carrier_hz)?;
            x.set_item("band_orders", t.band_orders)?;
            x.set_item("mean_rpm", t.mean_rpm)?;
            let c = PyList::empty(py);
            for k in &t.speed_candidates {
                let e = PyDict::new(py);
                e.set_item("rpm", k.rpm)?;
                e.set_item("ratio", k.ratio)?;
                e.set_item("score", k.score)?;
                c.append(e)?;
            }
            x.set_item("speed_candidates", c)?;
            d.set_item("tacholess", x)?;
        }
        None => d.set_item("tacholess", py.None())?,
    }
    d.set_item("warnings", messages(&r.warnings))?;
    Ok(d)
}

/// Labelled virtual-rig records over a grid: every combination of the values in `axes`
/// ((dotted key, values as text)) over the base scenario, each wear checkpoint of `revs`
/// recorded by the rig (settings as `rig`), the points on all cores with the GIL released.
/// Each record: its labels (the grid's values, revolutions, the deepest wear of either flank
/// [m], the first fault's kind and size, torque [N·m], speed [rpm]), the vibration [m/s²] and
/// tach [V] at `fs`; a point whose scenario is invalid gives its message in `error`; `point`
/// its grid index. `progress(done, total)` is called as points finish; `shard` (i, n) runs
/// only the points i, i + n, … of the grid (the same records as in the whole run: the seed
/// is the grid's).
#[pyfunction]
#[pyo3(signature = (scenario, axes, revs, fs=20_000.0, length_revs=20.0, snr_db=Some(20.0), seed=2009, progress=None, shard=None))]
#[allow(clippy::too_many_arguments)]
fn dataset<'py>(
    py: Python<'py>,
    scenario: &str,
    axes: Vec<(String, Vec<String>)>,
    revs: Vec<f64>,
    fs: f64,
    length_revs: f64,
    snr_db: Option<f64>,
    seed: u64,
    progress: Option<Py<PyAny>>,
    shard: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyList>> {
    use rayon::prelude::*;
    let base = Scenario::from_toml_str(scenario).map_err(|e| to_py(py, e.into()))?;
    let total: usize = axes.iter().map(|(_, v)| v.len()).product();
    if axes.iter().any(|(_, v)| v.is_empty()) || total == 0 {
        return Err(to_py(
            py,
            input("dataset: every axis needs at least one value"),
        ));
    }
    if total > 100_000 {
        return Err(to_py(
            py,
            input(format!("dataset: {total} grid points (at most 100 000)")),
        ));
    }
    // every key and value on its own before any work: a typo raises here, not as rows of errors
    for (k, vals) in &axes {
        for v in vals {
            let mut one = base.clone();
            one.set(k, v)
                .map_err(|e| to_py(py, GearwearError::from(e)))?;
            // a value outside its field's range (not a combination invalid together)
            let bad: Vec<_> = one
                .problems()
                .into_iter()
                .filter(|p| p.field == *k)
                .collect();
            if !bad.is_empty() {
                return Err(to_py(
                    py,
                    GearwearError::from(gearwear_core::ScenarioError::Invalid(bad)),
                ));
            }
        }
    }
    let settings = rig_settings(fs, length_revs, 0.01, 1.0, snr_db, 1, "pinion", seed, true)
        .map_err(|e| to_py(py, e))?;
    type Point = (
        usize,
        Vec<(String, String)>,
        Result<Vec<(f64, f64, Vec<f64>, Vec<f64>)>, String>,
        Scenario,
    );
    // shard (i, n): the grid points i, i + n, i + 2n, … (0-based), each with the seed and
    // labels it has in the whole grid, so the shards' records together are the whole run's
    let (part, parts) = shard.unwrap_or((0, 1));
    if parts == 0 || part >= parts {
        return Err(to_py(
            py,
            input(format!(
                "shard=({part}, {parts}): give (i, n) with 0 <= i < n"
            )),
        ));
    }
    let mine: Vec<usize> = (part..total).step_by(parts).collect();
    let progress = progress.map(|callback| Progress {
        callback,
        total: mine.len(),
    });
    // Ctrl-C: no new point starts (those running finish), then KeyboardInterrupt
    let points: Vec<Point> = interruptible_with_progress(py, progress, |stop, done| {
        Ok(mine
            .into_par_iter()
            .map(|i| {
                if stop.load(Ordering::Relaxed) {
                    return None;
                }
                let mut rest = i;
                let mut set = Vec::new();
                for (k, vals) in axes.iter().rev() {
                    set.push((k.clone(), vals[rest % vals.len()].clone()));
                    rest /= vals.len();
                }
                set.reverse();
                let mut s = base.clone();
                let run = (|| -> Result<_, GearwearError> {
                    for (k, v) in &set {
                        s.set(k, v)?;
                    }
                    let v = s.validate()?;
                    // one sweep: its wear result labels the records its states make
                    let report = Sweep::new(&v, &rig_sweep_options(&s, &revs, &settings))?
                        .finish_fastest()?;
                    let recs = record_states(&v, &report, &settings)?;
                    Ok(report
                        .wear
                        .checkpoints
                        .iter()
                        .zip(recs)
                        .map(|(c, r)| {
                            (
                                c.revolutions,
                                c.deepest_m(),
                                r.recording.vibration,
                                r.recording.tach.unwrap_or_default(),
                            )
                        })
                        .collect())
                })();
                done.fetch_add(1, Ordering::Relaxed);
                Some((i, set, run.map_err(|e| e.to_string()), s))
            })
            .collect::<Option<Vec<Point>>>())
    })?;
    let out = PyList::empty(py);
    for (i, set, run, s) in points {
        let labels = |d: &Bound<'py, PyDict>| -> PyResult<()> {
            d.set_item("point", i)?;
            for (k, v) in &set {
                d.set_item(k, v)?;
            }
            let f = s.faults.first();
            d.set_item(
                "fault_kind",
                f.map_or("none".to_string(), |f| {
                    format!("{:?}", f.kind).to_lowercase()
                }),
            )?;
            d.set_item("fault_size", f.map_or(0.0, |f| f.size))?;
            d.set_item("torque_nm", s.operating.pinion_torque)?;
            d.set_item("speed_rpm", s.operating.speed_rpm)?;
            Ok(())
        };
        match run {
            Ok(recs) => {
                for (rv, depth, vib, tach) in recs {
                    let d = PyDict::new(py);
                    labels(&d)?;
                    d.set_item("revolutions", rv)?;
                    d.set_item("wear_depth_m", depth)?;
                    d.set_item("sample_rate_hz", fs)?;
                    d.set_item("vibration", vib.into_pyarray(py))?;
                    d.set_item("tach", tach.into_pyarray(py))?;
                    d.set_item("error", py.None())?;
                    out.append(d)?;
                }
            }
            Err(e) => {
                let d = PyDict::new(py);
                labels(&d)?;
                d.set_item("error", e)?;
                out.append(d)?;
            }
        }
    }
    Ok(out)
}

/// The operating map (docs/model.md §19) over `speeds_rpm` [rpm] and `torques` [N·m] (default
/// the scenario's) at the wear state `revs` [pinion revolutions]: per point the dynamic
/// factor, RMS DTE, mesh harmonics and contact loss, with the resonance speeds; `sweep`
/// "independent", "up", "down" or "both". The points on all cores, the GIL released. Returns
/// the map as JSON text (the Python package reads it).
#[pyfunction]
#[pyo3(signature = (scenario, speeds_rpm, torques=Vec::new(), revs=0.0, sweep="independent", progress=None))]
fn map(
    py: Python<'_>,
    scenario: &str,
    speeds_rpm: Vec<f64>,
    torques: Vec<f64>,
    revs: f64,
    sweep: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    use gearwear_core::pipeline::map::{MapOptions, MapSweep, operating_map_parallel_unless};
    let (_, v) = valid(scenario).map_err(|e| to_py(py, e))?;
    let sweep = MapSweep::parse(sweep).ok_or_else(|| {
        to_py(
            py,
            input(format!(
                "sweep `{sweep}`: give independent, up, down or both"
            )),
        )
    })?;
    let o = MapOptions {
        speeds_rpm,
        torques,
        revolutions: revs,
        sweep,
        ..Default::default()
    };
    let total = o.speeds_rpm.len()
        * o.torques.len().max(1)
        * if o.sweep == MapSweep::UpDown { 2 } else { 1 };
    let progress = progress.map(|callback| Progress { callback, total });
    // Ctrl-C stops every lane at its next slice (KeyboardInterrupt)
    let m = interruptible_with_progress(py, progress, |stop, done| {
        operating_map_parallel_unless(
            &v,
            &o,
            || {
                done.fetch_add(1, Ordering::Relaxed);
            },
            stop,
        )
    })?;
    serde_json::to_string(&m).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The contact check of the worn state after `revs` pinion revolutions (docs/model.md
/// §5.4–5.8), as JSON: the path points A–E, pitch point, pressure extremes, film, power loss,
/// efficiency, the ISO 6336 rating and the warnings.
#[pyfunction]
#[pyo3(signature = (scenario, revs = 0.0))]
fn contact(py: Python<'_>, scenario: &str, revs: f64) -> PyResult<String> {
    let (_, v) = valid(scenario).map_err(|e| to_py(py, e))?;
    let r = py
        .detach(|| v.contact_report(revs))
        .map_err(|e| to_py(py, e))?;
    serde_json::to_string(&r).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The wear state and life fitted to recordings (docs/model.md §20): each of `records` is
/// (vibration [unit of the signal], sample rate [Hz], tach [V], age [pinion revolutions]),
/// averaged with `ppr` tach pulses a pinion revolution and the pinion's teeth; the wear
/// coefficient is fitted to their 1×–3× against the model's trend (`unknown_gain`: a gain per
/// harmonic), the life to `limit_depth_m` [m]. The model's harmonics pass the recording chain
/// `transfer` ("housing": the rig's default housing and sensor, as `rig` records; "none": the
/// bearing acceleration itself), as the CLI's `--transfer`. Returns the diagnosis as JSON text.
#[pyfunction]
#[pyo3(signature = (scenario, records, ppr=1, unknown_gain=false, limit_depth_m=20e-6, transfer="housing"))]
fn diagnose(
    py: Python<'_>,
    scenario: &str,
    records: Vec<(
        PyReadonlyArray1<'_, f64>,
        f64,
        PyReadonlyArray1<'_, f64>,
        f64,
    )>,
    ppr: usize,
    unknown_gain: bool,
    limit_depth_m: f64,
    transfer: &str,
) -> PyResult<String> {
    use gearwear_core::pipeline::diagnose::{
        DiagnoseOptions, ModelTrend, check_recordings, fit_wear, observe, trend_span,
    };
    let chain = match transfer {
        "housing" => gearwear_core::rig::RigSettings::default(),
        "none" => gearwear_core::rig::RigSettings::default().direct(),
        other => {
            return Err(to_py(
                py,
                input(format!(
                    "transfer={other:?}: give \"housing\" (the rig's default chain) or \"none\""
                )),
            ));
        }
    };
    let (s, v) = valid(scenario).map_err(|e| to_py(py, e))?;
    let recs: Vec<(Recording, f64)> = records
        .iter()
        .map(|(vib, fs, tach, age)| {
            (
                Recording {
                    sample_rate: *fs,
                    start_time: 0.0,
                    vibration: vec_of(vib),
                    tach: Some(vec_of(tach)),
                },
                *age,
            )
        })
        .collect();
    let teeth = s.gear.teeth_pinion;
    let settings = AnalysisSettings::gear(teeth);
    let names: Vec<String> = (1..=recs.len()).map(|i| format!("record {i}")).collect();
    for ((rec, _), name) in recs.iter().zip(&names) {
        rec.check()
            .map_err(|e| to_py(py, input(format!("{name}: {e}"))))?;
    }
    let obs = py
        .detach(|| -> Result<_, GearwearError> {
            let mut obs = Vec::new();
            let mut items = Vec::new();
            let mut mesh_hz = 0.0;
            for ((rec, age), name) in recs.iter().zip(&names) {
                let an =
                    analyse_recording(rec, AngleSource::Tach { per_rev: ppr }, &settings, None)
                        .map_err(|e| input(format!("{name}: {e}")))?;
                obs.push(observe(name, *age, rec, &an.tsa, &an.settings)?);
                items.push((name.as_str(), *age, an.tsa.speed_rpm.mean));
                mesh_hz += an.tsa.speed_rpm.mean / 60.0 * f64::from(an.settings.teeth);
            }
            check_recordings(&items).map_err(|(_, m)| input(m))?;
            Ok((obs, mesh_hz / recs.len().max(1) as f64))
        })
        .map_err(|e| to_py(py, e))?;
    let (obs, fm) = obs;
    let last = obs.iter().map(|o| o.revolutions).fold(0.0, f64::max);
    let o = DiagnoseOptions {
        unknown_gain,
        gains: [1.0, 2.0, 3.0].map(|h: f64| chain.gain_at(h * fm)),
        limit_depth_m,
        ..DiagnoseOptions::default()
    };
    // the model's trend to 4× the last age (as the CLI: at the records' rate), interruptible
    let rate = recs.iter().map(|r| r.0.sample_rate).fold(0.0, f64::max);
    let sweep = ModelTrend::sweep_for_records(&v, trend_span(last), o.trend_points, Some(rate))
        .map_err(|e| to_py(py, e))?;
    let report = run_sweep(py, sweep)?;
    let trend = ModelTrend::from_report(s.wear.coefficient, &report);
    let d = py
        .detach(|| fit_wear(&trend, &obs, &o))
        .map_err(|e| to_py(py, e))?;
    serde_json::to_string(&d).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The train of `toml`, validated as a train (one stage is a train of one).
fn valid_train(toml: &str) -> Result<ValidTrain, GearwearError> {
    Ok(Scenario::from_toml_str(toml)?.validate_train()?)
}

/// The train's kinematics as dict entries: `train` ("32:80,48:64"), `shafts` [{`shaft`
/// (0-based), `name`, `speed_rpm`, `ratio`}], `meshes` [{`stage` (1-based), `driving_teeth`,
/// `driven_teeth`, `frequency_hz`, `input_order`, `pinion_torque_n_m`}].
fn put_kinematics(py: Python<'_>, d: &Bound<'_, PyDict>, t: &ValidTrain) -> PyResult<()> {
    let k = t.kinematics();
    d.set_item("train", k.train)?;
    let shafts = PyList::empty(py);
    for s in k.shafts {
        let x = PyDict::new(py);
        x.set_item("shaft", s.shaft)?;
        x.set_item("name", s.name)?;
        x.set_item("speed_rpm", s.speed_rpm)?;
        x.set_item("ratio", s.ratio)?;
        shafts.append(x)?;
    }
    d.set_item("shafts", shafts)?;
    let meshes = PyList::empty(py);
    for m in k.meshes {
        let x = PyDict::new(py);
        x.set_item("stage", m.stage)?;
        x.set_item("driving_teeth", m.driving_teeth)?;
        x.set_item("driven_teeth", m.driven_teeth)?;
        x.set_item("frequency_hz", m.frequency_hz)?;
        x.set_item("input_order", m.input_order)?;
        x.set_item("pinion_torque_n_m", m.pinion_torque_n_m)?;
        meshes.append(x)?;
    }
    d.set_item("meshes", meshes)
}

/// The dynamics of a gear train (docs/model.md §21.1) after each of `revs` input-shaft
/// revolutions of wear (every stage at its own torque and speed): the train's kinematics, its
/// natural frequencies [Hz] and per checkpoint the time [s], every shaft's angle [rad] and
/// speed [rad/s], per mesh its DTE [m], force [N], stiffness [N/m] and contact-loss fraction,
/// per stage its bearings' accelerations (driving gear x, y; driven gear x, y) [m/s²].
/// `duration` [s] and `fs` [Hz] override the kept time and output rate.
#[pyfunction]
#[pyo3(signature = (scenario, revs, duration=None, fs=None))]
fn simulate_train<'py>(
    py: Python<'py>,
    scenario: &str,
    revs: Vec<f64>,
    duration: Option<f64>,
    fs: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let t = valid_train(scenario).map_err(|e| to_py(py, e))?;
    let revs = gearwear_core::wear::checked_checkpoints(&revs).map_err(|e| to_py(py, e.into()))?;
    let opts = t.options(duration, fs);
    let modes = t.modes().map_err(|e| to_py(py, e))?;
    let runs = interruptible(py, |stop| {
        let mut out = Vec::new();
        for &rv in &revs {
            match t.simulate_unless(rv, &opts, stop)? {
                Some((_, r)) => out.push((rv, r)),
                None => return Ok(None),
            }
        }
        Ok(Some(out))
    })?;
    let d = PyDict::new(py);
    put_kinematics(py, &d, &t)?;
    d.set_item(
        "natural_frequencies_hz",
        modes
            .iter()
            .map(|m| m.frequency_hz)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    let cps = PyList::empty(py);
    let mut warnings = Vec::new();
    for (rv, r) in runs {
        let cp = PyDict::new(py);
        cp.set_item("revolutions", rv)?;
        cp.set_item("sample_rate_hz", r.sample_rate_hz)?;
        cp.set_item("time_s", r.time_s.into_pyarray(py))?;
        let angles = PyList::empty(py);
        for a in r.shaft_angle_rad {
            angles.append(a.into_pyarray(py))?;
        }
        cp.set_item("shaft_angle_rad", angles)?;
        let speeds = PyList::empty(py);
        for w in r.shaft_speed_rad_s {
            speeds.append(w.into_pyarray(py))?;
        }
        cp.set_item("shaft_speed_rad_s", speeds)?;
        let meshes = PyList::empty(py);
        for (i, m) in r.meshes.into_iter().enumerate() {
            let x = PyDict::new(py);
            x.set_item("stage", i + 1)?;
            x.set_item("dte_m", m.dte_m.into_pyarray(py))?;
            x.set_item("mesh_force_n", m.mesh_force_n.into_pyarray(py))?;
            x.set_item("mesh_force_max_n", m.mesh_force_max_n)?;
            x.set_item("k_mesh_n_per_m", m.k_mesh_n_per_m.into_pyarray(py))?;
            x.set_item("contact_loss_fraction", m.contact_loss_fraction)?;
            meshes.append(x)?;
        }
        cp.set_item("meshes", meshes)?;
        let bearings = PyList::empty(py);
        for (i, b) in r.bearings.into_iter().enumerate() {
            let x = PyDict::new(py);
            x.set_item("stage", i + 1)?;
            x.set_item("pinion_x", b.pinion_x.into_pyarray(py))?;
            x.set_item("pinion_y", b.pinion_y.into_pyarray(py))?;
            x.set_item("gear_x", b.gear_x.into_pyarray(py))?;
            x.set_item("gear_y", b.gear_y.into_pyarray(py))?;
            bearings.append(x)?;
        }
        cp.set_item("bearings", bearings)?;
        cps.append(cp)?;
        for w in messages(&r.warnings) {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
    }
    d.set_item("checkpoints", cps)?;
    d.set_item("warnings", warnings)?;
    Ok(d)
}

/// Virtual-rig recordings of a gear train after each of `revs` input-shaft revolutions of
/// wear: one per accelerometer, each a shaft (1-based or "input", "intermediate", "output":
/// the bearing of that shaft's gear) or one weight per bearing (driving then driven gear of
/// each stage), the tach on `tach_shaft`; the rig's other settings as `rig`'s (`length_revs`
/// and `ppr` of the tach shaft; the record spans whole train periods). Each recording:
/// `revolutions`, `accelerometer` (0-based), `vibration` [m/s²], `tach` [V], `sample_rate_hz`,
/// `pulses_per_rev`, `mean_speed_rpm` (of the tach shaft), `noise_sigma`, `note`; the train,
/// for `tsa(train=…, shaft=…)`.
#[pyfunction]
#[pyo3(signature = (scenario, revs, accelerometers=Vec::new(), tach_shaft="input", fs=50_000.0, length_revs=60.0, fluctuation=0.02, fluctuation_hz=1.0, snr_db=Some(10.0), ppr=1, seed=2009, housing=true))]
#[allow(clippy::too_many_arguments)]
fn rig_train<'py>(
    py: Python<'py>,
    scenario: &str,
    revs: Vec<f64>,
    accelerometers: Vec<Bound<'py, PyAny>>,
    tach_shaft: &str,
    fs: f64,
    length_revs: f64,
    fluctuation: f64,
    fluctuation_hz: f64,
    snr_db: Option<f64>,
    ppr: usize,
    seed: u64,
    housing: bool,
) -> PyResult<Bound<'py, PyList>> {
    use gearwear_core::rig::TrainSensor;
    let t = valid_train(scenario).map_err(|e| to_py(py, e))?;
    let revs = gearwear_core::wear::checked_checkpoints(&revs).map_err(|e| to_py(py, e.into()))?;
    let train = t.gear_train();
    let n = t.stages().len();
    let bad = |m: String| to_py(py, input(m));
    let shaft = train
        .shaft_index(tach_shaft)
        .map_err(|e| bad(format!("tach_shaft: {e}")))?;
    let mut sensors = Vec::new();
    for a in &accelerometers {
        let sensor = match a.extract::<Vec<f64>>() {
            Ok(w) => TrainSensor::from_weights(&w, n)
                .map_err(|e| bad(format!("accelerometer weights {w:?}: {e}")))?,
            Err(_) => {
                let name = a
                    .str()
                    .map(|x| x.to_string())
                    .unwrap_or_else(|_| "?".into());
                TrainSensor::parse(&name, &train).map_err(|e| bad(format!("accelerometer: {e}")))?
            }
        };
        sensors.push(sensor);
    }
    if sensors.is_empty() {
        sensors.push(TrainSensor::default_for(n));
    }
    let settings = rig_settings(
        fs,
        length_revs,
        fluctuation,
        fluctuation_hz,
        snr_db,
        ppr,
        "pinion",
        seed,
        housing,
    )
    .map_err(|e| to_py(py, e))?;
    let records = interruptible(py, |stop| {
        let mut out = Vec::new();
        for &rv in &revs {
            match t.rig_unless(rv, &sensors, shaft, &settings, stop)? {
                Some((_, recs)) => out.push((rv, recs)),
                None => return Ok(None),
            }
        }
        Ok(Some(out))
    })?;
    let out = PyList::empty(py);
    for (rv, recs) in records {
        for (j, r) in recs.into_iter().enumerate() {
            let d = PyDict::new(py);
            d.set_item("revolutions", rv)?;
            d.set_item("accelerometer", j)?;
            d.set_item("train", train.to_string())?;
            d.set_item("tach_shaft", shaft + 1)?;
            d.set_item("sample_rate_hz", r.recording.sample_rate)?;
            d.set_item("vibration", r.recording.vibration.into_pyarray(py))?;
            d.set_item("tach", r.recording.tach.map(|t| t.into_pyarray(py)))?;
            d.set_item("pulses_per_rev", r.pulses_per_rev)?;
            d.set_item("mean_speed_rpm", r.mean_speed_rpm)?;
            d.set_item("noise_sigma", r.noise_sigma)?;
            d.set_item("note", r.note)?;
            out.append(d)?;
        }
    }
    Ok(out)
}

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // a panic reaches Python as pyo3's PanicException with its message; nothing is printed
    // on the terminal beside it (no Rust backtrace note), and nothing at all for a file
    // reader's panic that becomes an InputError (gearwear_core::io::guarded)
    std::panic::set_hook(Box::new(|_| {}));
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(scenario_toml, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(stage_toml, m)?)?;
    m.add_function(wrap_pyfunction!(tvms, m)?)?;
    m.add_function(wrap_pyfunction!(wear, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(rig, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_train, m)?)?;
    m.add_function(wrap_pyfunction!(rig_train, m)?)?;
    m.add_function(wrap_pyfunction!(tsa, m)?)?;
    m.add_function(wrap_pyfunction!(dataset, m)?)?;
    m.add_function(wrap_pyfunction!(map, m)?)?;
    m.add_function(wrap_pyfunction!(contact, m)?)?;
    m.add_function(wrap_pyfunction!(diagnose, m)?)?;
    Ok(())
}
