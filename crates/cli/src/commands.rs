//! The subcommands: each returns `Ok(true)` when all input was good, `Ok(false)` when some
//! input was bad (already reported on stderr), `Err` when it could not run at all.

use crate::{CurveFlags, InputFormat, Target, TextOrJson, emit};
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use thrust_library::{
    FileMotors, Importer, LoadedMotor, PositionedError, is_csv, read_file, resolve,
    user_library_dir,
};
use thrust_library::{Outcome, write_atomically};
use thrust_parser::{CurveMetadata, Motor, write_csv_curve, write_eng, write_rse};
use thrust_report::{Summary, Units, diagnostic_line};

impl CurveFlags {
    /// The metadata of a CSV curve from the flags (the masses required when `flown`: a
    /// converted or imported file).
    fn metadata(&self, file: &str, flown: bool) -> Result<CurveMetadata> {
        Ok(thrust_library::CurveInfo {
            designation: self.designation.clone(),
            manufacturer: self.manufacturer.clone(),
            diameter_mm: self.diameter_mm,
            length_mm: self.length_mm,
            propellant_mass_kg: self.propellant_mass_kg,
            total_mass_kg: self.total_mass_kg,
            delays: self.delays.clone(),
            clamp_negative: self.clamp_negative,
        }
        .metadata(file, flown)?)
    }

    /// True when `argument` is read as a CSV curve whatever its content: forced, or named
    /// `.csv` (a CSV curve by its content is found when it is read).
    fn reads_csv(&self, argument: &str) -> bool {
        match self.input_format {
            Some(format) => format == InputFormat::Csv,
            None => is_csv(argument),
        }
    }

    /// The motors of the file at `argument` by the flags (a reader forced, a `.csv` name, or
    /// a CSV curve found by its content: read with the flags' metadata), `read` reading it
    /// otherwise (a path, or a library name).
    fn read(
        &self,
        argument: &str,
        flown: bool,
        read: impl FnOnce() -> std::result::Result<FileMotors, thrust_library::LibraryError>,
    ) -> Result<FileMotors> {
        let path = Path::new(argument);
        let options = thrust_parser::ReadOptions {
            clamp_negative: self.clamp_negative,
        };
        let forced = |format| Ok(thrust_library::read_file_with(path, Some(format), options)?);
        // A file's negative thrusts clamped; a library motor reads as it is.
        let read = || {
            if self.clamp_negative && path.is_file() {
                thrust_library::read_file_with(path, None, options)
            } else {
                read()
            }
        };
        match self.input_format {
            _ if self.reads_csv(argument) => read_csv_file(path, self, flown),
            Some(InputFormat::Eng) => forced(thrust_parser::SourceFormat::Eng),
            Some(InputFormat::Rse) => forced(thrust_parser::SourceFormat::Rse),
            _ => match read() {
                Err(thrust_library::LibraryError::CsvCurve { .. }) => {
                    read_csv_file(path, self, flown)
                }
                other => Ok(other?),
            },
        }
    }
}

/// Reads a CSV curve file into a motor, metadata from the flags.
fn read_csv_file(path: &Path, flags: &CurveFlags, flown: bool) -> Result<FileMotors> {
    let metadata = flags.metadata(&path.display().to_string(), flown)?;
    Ok(thrust_library::read_csv_file(path, &metadata)?)
}

/// A path (any format) or a library name; with `pick`, `--designation` picks motors of a
/// file that is no CSV curve (for a CSV curve it is the designation).
fn load(
    argument: &str,
    flags: &CurveFlags,
    library: Option<&Path>,
    flown: bool,
    pick: bool,
) -> Result<FileMotors> {
    let mut file = flags.read(argument, flown, || resolve(argument, library))?;
    let csv = file
        .motors
        .first()
        .is_some_and(|m| m.parsed.value.source_format == thrust_parser::SourceFormat::Csv);
    if let Some(wanted) = flags.designation.as_ref().filter(|_| pick && !csv) {
        let available: Vec<String> = file
            .motors
            .iter()
            .map(|m| m.parsed.value.designation.clone())
            .collect();
        file.motors.retain(|m| {
            let motor = &m.parsed.value;
            motor.designation.eq_ignore_ascii_case(wanted)
                || motor.common_name.eq_ignore_ascii_case(wanted)
        });
        if file.motors.is_empty() {
            bail!(
                "{argument}: no motor of designation {wanted}; it holds {}",
                available.join(", ")
            );
        }
    }
    Ok(file)
}

fn report_errors(errors: &[PositionedError]) {
    for error in errors {
        eprintln!("{error}");
    }
}

