//! The transfer-function figure, `docs/images/transfer.svg`: how much one
//! iteration of each smoother keeps of each frequency, as a byte-stable SVG
//! (coordinates printed with two decimals, no fonts embedded).
//!
//! The frequency `k` is an eigenvalue of the uniform Laplacian `K = I − W`
//! (`W` averaging the neighbours), in `[0, 2]`. One explicit step keeps
//! `1 − λk` of it, one Taubin pair `(1 − λk)(1 − μk)`. The implicit step
//! solves with the cotangent Laplacian; on a regular mesh of equilateral
//! triangles `h̄² M⁻¹(−L) = 4K` (barycentric mass `√3/2·h²` per vertex, each
//! of the six edges weighing `1/√3`), so one solve keeps `1 / (1 + 4τk)`.

use std::fmt::Write;

/// One curve: its label, colour, dash pattern and transfer function.
struct Curve {
    label: &'static str,
    colour: &'static str,
    dash: &'static str,
    f: fn(f64) -> f64,
}

const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 400.0;
const LEFT: f64 = 56.0;
const RIGHT: f64 = 200.0;
const TOP: f64 = 20.0;
const BOTTOM: f64 = 44.0;
/// The range of f shown.
const F_MIN: f64 = -1.1;
const F_MAX: f64 = 1.1;

/// The Taubin defaults' pass-band edge `k_PB = 1/λ + 1/μ`.
const K_PB: f64 = 1.0 / 0.5 + 1.0 / -0.53;

fn x(k: f64) -> f64 {
    LEFT + k / 2.0 * (WIDTH - LEFT - RIGHT)
}

fn y(f: f64) -> f64 {
    TOP + (F_MAX - f.clamp(F_MIN, F_MAX)) / (F_MAX - F_MIN) * (HEIGHT - TOP - BOTTOM)
}

/// The figure's bytes.
pub(crate) fn transfer_svg() -> Vec<u8> {
    let curves = [
        Curve {
            label: "explicit, λ 0.5",
            colour: "#7f7f7f",
            dash: "6 4",
            f: |k| 1.0 - 0.5 * k,
        },
        Curve {
            label: "Taubin, λ 0.5, μ −0.53",
            colour: "#1f77b4",
            dash: "",
            f: |k| (1.0 - 0.5 * k) * (1.0 + 0.53 * k),
        },
        Curve {
            label: "Taubin, λ 0.6, μ −0.65",
            colour: "#2ca02c",
            dash: "",
            f: |k| (1.0 - 0.6 * k) * (1.0 + 0.65 * k),
        },
        Curve {
            label: "implicit, τ 1",
            colour: "#d62728",
            dash: "2 3",
            f: |k| 1.0 / (1.0 + 4.0 * k),
        },
        Curve {
            label: "implicit, τ 4",
            colour: "#9467bd",
            dash: "2 3",
            f: |k| 1.0 / (1.0 + 16.0 * k),
        },
    ];
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" viewBox=\"0 0 {WIDTH} {HEIGHT}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(w, "<rect width=\"{WIDTH}\" height=\"{HEIGHT}\" fill=\"white\"/>");
    // The Taubin defaults' pass band, 0 ≤ k ≤ k_PB.
    let _ = writeln!(
        w,
        "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"#1f77b4\" fill-opacity=\"0.12\"/>",
        x(0.0),
        y(F_MAX),
        x(K_PB) - x(0.0),
        y(F_MIN) - y(F_MAX)
    );
    let _ = writeln!(
        w,
        "<text x=\"{:.2}\" y=\"{:.2}\" fill=\"#1f77b4\">pass band, k &lt; 1/λ + 1/μ = {K_PB:.3}</text>",
        x(K_PB) + 4.0,
        y(-0.95)
    );
    // Grid lines and labels.
    for i in 0..=4 {
        let k = 0.5 * f64::from(i);
        let _ = writeln!(
            w,
            "<line x1=\"{0:.2}\" y1=\"{1:.2}\" x2=\"{0:.2}\" y2=\"{2:.2}\" stroke=\"#dddddd\"/>",
            x(k),
            y(F_MAX),
            y(F_MIN)
        );
        let _ = writeln!(
            w,
            "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{k:.1}</text>",
            x(k),
            y(F_MIN) + 16.0
        );
    }
    for i in -2..=2 {
        let f = 0.5 * f64::from(i);
        let colour = if i == 0 { "#888888" } else { "#dddddd" };
        let _ = writeln!(
            w,
            "<line x1=\"{0:.2}\" y1=\"{1:.2}\" x2=\"{2:.2}\" y2=\"{1:.2}\" stroke=\"{colour}\"/>",
            x(0.0),
            y(f),
            x(2.0)
        );
        let _ = writeln!(
            w,
            "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"end\">{f:.1}</text>",
            x(0.0) - 6.0,
            y(f) + 4.0
        );
    }
    let _ = writeln!(
        w,
        "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\">frequency k (eigenvalue of I − W)</text>",
        x(1.0),
        HEIGHT - 8.0
    );
    let _ = writeln!(
        w,
        "<text x=\"14\" y=\"{:.2}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {0:.2})\">kept per iteration, f(k)</text>",
        y(0.0)
    );
    // The curves, and their legend.
    for (i, c) in curves.iter().enumerate() {
        let points: Vec<String> = (0..=200)
            .map(|j| {
                let k = 2.0 * f64::from(j) / 200.0;
                format!("{:.2},{:.2}", x(k), y((c.f)(k)))
            })
            .collect();
        let dash = if c.dash.is_empty() {
            String::new()
        } else {
            format!(" stroke-dasharray=\"{}\"", c.dash)
        };
        let _ = writeln!(
            w,
            "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{dash} points=\"{}\"/>",
            c.colour,
            points.join(" ")
        );
        let ly = TOP + 20.0 + 20.0 * i as f64;
        let lx = WIDTH - RIGHT + 16.0;
        let _ = writeln!(
            w,
            "<line x1=\"{lx:.2}\" y1=\"{ly:.2}\" x2=\"{:.2}\" y2=\"{ly:.2}\" stroke=\"{}\" stroke-width=\"2\"{dash}/>",
            lx + 24.0,
            c.colour
        );
        let _ = writeln!(
            w,
            "<text x=\"{:.2}\" y=\"{:.2}\">{}</text>",
            lx + 30.0,
            ly + 4.0,
            c.label
        );
    }
    let _ = writeln!(w, "</svg>");
    s.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pass_band_edge_is_where_the_taubin_defaults_keep_everything() {
        let f = |k: f64| (1.0 - 0.5 * k) * (1.0 + 0.53 * k);
        assert!((f(K_PB) - 1.0).abs() < 1e-12, "{}", f(K_PB));
        assert!((K_PB - 0.1132).abs() < 1e-4);
    }

    #[test]
    fn the_figure_is_the_same_bytes_every_time_and_plain_svg() {
        let a = transfer_svg();
        assert_eq!(a, transfer_svg());
        let text = String::from_utf8(a).unwrap();
        assert!(text.starts_with("<svg ") && text.trim_end().ends_with("</svg>"));
        assert_eq!(text.matches("<polyline").count(), 5);
    }
}
