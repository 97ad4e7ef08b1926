//! Writing files so that nothing is lost: a temporary file in the target folder, renamed
//! into place; an existing different file is never replaced without `force`.

use anyhow::{Context, Result, bail};
use std::io::Write;
use std::path::Path;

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
pub fn write_atomically(target: &Path, bytes: &[u8], force: bool) -> Result<Outcome> {
    let existing = match std::fs::read(target) {
        Ok(existing) => Some(existing),
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => None,
        Err(error) => {
            return Err(error).with_context(|| format!("{}: cannot read", target.display()));
        }
    };
    match &existing {
        Some(existing) if existing == bytes => return Ok(Outcome::Unchanged),
        Some(_) if !force => bail!(
            "{}: a different file of that name exists; it was left as it is (use --force to replace it)",
            target.display()
        ),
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
        .with_context(|| format!("{}: cannot create a temporary file", folder.display()))?;
    temporary
        .write_all(bytes)
        .with_context(|| format!("{}: cannot write", folder.display()))?;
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
            .with_context(|| format!("{}: cannot set permissions", folder.display()))?;
    }
    temporary
        .as_file()
        .sync_all()
        .with_context(|| format!("{}: cannot sync", folder.display()))?;
    if existing.is_some() {
        temporary
            .persist(target)
            .with_context(|| format!("{}: cannot replace", target.display()))?;
        Ok(Outcome::Replaced)
    } else {
        // No-clobber: if another process created the file meanwhile, it is kept.
        temporary
            .persist_noclobber(target)
            .map_err(|e| e.error)
            .with_context(|| {
                format!(
                    "{}: cannot create (did it appear meanwhile?)",
                    target.display()
                )
            })?;
        Ok(Outcome::Created)
    }
}

/// A progress bar on standard error (drawn only on a terminal) for `len` items of work,
/// or `None` when there are fewer than `at_least`.
pub fn progress(len: usize, at_least: usize, message: &str) -> Option<indicatif::ProgressBar> {
    (len >= at_least).then(|| {
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(len as u64),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}") {
            bar.set_style(style);
        }
        bar.set_message(message.to_string());
        bar
    })
}