fn user_library_dir_of(flag: Option<&Path>) -> Option<PathBuf> {
    user_library_dir(flag).ok()
}

/// Every motor of every argument; bad ones are reported on stderr (the flag says if any).
fn load_all(
    arguments: &[String],
    library: Option<&Path>,
    flags: &CurveFlags,
) -> (Vec<LoadedMotor>, bool) {
    let mut all_good = true;
    let mut motors = Vec::new();
    for argument in arguments {
        // The flags give a CSV curve's metadata; they pick nothing from the other files.
        match load(argument, flags, library, false, false) {
            Ok(file) => {
                all_good &= file.errors.is_empty();
                report_errors(&file.errors);
                motors.extend(file.motors);
            }
            Err(error) => {
                all_good = false;
                eprintln!("{error:#}");
            }
        }
    }
    (motors, all_good)
}

pub fn info(
    arguments: &[String],
    format: TextOrJson,
    units: Units,
    library: Option<&Path>,
    flags: &CurveFlags,
) -> Result<bool> {
    let library = user_library_dir_of(library);
    let (motors, all_good) = load_all(arguments, library.as_deref(), flags);
    let summaries: Vec<Summary<'_>> = motors.iter().map(Summary::new).collect();
    match format {
        TextOrJson::Json => {
            let array: Vec<Value> = summaries.iter().map(Summary::to_json).collect();
            emit(&format!("{}\n", serde_json::to_string_pretty(&array)?));
        }
        TextOrJson::Text => {
            let texts: Vec<String> = summaries.iter().map(|s| s.to_text(units)).collect();
            if !texts.is_empty() {
                emit(&texts.join("\n"));
            }
        }
    }
    Ok(all_good)
}

fn file_report(origin: &str, problems: &[Problem]) -> Value {
    let problems: Vec<Value> = problems
        .iter()
        .map(|p| {
            json!({
                "code": p.code,
                "severity": p.severity,
                "line": p.span.map(|s| s.line),
                "column": p.span.map(|s| s.column),
                "message": p.message,
                "hint": p.hint,
            })
        })
        .collect();
    json!({"file": origin, "problems": problems})
}

/// A rocket file's problems and the motors it resolved, as `lint` prints them.
fn lint_rocket_file(
    path: &Path,
    origin: &str,
    library: Option<&Path>,
) -> (Vec<Problem>, Vec<String>) {
    let resolver = thrust_library::Library { user_dir: library };
    let (findings, motors) = thrust_design::lint_rocket(path, origin, &resolver);
    let problems = (findings.into_iter())
        .map(|f| Problem {
            severity: f.severity,
            code: f.code,
            origin: origin.into(),
            span: f.span,
            message: f.message,
            hint: f.hint,
        })
        .collect();
    (problems, motors)
}

/// One problem found by `lint`.
struct Problem {
    severity: &'static str,
    /// The finding's stable code (none for an error).
    code: Option<&'static str>,
    origin: String,
    span: Option<thrust_parser::Span>,
    message: String,
    hint: Option<String>,
}

