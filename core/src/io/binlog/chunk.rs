//! Compressed chunks unpacked whole by pure-Rust decoders (ruzstd, lz4_flex, bzip2's
//! libbz2-rs-sys), so the page's wasm build reads what the native one does. The output grows
//! only as the decoder writes it, up to the size the chunk declares (itself at most
//! [`super::MAX_CHUNK_BYTES`]).

use std::io::{self, Read};

use ruzstd::decoding::errors::{FrameDecoderError, ReadFrameHeaderError};
use ruzstd::decoding::{BlockDecodingStrategy, FrameDecoder};

/// A compression this module decodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Codec {
    /// Zstandard frames (RFC 8878), as MCAP's `zstd`.
    Zstd,
    /// LZ4 frames (the LZ4 frame format), as MCAP's `lz4` and ROS bags' `lz4`.
    Lz4,
    /// A bzip2 stream, as ROS bags' `bz2`.
    Bz2,
}

impl Codec {
    pub(super) fn name(self) -> &'static str {
        match self {
            Codec::Zstd => "zstd",
            Codec::Lz4 => "lz4",
            Codec::Bz2 => "bz2",
        }
    }
}

/// Unpacks `src` into `out` (cleared first), which must come to exactly `size` bytes.
///
/// # Errors
/// The decoder's complaint, or a size other than `size`, in words.
pub(crate) fn unpack(
    codec: Codec,
    src: &[u8],
    size: usize,
    out: &mut Vec<u8>,
) -> Result<(), String> {
    out.clear();
    match codec {
        Codec::Zstd => zstd(src, size, out)?,
        Codec::Lz4 => read_all(lz4_flex::frame::FrameDecoder::new(src), size, out)?,
        Codec::Bz2 => read_all(bzip2::read::BzDecoder::new(src), size, out)?,
    }
    if out.len() != size {
        let name = codec.name();
        return Err(if out.len() > size {
            format!("its {name} data unpacks to more than the {size} bytes the chunk declares")
        } else {
            format!(
                "its {name} data unpacks to {} bytes, but the chunk declares {size}",
                out.len()
            )
        });
    }
    Ok(())
}

/// Unpacks the zstd frames of `src` into `out` (cleared first), which may come to at most
/// `limit` bytes: for data that does not declare its size (rosbag2's per-message zstd).
///
/// # Errors
/// The decoder's complaint, or more than `limit` bytes, in words.
pub(crate) fn unzstd(src: &[u8], limit: usize, out: &mut Vec<u8>) -> Result<(), String> {
    out.clear();
    zstd(src, limit, out)?;
    if out.len() > limit {
        return Err(format!(
            "its zstd data unpacks to more than this reader's limit of {limit} bytes"
        ));
    }
    Ok(())
}

fn read_all<R: Read>(decoder: R, size: usize, out: &mut Vec<u8>) -> Result<(), String> {
    let limit = u64::try_from(size).map_or(u64::MAX, |s| s.saturating_add(1));
    decoder
        .take(limit)
        .read_to_end(out)
        .map(|_| ())
        .map_err(|e: io::Error| format!("its data does not decode ({e})"))
}

/// Every frame of `src` (skippable frames skipped), stopping once more than `size` bytes come.
fn zstd(mut src: &[u8], size: usize, out: &mut Vec<u8>) -> Result<(), String> {
    let bad = |e: FrameDecoderError| format!("its zstd data does not decode ({e})");
    let mut dec = FrameDecoder::new();
    while !src.is_empty() {
        match dec.reset(&mut src) {
            Ok(()) => {}
            Err(FrameDecoderError::ReadFrameHeaderError(ReadFrameHeaderError::SkipFrame {
                length,
                ..
            })) => {
                src = src
                    .get(length as usize..)
                    .ok_or("its zstd data ends inside a skippable frame")?;
                continue;
            }
            Err(e) => return Err(bad(e)),
        }
        loop {
            let done = dec
                .decode_blocks(&mut src, BlockDecodingStrategy::UptoBytes(1 << 20))
                .map_err(bad)?;
            dec.collect_to_writer(&mut *out)
                .map_err(|e| format!("its zstd data does not decode ({e})"))?;
            if out.len() > size {
                return Ok(());
            }
            if done {
                break;
            }
        }
        if let (Some(want), Some(got)) =
            (dec.get_checksum_from_data(), dec.get_calculated_checksum())
        {
            if want != got {
                return Err(format!(
                    "its zstd checksum is {got:#010x} where the frame says {want:#010x} (corrupt)"
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stored_blocks_of_each_codec_unpack() {
        // Hand-made streams whose layout the formats' specifications give directly: a zstd
        // frame with one raw block, and an LZ4 frame with one uncompressed block.
        let text = b"gyro";
        // zstd: magic, descriptor (single segment, 1-byte content size), size 4, block header
        // (last, raw, size 4) = 1 | 0 << 1 | 4 << 3.
        let mut z = vec![0x28, 0xb5, 0x2f, 0xfd, 0x20, 4];
        z.extend_from_slice(&[(1 | (4 << 3)) as u8, 0, 0]);
        z.extend_from_slice(text);
        let mut out = Vec::new();
        unpack(Codec::Zstd, &z, 4, &mut out).unwrap();
        assert_eq!(out, text);
        // A skippable frame before it is passed over.
        let mut skip = vec![0x50, 0x2a, 0x4d, 0x18, 2, 0, 0, 0, 9, 9];
        skip.extend_from_slice(&z);
        unpack(Codec::Zstd, &skip, 4, &mut out).unwrap();
        assert_eq!(out, text);
        assert_eq!(
            unpack(Codec::Zstd, &z, 3, &mut out),
            Err("its zstd data unpacks to more than the 3 bytes the chunk declares".into())
        );
        assert!(unpack(Codec::Zstd, &z[..8], 4, &mut out).is_err());
        unzstd(&z, 4, &mut out).unwrap();
        assert_eq!(out, text);
        assert_eq!(
            unzstd(&z, 3, &mut out),
            Err("its zstd data unpacks to more than this reader's limit of 3 bytes".into())
        );

        // LZ4: magic, FLG (version 01, block independence), BD (64 KiB), header checksum byte
        // (xxh32 of FLG BD >> 8), block size with the uncompressed bit, the bytes, end mark.
        let mut l = vec![0x04, 0x22, 0x4d, 0x18, 0x60, 0x40, 0x82];
        l.extend_from_slice(&(4u32 | 1 << 31).to_le_bytes());
        l.extend_from_slice(text);
        l.extend_from_slice(&[0; 4]);
        unpack(Codec::Lz4, &l, 4, &mut out).unwrap();
        assert_eq!(out, text);
        assert_eq!(
            unpack(Codec::Lz4, &l, 5, &mut out),
            Err("its lz4 data unpacks to 4 bytes, but the chunk declares 5".into())
        );
        assert!(unpack(Codec::Bz2, b"BZh9 not bzip2", 4, &mut out).is_err());
    }
}
