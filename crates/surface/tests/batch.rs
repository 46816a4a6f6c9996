//! Batch queries of the facade give, point for point, exactly what the
//! single calls give, on a closed surface (pseudo-normal signs) and an open
//! one (winding-number signs), in the sorted order batches take above 2048
//! points; and they refuse bad input without touching the output.

use surface::prelude::*;
use surface_testkit::Rng;

const NOISY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");
const CLEAN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");

fn closed() -> Surface {
    Surface::load_from_file(NOISY).unwrap()
}

/// The bunny with a tenth of its facets removed: open, so `Auto` signs by
/// the winding number.
fn open() -> Surface {
    let s = closed();
    let facets = s
        .facets()
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 10 != 3)
        .map(|(_, f)| *f);
    Surface::from_indexed(s.positions().to_vec(), facets.collect()).unwrap()
}

fn points(s: &Surface, n: usize) -> Vec<DVec3> {
    let b = s.bounding_box().unwrap();
    let mut rng = Rng::new(11);
    (0..n)
        .map(|k| {
            if k % 2 == 0 {
                b.center() + rng.cube() * (b.max - b.min) * 0.7
            } else {
                s.positions()[k % s.vertex_count()] + rng.cube() * b.diagonal() * 1e-3
            }
        })
        .collect()
}

#[test]
fn batches_equal_single_calls_bit_for_bit() {
    for (name, s, expected) in [
        ("closed", closed(), SignMethod::PseudoNormal),
        ("open", open(), SignMethod::WindingNumber),
    ] {
        assert_eq!(s.sign_method(SignMethod::Auto), expected, "{name}");
        let p = points(&s, 5000);
        let closest = s.closest_points(&p);
        let distances = s.distances(&p).unwrap();
        let mut into = vec![0.0; p.len()];
        s.distances_into(&p, &mut into).unwrap();
        assert_eq!(distances, into, "{name}");
        let fast = s.winding_numbers(&p, WindingAccuracy::FAST);
        let exact = s.winding_numbers(&p, WindingAccuracy::EXACT);
        let inside = s.contains(&p);
        for (k, &q) in p.iter().enumerate() {
            assert_eq!(closest[k], s.closest_point(q), "{name}: closest {k}");
            assert_eq!(
                distances[k].to_bits(),
                s.distance(q).unwrap().to_bits(),
                "{name}: {k}"
            );
            assert_eq!(
                fast[k].to_bits(),
                s.winding_number(q).to_bits(),
                "{name}: fast winding {k}"
            );
            assert_eq!(
                exact[k].to_bits(),
                s.winding_number_with(q, WindingAccuracy::EXACT).to_bits(),
                "{name}: exact winding {k}"
            );
            assert_eq!(inside[k], s.is_inside(q), "{name}: inside {k}");
        }
        for options in [
            SignOptions::AUTO,
            SignOptions::PSEUDO_NORMAL,
            SignOptions::WINDING_NUMBER,
        ] {
            let signed = s.signed_distances(&p, &options).unwrap();
            let with_points = s.signed_closest_points(&p, &options);
            for (k, &q) in p.iter().enumerate() {
                let one = s.signed_closest_point_with(q, &options);
                assert_eq!(with_points[k], one, "{name}: {options:?} {k}");
                assert_eq!(
                    signed[k].to_bits(),
                    one.unwrap().signed_distance.to_bits(),
                    "{name}: {k}"
                );
            }
        }
    }
}

#[test]
fn the_automatic_sign_agrees_with_inside_on_a_clean_closed_surface() {
    // The clean bunny: the noisy one folds over itself in places, where
    // pseudo-normal signs are not reliable.
    let s = Surface::load_from_file(CLEAN).unwrap();
    let p = points(&s, 3000);
    let signed = s.signed_distances(&p, &SignOptions::AUTO).unwrap();
    let inside = s.contains(&p);
    let agree = signed
        .iter()
        .zip(&inside)
        .filter(|(d, i)| (**d < 0.0) == **i)
        .count();
    // Only points within rounding of the surface may disagree.
    assert!(agree >= p.len() - 3, "{agree} of {}", p.len());
}

#[test]
fn bad_batches_are_refused_and_leave_the_output_alone() {
    let s = closed();
    let mut p = points(&s, 10);
    let mut out = vec![7.0; 9];
    assert!(matches!(
        s.distances_into(&p, &mut out),
        Err(SurfaceError::LengthMismatch { points: 10, out: 9 })
    ));
    p[4].z = f64::INFINITY;
    let mut out = vec![7.0; 10];
    assert!(matches!(
        s.signed_distances_into(&p, &SignOptions::AUTO, &mut out),
        Err(SurfaceError::NonFinitePoint { index: 4 })
    ));
    assert!(out.iter().all(|&d| d == 7.0));
    let mut flags = vec![true; 3];
    assert!(s.contains_into(&p, &mut flags).is_err());
    let empty = Surface::from_indexed(vec![DVec3::ZERO], vec![]).unwrap();
    assert!(matches!(
        empty.distances(&[DVec3::ZERO]),
        Err(SurfaceError::EmptySurface)
    ));
    assert_eq!(empty.distance(DVec3::ZERO), None);
}
