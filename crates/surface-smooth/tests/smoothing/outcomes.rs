//! Honest outcomes: the degenerate facets left at the end, collapses, the
//! volume rescale, and the τ that the implicit solve cannot make meaningful.

use glam::DVec3;
use surface_core::{Aabb, Mesh};
use surface_smooth::{Explicit, Implicit, Method, Parameter, SmoothError, SmoothOptions, Status, smooth};

use crate::{corpus_mesh, icosphere, noisy};

/// The signed volume of the facets at `p`, about the origin.
fn volume(mesh: &Mesh, p: &[DVec3]) -> f64 {
    mesh.facets()
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| p[v as usize]);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

fn diagonal(p: &[DVec3]) -> f64 {
    Aabb::of_points(p).unwrap().diagonal()
}

/// The facets whose area is at most `1e-14 · diagonal²` of the mesh's own box.
fn degenerate(mesh: &Mesh, p: &[DVec3]) -> usize {
    let d = diagonal(mesh.positions());
    mesh.facets()
        .iter()
        .filter(|f| {
            let [a, b, c] = f.map(|v| p[v as usize]);
            let area = 0.5 * (b - a).cross(c - a).length();
            area.is_nan() || area <= 1e-14 * d * d
        })
        .count()
}

#[test]
fn tau_beyond_the_bound_is_refused_by_name_and_bound() {
    let mesh = icosphere(3, 1.0);
    for tau in [1e9, 1e20, 1e300] {
        let err = smooth(
            &mesh,
            &Method::Implicit(Implicit::new(tau, 1)),
            &SmoothOptions::NONE,
        )
        .unwrap_err();
        assert_eq!(
            err,
            SmoothError::TauTooLarge {
                tau,
                limit: Implicit::TAU_MAX
            }
        );
        assert_eq!(err.parameter(), Some(Parameter::Tau));
        let text = err.to_string();
        assert!(
            text.starts_with(&format!("tau = {tau:e} ")) && text.contains("above 1e6 "),
            "{text}"
        );
    }
    assert!(
        Method::Implicit(Implicit::new(Implicit::TAU_MAX, 1))
            .validate()
            .is_ok()
    );
}

#[test]
fn large_accepted_tau_keeps_the_sphere_and_its_volume() {
    // The flow shrinks a sphere about its centre; rescaled, it is the sphere.
    let mut meshes = vec![icosphere(3, 1.0)];
    meshes.extend(corpus_mesh("trimesh-unit_sphere"));
    for mesh in &meshes {
        let v0 = volume(mesh, mesh.positions());
        for tau in [1e5, Implicit::TAU_MAX] {
            let options = SmoothOptions::NONE.with_preserve_volume(true);
            let (p, report) = smooth(mesh, &Method::Implicit(Implicit::new(tau, 1)), &options).unwrap();
            assert_eq!(report.status, Status::Ok, "tau {tau}");
            assert_eq!(report.degenerate_facets, 0);
            assert!(report.volume_scale.is_some_and(|s| s > 1.0), "{report:?}");
            let v = volume(mesh, &p);
            assert!((v - v0).abs() <= 1e-9 * v0, "tau {tau}: {v} vs {v0}");
            for q in &p {
                assert!((q.length() - 1.0).abs() < 0.02, "tau {tau}: |q| = {}", q.length());
            }
        }
    }
}

#[test]
fn the_knight_at_a_tau_refused_before_now_errs_and_below_the_bound_is_honest() {
    let Some(mesh) = corpus_mesh("igl-decimated-knight") else {
        return;
    };
    let options = SmoothOptions::NONE.with_preserve_volume(true);
    let err = smooth(&mesh, &Method::Implicit(Implicit::new(1e9, 1)), &options).unwrap_err();
    assert_eq!(err.parameter(), Some(Parameter::Tau));
    let v0 = volume(&mesh, mesh.positions());
    for tau in [1.0, 1e5] {
        let (p, report) = smooth(&mesh, &Method::Implicit(Implicit::new(tau, 1)), &options).unwrap();
        let v = volume(&mesh, &p);
        // Ok only if the volume was kept to the tolerance, and then it was.
        let kept = (v - v0).abs() <= 1e-9 * v0.abs();
        assert_eq!(
            report.status == Status::Ok,
            kept,
            "tau {tau}: {report:?}, {v} vs {v0}"
        );
        assert!(report.status == Status::Ok || matches!(report.status, Status::VolumeNotPreserved { .. }));
    }
}

