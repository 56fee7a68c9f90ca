//! Where the CSV reader gets its bytes: a text in memory, or anything that can hand them
//! over again from the start (the CLI reads a file that way, never holding it whole). The
//! bytes are checked as UTF-8 as they pass, and a leading byte-order mark is skipped.

use std::io::{self, Read};

use super::read::{CsvError, ReadError};

/// A file's bytes, read from the start as often as asked: [`crate::io::input::read`] reads
/// its first bytes (for the format), a CSV reader its first lines (for the delimiter), then
/// the whole once.
pub trait ByteSource {
    /// A reader from the first byte (rewinding the source).
    ///
    /// # Errors
    /// The source's own.
    fn open(&mut self) -> io::Result<Box<dyn Read + '_>>;

    /// The source's size in bytes, if known: the reader sizes the channels by it (an
    /// estimate only; a wrong one costs memory or copies, never a value).
    fn size_hint(&self) -> Option<u64> {
        None
    }

    /// The first `n` bytes (fewer if the file is shorter).
    ///
    /// # Errors
    /// The source's own.
    fn head(&mut self, n: usize) -> io::Result<Vec<u8>> {
        let mut head = Vec::with_capacity(n);
        self.open()?.take(n as u64).read_to_end(&mut head)?;
        Ok(head)
    }
}

impl ByteSource for &[u8] {
    fn open(&mut self) -> io::Result<Box<dyn Read + '_>> {
        Ok(Box::new(*self))
    }

    fn size_hint(&self) -> Option<u64> {
        Some(self.len() as u64)
    }
}

/// The payload of the `io::Error` [`Utf8Checked`] returns for invalid UTF-8.
#[derive(Debug)]
pub(super) struct NotUtf8(pub(super) usize);

impl core::fmt::Display for NotUtf8 {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "invalid UTF-8 at byte {}", self.0)
    }
}

impl std::error::Error for NotUtf8 {}

/// The [`ReadError`] an `io::Error` from a [`Utf8Checked`] reader stands for.
pub(super) fn source_error(e: io::Error) -> ReadError {
    match e
        .get_ref()
        .and_then(|inner| inner.downcast_ref::<NotUtf8>())
    {
        Some(NotUtf8(offset)) => ReadError::File(CsvError::NotText { offset: *offset }),
        None => ReadError::Io(e),
    }
}

/// A reader that checks that its bytes are UTF-8 as they pass (a sequence cut by a read
/// boundary is checked when the next read completes it) and skips a leading byte-order mark.
pub(super) struct Utf8Checked<R> {
    inner: R,
    /// Bytes handed over so far (after the BOM).
    passed: usize,
    /// The BOM's length, once skipped (it counts in the offset).
    bom: usize,
    /// The first bytes, read to look for a BOM, not handed over yet.
    head: Vec<u8>,
    /// An incomplete sequence at the end of what was handed over.
    tail: Vec<u8>,
    started: bool,
}

impl<R: Read> Utf8Checked<R> {
    pub(super) fn new(inner: R) -> Self {
        Utf8Checked {
            inner,
            passed: 0,
            bom: 0,
            head: Vec::new(),
            tail: Vec::new(),
            started: false,
        }
    }

    fn invalid(&self, at: usize) -> io::Error {
        io::Error::new(io::ErrorKind::InvalidData, NotUtf8(self.bom + at))
    }

    fn check(&mut self, chunk: &[u8]) -> io::Result<()> {
        let base = self.passed - self.tail.len();
        self.passed += chunk.len();
        let joined;
        let text: &[u8] = if self.tail.is_empty() {
            chunk
        } else {
            joined = [self.tail.as_slice(), chunk].concat();
            &joined
        };
        match core::str::from_utf8(text) {
            Ok(_) => {
                self.tail.clear();
                Ok(())
            }
            Err(e) if e.error_len().is_some() => Err(self.invalid(base + e.valid_up_to())),
            Err(e) => {
                self.tail = text[e.valid_up_to()..].to_vec();
                Ok(())
            }
        }
    }
}

