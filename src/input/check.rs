//! Checks every value of a loaded design.

use super::range::check_range;
use super::schema::{Design, Preset};
use super::Invalid;

/// Most characters of a design name: output file names are built from it,
/// and the longest (`NAME.sweep.json`) must stay within the 255 a file
/// name may have.
pub const MAX_DESIGN_NAME_CHARS: usize = 240;
/// Most characters of a part name.
pub const MAX_NAME_CHARS: usize = 64;
/// Most characters of a one-line text (description, film).
pub const MAX_TEXT_CHARS: usize = 500;
/// Most parts (and joins) of one design.
pub const MAX_PARTS: usize = 200;

/// Checks every value of a design; the error names the key.
pub fn check(d: &Design) -> Result<(), Invalid> {
    if d.design.name.is_empty()
        || !d
            .design
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(Invalid::new(
            "design.name",
            format!(
                "expected a file-name-safe name (letters, digits, - and _), found {:?}",
                d.design.name
            ),
        ));
    }
    for (key, text, max) in [
        ("design.name", &d.design.name, MAX_DESIGN_NAME_CHARS),
        ("design.description", &d.design.description, MAX_TEXT_CHARS),
        ("material.film", &d.material.film, MAX_TEXT_CHARS),
    ] {
        let n = text.chars().count();
        if n > max {
            return Err(Invalid::new(
                key,
                format!("expected at most {max} characters, found {n}"),
            ));
        }
        if let Some(c) = text.chars().find(|c| c.is_control()) {
            return Err(Invalid::new(
                key,
                format!("expected one line of text, found the control character {c:?}"),
            ));
        }
    }
    if d.parts.len() > MAX_PARTS {
        return Err(Invalid::new(
            "parts",
            format!(
                "expected at most {MAX_PARTS} parts, found {}",
                d.parts.len()
            ),
        ));
    }
    if d.joins.len() > MAX_PARTS {
        return Err(Invalid::new(
            "joins",
            format!(
                "expected at most {MAX_PARTS} joins, found {}",
                d.joins.len()
            ),
        ));
    }
    for name in d.parts.keys() {
        // Parts of included templates carry their include's prefix:
        // `osc.frame`. Each name in the path is a plain name.
        let ok = name.split('.').all(|seg| {
            !seg.is_empty()
                && seg.chars().count() <= MAX_NAME_CHARS
                && seg
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        });
        if !ok {
            return Err(Invalid::new(
                format!("parts.{name}"),
                format!("expected a part name of letters, digits, - and _ (at most {MAX_NAME_CHARS}), found {name:?}"),
            ));
        }
    }
    check_range(
        "material.thickness_mm",
        d.material.thickness_mm,
        0.01,
        2.0,
        "mm",
    )?;
    check_range(
        "material.youngs_modulus_mpa",
        d.material.youngs_modulus_mpa,
        1.0,
        1.0e6,
        "MPa",
    )?;
    check_range("supply.current_a", d.supply.current_a, 0.0, 20.0, "A")?;
    if let Some(v) = d.supply.voltage_v {
        check_range("supply.voltage_v", v, 1e-3, 1000.0, "V")?;
    }
    check_range("supply.internal_ohm", d.supply.internal_ohm, 0.0, 1e4, "Ω")?;
    check_range("supply.contact_ohm", d.supply.contact_ohm, 0.0, 1e4, "Ω")?;
    check_range(
        "actuator.alpha_per_c",
        d.actuator.alpha_per_c,
        -5e-3,
        5e-2,
        "1/°C",
    )?;
    check_range(
        "environment.cooling_ratio",
        d.environment.cooling_ratio,
        0.01,
        1e3,
        "",
    )?;
    check_range(
        "actuator.length_mm",
        d.actuator.length_mm,
        10.0,
        500.0,
        "mm",
    )?;
    for (key, v) in [
        ("actuator.tie_length_mm", d.actuator.tie_length_mm),
        (
            "actuator.second_tie_length_mm",
            d.actuator.second_tie_length_mm,
        ),
    ] {
        if let Some(l) = v {
            check_range(key, l, 10.0, 500.0, "mm")?;
        }
    }
    if let Some(l) = d.actuator.second_length_mm {
        check_range("actuator.second_length_mm", l, 10.0, 500.0, "mm")?;
    }
    check_range(
        "actuator.reference_length_mm",
        d.actuator.reference_length_mm,
        1.0,
        1000.0,
        "mm",
    )?;
    check_range(
        "actuator.resistance_ohm",
        d.actuator.resistance_ohm,
        1e-3,
        1e4,
        "Ω",
    )?;
    check_range(
        "actuator.stiffness_n_per_mm",
        d.actuator.stiffness_n_per_mm,
        -100.0,
        0.0,
        "N/mm",
    )?;
    check_range(
        "actuator.thermal_force_n_per_c",
        d.actuator.thermal_force_n_per_c,
        1e-6,
        10.0,
        "N/°C",
    )?;
    if d.environment.preset == Preset::Custom
        && (d.environment.c_th_ws_per_c.is_none() || d.environment.lambda_w_per_c.is_none())
    {
        return Err(Invalid::new(
            "environment.preset",
            "`custom` needs environment.c_th_ws_per_c and environment.lambda_w_per_c",
        ));
    }
    if let Some(c) = d.environment.c_th_ws_per_c {
        check_range("environment.c_th_ws_per_c", c, 1e-6, 100.0, "W·s/°C")?;
    }
    if let Some(l) = d.environment.lambda_w_per_c {
        check_range("environment.lambda_w_per_c", l, 1e-6, 100.0, "W/°C")?;
    }
    if let Some(t) = d.environment.cooling_time_constant_s {
        check_range("environment.cooling_time_constant_s", t, 1e-3, 1e4, "s")?;
    }
    let b = &d.beam;
    if let Some(v) = b.w_rise_mm {
        check_range("beam.w_rise_mm", v, -50.0, -0.01, "mm")?;
    }
    if let Some(v) = b.w_snap_mm {
        check_range("beam.w_snap_mm", v, -50.0, 0.0, "mm")?;
        if let Some(r) = b.w_rise_mm {
            if v <= r {
                return Err(Invalid::new("beam.w_snap_mm",
                    format!("expected a snap position past the apex (greater than beam.w_rise_mm = {r}), found {v}"),
                ));
            }
        }
    }
    if let Some(v) = b.w_snap_back_mm {
        check_range("beam.w_snap_back_mm", v, 0.0, 50.0, "mm")?;
    }
    if let Some(v) = b.f_snap_n {
        check_range("beam.f_snap_n", v, 1e-6, 100.0, "N")?;
    }
    if let Some(v) = b.f_snap_back_n {
        check_range("beam.f_snap_back_n", v, 1e-6, 100.0, "N")?;
    }
    check_range(
        "model.cooling_fraction",
        d.model.cooling_fraction,
        1e-6,
        0.999,
        "",
    )?;
    check_range(
        "model.snap_duration_s",
        d.model.snap_duration_s,
        0.0,
        10.0,
        "s",
    )?;
    let t = &d.tolerance;
    check_range("tolerance.cut_mm", t.cut_mm, 0.0, 2.0, "mm")?;
    check_range("tolerance.fold_deg", t.fold_deg, 0.0, 20.0, "°")?;
    for (k, v) in [
        ("resistance_rel", t.resistance_rel),
        ("stiffness_rel", t.stiffness_rel),
        ("c_th_rel", t.c_th_rel),
        ("lambda_rel", t.lambda_rel),
    ] {
        check_range(&format!("tolerance.{k}"), v, 0.0, 0.5, "")?;
    }
    check_range("tolerance.samples", t.samples as f64, 0.0, 1e5, "")?;
    for (name, part) in &d.parts {
        if !part.contains_key("kind") {
            return Err(Invalid::new(
                format!("parts.{name}.kind"),
                "every part needs a `kind` (e.g. beam-frame, biased-contact)",
            ));
        }
    }
    for (i, j) in d.joins.iter().enumerate() {
        for (field, v) in [("parent", &j.parent), ("child", &j.child)] {
            if v.split_once('.').is_none() {
                return Err(Invalid::new(
                    format!("joins[{i}].{field}"),
                    format!("expected `part.port`, found {v:?}"),
                ));
            }
        }
        check_range(
            &format!("joins[{i}].fold_deg"),
            j.fold_deg,
            -180.0,
            180.0,
            "degrees",
        )?;
        check_range(
            &format!("joins[{i}].offset_mm"),
            j.offset_mm,
            -1000.0,
            1000.0,
            "mm",
        )?;
    }
    Ok(())
}
