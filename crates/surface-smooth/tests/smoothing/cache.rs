//! A [`SmootherCache`] handed from smoother to smoother gives the bits of
//! fresh smoothers, and is reused only for its own topology and pins.

use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{
    Boundary, Explicit, Implicit, Method, SmoothOptions, SmoothReport, Smoother, SmootherCache, Taubin,
};
use surface_testkit::uv_sphere;

use crate::{Rng, icosphere, noisy};

fn bits(p: &[DVec3]) -> Vec<[u64; 3]> {
    p.iter().map(|q| q.to_array().map(f64::to_bits)).collect()
}

/// A run through `cache`: the positions, the report, whether the arrays
/// were reused, and the cache for the next run. `prepare` first if asked.
fn through(
    mesh: &Mesh,
    options: &SmoothOptions,
    method: &Method,
    cache: SmootherCache,
    prepare: bool,
) -> (Vec<DVec3>, SmoothReport, bool, SmootherCache) {
    let smoother = Smoother::with_cache(mesh, options, cache).unwrap();
    let reused = smoother.reused_cache();
    if prepare {
        smoother.prepare(method);
    }
    let mut p = mesh.positions().to_vec();
    let report = smoother.smooth(method, &mut p).unwrap();
    (p, report, reused, smoother.into_cache())
}

/// A run of a smoother of its own: the reference.
fn fresh(mesh: &Mesh, options: &SmoothOptions, method: &Method) -> (Vec<DVec3>, SmoothReport) {
    let smoother = Smoother::new(mesh, options).unwrap();
    assert!(!smoother.reused_cache());
    let mut p = mesh.positions().to_vec();
    let report = smoother.smooth(method, &mut p).unwrap();
    (p, report)
}

/// A noisy UV sphere of 19,802 vertices: above the size from which the
/// uniform methods sweep.
fn large() -> Mesh {
    noisy(&uv_sphere(100, 200), 0.001, 21)
}

/// [`large`] with a flat facet (a midpoint vertex on an edge, which is then
/// non-manifold), so that sweeps give up and plain applications handle it.
fn large_flat() -> Mesh {
    let base = large();
    let mut p = base.positions().to_vec();
    let mut f = base.facets().to_vec();
    let [a, b, _] = f[f.len() / 2];
    p.push((p[a as usize] + p[b as usize]) / 2.0);
    f.push([a, (p.len() - 1) as u32, b]);
    Mesh::from_indexed(p, f).unwrap()
}

fn methods() -> [Method; 3] {
    [
        Method::Taubin(Taubin::DEFAULT),
        Method::Explicit(Explicit::new(0.5, 7)),
        Method::Implicit(Implicit::new(1.0, 2)),
    ]
}

#[test]
fn a_cache_kept_across_position_changes_gives_the_bits_of_fresh_smoothers() {
    // A small open one: an icosphere without the facets around vertex 0.
    let ico = noisy(&icosphere(2, 1.0), 0.02, 5);
    let cut: Vec<[u32; 3]> = ico.facets().iter().copied().filter(|f| !f.contains(&0)).collect();
    let small_open = Mesh::from_indexed(ico.positions().to_vec(), cut).unwrap();
    assert!(small_open.connectivity().boundary_edge_count() > 0);
    for mesh in [large(), large_flat(), small_open] {
        let n = mesh.positions().len();
        let closed = mesh.connectivity().is_closed();
        let mask: Vec<bool> = (0..n).map(|v| v % 5 != 0).collect();
        let option_sets = [
            SmoothOptions::NONE,
            SmoothOptions::NONE.with_mask(mask),
            SmoothOptions::NONE.with_feature_angle(20.0),
            SmoothOptions::NONE.with_boundary(Boundary::Fixed),
            SmoothOptions::NONE.with_preserve_volume(true),
        ];
        for options in option_sets.iter().filter(|o| closed || !o.preserve_volume) {
            // Pins that do not depend on the positions: the arrays are reused.
            let stable_pins = options.feature_angle.is_none();
            for method in methods() {
                let mut current = mesh.clone();
                let mut cache = SmootherCache::default();
                for round in 0..3 {
                    let (p, report, reused, next) = through(&current, options, &method, cache, round == 1);
                    let (q, reference) = fresh(&current, options, &method);
                    let case = format!("{n} vertices, {options:?}, {method:?}, round {round}");
                    assert!(bits(&p) == bits(&q), "{case}");
                    assert_eq!(report, reference, "{case}");
                    let uniform = !matches!(method, Method::Implicit(_));
                    if round == 0 || !uniform {
                        assert!(!reused, "{case}: nothing to reuse");
                    } else if stable_pins {
                        assert!(reused, "{case}: the arrays are reused");
                    }
                    assert_eq!(next.topology(), Some(mesh.topology_id()), "{case}");
                    cache = next;
                    current.set_positions(&p).unwrap();
                }
            }
        }
    }
}

