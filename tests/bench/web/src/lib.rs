//! # gyroarray-bench-web
//!
//! The operations of `gyroarray-bench`, timed inside WebAssembly for `www/bench.html`:
//! the workloads, operations and timing rule are `gyroarray-bench`'s, so the results can
//! be divided by the native ones. This module supplies the clock (`performance.now()`,
//! coarsened to 0.1 ms in a page that is not cross-origin isolated), the memory reading
//! (the size of the linear memory after the first call; it only grows, and a counting
//! allocator would also count for the page) and the bindings. `make bench` builds it into
//! `www/bench-pkg/`; the page's own module does not contain it.

#[cfg(target_arch = "wasm32")]
pub mod bindings;
