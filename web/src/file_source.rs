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
/// end), and `progress(stage, fraction)` hears how far the reading is.
pub struct JsFile {
    read: Function,
    size: usize,
    progress: Option<Function>,
    /// Bytes handed over so far, over every pass.
    done: Cell<usize>,
    /// Bytes the reading is expected to take (the size: each reader reads the file once,
    /// the CSV reader its first lines before).
    expected: usize,
    /// `done` at the last report.
    reported: Cell<usize>,
}

impl JsFile {
    /// A file of `size` bytes.
    pub fn new(read: Function, size: usize, progress: Option<Function>) -> JsFile {
        JsFile {
            read,
            size,
            progress,
            done: Cell::new(0),
            expected: size.max(1),
            reported: Cell::new(0),
        }
    }

    /// The file's first `n` bytes (fewer if it is shorter).
    pub fn head(&self, n: usize) -> io::Result<Vec<u8>> {
        let mut out = vec![0; n.min(self.size)];
        let got = self.piece(0, &mut out)?;
        out.truncate(got);
        Ok(out)
    }

    /// Tells the page what is happening: `stage` and a fraction in [0, 1] (or none).
    pub fn report(&self, stage: &str, fraction: Option<f64>) {
        if let Some(f) = &self.progress {
            let fraction = fraction.map_or(JsValue::NULL, JsValue::from_f64);
            // A failing progress callback must not stop the reading.
            let _ = f.call2(&JsValue::NULL, &JsValue::from_str(stage), &fraction);
        }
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
        let done = self.done.get() + n;
        self.done.set(done);
        // Report every 2 % of the expected bytes.
        let expected = self.expected;
        if (done - self.reported.get()) * 50 >= expected {
            self.reported.set(done);
            self.report("reading", Some((done as f64 / expected as f64).min(1.0)));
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
