//! Drag tables from files: Mach and C_D, with or without a header (RASAero and OpenRocket
//! exports read by their column names).

use crate::table::{DataError, Table};

/// A drag table read from a file, and what was done to make it usable.
#[derive(Debug, Clone, PartialEq)]
pub struct DragTable {
    /// `(mach, cd)`, sorted by Mach, one point per Mach number.
    pub points: Vec<(f64, f64)>,
    /// What was fixed (sorted, repeated Mach numbers averaged, rows skipped).
    pub warnings: Vec<String>,
}

/// Reads a drag table. Without a header: Mach in the first column, C_D in the second. With
/// one: the column named `mach`, and for C_D `cd power-on` (when `power_on`) or
/// `cd power-off`, else `drag coefficient`, `cd`; RASAero's `alpha` column keeps the
/// smallest angle of attack. Rows are sorted by Mach; equal Mach numbers are averaged.
///
/// ```
/// let table = thrust_sim::read_drag_table("0.5,0.62\n0.1,0.60\n0.1,0.64\n", false)?;
/// assert_eq!(table.points, vec![(0.1, 0.62), (0.5, 0.62)]);
/// assert_eq!(table.warnings.len(), 2);
/// # Ok::<(), thrust_sim::DataError>(())
/// ```
pub fn read_drag_table(text: &str, power_on: bool) -> Result<DragTable, DataError> {
    read_drag_table_with(text, power_on, &DragColumns::default())
}

/// Which rows and column of a headed drag table to fly, where the names alone do not say.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragColumns<'a> {
    /// The C_D column by name (`[rocket] cd_column`).
    pub cd_column: Option<&'a str>,
    /// The rows at this angle of attack (`alpha_deg`; default the smallest).
    pub alpha_deg: Option<f64>,
    /// The rows at this air-brake deployment (`deployment_level`), from a column named for
    /// it (`deploy…`, `level`, `brake…`, `extension`); required when that column varies.
    pub deployment_level: Option<f64>,
}