pub fn lint(
    files: &[PathBuf],
    format: TextOrJson,
    deny_warnings: bool,
    flags: &CurveFlags,
    library: Option<&Path>,
) -> Result<bool> {
    let mut problems = Vec::new();
    let mut reports = Vec::new();
    let mut resolved_motors: Vec<String> = Vec::new();
    let (mut errors, mut warnings, mut motors) = (0usize, 0usize, 0usize);
    for path in files {
        let origin = path.display().to_string();
        let start = problems.len();
        if origin.to_ascii_lowercase().ends_with(".toml") {
            let (found, resolved) = lint_rocket_file(path, &origin, library);
            problems.extend(found);
            motors += resolved.len();
            let mut report = file_report(&origin, &problems[start..]);
            report["motors"] = json!(resolved);
            reports.push(report);
            resolved_motors.extend(resolved.into_iter().map(|m| format!("{origin}: motor {m}")));
            continue;
        }
        let loaded = flags.read(&origin, false, || read_file(path));
        match loaded {
            Ok(file) => {
                motors += file.motors.len();
                for loaded in &file.motors {
                    for warning in &Summary::new(loaded).warnings {
                        let finding = thrust_parser::Diagnostic::from(warning);
                        problems.push(Problem {
                            severity: finding.severity.name(),
                            code: Some(finding.code),
                            origin: origin.clone(),
                            span: warning.span,
                            message: warning.message.clone(),
                            hint: None,
                        });
                    }
                }
                for error in file.errors {
                    problems.push(Problem {
                        severity: "error",
                        code: None,
                        origin: origin.clone(),
                        span: error.error.span(),
                        message: error.error.kind().to_string(),
                        hint: Some(error.error.hint()),
                    });
                }
            }
            Err(error) => {
                let positioned = match error.downcast_ref::<thrust_library::LibraryError>() {
                    Some(thrust_library::LibraryError::Parse(p)) => Some(p),
                    _ => error.downcast_ref::<PositionedError>(),
                };
                let (span, message, hint) = match positioned {
                    Some(p) => (
                        p.error.span(),
                        p.error.kind().to_string(),
                        Some(p.error.hint()),
                    ),
                    None => (None, format!("{error:#}"), None),
                };
                problems.push(Problem {
                    severity: "error",
                    code: None,
                    origin: origin.clone(),
                    span,
                    message,
                    hint,
                });
            }
        }
        reports.push(file_report(&origin, &problems[start..]));
    }
    let mut notes = 0usize;
    for problem in &problems {
        match problem.severity {
            "error" => errors += 1,
            "note" => notes += 1,
            _ => warnings += 1,
        }
    }
    match format {
        TextOrJson::Json => emit(&format!("{}\n", serde_json::to_string_pretty(&reports)?)),
        TextOrJson::Text => {
            let mut text = String::new();
            for line in &resolved_motors {
                text.push_str(&format!("{line}\n"));
            }
            for p in &problems {
                let place = match p.span {
                    Some(span) => format!("{}:{span}", p.origin),
                    None => p.origin.clone(),
                };
                let hint = p
                    .hint
                    .as_ref()
                    .map(|h| format!(" (hint: {h})"))
                    .unwrap_or_default();
                text.push_str(&format!("{place}: {}: {}{hint}\n", p.severity, p.message));
            }
            text.push_str(&format!(
                "{} file(s), {motors} motor(s): {errors} error(s), {warnings} warning(s), {notes} note(s)\n",
                files.len()
            ));
            emit(&text);
        }
    }
    Ok(errors == 0 && (!deny_warnings || warnings == 0))
}

fn rendered(motors: &[Motor], loaded: &[LoadedMotor], to: Target) -> Result<(String, Vec<String>)> {
    Ok(match to {
        Target::Toml => bail!("--to toml converts an OpenRocket design (.ork), not a motor"),
        Target::Eng => {
            let written = write_eng(motors);
            (written.text, written.losses)
        }
        Target::Rse => {
            let written = write_rse(motors);
            (written.text, written.losses)
        }
        Target::Csv => match motors {
            [motor] => {
                let written = write_csv_curve(motor);
                (written.text, written.losses)
            }
            _ => {
                let names: Vec<&str> = motors.iter().map(|m| m.designation.as_str()).collect();
                bail!(
                    "a CSV holds one curve and this input has {} motors ({}); pick one with --designation",
                    motors.len(),
                    names.join(", ")
                )
            }
        },
        Target::Json => {
            let array: Vec<Value> = loaded.iter().map(|m| Summary::new(m).to_json()).collect();
            (
                format!("{}\n", serde_json::to_string_pretty(&array)?),
                Vec::new(),
            )
        }
    })
}

pub fn convert(
    input: &str,
    to: Target,
    output: Option<&Path>,
    force: bool,
    library: Option<&Path>,
    flags: &CurveFlags,
) -> Result<bool> {
    let library = user_library_dir_of(library);
    let file = load(input, flags, library.as_deref(), true, true)?;
    report_errors(&file.errors);
    if file.motors.is_empty() {
        return Ok(false);
    }
    for loaded in &file.motors {
        for warning in &loaded.parsed.warnings {
            eprintln!("{}", diagnostic_line(Some(&loaded.origin), &warning.into()));
        }
    }
    let motors: Vec<Motor> = file.motors.iter().map(|m| m.parsed.value.clone()).collect();
    let (text, losses) = rendered(&motors, &file.motors, to)?;
    for loss in &losses {
        eprintln!("note: not carried: {loss}");
    }
    match output {
        None => emit(&text),
        Some(path) => {
            let outcome = write_atomically(path, text.as_bytes(), force)?;
            let what = match outcome {
                Outcome::Created => "written",
                Outcome::Unchanged => "unchanged (same content)",
                Outcome::Replaced => "replaced",
            };
            eprintln!("{}: {what}", path.display());
        }
    }
    Ok(file.errors.is_empty())
}

