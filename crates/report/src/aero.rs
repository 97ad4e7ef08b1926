//! `thrust aero`: the airframe's figures as text, the C_D table as CSV, and the side profile
//! drawn to scale with the CG and CP marked, as OpenRocket's design view shows them.

use crate::{Align, Table, html_escape};
use std::fmt::Write as _;
use thrust_aero::Airframe;
use thrust_design::AeroFigures;

/// The figures as aligned text: the summary, each part, and the table against Mach every 0.1.
pub fn aero_text(figures: &AeroFigures) -> String {
    let mut text = String::new();
    let name = figures.name.as_deref().unwrap_or("rocket");
    let _ = writeln!(
        text,
        "{name}: airframe by parts, motor loaded, Mach {}",
        figures.mach
    );
    let _ = writeln!(
        text,
        "  mass           {:.1} g ({:.1} g after burnout)",
        figures.mass_kg * 1e3,
        figures.burnout.mass_kg * 1e3
    );
    let _ = writeln!(
        text,
        "  length         {:.1} mm, reference diameter {:.1} mm",
        figures.length_m * 1e3,
        figures.reference_diameter_m * 1e3
    );
    let _ = writeln!(
        text,
        "  CG             {:.1} mm from the tip ({:.1} mm after burnout)",
        figures.cg_m * 1e3,
        figures.burnout.cg_m * 1e3
    );
    let _ = writeln!(
        text,
        "  CP             {:.1} mm from the tip, C_Nα {:.3}/rad",
        figures.cp_m * 1e3,
        figures.cn_alpha_per_rad
    );
    let _ = writeln!(
        text,
        "  static margin  {:.2} cal ({:.2} cal after burnout)",
        figures.static_margin_cal, figures.burnout.static_margin_cal
    );
    let _ = writeln!(
        text,
        "  inertia        {:.3e} kg·m² longitudinal, {:.3e} kg·m² roll",
        figures.inertia_longitudinal_kgm2, figures.inertia_roll_kgm2
    );
    let mut parts = Table::new(&[
        "part",
        "kind",
        "mass (g)",
        "CG (mm)",
        "C_Nα (/rad)",
        "CP (mm)",
    ])
    .aligned(&[
        Align::Left,
        Align::Left,
        Align::Right,
        Align::Right,
        Align::Right,
        Align::Right,
    ]);
    for p in &figures.parts {
        parts.push(vec![
            p.name.clone(),
            p.kind.clone(),
            format!("{:.2}", p.mass_kg * 1e3),
            format!("{:.1}", p.cg_m * 1e3),
            if p.cp_m.is_some() {
                format!("{:.3}", p.cn_alpha_per_rad)
            } else {
                "-".into()
            },
            p.cp_m.map_or("-".into(), |cp| format!("{:.1}", cp * 1e3)),
        ]);
    }
    text.push('\n');
    text.push_str(&parts.text());
    let mut mach = Table::new(&[
        "Mach",
        "CP (mm)",
        "C_Nα (/rad)",
        "margin (cal)",
        "C_D off",
        "C_D on",
    ])
    .aligned(&[Align::Right; 6]);
    for row in figures
        .vs_mach
        .iter()
        .filter(|r| ((r.mach * 20.0).round() as i64) % 2 == 0)
    {
        mach.push(vec![
            format!("{:.1}", row.mach),
            format!("{:.1}", row.cp_m * 1e3),
            format!("{:.3}", row.cn_alpha_per_rad),
            format!("{:.2}", row.static_margin_cal),
            format!("{:.3}", row.cd_power_off),
            format!("{:.3}", row.cd_power_on),
        ]);
    }
    text.push('\n');
    text.push_str(&mach.text());
    text
}

/// `mach,cd_power_off,cd_power_on`, which `cd_mach_file` and `cd_mach_power_on_file` read by
/// column name.
pub fn aero_csv(figures: &AeroFigures) -> String {
    let mut csv = String::from("mach,cd_power_off,cd_power_on\n");
    for row in &figures.vs_mach {
        let _ = writeln!(
            csv,
            "{:.2},{:.6},{:.6}",
            row.mach, row.cd_power_off, row.cd_power_on
        );
    }
    csv
}

