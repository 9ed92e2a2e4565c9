//! Background work of the app: the wear simulation. Native: a worker thread that sends
//! progress messages; web: the same stepper advanced in time slices of each frame. Either way
//! the last result stays on screen until the new one is ready, and a job can be cancelled.

use crate::core::Scenario;
use crate::core::wear::{WearProgress, WearResult, WearSimulation};

/// Revolutions of the checkpoints the app records: 0 to the horizon in `n` equal steps.
pub fn app_checkpoints(horizon: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| horizon * i as f64 / n as f64).collect()
}

/// Number of intervals between the app's checkpoints.
pub const APP_INTERVALS: usize = 10;

/// What a finished job hands back.
pub type JobOutcome = Result<WearResult, String>;

/// A running wear simulation.
pub struct WearJob {
    /// Scenario the job computes.
    pub key: Scenario,
    /// Last progress report.
    pub progress: Option<WearProgress>,
    #[cfg(not(target_arch = "wasm32"))]
    rx: std::sync::mpsc::Receiver<Msg>,
    #[cfg(not(target_arch = "wasm32"))]
    cancel: std::sync::Arc<std::sync::atomic::AtomicBool>,
    #[cfg(target_arch = "wasm32")]
    sim: Option<WearSimulation>,
}

#[cfg(not(target_arch = "wasm32"))]
enum Msg {
    Progress(WearProgress),
    Done(JobOutcome),
}

impl std::fmt::Debug for WearJob {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WearJob")
            .field("progress", &self.progress)
            .finish()
    }
}

impl WearJob {
    /// Starts the wear simulation of `scenario` (validated by the caller).
    pub fn start(scenario: &Scenario, ctx: &egui::Context) -> Result<Self, String> {
        let (pair, _) = crate::core::validate(scenario).map_err(|e| e.to_string())?;
        let revs = app_checkpoints(scenario.wear.horizon_revolutions, APP_INTERVALS);
        let sim = WearSimulation::new(&pair, scenario, &revs).map_err(|e| e.to_string())?;
        #[cfg(not(target_arch = "wasm32"))]
        {
            use std::sync::atomic::{AtomicBool, Ordering};
            let (tx, rx) = std::sync::mpsc::channel();
            let cancel = std::sync::Arc::new(AtomicBool::new(false));
            let stop = cancel.clone();
            let ctx = ctx.clone();
            let mut sim = sim;
            std::thread::Builder::new()
                .name("gearwear-wear".into())
                .spawn(move || {
                    let outcome = loop {
                        if stop.load(Ordering::Relaxed) {
                            return;
                        }
                        match sim.step() {
                            Ok(true) => break Ok(sim.finish()),
                            Ok(false) => {
                                if tx.send(Msg::Progress(sim.progress())).is_err() {
                                    return;
                                }
                                ctx.request_repaint();
                            }
                            Err(e) => break Err(e.to_string()),
                        }
                    };
                    let _ = tx.send(Msg::Done(outcome));
                    ctx.request_repaint();
                })
                .map_err(|e| format!("cannot start the wear thread: {e}"))?;
            Ok(Self {
                key: scenario.clone(),
                progress: None,
                rx,
                cancel,
            })
        }
        #[cfg(target_arch = "wasm32")]
        {
            ctx.request_repaint();
            Ok(Self {
                key: scenario.clone(),
                progress: None,
                sim: Some(sim),
            })
        }
    }

    /// Collects progress; returns the outcome when the job has finished. On the web this
    /// advances the simulation for about `budget_ms` of this frame.
    pub fn poll(&mut self, ctx: &egui::Context, budget_ms: f64) -> Option<JobOutcome> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = (ctx, budget_ms);
            loop {
                match self.rx.try_recv() {
                    Ok(Msg::Progress(p)) => self.progress = Some(p),
                    Ok(Msg::Done(o)) => return Some(o),
                    Err(std::sync::mpsc::TryRecvError::Empty) => return None,
                    Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                        return Some(Err("the wear thread stopped unexpectedly".into()));
                    }
                }
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            let sim = self.sim.as_mut()?;
            let start = web_time::Instant::now();
            loop {
                match sim.step() {
                    Ok(true) => return self.sim.take().map(|s| Ok(s.finish())),
                    Ok(false) => {}
                    Err(e) => return Some(Err(e.to_string())),
                }
                self.progress = Some(sim.progress());
                if start.elapsed().as_secs_f64() * 1e3 > budget_ms {
                    ctx.request_repaint();
                    return None;
                }
            }
        }
    }

    /// Blocks until the job ends (for tests and headless use; native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait(&mut self) -> JobOutcome {
        loop {
            match self.rx.recv() {
                Ok(Msg::Progress(p)) => self.progress = Some(p),
                Ok(Msg::Done(o)) => return o,
                Err(_) => return Err("the wear thread stopped unexpectedly".into()),
            }
        }
    }

    /// Asks the job to stop; its thread ends at its next step (a step takes about a millisecond).
    pub fn cancel(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        self.cancel
            .store(true, std::sync::atomic::Ordering::Relaxed);
        #[cfg(target_arch = "wasm32")]
        {
            self.sim = None;
        }
    }
}

impl Drop for WearJob {
    fn drop(&mut self) {
        self.cancel();
    }
}