#[test]
fn explicit_steps_that_shrink_a_sphere_to_a_point_report_a_collapse() {
    let mesh = icosphere(2, 1.0);
    let d0 = diagonal(mesh.positions());
    let method = Method::Explicit(Explicit::new(0.5, 50_000));
    for preserve in [false, true] {
        let options = SmoothOptions::NONE.with_preserve_volume(preserve);
        let (p, report) = smooth(&mesh, &method, &options).unwrap();
        // The steps stop where every facet is degenerate, a few millionths
        // of the input's size: the rule's second half.
        assert!(
            diagonal(&p) < 1e-5 * d0,
            "the reference: {} vs {d0}",
            diagonal(&p)
        );
        let expected = degenerate(&mesh, &p);
        assert_eq!(expected, mesh.facets().len());
        assert_eq!(report.status, Status::Collapsed { triangles: expected });
        assert_eq!(report.degenerate_facets, expected);
        assert_eq!(report.volume_scale, None, "a collapse is not rescaled");
    }
    // A few steps shrink it, and nothing collapses.
    let (p, report) = smooth(&mesh, &Method::Explicit(Explicit::DEFAULT), &SmoothOptions::NONE).unwrap();
    assert!(diagonal(&p) > 0.5 * d0);
    assert_eq!(report.status, Status::Ok);
}

#[test]
fn the_degenerate_facets_at_the_end_are_counted_by_every_method() {
    // A noisy sphere with a collapsed facet and a zero-area sliver: both
    // stay degenerate; the count at the end is a fresh count on the result.
    let base = noisy(&icosphere(2, 1.0), 0.01, 5);
    let (mut p, mut f) = (base.positions().to_vec(), base.facets().to_vec());
    f.push([0, 0, 1]);
    let [a, b, _] = f[5];
    p.push((p[a as usize] + p[b as usize]) / 2.0);
    let mid = (p.len() - 1) as u32;
    f.push([a, mid, b]);
    let mesh = Mesh::from_indexed(p, f).unwrap();
    for method in [
        Method::default(),
        Method::Explicit(Explicit::DEFAULT),
        Method::Implicit(Implicit::DEFAULT),
    ] {
        let (q, report) = smooth(&mesh, &method, &SmoothOptions::NONE).unwrap();
        let expected = degenerate(&mesh, &q);
        assert!(expected >= 1, "{}", method.name());
        assert_eq!(report.degenerate_facets, expected, "{}", method.name());
        assert!(
            matches!(report.status, Status::Degenerate { triangles, .. } if triangles >= expected),
            "{}: {}",
            method.name(),
            report.status
        );
    }
}

#[test]
fn a_taubin_pair_that_passes_the_top_of_the_spectrum_but_blows_up_midway_diverged() {
    // λ = ½ zeroes f(2), so the k = 2 rule accepts any μ; but a huge |μ|
    // gives f(1) = ½ (1 − μ) ≫ 1, which compounds with every iteration.
    let mesh = noisy(&icosphere(3, 1.0), 0.001, 9);
    let d0 = diagonal(mesh.positions());
    for (mu, iterations) in [(-1e10, 5), (-1e300, 1), (-3.0, 60)] {
        let method = Method::Taubin(surface_smooth::Taubin::new(0.5, mu, iterations));
        for options in [
            SmoothOptions::NONE,
            SmoothOptions::NONE.with_preserve_volume(true),
        ] {
            let (p, report) = smooth(&mesh, &method, &options).unwrap();
            let Status::Diverged { growth } = report.status else {
                panic!("mu {mu}: {:?}", report.status);
            };
            let d1 = if p.iter().all(|q| q.is_finite()) {
                diagonal(&p)
            } else {
                f64::INFINITY
            };
            assert!(growth > Status::DIVERGENCE, "mu {mu}: growth {growth}");
            if d1.is_finite() {
                assert!(
                    (growth - d1 / d0).abs() <= 1e-12 * growth,
                    "{growth} vs {}",
                    d1 / d0
                );
            } else {
                assert_eq!(growth, f64::INFINITY);
            }
            assert_eq!(report.volume_scale, None, "a blown-up result is not rescaled");
            assert_eq!(report.status.as_str(), "diverged");
        }
    }
    // The same λ with a moderate μ is fine.
    let (_, report) = smooth(
        &mesh,
        &Method::Taubin(surface_smooth::Taubin::new(0.5, -0.53, 60)),
        &SmoothOptions::NONE,
    )
    .unwrap();
    assert!(
        !matches!(report.status, Status::Diverged { .. }),
        "{:?}",
        report.status
    );
}