/// The side profile to scale: each external part outlined, the fins above and below, the
/// guides on top, the CG (blue) and the CP (red) on the axis, and the margin written.
pub fn profile_svg(airframe: &Airframe, figures: &AeroFigures) -> String {
    let (width, margin_px) = (960.0, 40.0);
    let fins_aft = airframe
        .fin_sets()
        .iter()
        .flat_map(|f| f.outline_m.iter().map(|p| p.0))
        .fold(airframe.length_m(), f64::max);
    let tallest = airframe
        .fin_sets()
        .iter()
        .flat_map(|f| f.outline_m.iter().map(|p| p.1))
        .fold(airframe.reference_diameter_m() / 2.0, f64::max);
    let scale = (width - 2.0 * margin_px) / fins_aft.max(1e-6);
    let half_px = (tallest * scale).max(20.0);
    let height = 2.0 * half_px + 170.0;
    let axis = 70.0 + half_px;
    let x = |m: f64| margin_px + m * scale;
    let y = |r: f64| axis - r * scale;
    let mut svg = String::new();
    let _ = write!(
        svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height:.0}" viewBox="0 0 {width} {height:.0}" font-family="sans-serif" font-size="14">
<rect width="100%" height="100%" fill="white"/>
<text x="{margin_px}" y="28" font-size="18">{}</text>
"##,
        html_escape(figures.name.as_deref().unwrap_or("rocket"))
    );
    // The body: each part's upper edge and its mirror, closed at both ends.
    for (_, points) in airframe.body_outline() {
        let upper: Vec<String> = points
            .iter()
            .map(|&(px, r)| format!("{:.1},{:.1}", x(px), y(r)))
            .collect();
        let lower: Vec<String> = points
            .iter()
            .rev()
            .map(|&(px, r)| format!("{:.1},{:.1}", x(px), y(-r)))
            .collect();
        let _ = writeln!(
            svg,
            r##"<polygon points="{} {}" fill="#eef2f7" stroke="#333" stroke-width="1.5"/>"##,
            upper.join(" "),
            lower.join(" ")
        );
    }
    for fin in airframe.fin_sets() {
        for sign in [1.0, -1.0] {
            let points: Vec<String> = fin
                .outline_m
                .iter()
                .map(|&(px, r)| format!("{:.1},{:.1}", x(px), y(sign * r)))
                .collect();
            let _ = writeln!(
                svg,
                r##"<polygon points="{}" fill="#d9e3ef" stroke="#333" stroke-width="1.5"/>"##,
                points.join(" ")
            );
        }
    }
    if let Some((fore, aft, diameter)) = figures.motor_outline_m {
        let _ = writeln!(
            svg,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#8a5a00" stroke-width="1.5" stroke-dasharray="5 3"/>"##,
            x(fore),
            y(diameter / 2.0),
            (aft - fore) * scale,
            diameter * scale
        );
    }
    let _ = writeln!(
        svg,
        r##"<line x1="{:.1}" y1="{axis:.1}" x2="{:.1}" y2="{axis:.1}" stroke="#999" stroke-dasharray="6 4"/>"##,
        x(0.0) - 10.0,
        x(fins_aft) + 10.0
    );
    // CG: a blue circle with quarters; CP: a red circle with a dot.
    let (cg, cp) = (x(figures.cg_m), x(figures.cp_m));
    let _ = writeln!(
        svg,
        r##"<circle cx="{cg:.1}" cy="{axis:.1}" r="9" fill="white" stroke="#1f5fbf" stroke-width="2.5"/>
<path d="M{cg:.1},{:.1} L{cg:.1},{:.1} M{:.1},{axis:.1} L{:.1},{axis:.1}" stroke="#1f5fbf" stroke-width="2.5"/>
<circle cx="{cp:.1}" cy="{axis:.1}" r="9" fill="white" stroke="#c62828" stroke-width="2.5"/>
<circle cx="{cp:.1}" cy="{axis:.1}" r="3" fill="#c62828"/>"##,
        axis - 9.0,
        axis + 9.0,
        cg - 9.0,
        cg + 9.0
    );
    let below = axis + half_px + 34.0;
    let _ = writeln!(
        svg,
        r##"<text x="{cg:.1}" y="{below:.1}" fill="#1f5fbf" text-anchor="middle">CG {:.1} mm</text>
<text x="{cp:.1}" y="{:.1}" fill="#c62828" text-anchor="middle">CP {:.1} mm</text>
<text x="{:.1}" y="28" text-anchor="end" font-size="13"><tspan fill="#1f5fbf">⊕ CG</tspan>  <tspan fill="#c62828">⊙ CP</tspan>  <tspan fill="#8a5a00">┅ motor</tspan></text>
<text x="{margin_px}" y="{:.1}">length {:.1} mm, diameter {:.1} mm, mass {:.1} g with the motor; stability {:.2} cal at Mach {} (C_Nα {:.2}/rad)</text>"##,
        figures.cg_m * 1e3,
        below + 20.0,
        figures.cp_m * 1e3,
        width - margin_px,
        below + 50.0,
        figures.length_m * 1e3,
        figures.reference_diameter_m * 1e3,
        figures.mass_kg * 1e3,
        figures.static_margin_cal,
        figures.mach,
        figures.cn_alpha_per_rad
    );
    svg.push_str("</svg>\n");
    svg
}

/// `thrust chute --format json`: the inputs and the sizing, SI units in every name.
pub fn chute_json(
    sized: &thrust_sim::ChuteSizing,
    mass_kg: f64,
    cd: f64,
    altitude_m: f64,
) -> serde_json::Value {
    serde_json::json!({
        "mass_kg": mass_kg, "cd": cd, "altitude_m": altitude_m,
        "diameter_m": sized.diameter_m, "descent_speed_mps": sized.descent_speed_mps,
        "air_density_kgpm3": sized.air_density_kgpm3,
    })
}

/// `thrust chute`'s line: the diameter and the speed in SI and imperial units.
pub fn chute_text(
    sized: &thrust_sim::ChuteSizing,
    mass_kg: f64,
    cd: f64,
    altitude_m: f64,
) -> String {
    let (diameter, speed, density) = (
        sized.diameter_m,
        sized.descent_speed_mps,
        sized.air_density_kgpm3,
    );
    format!(
        "canopy diameter {diameter:.3} m ({:.1} in) for {speed:.2} m/s ({:.1} ft/s) with {mass_kg} kg, C_D {cd}, air {density:.4} kg/m³ at {altitude_m} m\n",
        diameter / 0.0254,
        speed / 0.3048
    )
}
