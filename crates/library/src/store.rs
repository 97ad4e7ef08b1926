//! Writing files so that nothing is lost: a temporary file in the target folder, renamed
//! into place; an existing different file is never replaced without `force`.

use std::io::Write;
use std::path::Path;

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// A different file of that name is there and `force` was not given.
    #[error(
        "{0}: a different file of that name exists; it was left as it is (use --force to replace it)"
    )]
    Exists(String),
    /// The file system refused (`what` names the step).
    #[error("{path}: cannot {what}: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// The step: read, create a temporary file, write, set permissions, sync, replace, create.
        what: &'static str,
        /// The reason.
        source: std::io::Error,
    },
}

fn io(path: &Path, what: &'static str) -> impl FnOnce(std::io::Error) -> StoreError {
    let path = path.display().to_string();
    move |source| StoreError::Io { path, what, source }
}

/// What happened to the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The file did not exist and was written.
    Created,
    /// The file existed with exactly these bytes; nothing was written.
    Unchanged,
    /// The file existed with other bytes and was replaced (only with `force`).
    Replaced,
}

/// Writes `bytes` to `target` atomically.
///
/// ```
/// use thrust_library::{Outcome, write_atomically};
/// let dir = std::env::temp_dir().join(format!("thrust-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let file = dir.join("a.txt");
/// let _ = std::fs::remove_file(&file);
/// assert_eq!(write_atomically(&file, b"one", false).unwrap(), Outcome::Created);
/// assert_eq!(write_atomically(&file, b"one", false).unwrap(), Outcome::Unchanged);
/// assert!(write_atomically(&file, b"two", false).is_err());
/// assert_eq!(std::fs::read(&file).unwrap(), b"one");
/// assert_eq!(write_atomically(&file, b"two", true).unwrap(), Outcome::Replaced);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomically(target: &Path, bytes: &[u8], force: bool) -> Result<Outcome, StoreError> {
    let existing = match std::fs::read(target) {
        Ok(existing) => Some(existing),
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => None,
        Err(error) => return Err(io(target, "read")(error)),
    };
    match &existing {
        Some(existing) if existing == bytes => return Ok(Outcome::Unchanged),
        Some(_) if !force => return Err(StoreError::Exists(target.display().to_string())),
        _ => {}
    }
    let folder = match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let mut temporary = tempfile::Builder::new()
        .prefix(".thrust-")
        .suffix(".tmp")
        .tempfile_in(folder)
        .map_err(io(folder, "create a temporary file"))?;
    temporary.write_all(bytes).map_err(io(folder, "write"))?;
    // A temporary file is private (0600); the result gets the replaced file's permissions,
    // or the usual 0644 for a new one.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(target)
            .map(|m| m.permissions().mode())
            .unwrap_or(0o644);
        temporary
            .as_file()
            .set_permissions(std::fs::Permissions::from_mode(mode))
            .map_err(io(folder, "set permissions"))?;
    }
    temporary.as_file().sync_all().map_err(io(folder, "sync"))?;
    if existing.is_some() {
        temporary
            .persist(target)
            .map_err(|e| io(target, "replace")(e.error))?;
        Ok(Outcome::Replaced)
    } else {
        // No-clobber: if another process created the file meanwhile, it is kept.
        temporary
            .persist_noclobber(target)
            .map_err(|e| io(target, "create (did it appear meanwhile?)")(e.error))?;
        Ok(Outcome::Created)
    }
}
