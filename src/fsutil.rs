//! File utilities shared by the commands that write result folders: atomic
//! writes and the content hashes that identify an input file.

use std::path::{Path, PathBuf};

/// A file that could not be written or renamed.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {cause}")]
pub struct FileError {
    /// The path.
    pub path: String,
    /// The cause.
    pub cause: std::io::Error,
}

/// Writes `bytes` to `path` atomically and durably, so the file is either
/// complete or absent, also after a power loss: the bytes go to a sibling
/// `<name>.<process id>.tmp` (unique per process, so two processes never
/// share a temporary file), which is flushed to disk (fsync) and renamed
/// over `path`; then the directory is flushed too, so the rename survives.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    use std::io::Write;
    let err = |path: &Path| {
        let path = path.display().to_string();
        move |cause| FileError { path, cause }
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".{}.tmp", std::process::id()));
    let tmp = PathBuf::from(tmp);
    let mut file = std::fs::File::create(&tmp).map_err(err(&tmp))?;
    file.write_all(bytes).map_err(err(&tmp))?;
    file.sync_all().map_err(err(&tmp))?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(err(path))?;
    sync_dir(path).map_err(err(path))
}

/// Flushes the directory holding `path` (where directories can be opened).
fn sync_dir(path: &Path) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if cfg!(unix) {
        std::fs::File::open(dir)?.sync_all()?;
    }
    Ok(())
}

/// FNV-1a 64-bit hash (offset basis 0xcbf29ce484222325, prime 0x100000001b3)
/// of a file's bytes: identifies the input, not a cryptographic digest.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// [`fnv1a64`] as 16 lower-case hex digits.
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a64(bytes))
}

/// SHA-256 (FIPS 180-4) of `bytes` as 64 lower-case hex digits, the form
/// `sha256sum` prints, so a recorded hash can be checked by hand.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    lower_hex(&sha2::Sha256::digest(bytes))
}

/// [`sha256_hex`] of a file's content, read as a stream (no size limit, no
/// copy in memory).
pub fn sha256_file(path: &Path) -> Result<String, FileError> {
    use sha2::Digest;
    let err = |cause| FileError {
        path: path.display().to_string(),
        cause,
    };
    let mut hasher = sha2::Sha256::new();
    std::io::copy(&mut std::fs::File::open(path).map_err(err)?, &mut hasher).map_err(err)?;
    Ok(lower_hex(&hasher.finalize()))
}

fn lower_hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_reference_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
        assert_eq!(fnv1a64_hex(b"a"), "af63dc4c8601ec8c");
    }

    #[test]
    fn sha256_matches_reference_vectors() {
        // FIPS 180-4 examples (also `printf abc | sha256sum`).
        assert_eq!(
            sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("abc");
        std::fs::write(&p, b"abc").unwrap();
        assert_eq!(sha256_file(&p).unwrap(), sha256_hex(b"abc"));
        let e = sha256_file(&dir.path().join("none"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("none"), "{e}");
    }

    #[test]
    fn write_atomic_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        write_atomic(&p, b"x\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"x\n");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "{names:?}");
        let e = write_atomic(&dir.path().join("no/such/b.csv"), b"").unwrap_err();
        let tmp = format!("b.csv.{}.tmp", std::process::id());
        assert!(e.to_string().contains(&tmp), "{e}");
    }
}
