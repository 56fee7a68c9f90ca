//! The exports `www/js/bench.js` calls. Results cross to JavaScript as JSON.

use std::cell::RefCell;

use gyroarray_bench::{measure, row, Clock, Op, Probe, Workload};
use serde_json::json;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

#[wasm_bindgen]
extern "C" {
    /// `performance.now()`, in a window or a worker (ms).
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn now_ms() -> f64;
}

struct Performance;

impl Clock for Performance {
    fn now_s(&self) -> f64 {
        now_ms() / 1e3
    }
    fn floor_s(&self) -> f64 {
        1e-6
    }
}

/// The size of the linear memory (bytes).
struct LinearMemory;

impl Probe for LinearMemory {
    type Reading = usize;
    fn start(&mut self) {}
    fn read(&mut self) -> usize {
        core::arch::wasm32::memory_size(0) * 65536
    }
}

thread_local! {
    /// The data of the last size asked for.
    static WORK: RefCell<Option<Workload>> = const { RefCell::new(None) };
}

/// The operations in the order `gyroarray-bench` runs them: JSON
/// `[{"name", "label", "fixed_size"}]` (`fixed_size`: a preset run, at its own size).
#[wasm_bindgen(js_name = benchOps)]
pub fn bench_ops() -> String {
    let ops: Vec<_> = Op::ALL
        .iter()
        .map(|op| json!({"name": op.name(), "label": op.label(), "fixed_size": op.preset_size().is_some()}))
        .collect();
    serde_json::Value::from(ops).to_string()
}

/// Times operation `name` at `samples` per gyro (a preset run has its own size): JSON with
/// `op`, `samples`, `gyros`, `median_s`, `min_s`, `max_s`, `runs`, `calls_per_run`, `unit`,
/// `throughput` and `wasm_memory_bytes`. The data of one size are simulated once and kept
/// until another size is asked for or [`bench_release`] is called.
///
/// # Errors
/// An unknown operation or a size the model refuses.
#[wasm_bindgen(js_name = benchOp)]
pub fn bench_op(name: &str, samples: usize, repeat: usize) -> Result<String, JsError> {
    let op: Op = name.parse()?;
    let m = if op.preset_size().is_some() {
        measure(&Performance, &mut LinearMemory, repeat, || op.run_fixed())
    } else {
        WORK.with(|cell| {
            let mut slot = cell.borrow_mut();
            if slot.as_ref().is_none_or(|w| w.samples != samples) {
                *slot = None;
                *slot = Some(Workload::new(samples).map_err(|e| JsError::new(&e))?);
            }
            let w = slot.as_ref().expect("just filled");
            Ok::<_, JsError>(measure(&Performance, &mut LinearMemory, repeat, || {
                op.run(w)
            }))
        })?
    };
    let mut r = row(op, samples, &m);
    r["wasm_memory_bytes"] = json!(m.memory);
    Ok(r.to_string())
}

/// Frees the data kept by [`bench_op`].
#[wasm_bindgen(js_name = benchRelease)]
pub fn bench_release() {
    WORK.with(|cell| *cell.borrow_mut() = None);
}
