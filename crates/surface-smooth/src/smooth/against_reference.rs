//! Property tests: the engine, forced into sweeps and into plain
//! applications, on one and two threads, against the plain reference of
//! [`crate::reference`] on random meshes of more than 10k vertices with pins,
//! collapsed, sliver and flat facets, holes, fins on non-manifold edges and
//! isolated vertices.
//!
//! The engine sums a vertex's neighbours in its own order (breadth-first
//! vertex numbers, the owned facets' corners first, in two chains of
//! alternate terms) and writes `p − (Σ (p − x_j)) · f/|N|`, while the
//! reference sums `x_j` in ascending original index and writes
//! `x + f · (mean − x)`: the summation order differs, so the two agree to
//! round-off (1e-12 of the box diagonal is asserted), not to the bit. The
//! engine's four runs share its summation order and are asserted equal bit
//! for bit.
//!
//! 8 cases by default (a few seconds); `PROPTEST_CASES=200 cargo test -p
//! surface-smooth against_reference` runs more.

use glam::DVec3;
use proptest::prelude::*;
use surface_core::Mesh;
use surface_testkit::{Rng, uv_sphere};

use super::{Limits, Smoother};
use crate::constraints::pins;
use crate::{Boundary, Explicit, Method, SmoothOptions, SmoothReport, Status, Taubin, reference};

/// The random choices of one case; each shrinks toward a plainer mesh.
#[derive(Clone, Debug)]
struct Case {
    /// The UV sphere's rings and segments (at least 79 · 128 + 2 vertices).
    rings: usize,
    segments: usize,
    /// Seeds the noise and the places of the modifications.
    seed: u64,
    /// Holes cut out (facets near a random vertex removed), which leaves
    /// open boundaries and unreferenced (isolated) vertices.
    holes: usize,
    /// Fin facets on an existing edge (then non-manifold), to a new vertex.
    fins: usize,
    /// Facets with a repeated vertex: on a pair of vertices that share no
    /// other facet, on an edge, on a point.
    collapsed: usize,
    /// Slivers: a facet on an edge with its third corner 1e-15 of the
    /// diagonal off the edge's midpoint (degenerate but for a zero threshold).
    slivers: usize,
    /// Flat facets of a vertex and two new vertices at its very position
    /// (doubled area exactly zero, in every step).
    flat: usize,
    /// Vertices of no facet.
    isolated: usize,
    /// The share of vertices left out of the mask (none: no mask).
    unmasked: Option<f64>,
    fixed_boundary: bool,
    feature_angle: Option<f64>,
    /// The threshold of the second run (the first has 0, where exactly
    /// flat facets are not degenerate).
    degenerate_area: f64,
    /// Taubin pairs, and explicit steps (twice as many).
    iterations: u32,
    /// λ, and μ = −(λ + 0.03) (a pair that passes `Method::validate` for λ
    /// up to 0.7).
    lambda: f64,
}

fn case() -> impl Strategy<Value = Case> {
    (
        (80usize..=90, 128usize..=140, any::<u64>()),
        (0usize..4, 0usize..4, 0usize..5, 0usize..4, 0usize..4, 0usize..4),
        (
            prop::option::of(0.02f64..0.3),
            any::<bool>(),
            prop::option::of(5.0f64..60.0),
            prop_oneof![Just(1e-14), Just(1e-12), Just(1e-10)],
            1u32..=2,
            0.3f64..0.7,
        ),
    )
        .prop_map(
            |(
                (rings, segments, seed),
                (holes, fins, collapsed, slivers, flat, isolated),
                (unmasked, fixed_boundary, feature_angle, degenerate_area, iterations, lambda),
            )| Case {
                rings,
                segments,
                seed,
                holes,
                fins,
                collapsed,
                slivers,
                flat,
                isolated,
                unmasked,
                fixed_boundary,
                feature_angle,
                degenerate_area,
                iterations,
                lambda,
            },
        )
}