/// [`read_drag_table`] with the rows and column `columns` pick.
///
/// ```
/// use thrust_sim::{DragColumns, read_drag_table_with};
/// let brakes = "mach,deployment_level,cd\n0.1,0,0.5\n0.1,1,0.9\n0.5,0,0.48\n0.5,1,0.85\n";
/// // Averaging the closed and the open brake would fly neither: refused, the column named.
/// let refused = thrust_sim::read_drag_table(brakes, false).unwrap_err().to_string();
/// assert!(refused.contains("deployment_level"), "{refused}");
/// let open = read_drag_table_with(brakes, false, &DragColumns { deployment_level: Some(1.0), ..Default::default() })?;
/// assert_eq!(open.points, vec![(0.1, 0.9), (0.5, 0.85)]);
/// # Ok::<(), thrust_sim::DataError>(())
/// ```
///
/// # Errors
/// As [`read_drag_table`]; a named column that is not there; a deployment column that varies
/// with no level chosen, or a level or angle no row has.
pub fn read_drag_table_with(
    text: &str,
    power_on: bool,
    columns: &DragColumns<'_>,
) -> Result<DragTable, DataError> {
    let table = Table::parse(text)?;
    let mut warnings = Vec::new();
    let headed = !table.header.is_empty();
    let (mach_column, cd_column, alpha_column) = if headed {
        let mach = table
            .column(&["mach"])
            .ok_or("the header has no Mach column (name it mach)")?;
        let preferred: &[&str] = if power_on {
            &["power-on", "power on", "power_on"]
        } else {
            &["power-off", "power off", "power_off"]
        };
        let cd = match columns.cd_column {
            Some(name) => {
                let wanted = name.trim().to_lowercase();
                table
                    .header
                    .iter()
                    .position(|h| *h == wanted)
                    .ok_or_else(|| {
                        format!(
                            "cd_column \"{name}\": the header has {}",
                            table.header.join(", ")
                        )
                    })?
            }
            None => table
                .column(preferred)
                .or_else(|| table.column(&["drag coefficient", "cd", "c_d", "drag"]))
                .ok_or("the header has no drag-coefficient column (name it cd)")?,
        };
        (mach, cd, table.column(&["alpha"]))
    } else {
        (0, 1, None)
    };
    let values_of = |column: usize| -> Vec<f64> {
        let mut values: Vec<f64> = table
            .rows
            .iter()
            .filter_map(|(_, row)| row.get(column).copied())
            .filter(|v| v.is_finite())
            .collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        values
    };
    let lowest_alpha = match (alpha_column, columns.alpha_deg) {
        (Some(a), Some(wanted)) => {
            if !values_of(a).contains(&wanted) {
                return Err(format!(
                    "alpha_deg = {wanted}: the table's angles are {:?}",
                    values_of(a)
                )
                .into());
            }
            Some(wanted)
        }
        (None, Some(wanted)) => {
            return Err(format!("alpha_deg = {wanted}: the table has no alpha column").into());
        }
        (a, None) => a.and_then(|a| values_of(a).first().copied()),
    };
    let deployment_column = headed
        .then(|| table.column(&["deploy", "level", "brake", "extension"]))
        .flatten()
        .filter(|&d| d != cd_column && d != mach_column);
    let deployment = match (deployment_column, columns.deployment_level) {
        (Some(d), Some(wanted)) => {
            if !values_of(d).contains(&wanted) {
                return Err(format!(
                    "deployment_level = {wanted}: the column \"{}\" holds {:?}",
                    table.header[d],
                    values_of(d)
                )
                .into());
            }
            Some((d, wanted))
        }
        (Some(d), None) if values_of(d).len() > 1 => {
            return Err(format!(
                "the column \"{}\" holds {:?}: one drag curve per value; pick one with deployment_level",
                table.header[d],
                values_of(d)
            )
            .into());
        }
        (None, Some(wanted)) => {
            return Err(format!(
                "deployment_level = {wanted}: the table has no deployment column (columns: {})",
                table.header.join(", ")
            )
            .into());
        }
        _ => None,
    };
    let mut points = Vec::new();
    let mut skipped = 0usize;
    for (line, row) in &table.rows {
        if let (Some(a), Some(lowest)) = (alpha_column, lowest_alpha)
            && row.get(a).copied() != Some(lowest)
        {
            continue;
        }
        if let Some((d, level)) = deployment
            && row.get(d).copied() != Some(level)
        {
            continue;
        }
        let (mach, cd) = (
            row.get(mach_column).copied().unwrap_or(f64::NAN),
            row.get(cd_column).copied().unwrap_or(f64::NAN),
        );
        if mach.is_nan() || cd.is_nan() {
            if headed {
                skipped += 1;
                continue;
            }
            return Err(DataError::at(*line, "expected two numbers, Mach and C_D"));
        }
        if !(0.0..=100.0).contains(&mach) || !(0.0..=100.0).contains(&cd) {
            return Err(DataError::at(
                *line,
                format!("Mach {mach}, C_D {cd}: both lie between 0 and 100"),
            ));
        }
        points.push((mach, cd));
    }
    if skipped > 0 {
        warnings.push(format!(
            "{skipped} rows without a Mach number or C_D skipped"
        ));
    }
    if points.is_empty() {
        return Err("no (Mach, C_D) rows".into());
    }
    if !points.windows(2).all(|w| w[1].0 >= w[0].0) {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        warnings.push("rows sorted by Mach number".into());
    }
    let mut merged: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    let mut repeats = 0usize;
    let mut run = 1.0;
    for (mach, cd) in points {
        match merged.last_mut() {
            Some(last) if last.0 == mach => {
                // Running mean of the run of equal Mach numbers.
                run += 1.0;
                last.1 += (cd - last.1) / run;
                repeats += 1;
            }
            _ => {
                run = 1.0;
                merged.push((mach, cd));
            }
        }
    }
    if repeats > 0 {
        warnings.push(format!(
            "{repeats} repeated Mach numbers: their C_D values averaged"
        ));
    }
    Ok(DragTable {
        points: merged,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn openrocket_flight_data_export_reads_by_column_name() {
        // OpenRocket writes its header as a comment and rows in time order: Mach rises
        // and falls again, with repeats; NaN-like blanks before launch.
        let text = "# Time (s),Altitude (m),Mach number (\u{200b}),Drag coefficient (\u{200b})\n\
                    0,0,,\n0.1,0.2,0.05,0.61\n0.2,1.0,0.2,0.52\n0.3,2.5,0.3,0.50\n\
                    # Event APOGEE occurred at t=0.4 seconds\n0.4,3.0,0.2,0.54\n";
        let table = read_drag_table(text, false).unwrap();
        assert_eq!(table.points, vec![(0.05, 0.61), (0.2, 0.53), (0.3, 0.50)]);
        let warnings = table.warnings.join("; ");
        assert!(warnings.contains("1 rows without"), "{warnings}");
        assert!(
            warnings.contains("sorted") && warnings.contains("averaged"),
            "{warnings}"
        );
    }

    #[test]
    fn rasaero_export_keeps_zero_alpha_and_picks_power_on_or_off() {
        let text = "Mach,Alpha,CD,CD Power-Off,CD Power-On\n\
                    0.1,0,0.5,0.52,0.45\n0.1,4,0.7,0.72,0.65\n0.5,0,0.48,0.50,0.44\n";
        let off = read_drag_table(text, false).unwrap();
        assert_eq!(off.points, vec![(0.1, 0.52), (0.5, 0.50)]);
        let on = read_drag_table(text, true).unwrap();
        assert_eq!(on.points, vec![(0.1, 0.45), (0.5, 0.44)]);
        assert!(off.warnings.is_empty());
    }

    #[test]
    fn thrust_aero_csv_gives_each_file_key_its_column() {
        // The header `thrust aero --csv` writes (DESIGN §7).
        let text =
            "mach,cd_power_off,cd_power_on\n0.05,0.509721,0.467758\n0.10,0.510587,0.468284\n";
        let off = read_drag_table(text, false).unwrap();
        assert_eq!(off.points, vec![(0.05, 0.509721), (0.10, 0.510587)]);
        let on = read_drag_table(text, true).unwrap();
        assert_eq!(on.points, vec![(0.05, 0.467758), (0.10, 0.468284)]);
    }

    #[test]
    fn bad_tables_say_what_and_where() {
        assert!(
            read_drag_table("", false)
                .unwrap_err()
                .to_string()
                .contains("no (Mach, C_D) rows")
        );
        assert!(
            read_drag_table("0.1,-0.5\n", false)
                .unwrap_err()
                .to_string()
                .contains("line 1")
        );
        assert!(
            read_drag_table("speed,cd\n1,2\n", false)
                .unwrap_err()
                .to_string()
                .contains("no Mach column")
        );
    }
}
