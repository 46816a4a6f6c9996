//! Properties on random facet soups, each checked against a brute-force
//! reference written independently of the library's algorithms.

use std::collections::{BTreeMap, BTreeSet};

use glam::{DVec3, Vec3};
use proptest::prelude::*;
use surface_core::{Connectivity, Facet, Measures, Mesh, ReadOptions, StlFormat, VertexPool, WeldOptions};

/// Coordinates from a small set (so corners coincide often), −0.0 included.
fn coord() -> impl Strategy<Value = f32> + Clone {
    prop_oneof![
        Just(0.0f32),
        Just(-0.0f32),
        Just(1.0),
        Just(-1.0),
        Just(0.5),
        Just(2.0)
    ]
}

fn soup(max: usize) -> impl Strategy<Value = Vec<[Vec3; 3]>> {
    let v = || (coord(), coord(), coord()).prop_map(|(x, y, z)| Vec3::new(x, y, z));
    prop::collection::vec([v(), v(), v()], 0..max)
}

fn key(v: Vec3) -> [u32; 3] {
    [v.x, v.y, v.z].map(|c| if c == 0.0 { 0 } else { c.to_bits() })
}

/// A closed, outward star-shaped surface: a UV sphere with random radii.
fn star(radii: &[f64], rings: usize, segments: usize, offset: DVec3) -> Mesh {
    let mut p = vec![DVec3::Z * radii[0], -DVec3::Z * radii[1]];
    for i in 1..rings {
        let theta = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segments {
            let phi = std::f64::consts::TAU * j as f64 / segments as f64;
            let r = radii[(2 + p.len()) % radii.len()];
            p.push(r * DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()));
        }
    }
    let at = |i: usize, j: usize| (2 + (i - 1) * segments + j % segments) as u32;
    let mut f = Vec::new();
    for j in 0..segments {
        f.push([0, at(1, j), at(1, j + 1)]);
        f.push([1, at(rings - 1, j + 1), at(rings - 1, j)]);
        for i in 1..rings - 1 {
            f.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            f.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    Mesh::from_indexed(p.into_iter().map(|q| q + offset).collect(), f).unwrap()
}

proptest! {
    #[test]
    fn welding_matches_brute_force_and_is_idempotent(facets in soup(40)) {
        let pool = VertexPool::weld_f32(&facets, &WeldOptions::EXACT).unwrap();
        let distinct: BTreeSet<[u32; 3]> = facets.iter().flatten().map(|&v| key(v)).collect();
        prop_assert_eq!(pool.vertex_count(), distinct.len());
        for (t, f) in facets.iter().zip(pool.facets()) {
            for (v, &i) in t.iter().zip(f) {
                prop_assert_eq!(key(pool.positions()[i as usize].as_vec3()), key(*v));
            }
        }
        let again: Vec<Facet> = pool.iter_facets().collect();
        let rewelded = VertexPool::weld(&again, &WeldOptions::EXACT).unwrap();
        prop_assert_eq!(rewelded, pool);
    }

    #[test]
    fn connectivity_matches_brute_force(facets in soup(40)) {
        let pool = VertexPool::weld_f32(&facets, &WeldOptions::EXACT).unwrap();
        let c = Connectivity::new(&pool);
        prop_assert_eq!(c.validate(&pool), Ok(()));
        // Directed uses per undirected edge.
        let mut uses: BTreeMap<(u32, u32), Vec<bool>> = BTreeMap::new();
        for f in pool.facets() {
            for s in 0..3 {
                let (a, b) = (f[s], f[(s + 1) % 3]);
                if a != b {
                    uses.entry((a.min(b), a.max(b))).or_default().push(a < b);
                }
            }
        }
        let edges: Vec<[u32; 2]> = uses.keys().map(|&(a, b)| [a, b]).collect();
        prop_assert_eq!(c.edges(), edges.as_slice());
        prop_assert_eq!(c.boundary_edge_count(), uses.values().filter(|u| u.len() == 1).count());
        prop_assert_eq!(c.nonmanifold_edge_count(), uses.values().filter(|u| u.len() > 2).count());
        prop_assert_eq!(c.misoriented_edge_count(), uses.values().filter(|u| u.len() == 2 && u[0] == u[1]).count());
        // Components by repeated relaxation of labels over shared edges.
        let n = pool.facet_count();
        let mut label: Vec<usize> = (0..n).collect();
        let mut by_edge: BTreeMap<(u32, u32), Vec<usize>> = BTreeMap::new();
        for (i, f) in pool.facets().iter().enumerate() {
            for s in 0..3 {
                let (a, b) = (f[s], f[(s + 1) % 3]);
                if a != b {
                    by_edge.entry((a.min(b), a.max(b))).or_default().push(i);
                }
            }
        }
        loop {
            let mut changed = false;
            for fs in by_edge.values() {
                let m = fs.iter().map(|&f| label[f]).min().unwrap();
                for &f in fs {
                    if label[f] != m { label[f] = m; changed = true; }
                }
            }
            if !changed { break; }
        }
        let count = label.iter().collect::<BTreeSet<_>>().len();
        prop_assert_eq!(c.component_count(), count);
        prop_assert_eq!(
            c.euler_characteristic(),
            pool.vertex_count() as i64 - edges.len() as i64 + n as i64
        );
    }

    #[test]
    fn closed_volume_is_invariant_under_translation(
        radii in prop::collection::vec(0.5f64..2.0, 7..20),
        offset in (-1e4f64..1e4, -1e4f64..1e4, -1e4f64..1e4),
    ) {
        let here = star(&radii, 6, 9, DVec3::ZERO);
        let there = star(&radii, 6, 9, DVec3::new(offset.0, offset.1, offset.2));
        prop_assert!(here.connectivity().is_closed() && here.connectivity().is_oriented());
        let (a, b) = (here.measures(), there.measures());
        prop_assert!(a.volume > 0.0);
        prop_assert!((a.volume - b.volume).abs() <= 1e-9 * a.volume, "{} vs {}", a.volume, b.volume);
        prop_assert!((a.area - b.area).abs() <= 1e-9 * a.area);
    }

    #[test]
    fn binary_and_ascii_round_trips_are_exact(facets in soup(30)) {
        for format in [StlFormat::Binary, StlFormat::Ascii] {
            let mut bytes = Vec::new();
            let f64s = facets.iter().map(|t| Facet::new(t[0].as_dvec3(), t[1].as_dvec3(), t[2].as_dvec3()));
            surface_core::stl::write_stl_to(&mut bytes, "p", f64s, format).unwrap();
            let back = surface_core::read_stl_bytes(&bytes, ReadOptions::STRICT).unwrap();
            prop_assert_eq!(back.format, format);
            let bits = |f: &[[Vec3; 3]]| f.iter().flatten().map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>();
            prop_assert_eq!(bits(&back.facets), bits(&facets));
        }
    }

    #[test]
    fn reading_arbitrary_bytes_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let _ = surface_core::read_stl_bytes(&bytes, ReadOptions::STRICT);
        let _ = surface_core::read_stl_bytes(&bytes, ReadOptions::LENIENT);
    }
}

#[test]
fn results_are_bit_identical_for_1_2_and_8_threads() {
    // A large soup: a dense sphere written facet by facet, so welding has work.
    let mesh = star(&[1.0, 1.1, 0.9, 1.05, 0.95], 300, 400, DVec3::new(3.0, -2.0, 1.0));
    let facets: Vec<Facet> = mesh.pool().iter_facets().collect();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let m = Mesh::adopt_facets(&facets, &WeldOptions::EXACT).unwrap();
            let measures = Measures::of(m.pool());
            (
                m,
                measures.area.to_bits(),
                measures.volume.to_bits(),
                measures.centroid.to_array().map(f64::to_bits),
            )
        })
    };
    let one = run(1);
    assert_eq!(one.0.facets().len(), 2 * 400 * 299);
    assert_eq!(run(2), one);
    assert_eq!(run(8), one);
}
