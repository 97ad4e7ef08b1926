//! Progress on standard error, and files written as the commands write them.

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

/// Writes `text` to `path` atomically (an existing different file only with `force`) and
/// says on standard error that `what` was written.
pub fn write_file(
    path: &std::path::Path,
    text: &str,
    force: bool,
    what: &str,
) -> anyhow::Result<()> {
    thrust_library::write_atomically(path, text.as_bytes(), force)?;
    eprintln!("{}: {what} written", path.display());
    Ok(())
}
