//! wasm glue (in progress)
