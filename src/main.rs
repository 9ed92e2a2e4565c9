//! gearwear: opens the app window (native), starts the app in the page (wasm32), or runs a
//! command-line subcommand (`gearwear --help`).

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    let start = match gearwear::cli::main_entry() {
        gearwear::cli::Entry::Exit(code) => std::process::exit(code),
        gearwear::cli::Entry::App(start) => start,
    };
    env_logger::init();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("gearwear")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 500.0]),
        ..Default::default()
    };
    eframe::run_native(
        "gearwear",
        options,
        Box::new(move |cc| Ok(Box::new(gearwear::GearwearApp::with_start(cc, &start)))),
    )
}

/// Shows a panic message on the page itself (not only in the console), so a user sees what
/// went wrong and can report it.
#[cfg(target_arch = "wasm32")]
fn install_panic_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        previous(info);
        if let Some(doc) = web_sys::window().and_then(|w| w.document()) {
            if let Some(el) = doc.get_element_by_id("loading_text") {
                el.remove();
            }
            if let Some(el) = doc.get_element_by_id("panic_message") {
                el.set_text_content(Some(&format!(
                    "gearwear stopped with an internal error:\n{info}\n\nReload the page to start again; your scenario is kept in the browser's storage."
                )));
                let _ = el.set_attribute("style", "display: block");
            }
        }
    }));
}

#[cfg(target_arch = "wasm32")]
fn main() {
    use wasm_bindgen::JsCast as _;
    eframe::WebLogger::init(log::LevelFilter::Warn).ok();
    install_panic_hook();
    let web_options = eframe::WebOptions::default();
    wasm_bindgen_futures::spawn_local(async {
        let document = web_sys::window()
            .and_then(|w| w.document())
            .expect("no document");
        let canvas = document
            .get_element_by_id("the_canvas_id")
            .expect("no canvas element with id the_canvas_id")
            .dyn_into::<web_sys::HtmlCanvasElement>()
            .expect("the_canvas_id is not a canvas");
        let start = eframe::WebRunner::new()
            .start(
                canvas,
                web_options,
                Box::new(|cc| {
                    let mut app = gearwear::GearwearApp::new(cc);
                    // a link's scenario wins over the stored one; a bad link is a message
                    if let Some(hash) = web_sys::window().and_then(|w| w.location().hash().ok()) {
                        app.apply_hash(&hash);
                    }
                    Ok(Box::new(app))
                }),
            )
            .await;
        if let Some(loading) = document.get_element_by_id("loading_text") {
            match start {
                Ok(_) => loading.remove(),
                Err(e) => {
                    loading.set_inner_html(&format!(
                        "<p>gearwear could not start: {e:?}</p><p>This page needs WebGL 2.</p>"
                    ));
                }
            }
        }
    });
}
