//! `gearwear rig`: the virtual test rig's recordings.

use std::path::PathBuf;

use gearwear_core::GearwearError;
use gearwear_core::pipeline::IoAction;

use super::{ScenarioArgs, parse_revs};

/// Arguments of `gearwear rig`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario selection and overrides.
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// The dynamics solver.
    #[command(flatten)]
    pub solver: super::SolverArg,
    /// Pinion revolutions of the wear checkpoints, comma separated; one file each.
    #[arg(long, value_delimiter = ',', default_value = "0")]
    pub revs: Vec<String>,
    /// Output file (.csv or .wav); with several checkpoints `-<revs>` is added to the stem.
    #[arg(long)]
    pub out: PathBuf,
    /// Length of each recording in revolutions of the tach shaft.
    #[arg(long, default_value_t = 60.0)]
    pub length_revs: f64,
    /// Sensor sample rate [Hz].
    #[arg(long, default_value_t = 50_000.0)]
    pub fs: f64,
    /// Peak speed fluctuation as a fraction of the mean (0.05 = ±5 %).
    #[arg(long, default_value_t = 0.02)]
    pub fluctuation: f64,
    /// Frequency of a sinusoidal speed fluctuation [Hz]; see --random-bandwidth.
    #[arg(long, default_value_t = 1.0)]
    pub fluctuation_hz: f64,
    /// Use slow random fluctuation with content below this frequency [Hz] instead.
    #[arg(long)]
    pub random_bandwidth: Option<f64>,
    /// Signal-to-noise ratio [dB]; omit for 10 dB, `inf` for none.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub snr_db: f64,
    /// Interfering tone `FREQ_HZ:REL_AMPLITUDE` (amplitude relative to the signal RMS),
    /// repeatable.
    #[arg(long = "tone")]
    pub tones: Vec<String>,
    /// Tach pulses per revolution.
    #[arg(long, default_value_t = 1)]
    pub ppr: usize,
    /// Shaft carrying the tach.
    #[arg(long, default_value = "pinion", value_parser = ["pinion", "gear"])]
    pub shaft: String,
    /// Accelerometer: gear or pinion bearing, Y direction.
    #[arg(long, default_value = "gear", value_parser = ["gear", "pinion"])]
    pub channel: String,
    /// Seed of the noise and random fluctuation.
    #[arg(long, default_value_t = 2009)]
    pub seed: u64,
    /// Between bearing and sensor: `housing` (a generic housing, a general-purpose
    /// accelerometer and the anti-alias filter; docs/model.md §10.1), `none` (the
    /// bearing acceleration itself, as earlier releases), or a CSV file of a measured FRF
    /// (frequency [Hz], magnitude, phase [deg]) in place of the generic housing.
    #[arg(long, default_value = "housing")]
    pub transfer: String,
    /// Gear train: the shaft carrying the tach, a 1-based number or input / intermediate /
    /// output (default input); in place of --shaft.
    #[arg(long)]
    pub tach_shaft: Option<String>,
    /// Gear train: an accelerometer, on the bearing of a shaft (a 1-based number or input /
    /// intermediate / output) or as weights of every bearing's ÿ, driving then driven gear of
    /// each stage (`0,1,1,0` for two stages); repeatable, one recording each (`-a<k>` added to
    /// the file stem). Default: the bearing of the second shaft.
    #[arg(long = "accelerometer")]
    pub accelerometers: Vec<String>,
}

/// Runs `gearwear rig`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args {
        input,
        solver,
        revs,
        out,
        length_revs,
        fs,
        fluctuation,
        fluctuation_hz,
        random_bandwidth,
        snr_db,
        tones,
        ppr,
        shaft,
        channel,
        seed,
        transfer,
        tach_shaft,
        accelerometers,
    } = a;
    input.load().map_err(GearwearError::from).and_then(|s| {
        let s = solver.apply(s)?;
        let bad = GearwearError::Input;
        let revs = parse_revs(&revs)?;
        let mut tone_list = Vec::new();
        for t in &tones {
            let (f, a) = t
                .split_once(':')
                .and_then(|(f, a)| Some((f.trim().parse().ok()?, a.trim().parse().ok()?)))
                .ok_or_else(|| bad(format!("--tone `{t}`: expected FREQ_HZ:REL_AMPLITUDE")))?;
            tone_list.push(gearwear_core::rig::Tone {
                frequency_hz: f,
                relative_amplitude: a,
            });
        }
        use gearwear_core::rig::{Channel, Fluctuation, RigSettings, Shaft};
        let rig = RigSettings {
            channel: if channel == "pinion" { Channel::PinionY } else { Channel::GearY },
            shaft: if shaft == "gear" { Shaft::Gear } else { Shaft::Pinion },
            pulses_per_rev: ppr,
            revolutions: length_revs,
            sample_rate_hz: fs,
            speed_fluctuation: fluctuation,
            fluctuation: match random_bandwidth {
                Some(b) => Fluctuation::Random { bandwidth_hz: b },
                None => Fluctuation::Sine {
                    frequency_hz: fluctuation_hz,
                },
            },
            snr_db: snr_db.is_finite().then_some(snr_db),
            tones: tone_list,
            seed,
            ..rig_chain(&transfer)?
        };
        // the recordings come in the sweep's order: sorted, each revolution count once
        let revs = gearwear_core::wear::checked_checkpoints(&revs)?;
        if !s.stages.is_empty() {
            return train_rig(&s, &revs, &out, &rig, tach_shaft.as_deref(), &accelerometers);
        }
        if tach_shaft.is_some() || !accelerometers.is_empty() {
            return Err(bad(
                "--tach-shaft and --accelerometer are for a gear train; a pair takes --shaft and --channel".into(),
            ));
        }
        let recs = gearwear_core::pipeline::rig_sweep(&s.validate()?, &revs, &rig)?;
        let mut text = String::new();
        for (rv, r) in revs.iter().zip(&recs) {
            let path = if revs.len() == 1 {
                out.clone()
            } else {
                let stem = out.file_stem().and_then(|x| x.to_str()).unwrap_or("rig");
                let ext = out.extension().and_then(|x| x.to_str()).unwrap_or("csv");
                out.with_file_name(format!("{stem}-{rv}.{ext}"))
            };
            let wav = write_recording(&path, &r.recording)?;
            text.push_str(&format!(
                "{}: {} samples at {} Hz, {:.1} rpm tach shaft ({} teeth, {} pulses/rev), noise σ {:.4} m/s²; TSA with --ppr {} --teeth {}{}\n",
                path.display(),
                r.recording.vibration.len(),
                r.recording.sample_rate,
                r.mean_speed_rpm,
                r.shaft_teeth,
                r.pulses_per_rev,
                r.noise_sigma,
                r.pulses_per_rev,
                r.shaft_teeth,
                if wav { " --format wav --vib-col 0 --tach-col 1" } else { " --time-col 0 --vib-col 1 --tach-col 2" },
            ));
        }
        Ok(text)
    })
}

