//! The one-click report (*Report* in the top bar): one self-contained HTML file with the window's views
//! as shown (a PNG in the page), the key numbers with their units — geometry and stiffness,
//! wear depths, mesh harmonics, the contact check and the ISO 6336 stresses, the warnings —
//! and the scenario as TOML to load again. Made from what the views draw; nothing is
//! recomputed.

use std::fmt::Write as _;

use base64::Engine as _;

use super::Computed;
use gearwear_core::scenario::Scenario;

/// `text` with the HTML special characters escaped.
fn esc(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A table of (quantity, value with unit) rows.
fn table(title: &str, rows: &[(String, String)]) -> String {
    let mut t = format!("<h2>{}</h2>\n<table>\n", esc(title));
    for (k, v) in rows {
        let _ = writeln!(t, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
    }
    t + "</table>\n"
}

/// Geometry and the healthy mesh stiffness.
fn stiffness_rows(c: &Computed) -> Vec<(String, String)> {
    let Some(r) = &c.report else {
        return Vec::new();
    };
    let s = &r.mesh.summary;
    vec![
        (
            "contact ratio ε_α".into(),
            format!("{:.4}", r.pair.contact_ratio),
        ),
        ("k_m single min".into(), format!("{:.4e} N/m", s.single_min)),
        ("k_m double max".into(), format!("{:.4e} N/m", s.double_max)),
        ("k_m mean".into(), format!("{:.4e} N/m", s.mean)),
        (
            "ISO 6336-1 c_γα·b".into(),
            format!("{:.4e} N/m", r.iso.c_gamma_alpha_n_per_m),
        ),
    ]
}

/// Per wear checkpoint: depths, the mesh harmonics of ÿ_g when the dynamics are there, and the
/// contact check.
fn checkpoint_rows(c: &Computed) -> String {
    let Some(w) = &c.wear else {
        return "<p>No wear result yet.</p>\n".into();
    };
    let mut t = String::from(
        "<h2>Wear checkpoints</h2>\n<table>\n<tr><th>revolutions</th><th>deepest pinion [µm]</th><th>deepest gear [µm]</th><th>ÿ_g 1× / 2× / 3× [m/s²]</th><th>RMS ÿ_g [m/s²]</th><th>contact loss [%]</th><th>pitch p0 [MPa]</th><th>σ_H [MPa] (S_H)</th><th>σ_F pinion / gear [MPa] (S_F)</th><th>λ min</th><th>η [%]</th></tr>\n",
    );
    let states = c.dynamics.as_ref().map(|d| &d.report.states);
    for (i, cp) in w.checkpoints.iter().enumerate() {
        let dynamics = states.and_then(|s| s.get(i)).map_or(
            ("–".to_string(), "–".to_string(), "–".to_string()),
            |st| {
                let h = &st.harmonics_gear_y;
                (
                    format!(
                        "{:.4} / {:.4} / {:.4}",
                        h.first().copied().unwrap_or(0.0),
                        h.get(1).copied().unwrap_or(0.0),
                        h.get(2).copied().unwrap_or(0.0)
                    ),
                    format!("{:.3}", st.rms_gear_y),
                    format!("{:.2}", 100.0 * st.signals.contact_loss_fraction),
                )
            },
        );
        let contact = c.contact.get(i).map_or(
            [
                "–".to_string(),
                "–".into(),
                "–".into(),
                "–".into(),
                "–".into(),
            ],
            |r| {
                let iso = r.iso6336.as_ref();
                [
                    format!("{:.1}", r.pitch_point.pressure_pa * 1e-6),
                    iso.map_or("–".into(), |i| {
                        format!("{:.1} ({:.3})", i.sigma_h_pa * 1e-6, i.safety_h)
                    }),
                    iso.map_or("–".into(), |i| {
                        format!(
                            "{:.1} / {:.1} ({:.2} / {:.2})",
                            i.pinion.sigma_f_pa * 1e-6,
                            i.gear.sigma_f_pa * 1e-6,
                            i.pinion.safety_f,
                            i.gear.safety_f
                        )
                    }),
                    format!("{:.3}", r.film.lambda),
                    format!("{:.3}", 100.0 * r.efficiency),
                ]
            },
        );
        let _ = writeln!(
            t,
            "<tr><td>{:.4e}</td><td>{:.3}</td><td>{:.3}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            cp.revolutions,
            cp.deepest(gearwear_core::geometry::Member::Pinion).0 * 1e6,
            cp.deepest(gearwear_core::geometry::Member::Gear).0 * 1e6,
            dynamics.0,
            dynamics.1,
            dynamics.2,
            contact.map(|x| esc(&x)).join("</td><td>")
        );
    }
    t + "</table>\n"
}

/// The report of scenario `s` with the results in `c` and the window's image `png`.
pub fn html(s: &Scenario, c: &Computed, png: &[u8]) -> String {
    let mut t = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>gearwear report — {name}</title>\n<style>body{{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em}}table{{border-collapse:collapse;margin:0.5em 0}}th,td{{border:1px solid #bbb;padding:0.2em 0.5em;text-align:left;font-variant-numeric:tabular-nums}}img{{max-width:100%;border:1px solid #888}}pre{{background:#f4f4f4;padding:0.5em;overflow:auto}}.warn{{color:#a06000}}</style></head><body>\n<h1>gearwear report — {name}</h1>\n<p>{source}</p>\n",
        name = esc(&s.name),
        source = esc(&s.source)
    );
    let _ = writeln!(
        t,
        "<p>z {}/{}, m {} mm, b {} mm, T_p {} N·m, {} rpm, k {:e} m²/N</p>",
        s.gear.teeth_pinion,
        s.gear.teeth_gear,
        s.gear.module * 1e3,
        s.gear.face_width * 1e3,
        s.operating.pinion_torque,
        s.operating.speed_rpm,
        s.wear.coefficient
    );
    let _ = writeln!(
        t,
        "<h2>The views</h2>\n<img alt=\"the gearwear window\" src=\"data:image/png;base64,{}\">",
        base64::engine::general_purpose::STANDARD.encode(png)
    );
    t += &table("Geometry and mesh stiffness (unworn)", &stiffness_rows(c));
    t += &checkpoint_rows(c);
    if let (Some(r), Some(report)) = (&c.reference, &c.report) {
        let rows = super::compare::differences(report, c.dynamics.as_ref(), r);
        t += &table(
            &format!(
                "Compared with the reference `{}` (present, then the reference's value and the difference)",
                r.name
            ),
            &rows,
        );
        let _ = write!(
            t,
            "<h3>The reference's scenario</h3>\n<pre>{}</pre>\n",
            esc(&r.scenario.to_toml_string())
        );
    }
    let warnings: Vec<String> = c
        .report
        .iter()
        .flat_map(|r| r.warnings.iter())
        .chain(c.wear.iter().flat_map(|w| w.warnings.iter()))
        .map(|w| w.message.clone())
        .collect();
    if !warnings.is_empty() {
        t += "<h2>Warnings</h2>\n<ul>\n";
        for w in warnings {
            let _ = writeln!(t, "<li class=\"warn\">{}</li>", esc(&w));
        }
        t += "</ul>\n";
    }
    let _ = write!(
        t,
        "<h2>Scenario (TOML: save as a .toml file and open it in gearwear)</h2>\n<pre>{}</pre>\n</body></html>\n",
        esc(&s.to_toml_string())
    );
    t
}
