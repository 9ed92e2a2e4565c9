// The computing worker's entry (src/app/worker.rs): loads the worker's wasm (Trunk's
// `gearwear-worker` build) and tells the page if it cannot.
importScripts('./gearwear-worker.js');
wasm_bindgen({ module_or_path: './gearwear-worker_bg.wasm' }).catch((e) => {
  postMessage(`the computing worker could not load its code: ${e}`);
});
