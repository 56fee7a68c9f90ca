//! A read-only reader of SQLite's database file format
//! (<https://www.sqlite.org/fileformat.html>), as much of it as a rosbag2 `.db3` bag needs:
//! the 100-byte header, table b-trees (interior and leaf pages, §1.6), varints, records
//! with their serial types (§2.1) and overflow pages (§1.7), and `sqlite_schema` on page 1
//! to find a table's root page.
//!
//! Hand-written because the page's wasm32-unknown-unknown build cannot link the C library
//! (rusqlite, libsqlite3-sys), and the pure-Rust readers on crates.io (sqlite_wasm_reader
//! 0.3, sqlite-read 0.1) are young single-author crates that bring a query language and a
//! logger where a table scan is all that is wanted. Index b-trees, the freelist, WAL files
//! and pointer-map pages are never read: a table scan does not need them.
//!
//! Every page is checked before it is read: its number within the file, its type, its cell
//! pointers within the page, each page visited once per scan (a corrupt child pointer
//! cannot loop). Errors are [`BinLogError`]s that name the page and its byte offset.

use std::borrow::Cow;

use super::BinLogError;
use crate::io::log::Format;

/// The first 16 bytes of every SQLite 3 database.
pub(crate) const MAGIC: &[u8] = b"SQLite format 3\0";

const HEADER_LEN: usize = 100;
const LEAF_TABLE: u8 = 13;
const INTERIOR_TABLE: u8 = 5;

/// One column's value in a record. Text and blobs borrow from the record's payload.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Value<'a> {
    Null,
    Int(i64),
    Float(f64),
    Text(&'a [u8]),
    Blob(&'a [u8]),
}

/// A database in memory, its header checked.
pub(crate) struct Db<'a> {
    b: &'a [u8],
    page_size: usize,
    /// Bytes of each page used by b-trees (the page less its reserved bytes).
    usable: usize,
    pages: u32,
}

pub(crate) fn corrupt(at: impl Into<String>, what: impl Into<String>) -> BinLogError {
    BinLogError::Corrupt {
        format: Format::Db3,
        at: at.into(),
        what: what.into(),
    }
}

fn truncated(len: usize, part: String) -> BinLogError {
    BinLogError::Truncated {
        format: Format::Db3,
        offset: len as u64,
        part,
    }
}

fn be(b: &[u8]) -> u64 {
    b.iter().fold(0, |v, &x| v << 8 | u64::from(x))
}

/// A varint (§1.6: big-endian, 7 bits a byte with the high bit set on all but the last, the
/// ninth byte whole) and its length; `None` when `b` ends first.
pub(crate) fn varint(b: &[u8]) -> Option<(u64, usize)> {
    let mut v = 0u64;
    for i in 0..9 {
        let x = *b.get(i)?;
        if i == 8 {
            return Some((v << 8 | u64::from(x), 9));
        }
        v = v << 7 | u64::from(x & 0x7f);
        if x < 0x80 {
            return Some((v, i + 1));
        }
    }
    unreachable!("the ninth byte returns")
}

