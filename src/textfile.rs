//! Cycle files as text: at most [`MAX_FILE_BYTES`] bytes, UTF-8 (else the
//! line and byte of the first bad byte are named), lines ending in LF, CRLF or
//! a lone CR (old Mac files), all three counting as one line break.

use std::io::Read;

use super::error::CycleError;
use super::units::MAX_FILE_BYTES;

/// Reads at most [`MAX_FILE_BYTES`] bytes; more is an error, so a huge or
/// endless stream never fills memory.
pub(super) fn read_limited<R: Read>(source_name: &str, reader: R) -> Result<Vec<u8>, CycleError> {
    let mut bytes = Vec::new();
    reader
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|cause| CycleError::Io {
            path: source_name.to_string(),
            cause,
        })?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(CycleError::TooLarge {
            source_name: source_name.to_string(),
        });
    }
    Ok(bytes)
}

/// The bytes as UTF-8 text, or an error naming the line, the byte in the
/// line and the file offset of the first byte that is not UTF-8.
pub(super) fn decode<'a>(source_name: &str, bytes: &'a [u8]) -> Result<&'a str, CycleError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let offset = e.valid_up_to();
        let before = &bytes[..offset];
        let is_break = |i: usize| {
            before[i] == b'\n' || (before[i] == b'\r' && before.get(i + 1) != Some(&b'\n'))
        };
        let breaks = (0..offset).filter(|&i| is_break(i)).count();
        let line_start = before
            .iter()
            .rposition(|&b| b == b'\n' || b == b'\r')
            .map_or(0, |p| p + 1);
        CycleError::NotUtf8 {
            source_name: source_name.to_string(),
            line: breaks + 1,
            column: offset - line_start + 1,
            offset,
            byte: bytes[offset],
        }
    })
}

/// The lines of `text` without their line ends (LF, CRLF or CR); like
/// [`str::lines`], a final line end does not start another line.
pub(super) fn lines(text: &str) -> Lines<'_> {
    Lines { rest: text }
}

/// Iterator of [`lines`].
pub(super) struct Lines<'a> {
    rest: &'a str,
}

impl<'a> Iterator for Lines<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        if self.rest.is_empty() {
            return None;
        }
        let Some(end) = self.rest.find(['\n', '\r']) else {
            return Some(std::mem::take(&mut self.rest));
        };
        let line = &self.rest[..end];
        let skip = if self.rest[end..].starts_with("\r\n") {
            2
        } else {
            1
        };
        self.rest = &self.rest[end + skip..];
        Some(line)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lf_crlf_and_lone_cr_all_end_lines() {
        let got: Vec<_> = lines("a\nb\r\nc\rd\r\re").collect();
        assert_eq!(got, ["a", "b", "c", "d", "", "e"]);
        assert_eq!(lines("a\n").count(), 1);
        assert_eq!(lines("").count(), 0);
    }

    #[test]
    fn bad_byte_is_located_by_line_and_offset() {
        let e = decode("f.csv", b"time_s\r\n0,1\r1,\xff2\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "f.csv line 3, byte 3 of the line (byte offset 14 of the file): 0xff is not \
             valid UTF-8; expected UTF-8 text"
        );
        let e = decode("f.csv", b"ab\n\xc3").unwrap_err();
        assert!(e.to_string().contains("line 2, byte 1"), "{e}");
        let e = decode("f.csv", b"\xfe").unwrap_err();
        assert!(e.to_string().contains("line 1, byte 1"), "{e}");
    }

    #[test]
    fn a_stream_over_the_limit_is_refused_without_reading_it_all() {
        let endless = std::io::repeat(b'0');
        let e = read_limited("big.csv", endless).unwrap_err();
        assert!(e.to_string().contains("big.csv") && e.to_string().contains("64 MiB"));
    }
}
