//! The predicted against measured contact-force comparison (`shoulderlab evaluate --contact`,
//! [`crate::analysis::contact`]) as a time-aligned table and an SVG plot.
//!
//! In: a [`ContactComparison`]. Out: the CSV text ([`contact_csv`]: one row per motion frame,
//! `time_s, measured_time_s, predicted_x_n, predicted_y_n, predicted_z_n, predicted_n,
//! measured_x_n, measured_y_n, measured_z_n, measured_n, status`; x, y, z of the comparison's
//! frame, an empty cell where a force is missing, `status` `compared`, `not solved`,
//! `no measurement` or `neither`) and the SVG text ([`contact_svg`]: both magnitudes over
//! time, with the measures in the title).

use std::fmt::Write as _;

use super::format::cell;
use crate::analysis::contact::ContactComparison;

/// The columns of [`contact_csv`].
pub const CONTACT_COLUMNS: [&str; 11] = [
    "time_s",
    "measured_time_s",
    "predicted_x_n",
    "predicted_y_n",
    "predicted_z_n",
    "predicted_n",
    "measured_x_n",
    "measured_y_n",
    "measured_z_n",
    "measured_n",
    "status",
];

/// The aligned table (module docs).
pub fn contact_csv(c: &ContactComparison) -> String {
    let mut out = CONTACT_COLUMNS.join(",");
    out.push('\n');
    let v = |f: Option<crate::math::Vec3>| -> [String; 4] {
        match f {
            Some(p) => [cell(p.x), cell(p.y), cell(p.z), cell(p.norm())],
            None => Default::default(),
        }
    };
    for r in &c.rows {
        let p = v(r.predicted_n);
        let m = v(r.measured_n);
        let _ = writeln!(
            out,
            "{},{},{},{},{}",
            cell(r.time_s),
            cell(r.measured_time_s),
            p.join(","),
            m.join(","),
            r.status()
        );
    }
    out
}

/// One line of the measures, for titles and the console: `RMSE 123 N (14.8 % BW), peak ratio
/// 1.21, r 0.83, best lag +0.10 s (r 0.88); 560 frames compared, 3 not solved`.
pub fn contact_measures_line(c: &ContactComparison) -> String {
    let r = c
        .correlation
        .map_or_else(|| "undefined".to_string(), |r| format!("{r:.3}"));
    let lag = c.best_lag.map_or_else(
        || "undefined".to_string(),
        |(l, r)| format!("{l:+.2} s (r {r:.3})"),
    );
    format!(
        "RMSE {:.1} N ({:.1} % BW), peak ratio {:.2} ({:.0} N / {:.0} N), r {r}, best lag {lag}; \
         {} frames compared, {} not solved, {} without measurement",
        c.rmse_n,
        c.rmse_pct_bw(),
        c.peak_ratio(),
        c.peak_predicted_n,
        c.peak_measured_n,
        c.compared,
        c.unsolved,
        c.unmeasured
    )
}

/// The plot (module docs): magnitudes \[N\] over motion time \[s\], the measurement in grey, the
/// prediction in blue (unsolved frames break its line).
pub fn contact_svg(c: &ContactComparison, title: &str) -> String {
    let (w, h) = (900.0, 420.0);
    let (l, r, t, b) = (70.0, 20.0, 60.0, 50.0);
    let t0 = c.rows.first().map_or(0.0, |r| r.time_s);
    let t1 = c.rows.last().map_or(1.0, |r| r.time_s).max(t0 + 1e-6);
    let fmax = c.peak_predicted_n.max(c.peak_measured_n).max(1.0) * 1.1;
    let step = crate::math::nice_step(fmax / 5.0);
    let x = |tt: f64| l + (tt - t0) / (t1 - t0) * (w - l - r);
    let y = |f: f64| h - b - f / fmax * (h - t - b);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{l}" y="20" font-size="14">{}</text>"#,
        escape(title)
    );
    let _ = writeln!(
        s,
        r##"<text x="{l}" y="40" fill="#444">{}</text>"##,
        escape(&contact_measures_line(c))
    );
    // Grid and axes.
    let mut f = 0.0;
    while f <= fmax {
        let _ = writeln!(
            s,
            r##"<line x1="{l}" y1="{0:.1}" x2="{1}" y2="{0:.1}" stroke="#ddd"/><text x="{2}" y="{3:.1}" text-anchor="end">{4}</text>"##,
            y(f),
            w - r,
            l - 6.0,
            y(f) + 4.0,
            f
        );
        f += step;
    }
    let tstep = crate::math::nice_step((t1 - t0) / 8.0);
    let mut tt = (t0 / tstep).ceil() * tstep;
    while tt <= t1 + 1e-9 {
        let _ = writeln!(
            s,
            r##"<line x1="{0:.1}" y1="{1}" x2="{0:.1}" y2="{2}" stroke="#eee"/><text x="{0:.1}" y="{3}" text-anchor="middle">{4}</text>"##,
            x(tt),
            t,
            h - b,
            h - b + 16.0,
            (tt * 1000.0).round() / 1000.0
        );
        tt += tstep;
    }
    let _ = writeln!(
        s,
        r##"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" stroke="#444"/>"##,
        w - l - r,
        h - t - b
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">time [s] (motion)</text>"#,
        (l + w - r) / 2.0,
        h - 12.0
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate(18 {}) rotate(-90)" text-anchor="middle">GH contact force |F| [N]</text>"#,
        (t + h - b) / 2.0
    );
    for (pick, colour, name, ly) in [
        (0usize, "#888", "measured", t + 14.0),
        (1, "#1f5fbf", "predicted", t + 30.0),
    ] {
        let mut d = String::new();
        let mut pen_up = true;
        for row in &c.rows {
            let v = if pick == 0 {
                row.measured_n
            } else {
                row.predicted_n
            };
            match v {
                Some(p) => {
                    let _ = write!(
                        d,
                        "{}{:.1},{:.1} ",
                        if pen_up { "M" } else { "L" },
                        x(row.time_s),
                        y(p.norm())
                    );
                    pen_up = false;
                }
                None => pen_up = true,
            }
        }
        let _ = writeln!(
            s,
            r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="1.6"/>"#
        );
        let _ = writeln!(
            s,
            r#"<line x1="{0}" y1="{ly}" x2="{1}" y2="{ly}" stroke="{colour}" stroke-width="2"/><text x="{2}" y="{3}">{name}</text>"#,
            w - r - 120.0,
            w - r - 95.0,
            w - r - 90.0,
            ly + 4.0
        );
    }
    s.push_str("</svg>\n");
    s
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