impl<'a> Db<'a> {
    /// Checks the header (§1.3) and that the file holds every page it declares.
    ///
    /// # Errors
    /// Not a database, a header out of its documented ranges, a file shorter than its pages.
    pub(crate) fn open(b: &'a [u8]) -> Result<Self, BinLogError> {
        if !b.starts_with(MAGIC) {
            return Err(corrupt(
                "byte 0",
                "a .db3 starts with \"SQLite format 3\\0\"",
            ));
        }
        if b.len() < HEADER_LEN {
            return Err(truncated(b.len(), "inside the 100-byte header".into()));
        }
        let page_size = match be(&b[16..18]) {
            1 => 65536,
            s if (512..=32768).contains(&s) && s.is_power_of_two() => s as usize,
            s => {
                return Err(corrupt(
                    "the header at byte 16",
                    format!("page size {s}; SQLite's is a power of two from 512 to 65536"),
                ))
            }
        };
        let reserved = usize::from(b[20]);
        if b[21..24] != [64, 32, 32] || page_size - reserved < 480 {
            return Err(corrupt(
                "the header at byte 20",
                "reserved bytes or payload fractions out of the documented range (fractions \
                 64, 32, 32; at least 480 usable bytes a page)",
            ));
        }
        if b[56..60] != [0, 0, 0, 1] {
            return Err(corrupt(
                "the header at byte 56",
                format!("text encoding {}; rosbag2 writes UTF-8 (1)", be(&b[56..60])),
            ));
        }
        // The in-header size is valid when the change counter matches "version valid for"
        // (§1.3.9); else the file's length gives it.
        let declared = be(&b[28..32]);
        let pages = if declared > 0 && b[24..28] == b[92..96] {
            declared
        } else {
            b.len().div_ceil(page_size) as u64
        };
        let need = pages.saturating_mul(page_size as u64);
        if (b.len() as u64) < need {
            return Err(truncated(
                b.len(),
                format!(
                    "inside page {} of {pages} ({page_size}-byte pages, {need} bytes in all)",
                    b.len() / page_size + 1
                ),
            ));
        }
        Ok(Db {
            b,
            page_size,
            usable: page_size - reserved,
            pages: u32::try_from(pages)
                .map_err(|_| corrupt("the header at byte 28", "more than 2³² pages"))?,
        })
    }

    /// Where page `n` starts in the file.
    fn start(&self, n: u32) -> usize {
        (n as usize - 1) * self.page_size
    }

    fn at(&self, n: u32, off: usize) -> String {
        format!("page {n} (byte {})", self.start(n) + off)
    }

