//! The rule that keeps Taubin pairs from growing the highest frequency,
//! against the transfer function `f(k) = (1 − λk)(1 − μk)` evaluated
//! independently, and against runs on a noisy sphere.

use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{Explicit, Method, Parameter, SmoothError, SmoothOptions, Taubin, smooth};

use crate::{icosphere, noisy};

/// The total area of the facets at `p`.
fn area(mesh: &Mesh, p: &[DVec3]) -> f64 {
    mesh.facets()
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| p[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

/// `max |f(k)|` over a fine grid of `k ∈ [0, 2]` (both ends included), from
/// the expanded polynomial `1 − (λ + μ)k + λμk²`.
fn worst_gain(lambda: f64, mu: f64, samples: usize) -> (f64, f64) {
    let f = |k: f64| 1.0 - (lambda + mu) * k + lambda * mu * k * k;
    let top = f(2.0).abs();
    let all = (0..=samples)
        .map(|i| f(2.0 * i as f64 / samples as f64).abs())
        .fold(0.0, f64::max);
    (top, all)
}

#[test]
fn the_verdict_on_a_grid_of_pairs_is_the_gain_at_the_top_of_the_spectrum() {
    let (mut accepted, mut refused) = (0, 0);
    for i in 1..=100 {
        let lambda = f64::from(i) / 100.0;
        for j in 1..=300 {
            // μ from just below −λ down to −λ − 6.
            let mu = -lambda - f64::from(j) / 50.0;
            let (top, _) = worst_gain(lambda, mu, 1);
            if (top - 1.0).abs() < 1e-9 {
                continue; // on the boundary the two evaluations may round apart
            }
            let verdict = Method::Taubin(Taubin::new(lambda, mu, 3)).validate();
            if top <= 1.0 {
                assert_eq!(verdict, Ok(()), "({lambda}, {mu}): |f(2)| = {top}");
                accepted += 1;
            } else {
                let err = verdict.expect_err("grows the highest frequency");
                assert_eq!(err, SmoothError::HighFrequencyGrowth { lambda, mu });
                // λ is to blame when no μ < −λ passes: |f(2)| > 4λ² − 1 ≥ 1.
                let blamed = if 2.0 * lambda * lambda >= 1.0 {
                    Parameter::Lambda
                } else {
                    Parameter::Mu
                };
                assert_eq!(err.parameter(), Some(blamed), "({lambda}, {mu})");
                assert!(err.to_string().starts_with(blamed.name()), "{err}");
                refused += 1;
            }
        }
    }
    assert!(
        accepted > 1000 && refused > 1000,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn the_message_gives_the_range_of_mu_that_passes() {
    // λ = 0.3: |f(2)| ≤ 1 ⟺ μ ≥ −λ/(1 − 2λ) = −0.75.
    let err = Method::Taubin(Taubin::new(0.3, -5.0, 20)).validate().unwrap_err();
    let text = err.to_string();
    assert!(text.starts_with("mu = -5 "), "{text}");
    assert!(text.contains("[-0.75"), "{text}");
    for mu in [-0.74, -0.5, -0.31] {
        assert_eq!(Method::Taubin(Taubin::new(0.3, mu, 1)).validate(), Ok(()), "{mu}");
    }
    assert!(Method::Taubin(Taubin::new(0.3, -0.76, 1)).validate().is_err());
}

#[test]
fn usual_pairs_pass_and_their_peak_gain_stays_accepted() {
    for (lambda, mu) in [(0.5, -0.53), (0.33, -0.34), (0.6307, -0.6732)] {
        assert_eq!(Method::Taubin(Taubin::new(lambda, mu, 5)).validate(), Ok(()));
        let (top, all) = worst_gain(lambda, mu, 100_000);
        assert!(top <= 1.0, "({lambda}, {mu}): |f(2)| = {top}");
        // The interior maximum 1 + (λ + μ)²/(−4λμ) at k* = (1/λ + 1/μ)/2.
        let k = 0.5 * (1.0 / lambda + 1.0 / mu);
        let peak = 1.0 + (lambda + mu).powi(2) / (-4.0 * lambda * mu);
        assert!((0.0..2.0).contains(&k));
        assert!(((1.0 - lambda * k) * (1.0 - mu * k) - peak).abs() < 1e-15);
        assert!(peak > 1.0 && peak < 1.01, "({lambda}, {mu}): peak {peak}");
        assert!(
            (all - peak).abs() < 1e-9,
            "the sampled maximum {all} is the peak {peak}"
        );
    }
    assert_eq!(Method::Taubin(Taubin::DEFAULT).validate(), Ok(()));
}

#[test]
fn every_explicit_step_in_range_damps_and_the_rest_is_refused() {
    for i in 1..=1000 {
        let lambda = f64::from(i) / 1000.0;
        // 1 − λk over k ∈ [0, 2]: the largest magnitude is at an end.
        assert!((1.0 - 2.0 * lambda).abs() <= 1.0);
        assert_eq!(Method::Explicit(Explicit::new(lambda, 1)).validate(), Ok(()));
    }
    for lambda in [1.0 + 1e-12, 1.5, 0.0, -0.5] {
        assert_eq!(
            Method::Explicit(Explicit::new(lambda, 1)).validate(),
            Err(SmoothError::LambdaOutOfRange(lambda))
        );
    }
}

#[test]
fn accepted_pairs_do_not_grow_a_noisy_sphere_and_the_repros_are_refused() {
    let mesh = noisy(&icosphere(3, 1.0), 0.01, 7);
    let before = area(&mesh, mesh.positions());
    for (lambda, mu) in [(0.5_f64, -0.53_f64), (0.33, -0.34), (0.6307, -0.6732)] {
        // A few pairs remove the noise: the area drops. Many pairs then
        // inflate the smooth shape by at most the pass-band peak per pair
        // (lengths by `peak`, areas by its square), never by the noise's growth.
        let peak = 1.0 + (lambda + mu).powi(2) / (-4.0 * lambda * mu);
        for (iterations, bound) in [(20, before), (200, before * peak.powi(2 * 200))] {
            let method = Method::Taubin(Taubin::new(lambda, mu, iterations));
            let (p, _) = smooth(&mesh, &method, &SmoothOptions::NONE).unwrap();
            let after = area(&mesh, &p);
            assert!(
                after < bound,
                "({lambda}, {mu}) x {iterations}: {after} vs {bound}"
            );
            assert!(after > 0.5 * before, "({lambda}, {mu}) x {iterations}: {after}");
        }
    }
    for (lambda, mu, iterations, blamed) in [
        (1.0, -1.05, 200, Parameter::Lambda),
        (0.3, -5.0, 20, Parameter::Mu),
    ] {
        let method = Method::Taubin(Taubin::new(lambda, mu, iterations));
        let err = smooth(&mesh, &method, &SmoothOptions::NONE).unwrap_err();
        assert_eq!(err, SmoothError::HighFrequencyGrowth { lambda, mu });
        assert_eq!(err.parameter(), Some(blamed));
    }
}