pub fn import(
    files: &[PathBuf],
    library: Option<&Path>,
    force: bool,
    dry_run: bool,
    flags: &CurveFlags,
) -> Result<bool> {
    let folder = user_library_dir(library)?;
    if !dry_run {
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("{}: cannot create the library folder", folder.display()))?;
    }
    let progress = crate::output::progress(files.len(), 10, "");
    let (mut imported, mut bad) = (0usize, Vec::new());
    let mut importer = Importer::new(&folder);
    for path in files {
        if let Some(bar) = &progress {
            bar.set_message(path.display().to_string());
            bar.inc(1);
        }
        match import_one(&mut importer, path, force, dry_run, flags) {
            Ok(lines) => {
                imported += 1;
                let text = lines.join("\n") + "\n";
                match &progress {
                    Some(bar) => bar.suspend(|| emit(&text)),
                    None => emit(&text),
                }
            }
            Err(error) => {
                let message = format!("{error:#}");
                match &progress {
                    Some(bar) => bar.suspend(|| eprintln!("{message}")),
                    None => eprintln!("{message}"),
                }
                bad.push(path.display().to_string());
            }
        }
    }
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }
    let verb = if dry_run {
        "checked (dry run, nothing written)"
    } else {
        "imported"
    };
    eprintln!(
        "{imported} file(s) {verb} into {}; {} failed{}",
        folder.display(),
        bad.len(),
        if bad.is_empty() {
            String::new()
        } else {
            format!(": {}", bad.join(", "))
        }
    );
    Ok(bad.is_empty())
}

/// Checks one file and writes it into the library; returns the lines to print.
fn import_one(
    importer: &mut Importer,
    path: &Path,
    force: bool,
    dry_run: bool,
    flags: &CurveFlags,
) -> Result<Vec<String>> {
    let origin = path.display().to_string();
    // Named `.csv`, the metadata must be whole; another file uses it only if it turns out a
    // CSV curve by its content.
    let metadata = if flags.reads_csv(&origin) {
        Some(flags.metadata(&origin, true)?)
    } else {
        flags.metadata(&origin, true).ok()
    };
    let forced = flags.input_format.map(|format| match format {
        InputFormat::Eng => thrust_parser::SourceFormat::Eng,
        InputFormat::Rse => thrust_parser::SourceFormat::Rse,
        InputFormat::Csv => thrust_parser::SourceFormat::Csv,
    });
    let options = thrust_parser::ReadOptions {
        clamp_negative: flags.clamp_negative,
    };
    let imported = importer.import(path, force, dry_run, metadata.as_ref(), (forced, options))?;
    let mut lines = Vec::new();
    for loaded in &imported.motors {
        let summary = Summary::new(loaded);
        let motor = &loaded.parsed.value;
        lines.push(format!(
            "{}: {} {}, class {} ({:.0}%), {:.2} N·s, average {:.1} N, burn {:.2} s",
            origin,
            motor.manufacturer,
            motor.designation,
            summary.stats.impulse_class,
            summary.stats.class_percent,
            summary.stats.total_impulse_ns,
            summary.stats.average_thrust_n,
            summary.stats.burn_time_s
        ));
        for warning in &summary.warnings {
            lines.push(format!(
                "  {}",
                diagnostic_line(Some(&origin), &warning.into())
            ));
        }
    }
    let target = imported.target.display();
    lines.push(match imported.outcome {
        None => format!("  would write {target}"),
        Some(Outcome::Created) => format!("  added as {target}"),
        Some(Outcome::Unchanged) => format!("  already in the library as {target}"),
        Some(Outcome::Replaced) => format!("  replaced {target}"),
    });
    Ok(lines)
}

pub fn curve(args: &crate::CurveArgs) -> Result<bool> {
    let library = user_library_dir_of(args.library.as_deref());
    let file = load(&args.motor, &args.curve, library.as_deref(), false, true)?;
    report_errors(&file.errors);
    let loaded = match file.motors.as_slice() {
        [one] => one,
        [] => return Ok(false),
        many => {
            let names: Vec<&str> = many
                .iter()
                .map(|m| m.parsed.value.designation.as_str())
                .collect();
            bail!(
                "{}: {} motors ({}); pick one with --designation",
                args.motor,
                many.len(),
                names.join(", ")
            )
        }
    };
    crate::curve::curve(
        loaded,
        &args.model,
        args.degree,
        args.step,
        args.format,
        args.mass,
        args.plot.as_deref(),
        args.force,
    )?;
    Ok(file.errors.is_empty())
}

pub fn compare(
    arguments: &[String],
    library: Option<&Path>,
    flags: &CurveFlags,
    _model: &str,
    out: &crate::compare::CompareOutput<'_>,
) -> Result<bool> {
    let library = user_library_dir_of(library);
    let (motors, all_good) = load_all(arguments, library.as_deref(), flags);
    crate::compare::compare(&motors, out)?;
    Ok(all_good)
}
