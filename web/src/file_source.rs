//! A user's file read a piece at a time from the worker (`FileReaderSync` over a `File`), so
//! the module's memory holds the samples and one piece, never the whole file; and the
//! reading's progress reported to the page.

use std::cell::Cell;
use std::io::{self, Read};

use gyroarray::io::csv::ByteSource;
use js_sys::{Function, Uint8Array};
use wasm_bindgen::JsValue;

/// Bytes asked of the page at a time. 16 MiB: in Chromium (tests/bench/big_page.mjs, a 1 h
/// EuRoC CSV of 157 MB) the reading took 1.6–1.8 s this way, 2.1–2.4 s in 4 MiB pieces and
/// 2.5–3.6 s in 1 MiB ones; the wasm memory at the end was the same, 120–121 MB.
pub const PIECE_BYTES: usize = 1 << 24;

/// The file: `read(offset, length)` returns a `Uint8Array` of those bytes (fewer at the
/// end), and `progress(stage, fraction, words)` hears how far the reading is.
pub struct JsFile {
    read: Function,
    size: usize,
    progress: Option<Function>,
    /// Bytes handed over so far, over every pass (u64: wasm32's `usize` is 32 bits).
    done: Cell<u64>,
    /// `done` at the last report.
    reported: Cell<u64>,
    /// When the reading began (ms, `Date.now()`).
    started_ms: f64,
}

impl JsFile {
    /// A file of `size` bytes.
    pub fn new(read: Function, size: usize, progress: Option<Function>) -> JsFile {
        JsFile {
            read,
            size,
            progress,
            done: Cell::new(0),
            reported: Cell::new(0),
            started_ms: js_sys::Date::now(),
        }
    }

    /// The file's first `n` bytes (fewer if it is shorter).
    pub fn head(&self, n: usize) -> io::Result<Vec<u8>> {
        let mut out = vec![0; n.min(self.size)];
        let got = self.piece(0, &mut out)?;
        out.truncate(got);
        Ok(out)
    }

    /// Tells the page `stage`, a fraction in [0, 1] (or none) and the same in words.
    pub fn report(&self, stage: &str, fraction: Option<f64>, words: &str) {
        if let Some(f) = &self.progress {
            let fraction = fraction.map_or(JsValue::NULL, JsValue::from_f64);
            // A failing progress callback must not stop the reading.
            let _ = f.call3(
                &JsValue::NULL,
                &JsValue::from_str(stage),
                &fraction,
                &JsValue::from_str(&crate::page(words.to_string())),
            );
        }
    }

    pub(crate) fn report_analysing(&self) {
        self.report("analysing", None, "read; analysing");
    }

    fn piece(&self, offset: usize, buf: &mut [u8]) -> io::Result<usize> {
        let len = buf.len().min(self.size.saturating_sub(offset));
        if len == 0 {
            return Ok(0);
        }
        let got = self
            .read
            .call2(
                &JsValue::NULL,
                &JsValue::from_f64(offset as f64),
                &JsValue::from_f64(len as f64),
            )
            .map_err(|e| io::Error::other(format!("reading the file: {e:?}")))?;
        let bytes = Uint8Array::new(&got);
        let n = (bytes.length() as usize).min(len);
        bytes.subarray(0, n as u32).copy_to(&mut buf[..n]);
        let done = self.done.get() + n as u64;
        self.done.set(done);
        let size = (self.size as u64).max(1);
        if (done - self.reported.get()) * 50 >= size {
            self.reported.set(done);
            let elapsed_s = (js_sys::Date::now() - self.started_ms) / 1000.0;
            let done = done.min(size);
            let words = gyroarray::format::progress(done, size, elapsed_s);
            self.report("reading", Some(done as f64 / size as f64), &words);
        }
        Ok(n)
    }
}

/// A reader of the file from byte 0.
pub struct Pieces<'a> {
    file: &'a JsFile,
    offset: usize,
}

impl Read for Pieces<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let want = buf.len().min(PIECE_BYTES);
        let n = self.file.piece(self.offset, &mut buf[..want])?;
        self.offset += n;
        Ok(n)
    }
}

impl JsFile {
    /// A reader from the first byte.
    pub fn reader(&self) -> Pieces<'_> {
        Pieces {
            file: self,
            offset: 0,
        }
    }
}

impl ByteSource for &JsFile {
    fn open(&mut self) -> io::Result<Box<dyn Read + '_>> {
        Ok(Box::new(io::BufReader::with_capacity(
            PIECE_BYTES,
            self.reader(),
        )))
    }

    fn size_hint(&self) -> Option<u64> {
        Some(self.size as u64)
    }

    fn head(&mut self, n: usize) -> io::Result<Vec<u8>> {
        JsFile::head(self, n)
    }
}