impl<R: Read> Read for Utf8Checked<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if !self.started {
            self.started = true;
            let mut head = [0u8; 3];
            let mut got = 0;
            while got < 3 {
                let n = self.inner.read(&mut head[got..])?;
                if n == 0 {
                    break;
                }
                got += n;
            }
            if head[..got] == [0xEF, 0xBB, 0xBF] {
                self.bom = 3;
            } else {
                self.head.extend_from_slice(&head[..got]);
            }
        }
        if buf.is_empty() {
            return Ok(0);
        }
        let n = if self.head.is_empty() {
            self.inner.read(buf)?
        } else {
            let n = self.head.len().min(buf.len());
            buf[..n].copy_from_slice(&self.head[..n]);
            self.head.drain(..n);
            n
        };
        if n == 0 {
            if !self.tail.is_empty() {
                return Err(self.invalid(self.passed - self.tail.len()));
            }
            return Ok(0);
        }
        self.check(&buf[..n])?;
        Ok(n)
    }
}

/// A reader that ends the text with a line end if it lacks one, so that every record ends
/// with one and the CSV parser's position after a record names the line after it.
pub(super) struct LineEnded<R> {
    inner: R,
    last: Option<u8>,
    ended: bool,
}

impl<R: Read> LineEnded<R> {
    pub(super) fn new(inner: R) -> Self {
        LineEnded {
            inner,
            last: None,
            ended: false,
        }
    }
}

impl<R: Read> Read for LineEnded<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if buf.is_empty() || self.ended {
            return Ok(0);
        }
        let n = self.inner.read(buf)?;
        if n > 0 {
            self.last = Some(buf[n - 1]);
            return Ok(n);
        }
        self.ended = true;
        if self.last.is_some_and(|b| b != b'\n') {
            buf[0] = b'\n';
            return Ok(1);
        }
        Ok(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader that hands over one byte at a time (every sequence cut).
    struct Trickle<'a>(&'a [u8]);

    impl Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            match (self.0.split_first(), buf.is_empty()) {
                (Some((&b, rest)), false) => {
                    buf[0] = b;
                    self.0 = rest;
                    Ok(1)
                }
                _ => Ok(0),
            }
        }
    }

    fn through(bytes: &[u8], trickle: bool) -> Result<Vec<u8>, ReadError> {
        let mut out = Vec::new();
        let r = if trickle {
            Utf8Checked::new(Trickle(bytes)).read_to_end(&mut out)
        } else {
            Utf8Checked::new(bytes).read_to_end(&mut out)
        };
        r.map(|_| out).map_err(source_error)
    }

    #[test]
    fn a_line_end_is_added_only_where_missing() {
        for (text, want) in [
            ("a\n1", "a\n1\n"),
            ("a\n1\n", "a\n1\n"),
            ("1\r", "1\r\n"),
            ("", ""),
        ] {
            for trickle in [false, true] {
                let mut out = String::new();
                if trickle {
                    LineEnded::new(Trickle(text.as_bytes())).read_to_string(&mut out)
                } else {
                    LineEnded::new(text.as_bytes()).read_to_string(&mut out)
                }
                .unwrap();
                assert_eq!(out, want, "{text:?} trickle {trickle}");
            }
        }
    }

    #[test]
    fn the_offset_is_that_of_the_whole_text() {
        for bytes in [
            &b"a,b\n1,2\n"[..],
            "µ°,x\n".as_bytes(),
            b"\xef\xbb\xbfa\n",
            b"\xef\xbb",
            b"",
            b"\xff",
            b"ab\xe2\x82",
            b"ab\xe2\x82\n",
            b"\xef\xbb\xbf\xc3(",
            "é".repeat(5000).as_bytes(),
        ] {
            let want = match core::str::from_utf8(bytes) {
                Ok(s) => Ok(s.strip_prefix('\u{feff}').unwrap_or(s).as_bytes().to_vec()),
                Err(e) => Err(e.valid_up_to()),
            };
            for trickle in [false, true] {
                let got = through(bytes, trickle).map_err(|e| match e {
                    ReadError::File(CsvError::NotText { offset }) => offset,
                    e => panic!("{e}"),
                });
                assert_eq!(got, want, "{bytes:?} trickle {trickle}");
            }
        }
    }
}