/// The rig's default settings with the chain `--transfer` names between bearing and sensor:
/// `housing` (the default rig), `none` ([`RigSettings::direct`]) or a CSV file of a measured
/// FRF in place of the housing (`rig` and `diagnose`).
pub(super) fn rig_chain(transfer: &str) -> Result<gearwear_core::rig::RigSettings, GearwearError> {
    use gearwear_core::rig::RigSettings;
    Ok(match transfer {
        "none" => RigSettings::default().direct(),
        "housing" => RigSettings::default(),
        path => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| GearwearError::io(IoAction::Read, path, &e))?;
            RigSettings {
                transfer: gearwear_core::io::frf::read_frf_csv(&text)
                    .map_err(|e| GearwearError::Input(format!("--transfer {path}: {e}")))?,
                ..RigSettings::default()
            }
        }
    })
}

/// Writes a recording as WAV or CSV by the file's extension; true for WAV.
fn write_recording(
    path: &std::path::Path,
    rec: &gearwear_core::signal::Recording,
) -> Result<bool, GearwearError> {
    let wav = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("wav"));
    let res = std::fs::File::create(path)
        .map_err(|e| e.to_string())
        .and_then(|f| {
            if wav {
                gearwear_core::io::recording::write_wav(std::io::BufWriter::new(f), rec)
                    .map_err(|e| e.to_string())
            } else {
                gearwear_core::io::recording::write_csv(f, rec).map_err(|e| e.to_string())
            }
        });
    res.map_err(|message| GearwearError::Io {
        action: IoAction::Write,
        path: path.display().to_string(),
        message,
    })?;
    Ok(wav)
}

/// `rig` of a gear train: one recording per checkpoint and accelerometer.
fn train_rig(
    s: &gearwear_core::scenario::Scenario,
    revs: &[f64],
    out: &std::path::Path,
    rig: &gearwear_core::rig::RigSettings,
    tach_shaft: Option<&str>,
    accelerometers: &[String],
) -> Result<String, GearwearError> {
    use gearwear_core::rig::TrainSensor;
    let bad = GearwearError::Input;
    let t = s.validate_train()?;
    let train = t.gear_train();
    let n = s.stage_count();
    let shaft = match tach_shaft {
        None => 0,
        Some(v) => train
            .shaft_index(v)
            .map_err(|e| bad(format!("--tach-shaft: {e}")))?,
    };
    let mut sensors = accelerometers
        .iter()
        .map(|a| TrainSensor::parse(a, &train).map_err(|e| bad(format!("--accelerometer {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    if sensors.is_empty() {
        sensors.push(TrainSensor::default_for(n));
    }
    let mut text = String::new();
    for rv in revs {
        let (_, recs) = t.rig(*rv, &sensors, shaft, rig)?;
        for (j, r) in recs.iter().enumerate() {
            let stem = out.file_stem().and_then(|x| x.to_str()).unwrap_or("rig");
            let ext = out.extension().and_then(|x| x.to_str()).unwrap_or("csv");
            let mut name = stem.to_string();
            if revs.len() > 1 {
                name += &format!("-{rv}");
            }
            if recs.len() > 1 {
                name += &format!("-a{}", j + 1);
            }
            let path = if name == stem {
                out.to_path_buf()
            } else {
                out.with_file_name(format!("{name}.{ext}"))
            };
            let wav = write_recording(&path, &r.recording)?;
            text.push_str(&format!(
                "{}: {} samples at {} Hz, tach on the {} shaft at {:.1} rpm ({} pulses/rev), noise σ {:.4} m/s²; TSA with --train {train} --shaft {} --ppr {}{}\n",
                path.display(),
                r.recording.vibration.len(),
                r.recording.sample_rate,
                train.shaft_name(shaft),
                r.mean_speed_rpm,
                r.pulses_per_rev,
                r.noise_sigma,
                shaft + 1,
                r.pulses_per_rev,
                if wav { " --format wav --vib-col 0 --tach-col 1" } else { " --time-col 0 --vib-col 1 --tach-col 2" },
            ));
            if j == 0
                && let Some(n) = &r.note
            {
                text.push_str(&format!("note: {n}\n"));
            }
        }
    }
    Ok(text)
}