#[test]
fn one_cache_serves_every_method_options_and_thread_count() {
    let mut mesh = large_flat();
    let mut cache = SmootherCache::new();
    // Implicit runs keep the arrays a uniform run left; a coarser
    // degenerate-area factor changes the threshold, not the arrays; the
    // sweeps' rings are planned per thread count.
    let steps = [
        (Method::Taubin(Taubin::DEFAULT), SmoothOptions::NONE, 2, false),
        (Method::Implicit(Implicit::DEFAULT), SmoothOptions::NONE, 2, true),
        (
            Method::Explicit(Explicit::new(0.5, 12)),
            SmoothOptions::NONE.with_degenerate_area(1e-9),
            3,
            true,
        ),
        (
            Method::Taubin(Taubin::new(0.6, -0.65, 3)),
            SmoothOptions::NONE,
            1,
            true,
        ),
        (Method::Taubin(Taubin::DEFAULT), SmoothOptions::NONE, 2, true),
    ];
    for (k, (method, options, threads, reuse)) in steps.iter().enumerate() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(*threads)
            .build()
            .unwrap();
        let (p, report, reused, next) = pool.install(|| through(&mesh, options, method, cache, k % 2 == 0));
        let (q, reference) = pool.install(|| fresh(&mesh, options, method));
        assert!(bits(&p) == bits(&q), "step {k}");
        assert_eq!(report, reference, "step {k}");
        assert_eq!(reused, *reuse, "step {k}");
        assert!(next.holds_arrays(), "step {k}");
        cache = next;
        mesh.set_positions(&p).unwrap();
    }
}

/// `mesh` with its vertices renumbered by a random permutation: the same
/// surface and counts, other facets.
fn renumbered(mesh: &Mesh, seed: u64) -> Mesh {
    let n = mesh.positions().len();
    let mut order: Vec<usize> = (0..n).collect();
    let mut rng = Rng::new(seed);
    for i in (1..n).rev() {
        order.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
    }
    let mut new_index = vec![0u32; n];
    for (new, &old) in order.iter().enumerate() {
        new_index[old] = new as u32;
    }
    let p = order.iter().map(|&old| mesh.positions()[old]).collect();
    let f = mesh
        .facets()
        .iter()
        .map(|t| t.map(|v| new_index[v as usize]))
        .collect();
    Mesh::from_indexed(p, f).unwrap()
}

#[test]
fn a_cache_of_another_topology_is_not_reused() {
    let a = large();
    let method = Method::Taubin(Taubin::DEFAULT);
    let filled = || {
        let (_, _, _, cache) = through(&a, &SmoothOptions::NONE, &method, SmootherCache::new(), true);
        assert!(cache.holds_arrays());
        cache
    };
    let b = renumbered(&a, 3);
    assert_eq!(
        (b.positions().len(), b.facets().len()),
        (a.positions().len(), a.facets().len())
    );
    assert_ne!(b.facets(), a.facets());
    // The same facets built again are another topology too.
    let rebuilt = Mesh::from_indexed(a.positions().to_vec(), a.facets().to_vec()).unwrap();
    for other in [&b, &rebuilt] {
        assert_ne!(other.topology_id(), a.topology_id());
        let (p, report, reused, next) = through(other, &SmoothOptions::NONE, &method, filled(), false);
        assert!(!reused);
        let (q, reference) = fresh(other, &SmoothOptions::NONE, &method);
        assert!(bits(&p) == bits(&q));
        assert_eq!(report, reference);
        assert_eq!(next.topology(), Some(other.topology_id()));
    }
    // A clone keeps the topology, and the cache.
    let clone = a.clone();
    let (_, _, reused, _) = through(&clone, &SmoothOptions::NONE, &method, filled(), false);
    assert!(reused);
}

#[test]
fn changed_pins_are_not_reused() {
    let mesh = large();
    let options = SmoothOptions::NONE.with_feature_angle(30.0);
    let method = Method::Taubin(Taubin::DEFAULT);
    let (_, before, _, cache) = through(&mesh, &options, &method, SmootherCache::new(), false);
    // A spike: the edges around one vertex turn sharp and pin their ends.
    let mut spiked = mesh.clone();
    let mut p = mesh.positions().to_vec();
    p[1000] *= 1.5;
    spiked.set_positions(&p).unwrap();
    assert_eq!(spiked.topology_id(), mesh.topology_id());
    let (p, after, reused, cache) = through(&spiked, &options, &method, cache, false);
    assert!(
        after.pinned_vertices > before.pinned_vertices,
        "{before:?} {after:?}"
    );
    assert!(!reused, "other pins: the arrays are built again");
    let (q, reference) = fresh(&spiked, &options, &method);
    assert!(bits(&p) == bits(&q));
    assert_eq!(after, reference);
    // The same pins again: reused.
    let (p, again, reused, _) = through(&spiked, &options, &method, cache, false);
    assert!(reused);
    assert!(bits(&p) == bits(&q));
    assert_eq!(again, reference);
}

#[test]
fn the_cache_is_send_and_its_debug_is_a_summary() {
    fn send_and_sync<T: Send + Sync>() {}
    send_and_sync::<SmootherCache>();
    let mesh = icosphere(1, 1.0);
    let empty = format!("{:?}", SmootherCache::default());
    assert!(empty.contains("topology: None"), "{empty}");
    let (_, _, _, cache) = through(
        &mesh,
        &SmoothOptions::NONE,
        &Method::default(),
        SmootherCache::new(),
        false,
    );
    let full = format!("{cache:?}");
    assert!(
        full.contains("vertices: 42") && full.contains("arrays: true"),
        "{full}"
    );
    assert!(full.len() < 200, "{full}");
}
