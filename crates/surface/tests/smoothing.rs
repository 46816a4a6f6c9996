//! Repeated smoothing of one `Surface` reuses what the first run built, and
//! gives the bits of a surface built afresh at the same positions.

use surface::prelude::*;

const NOISY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");

#[test]
fn a_second_smoothing_equals_a_fresh_surfaces() {
    let methods = [
        Method::default(),
        Method::Explicit(Explicit::DEFAULT),
        Method::Implicit(Implicit::DEFAULT),
    ];
    let options = [
        SmoothOptions::NONE,
        SmoothOptions::NONE.with_feature_angle(30.0),
        SmoothOptions::NONE.with_preserve_volume(true),
    ];
    for method in &methods {
        for option in &options {
            let mut s = Surface::load_from_file(NOISY).unwrap();
            s.prepare_smoothing(method, option).unwrap();
            s.smooth(method, option).unwrap();
            let mut fresh = Surface::from_indexed(s.positions().to_vec(), s.facets().to_vec()).unwrap();
            let second = s.smooth(method, option).unwrap();
            let once = fresh.smooth(method, option).unwrap();
            assert_eq!(s.positions(), fresh.positions(), "{method:?} {option:?}");
            assert_eq!(format!("{second:?}"), format!("{once:?}"));
        }
    }
}

#[test]
fn bad_parameters_change_nothing_and_keep_reuse_exact() {
    let mut s = Surface::load_from_file(NOISY).unwrap();
    s.smooth(&Method::default(), &SmoothOptions::NONE).unwrap();
    let before = s.positions().to_vec();
    let bad = Method::Taubin(Taubin::new(0.5, -0.4, 5));
    assert!(matches!(
        s.smooth(&bad, &SmoothOptions::NONE),
        Err(SurfaceError::Smooth(_))
    ));
    assert!(s.prepare_smoothing(&bad, &SmoothOptions::NONE).is_err());
    assert_eq!(s.positions(), &before[..]);
    let mut fresh = Surface::from_indexed(before, s.facets().to_vec()).unwrap();
    s.smooth(&Method::default(), &SmoothOptions::NONE).unwrap();
    fresh.smooth(&Method::default(), &SmoothOptions::NONE).unwrap();
    assert_eq!(s.positions(), fresh.positions());
}

#[test]
fn a_diverging_run_is_refused_and_an_interrupted_one_changes_nothing() {
    use std::ops::ControlFlow;
    let mut s = Surface::load_from_file(NOISY).unwrap();
    let before = s.positions().to_vec();
    let volume = s.volume();
    // λ = ½ passes the rule at the top of the spectrum, but f(1) = ½(1 − μ) ≫ 1.
    let blow_up = Method::Taubin(Taubin::new(0.5, -1e10, 3));
    let err = s.smooth(&blow_up, &SmoothOptions::NONE).unwrap_err();
    let SurfaceError::Diverged { growth } = err else {
        panic!("{err:?}");
    };
    assert!(growth > 10.0, "{growth}");
    assert!(
        err.to_string()
            .starts_with("smoothing diverged: the surface grew "),
        "{err}"
    );
    assert_eq!((s.positions(), s.volume()), (&before[..], volume));
    let mut told = 0;
    let stop = s.smooth_observed(
        &Method::Taubin(Taubin::DEFAULT.with_iterations(50)),
        &SmoothOptions::NONE,
        &mut |p| {
            told += 1;
            if p.done >= 10 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    );
    assert!(
        matches!(
            stop,
            Err(SurfaceError::Smooth(SmoothError::Interrupted { total: 100, .. }))
        ),
        "{stop:?}"
    );
    assert!(told >= 1);
    assert_eq!((s.positions(), s.volume()), (&before[..], volume));
    // And the surface smooths as a fresh one afterwards.
    let mut fresh = Surface::from_indexed(before.clone(), s.facets().to_vec()).unwrap();
    s.smooth(&Method::default(), &SmoothOptions::NONE).unwrap();
    fresh.smooth(&Method::default(), &SmoothOptions::NONE).unwrap();
    assert_eq!(s.positions(), fresh.positions());
}
