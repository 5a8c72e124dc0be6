//! The exclusive lock of a study folder, so that two processes never write
//! into one folder at once.
//!
//! The lock is an operating-system lock (`flock` on Unix, `LockFileEx` on
//! Windows, through the `fs4` crate) on the file `<study>/.lock`, taken
//! before anything else is read or written in the folder and held until the
//! study returns. The operating system releases it when the process ends in
//! any way (also `SIGKILL` or a crash), so a lock left by a dead process
//! never blocks the next run. The file holds the process id and start time
//! of the holder, for the message of a refused run; it stays in the folder
//! (removing it could let two processes lock two different files).

use super::{io_err, StudyError};
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{Seek, Write};
use std::path::Path;
use std::time::SystemTime;

/// The name of the lock file in a study folder.
pub const LOCK_FILE: &str = ".lock";

/// What the lock file says about its holder.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub struct LockHolder {
    /// Process id.
    pub pid: u32,
    /// Start of the run, UTC, RFC 3339 (e.g. `2026-05-01T09:30:00Z`).
    pub started: String,
}

impl LockHolder {
    /// This process, now.
    fn this_process() -> Self {
        LockHolder {
            pid: std::process::id(),
            started: humantime::format_rfc3339_seconds(SystemTime::now()).to_string(),
        }
    }

    /// The holder written in a lock file, if it can be read.
    fn read(path: &Path) -> Option<Self> {
        serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
    }
}

/// A held lock on a study folder; dropping it releases the lock.
#[derive(Debug)]
pub struct StudyLock {
    // Held for its operating-system lock, released when the file closes.
    _file: File,
}

impl StudyLock {
    /// Creates `dir` if needed and locks it, or refuses at once with
    /// [`StudyError::Locked`] naming the holder when another process has it.
    pub fn acquire(dir: &Path) -> Result<Self, StudyError> {
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        let path = dir.join(LOCK_FILE);
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io_err(&path))?;
        match fs4::FileExt::try_lock(&file) {
            Ok(()) => {}
            Err(fs4::TryLockError::WouldBlock) => return Err(locked(&path)),
            Err(fs4::TryLockError::Error(cause)) => return Err(io_err(&path)(cause)),
        }
        let json = serde_json::to_string(&LockHolder::this_process()).expect("serialises");
        file.set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| file.write_all(format!("{json}\n").as_bytes()))
            .and_then(|()| file.sync_data())
            .map_err(io_err(&path))?;
        Ok(StudyLock { _file: file })
    }
}

/// The error of a folder locked by another process.
fn locked(path: &Path) -> StudyError {
    let holder = match LockHolder::read(path) {
        Some(h) => format!("pid {}, started {}", h.pid, h.started),
        None => "pid unknown: it is just starting".into(),
    };
    StudyError::Locked {
        path: path.display().to_string(),
        holder,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_until_the_first_is_dropped() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("new");
        let first = StudyLock::acquire(&dir).unwrap();
        let holder = LockHolder::read(&dir.join(LOCK_FILE)).unwrap();
        assert_eq!(holder.pid, std::process::id());
        assert!(holder.started.ends_with('Z'), "{}", holder.started);
        let e = StudyLock::acquire(&dir).unwrap_err().to_string();
        let expected = format!(
            "another h2hev study (pid {}, started {}) holds {}",
            holder.pid,
            holder.started,
            dir.join(LOCK_FILE).display()
        );
        assert!(e.starts_with(&expected), "{e}");
        assert!(e.ends_with("wait for it or choose another --out"), "{e}");
        drop(first);
        let again = StudyLock::acquire(&dir).unwrap();
        drop(again);
    }

    #[test]
    fn a_lock_file_without_holder_is_named_as_starting() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join(LOCK_FILE);
        std::fs::write(&path, "").unwrap();
        let e = locked(&path).to_string();
        assert!(e.contains("pid unknown"), "{e}");
    }
}
