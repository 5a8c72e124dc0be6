//! Text input files (cycles, maps): read at most a given number of bytes, as
//! UTF-8 (else the line and byte of the first bad byte are named), split
//! into lines ending in LF, CRLF or a lone CR (old Mac files), all three
//! counting as one line break.

use std::io::Read;

/// Reads at most `limit` bytes; `Ok(None)` when the input is longer, so a
/// huge or endless stream never fills memory.
pub(crate) fn read_limited<R: Read>(reader: R, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut bytes = Vec::new();
    reader.take(limit + 1).read_to_end(&mut bytes)?;
    Ok((bytes.len() as u64 <= limit).then_some(bytes))
}

/// Where the first byte that is not UTF-8 is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BadByte {
    /// 1-based line.
    pub line: usize,
    /// 1-based byte position in that line.
    pub column: usize,
    /// 0-based byte offset in the input.
    pub offset: usize,
    /// The byte.
    pub byte: u8,
}

impl BadByte {
    /// The message without the line: `byte 3 of the line (byte offset 14 of
    /// the file): 0xff is not valid UTF-8; expected UTF-8 text`.
    pub fn detail(&self) -> String {
        format!(
            "byte {} of the line (byte offset {} of the file): 0x{:02x} is not valid UTF-8; \
             expected UTF-8 text",
            self.column, self.offset, self.byte
        )
    }
}

impl std::fmt::Display for BadByte {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, {}", self.line, self.detail())
    }
}

/// The bytes as UTF-8 text, or where the first bad byte is.
pub(crate) fn decode(bytes: &[u8]) -> Result<&str, BadByte> {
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
        BadByte {
            line: breaks + 1,
            column: offset - line_start + 1,
            offset,
            byte: bytes[offset],
        }
    })
}

/// The lines of `text` without their line ends (LF, CRLF or CR); like
/// [`str::lines`], a final line end does not start another line.
pub(crate) fn lines(text: &str) -> Lines<'_> {
    Lines { rest: text }
}

/// Iterator of [`lines`].
pub(crate) struct Lines<'a> {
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
        let e = decode(b"time_s\r\n0,1\r1,\xff2\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 3, byte 3 of the line (byte offset 14 of the file): 0xff is not \
             valid UTF-8; expected UTF-8 text"
        );
        let e = decode(b"ab\n\xc3").unwrap_err();
        assert_eq!((e.line, e.column), (2, 1));
        let e = decode(b"\xfe").unwrap_err();
        assert_eq!((e.line, e.column, e.offset), (1, 1, 0));
    }

    #[test]
    fn a_stream_over_the_limit_is_refused_without_reading_it_all() {
        assert_eq!(read_limited(std::io::repeat(b'0'), 1 << 20).unwrap(), None);
        assert_eq!(read_limited(&b"abc"[..], 3).unwrap(), Some(b"abc".to_vec()));
    }
}
