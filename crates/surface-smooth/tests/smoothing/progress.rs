//! Observed runs: the progress an observer is told, a stop that leaves the
//! positions as they were, and an observer that changes nothing of a run it
//! lets finish.

use std::ops::ControlFlow;

use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{Explicit, Implicit, Method, Progress, SmoothError, SmoothOptions, Smoother, Taubin};

use crate::{icosphere, noisy};

/// The three methods, with enough steps for a run to be stopped midway.
fn methods() -> [Method; 3] {
    [
        Method::Taubin(Taubin::DEFAULT.with_iterations(40)),
        Method::Explicit(Explicit::new(0.3, 25)),
        Method::Implicit(Implicit::new(0.5, 6)),
    ]
}

/// Steps a method makes: applications, or solves.
fn steps(method: &Method) -> usize {
    match method {
        Method::Taubin(t) => 2 * t.iterations as usize,
        Method::Explicit(e) => e.iterations as usize,
        Method::Implicit(i) => i.iterations as usize,
        _ => unreachable!("the three methods"),
    }
}

/// A small sphere (plain applications) and one large enough for sweeps.
fn meshes() -> [Mesh; 2] {
    [
        noisy(&icosphere(2, 1.0), 0.01, 3),
        noisy(&icosphere(5, 1.0), 0.002, 4),
    ]
}

#[test]
fn an_observer_that_lets_the_run_finish_sees_rising_progress_and_changes_nothing() {
    for mesh in meshes() {
        let smoother = Smoother::new(&mesh, &SmoothOptions::NONE).unwrap();
        for method in methods() {
            let mut plain = mesh.positions().to_vec();
            let plain_report = smoother.smooth(&method, &mut plain).unwrap();
            let mut seen: Vec<Progress> = Vec::new();
            let mut observed = mesh.positions().to_vec();
            let report = smoother
                .smooth_observed(&method, &mut observed, &mut |p| {
                    seen.push(p);
                    ControlFlow::Continue(())
                })
                .unwrap();
            assert_eq!(
                (observed == plain, report == plain_report),
                (true, true),
                "{method:?}"
            );
            let total = steps(&method);
            assert!(!seen.is_empty(), "{method:?}: told nothing");
            assert!(
                seen.iter()
                    .all(|p| p.total == total && 0 < p.done && p.done < total)
            );
            assert!(seen.windows(2).all(|w| w[0].done < w[1].done), "{seen:?}");
        }
    }
}

#[test]
fn a_stopped_run_is_interrupted_and_leaves_the_positions_as_they_were() {
    for mesh in meshes() {
        let smoother = Smoother::new(&mesh, &SmoothOptions::NONE.with_preserve_volume(true)).unwrap();
        for method in methods() {
            let total = steps(&method);
            let mut positions = mesh.positions().to_vec();
            let mut told = 0;
            let result = smoother.smooth_observed(&method, &mut positions, &mut |p| {
                told += 1;
                if 2 * p.done >= total {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            });
            let Err(SmoothError::Interrupted { done, total: t }) = result else {
                panic!("{method:?}: {result:?}");
            };
            assert_eq!(t, total);
            assert!(2 * done >= total && done < total, "{done} of {total}");
            assert_eq!(positions, mesh.positions(), "{method:?}: positions changed");
            // The smoother is as good as new afterwards.
            let mut again = mesh.positions().to_vec();
            let mut fresh = mesh.positions().to_vec();
            let a = smoother.smooth(&method, &mut again).unwrap();
            let b = Smoother::new(&mesh, &SmoothOptions::NONE.with_preserve_volume(true))
                .unwrap()
                .smooth(&method, &mut fresh)
                .unwrap();
            assert!(
                again == fresh && a == b,
                "{method:?}: a stopped run left state behind"
            );
            assert!(told >= 1);
        }
    }
}

#[test]
fn a_single_step_is_never_interrupted() {
    let mesh = noisy(&icosphere(2, 1.0), 0.01, 5);
    let smoother = Smoother::new(&mesh, &SmoothOptions::NONE).unwrap();
    for method in [
        Method::Explicit(Explicit::new(0.3, 1)),
        Method::Implicit(Implicit::new(0.5, 1)),
    ] {
        let mut p: Vec<DVec3> = mesh.positions().to_vec();
        let report = smoother.smooth_observed(&method, &mut p, &mut |_| ControlFlow::Break(()));
        assert!(report.is_ok(), "{method:?}: {report:?}");
        assert_ne!(p, mesh.positions());
    }
}
