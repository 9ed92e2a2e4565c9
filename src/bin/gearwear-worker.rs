//! gearwear-worker: the browser build's Web Worker, where the app's sweep runs off the page's
//! UI thread (`gearwear::app::worker`). Natively there is nothing for it to do.

#[cfg(target_arch = "wasm32")]
fn main() {
    gearwear::app::worker::serve();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!(
        "gearwear-worker is the browser build's computing worker; run `gearwear` for the app or the command line"
    );
    std::process::exit(2);
}