/// The mesh and the options of a case (without the threshold).
fn build(c: &Case) -> (Mesh, SmoothOptions) {
    let base = uv_sphere(c.rings, c.segments);
    let mut rng = Rng::new(c.seed);
    let below = |rng: &mut Rng, n: usize| (rng.next_u64() % n as u64) as usize;
    let mut p: Vec<DVec3> = base
        .positions()
        .iter()
        .map(|&q| q + 0.004 * rng.unit() * rng.direction())
        .collect();
    let mut f = base.facets().to_vec();
    for _ in 0..c.holes {
        let centre = p[below(&mut rng, p.len())];
        f.retain(|t| t.iter().all(|&v| p[v as usize].distance(centre) > 0.1));
    }
    let pick = |rng: &mut Rng, f: &[[u32; 3]]| f[below(rng, f.len())];
    for _ in 0..c.fins {
        let [a, b, _] = pick(&mut rng, &f);
        p.push((p[a as usize] + p[b as usize]) / 2.0 + 0.03 * rng.direction());
        f.push([a, b, (p.len() - 1) as u32]);
    }
    let near = base.vertex_neighbours();
    for k in 0..c.collapsed {
        let [a, b, _] = pick(&mut rng, &f);
        let t = match k % 3 {
            0 => {
                // A vertex two edges away from `a`: the edge to it is held by
                // the collapsed facet alone.
                let w = near
                    .row(b as usize)
                    .iter()
                    .copied()
                    .find(|&w| w != a && !near.row(a as usize).contains(&w))
                    .unwrap_or(b);
                [a, w, a]
            }
            1 => [a, a, b],
            _ => [a, a, a],
        };
        f.push(t);
    }
    for _ in 0..c.slivers {
        let [a, b, _] = pick(&mut rng, &f);
        p.push((p[a as usize] + p[b as usize]) / 2.0 + 3.5e-15 * rng.direction());
        f.push([a, (p.len() - 1) as u32, b]);
    }
    for _ in 0..c.flat {
        let [a, ..] = pick(&mut rng, &f);
        p.extend([p[a as usize]; 2]);
        f.push([a, (p.len() - 2) as u32, (p.len() - 1) as u32]);
    }
    for _ in 0..c.isolated {
        p.push(rng.cube());
    }
    let n = p.len();
    let mut options = SmoothOptions::NONE;
    options.mask = c
        .unmasked
        .map(|share| (0..n).map(|_| rng.unit() >= share).collect());
    if c.fixed_boundary {
        options.boundary = Boundary::Fixed;
    }
    options.feature_angle = c.feature_angle;
    (Mesh::from_indexed(p, f).expect("a valid mesh"), options)
}

/// The number of cases: `PROPTEST_CASES`, or 8.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(8)
}

/// Bits of positions, so that comparisons see signed zeros and NaNs.
fn bits(p: &[DVec3]) -> Vec<[u64; 3]> {
    p.iter().map(|q| q.to_array().map(f64::to_bits)).collect()
}

/// Checks the engine against the reference on one mesh, method and options.
fn check(
    mesh: &Mesh,
    options: &SmoothOptions,
    method: &Method,
    factors: &[f64],
) -> Result<(), TestCaseError> {
    let sweep = Limits {
        ring_bytes: usize::MAX,
        cached_bytes: 0,
        max_halo: f64::INFINITY,
    };
    let plain = Limits {
        cached_bytes: usize::MAX,
        ..Limits::DEFAULT
    };
    let mut runs: Vec<(Vec<DVec3>, SmoothReport)> = Vec::new();
    for (limits, name) in [(sweep, "sweeps"), (plain, "plain")] {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a pool");
            let mut smoother = Smoother::new(mesh, options).expect("valid options");
            smoother.limits = limits;
            let block = smoother
                .uniform()
                .plan(factors.len(), threads, limits, Vec::new())
                .block;
            prop_assert_eq!(block >= 2, name == "sweeps", "{} plans sweeps or not", name);
            let mut p = mesh.positions().to_vec();
            let report = pool.install(|| smoother.smooth(method, &mut p)).expect("smooths");
            if let Some((first, _)) = runs.first() {
                prop_assert!(
                    bits(&p) == bits(first),
                    "{} on {} threads: other bits",
                    name,
                    threads
                );
            }
            runs.push((p, report));
        }
    }
    let (engine, report) = &runs[0];
    prop_assert!(runs.iter().all(|(_, r)| r == report), "the same reports");
    let pinned = pins(mesh, options);
    let spec = reference::smooth(
        mesh.facets(),
        mesh.positions(),
        &pinned,
        factors,
        options.degenerate_area,
    );
    let d = surface_core::Aabb::of_points(mesh.positions())
        .expect("points")
        .diagonal();
    let (worst, at) = engine
        .iter()
        .zip(&spec.positions)
        .map(|(e, r)| (*e - *r).length())
        .enumerate()
        .fold(
            (0.0f64, 0),
            |(m, at), (i, x)| if x > m { (x, i) } else { (m, at) },
        );
    prop_assert!(
        worst <= 1e-12 * d,
        "vertex {} is {:e} from the reference (diagonal {})",
        at,
        worst,
        d
    );
    prop_assert_eq!(report.pinned_vertices, spec.still);
    // The status also counts the degenerate facets left at the end, by the
    // report's own rule (the engine's count, taken as it is).
    let left = report.degenerate_facets;
    let expected = if spec.steps == 0 && left == 0 {
        Status::Ok
    } else {
        Status::Degenerate {
            triangles: spec.worst.max(left),
            steps: spec.steps,
        }
    };
    prop_assert_eq!(report.status, expected);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn the_engine_follows_the_reference(c in case()) {
        let (mesh, options) = build(&c);
        prop_assert!(mesh.positions().len() >= 10_000);
        let explicit = vec![c.lambda; 2 * c.iterations as usize];
        let taubin: Vec<f64> = (0..2 * c.iterations)
            .map(|k| if k % 2 == 0 { c.lambda } else { -(c.lambda + 0.03) })
            .collect();
        for area in [0.0, c.degenerate_area] {
            let options = SmoothOptions { degenerate_area: area, ..options.clone() };
            check(
                &mesh,
                &options,
                &Method::Explicit(Explicit::new(c.lambda, 2 * c.iterations)),
                &explicit,
            )?;
            check(
                &mesh,
                &options,
                &Method::Taubin(Taubin::new(c.lambda, -(c.lambda + 0.03), c.iterations)),
                &taubin,
            )?;
        }
    }
}
