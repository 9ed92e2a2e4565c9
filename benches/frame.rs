//! CPU time of one app frame while the wear coefficient is being dragged (target < 16 ms
//! native): every iteration changes `wear.coefficient` as a slider drag would and runs one
//! egui frame of the whole UI (layout, plots, tessellation; no GPU) through egui_kittest, on
//! the Wear view with a finished result on screen and the debounced background run restarting.

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use gearwear::GearwearApp;

fn frame(c: &mut Criterion) {
    for (name, tab) in [
        (
            "frame_drag_wear_coefficient_wear_view",
            gearwear::app::Tab::Wear,
        ),
        (
            "frame_drag_wear_coefficient_dynamics_view",
            gearwear::app::Tab::Dynamics,
        ),
    ] {
        let mut app = GearwearApp::default();
        let ctx = egui::Context::default();
        app.wait_for_wear(&ctx);
        app.view.tab = tab;
        let mut h = Harness::builder()
            .with_size(egui::vec2(1280.0, 800.0))
            .build_ui_state(|ui, app: &mut GearwearApp| app.ui_contents(ui), app);
        h.run_steps(3);
        let mut k = 0u64;
        c.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                h.state_mut().scenario.wear.coefficient = 5e-17 * (1.0 + 0.001 * (k % 500) as f64);
                h.step();
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = frame
}
criterion_main!(benches);
