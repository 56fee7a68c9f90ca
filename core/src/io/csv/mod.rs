//! Gyro records as CSV text (the core does no file I/O: callers pass and take strings).
//!
//! Written format: a header `time_s,gyro_1,...,gyro_N[,true_rate]`, then one row per sample,
//! rates in °/s, time as t0 + k/f_s, numbers in Rust's shortest round-trip form (the same
//! bytes on every platform).
//!
//! Read format (see [`read`]): RFC 4180 (quoted fields, embedded delimiters and line
//! ends), delimiter `,`, `;`, tab or runs of spaces; an optional header, which may be a
//! first line starting with `#` (EuRoC's `#timestamp [ns],w_RS_S_x [rad s^-1],…`); an
//! optional time column (the first column, named as [`crate::io::header::time_column`]
//! says), an optional `true_rate` column; units in the header
//! ([`crate::io::header::column`]); blank lines and other lines starting with `#` are
//! skipped; a UTF-8 byte-order mark and CRLF line ends are accepted.

mod read;
mod source;
mod write;

pub use read::{channels_in, read, read_source, CsvError, Delimiter, ReadError};
pub use source::ByteSource;
pub use write::{to_csv, write_header, write_rows};
