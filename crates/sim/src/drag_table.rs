//! Drag tables from files: Mach and C_D, with or without a header (RASAero and OpenRocket
//! exports read by their column names).

use crate::table::Table;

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
/// # Ok::<(), String>(())
/// ```
pub fn read_drag_table(text: &str, power_on: bool) -> Result<DragTable, String> {
    let table = Table::parse(text)?;
    let mut warnings = Vec::new();
    let headed = !table.header.is_empty();
    let (mach_column, cd_column, alpha_column) = if headed {
        let mach = table
            .column(&["mach"])
            .ok_or("the header has no Mach column (name it mach)")?;
        let preferred: &[&str] = if power_on {
            &["cd power-on", "cd power on", "power-on", "power on"]
        } else {
            &["cd power-off", "cd power off", "power-off", "power off"]
        };
        let cd = table
            .column(preferred)
            .or_else(|| table.column(&["drag coefficient", "cd", "c_d", "drag"]))
            .ok_or("the header has no drag-coefficient column (name it cd)")?;
        (mach, cd, table.column(&["alpha"]))
    } else {
        (0, 1, None)
    };
    let lowest_alpha = alpha_column.and_then(|a| {
        table
            .rows
            .iter()
            .filter_map(|(_, row)| row.get(a).copied())
            .filter(|v| v.is_finite())
            .min_by(f64::total_cmp)
    });
    let mut points = Vec::new();
    let mut skipped = 0usize;
    for (line, row) in &table.rows {
        if let (Some(a), Some(lowest)) = (alpha_column, lowest_alpha)
            && row.get(a).copied() != Some(lowest)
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
            return Err(format!("line {line}: expected two numbers, Mach and C_D"));
        }
        if !(0.0..=100.0).contains(&mach) || !(0.0..=100.0).contains(&cd) {
            return Err(format!(
                "line {line}: Mach {mach}, C_D {cd}: both lie between 0 and 100"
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