    /// Page `n`'s usable bytes.
    ///
    /// # Errors
    /// A page number outside the file.
    fn page(&self, n: u32, from: &str) -> Result<&'a [u8], BinLogError> {
        if n == 0 || n > self.pages {
            return Err(corrupt(
                from,
                format!(
                    "a pointer to page {n}; the file has pages 1 to {}",
                    self.pages
                ),
            ));
        }
        let s = self.start(n);
        Ok(&self.b[s..s + self.usable])
    }

    /// The root page of the table `name`, from `sqlite_schema` (page 1); `None` when there
    /// is no such table.
    ///
    /// # Errors
    /// A corrupt schema table.
    pub(crate) fn table_root(&self, name: &str) -> Result<Option<u32>, BinLogError> {
        let mut root = None;
        self.scan(1, "sqlite_schema", |_, row, at| {
            // type, name, tbl_name, rootpage, sql
            if let [Value::Text(b"table"), Value::Text(n), _, page, ..] = row {
                if *n == name.as_bytes() {
                    root = Some(match page {
                        Value::Int(p) => u32::try_from(*p)
                            .map_err(|_| corrupt(at, format!("table {name}'s root page {p}")))?,
                        other => {
                            return Err(corrupt(at, format!("table {name}'s root page {other:?}")))
                        }
                    });
                }
            }
            Ok(())
        })?;
        Ok(root)
    }

    /// Every row of the table b-tree at `root`, in rowid order: `f(rowid, values, where)`.
    ///
    /// # Errors
    /// A corrupt page, cell or record; `f`'s error.
    pub(crate) fn scan<F>(&self, root: u32, table: &str, mut f: F) -> Result<(), BinLogError>
    where
        F: FnMut(i64, &[Value<'_>], &str) -> Result<(), BinLogError>,
    {
        let mut seen = vec![false; self.pages as usize + 1];
        let mut stack = vec![(root, format!("table {table}'s root"))];
        while let Some((n, from)) = stack.pop() {
            let page = self.page(n, &from)?;
            if std::mem::replace(&mut seen[n as usize], true) {
                return Err(corrupt(
                    from,
                    format!("page {n} is reached twice in table {table}'s b-tree"),
                ));
            }
            let h = if n == 1 { HEADER_LEN } else { 0 };
            let kind = page[h];
            let cells = be(&page[h + 3..h + 5]) as usize;
            let ptrs = h + if kind == INTERIOR_TABLE { 12 } else { 8 };
            if kind != LEAF_TABLE && kind != INTERIOR_TABLE {
                return Err(corrupt(
                    self.at(n, h),
                    format!(
                        "page type {kind} in table {table}'s b-tree; a table page is 5 \
                         (interior) or 13 (leaf)"
                    ),
                ));
            }
            if ptrs + 2 * cells > page.len() {
                return Err(corrupt(
                    self.at(n, h + 3),
                    format!("{cells} cells do not fit in the page"),
                ));
            }
            let cell = |i: usize| -> Result<usize, BinLogError> {
                let off = be(&page[ptrs + 2 * i..ptrs + 2 * i + 2]) as usize;
                if off < ptrs + 2 * cells || off >= page.len() {
                    return Err(corrupt(
                        self.at(n, ptrs + 2 * i),
                        format!("cell {i} points to offset {off}, outside the cell area"),
                    ));
                }
                Ok(off)
            };
            if kind == INTERIOR_TABLE {
                let right = be(&page[h + 8..h + 12]) as u32;
                stack.push((
                    right,
                    format!("{}, its right-most pointer", self.at(n, h + 8)),
                ));
                for i in (0..cells).rev() {
                    let off = cell(i)?;
                    let child = page.get(off..off + 4).ok_or_else(|| {
                        corrupt(self.at(n, off), "a child pointer past the page's end")
                    })?;
                    stack.push((be(child) as u32, format!("{}, cell {i}", self.at(n, off))));
                }
                continue;
            }
            for i in 0..cells {
                let off = cell(i)?;
                let at = self.at(n, off);
                let (rowid, payload) = self.leaf_cell(n, page, off)?;
                let mut values = Vec::with_capacity(8);
                record(&payload, &mut values).map_err(|what| corrupt(&at, what))?;
                f(rowid, &values, &at)?;
            }
        }
        Ok(())
    }

    /// A table leaf cell at `off` of page `n`: its rowid and its whole payload, gathered from
    /// overflow pages when it spills (§1.7).
    fn leaf_cell(
        &self,
        n: u32,
        page: &'a [u8],
        off: usize,
    ) -> Result<(i64, Cow<'a, [u8]>), BinLogError> {
        let bad = |what: &str| corrupt(self.at(n, off), what.to_string());
        let (size, k1) = varint(&page[off..]).ok_or_else(|| bad("a cell past the page's end"))?;
        let (rowid, k2) =
            varint(&page[off + k1..]).ok_or_else(|| bad("a cell past the page's end"))?;
        let body = off + k1 + k2;
        let u = self.usable;
        let x = u - 35;
        let size = usize::try_from(size).map_err(|_| bad("a payload size beyond memory"))?;
        let local = if size <= x {
            size
        } else {
            let m = (u - 12) * 32 / 255 - 23;
            let k = m + (size - m) % (u - 4);
            if k <= x {
                k
            } else {
                m
            }
        };
        let here = page
            .get(body..body + local)
            .ok_or_else(|| bad("a payload past the page's end"))?;
        if local == size {
            return Ok((rowid as i64, Cow::Borrowed(here)));
        }
        let next = page
            .get(body + local..body + local + 4)
            .ok_or_else(|| bad("an overflow pointer past the page's end"))?;
        let mut out = Vec::with_capacity(size.min(self.b.len()));
        out.extend_from_slice(here);
        let mut next = be(next) as u32;
        let mut from = format!("{}, its overflow pointer", self.at(n, off));
        let mut hops = 0usize;
        while out.len() < size {
            hops += 1;
            if next == 0 || hops > self.pages as usize {
                return Err(corrupt(
                    from,
                    format!(
                        "the overflow chain ends after {} of the payload's {size} bytes",
                        out.len()
                    ),
                ));
            }
            let p = self.page(next, &from)?;
            let take = (size - out.len()).min(u - 4);
            out.extend_from_slice(&p[4..4 + take]);
            from = format!("overflow {}", self.at(next, 0));
            next = be(&p[..4]) as u32;
        }
        Ok((rowid as i64, Cow::Owned(out)))
    }
}

/// The values of a record (§2.1): a header of serial types, then their bodies.
///
/// # Errors
/// A header or a body past the payload's end, a reserved serial type, in words.
pub(crate) fn record<'p>(p: &'p [u8], out: &mut Vec<Value<'p>>) -> Result<(), String> {
    let short = || format!("a record whose header or values pass its {} bytes", p.len());
    let (head, mut h) = varint(p).ok_or_else(short)?;
    let head = usize::try_from(head).map_err(|_| short())?;
    if head > p.len() || head < h {
        return Err(short());
    }
    let mut body = head;
    while h < head {
        let (t, k) = varint(&p[h..head]).ok_or_else(short)?;
        h += k;
        let len = match t {
            0 | 8 | 9 => 0,
            1..=4 => t as usize,
            5 => 6,
            6 | 7 => 8,
            10 | 11 => return Err(format!("reserved serial type {t}")),
            _ => usize::try_from((t - 12) / 2).map_err(|_| short())?,
        };
        let v = p.get(body..body.saturating_add(len)).ok_or_else(short)?;
        body += len;
        let int = |v: &[u8]| {
            let shift = 64 - 8 * v.len() as u32;
            ((be(v) << shift) as i64) >> shift
        };
        out.push(match t {
            0 => Value::Null,
            1..=6 => Value::Int(int(v)),
            7 => Value::Float(f64::from_bits(be(v))),
            8 => Value::Int(0),
            9 => Value::Int(1),
            t if t % 2 == 0 => Value::Blob(v),
            _ => Value::Text(v),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varints_as_documented() {
        assert_eq!(varint(&[0x00]), Some((0, 1)));
        assert_eq!(varint(&[0x7f]), Some((127, 1)));
        assert_eq!(varint(&[0x81, 0x00]), Some((128, 2)));
        assert_eq!(varint(&[0xff; 9]), Some((u64::MAX, 9)));
        assert_eq!(varint(&[0x81]), None);
    }

    #[test]
    fn records_of_every_serial_type() {
        // Header: its size 10, then NULL, i8, i16, i24, f64, 0, 1, a 2-byte blob (16), a 1-byte
        // text (15).
        let mut p = vec![10, 0, 1, 2, 3, 7, 8, 9, 16, 15];
        p.extend_from_slice(&[0xff, 0x01, 0x00, 0xff, 0xff, 0xfe]);
        p.extend_from_slice(&1.5f64.to_bits().to_be_bytes());
        p.extend_from_slice(&[0xab, 0xcd, b'x']);
        let mut out = Vec::new();
        record(&p, &mut out).unwrap();
        assert_eq!(
            out,
            [
                Value::Null,
                Value::Int(-1),
                Value::Int(256),
                Value::Int(-2),
                Value::Float(1.5),
                Value::Int(0),
                Value::Int(1),
                Value::Blob(&[0xab, 0xcd]),
                Value::Text(b"x"),
            ]
        );
        out.clear();
        assert!(record(&p[..p.len() - 1], &mut out).is_err());
        assert_eq!(
            record(&[2, 10], &mut out),
            Err("reserved serial type 10".into())
        );
    }

    #[test]
    fn headers_out_of_range_are_refused() {
        let mut h = MAGIC.to_vec();
        h.resize(512, 0);
        h[16..18].copy_from_slice(&1000u16.to_be_bytes());
        assert!(
            matches!(Db::open(&h), Err(BinLogError::Corrupt { at, .. }) if at.contains("byte 16"))
        );
        h[16..18].copy_from_slice(&512u16.to_be_bytes());
        h[21..24].copy_from_slice(&[64, 32, 32]);
        h[56..60].copy_from_slice(&[0, 0, 0, 2]);
        assert!(
            matches!(Db::open(&h), Err(BinLogError::Corrupt { what, .. }) if what.contains("UTF-8"))
        );
        assert!(matches!(
            Db::open(&h[..50]),
            Err(BinLogError::Truncated { offset: 50, .. })
        ));
    }
}
