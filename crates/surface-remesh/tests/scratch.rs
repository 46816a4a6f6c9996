use surface_core::{Mesh, glam::DVec3};
use surface_remesh::*;
fn cube() -> Mesh {
    let positions = (0..8).map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64)).collect();
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let facets = quads.iter().flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]]).collect();
    Mesh::from_indexed(positions, facets).unwrap()
}
#[test]
fn split_all() {
    let mut e = EditMesh::from_mesh(&cube()).unwrap();
    let edges: Vec<u32> = e.edges().collect();
    for h in edges {
        let (a, b) = (e.tail(h), e.head(h));
        let m = e.split(h, 0.5 * (e.position(a) + e.position(b)));
        e.validate().unwrap();
        let l: Vec<f64> = e.edges().map(|g| e.edge_length(g)).collect();
        eprintln!("split {a}-{b} -> {m}: max {}", l.iter().cloned().fold(0.0, f64::max));
    }
}
#[test]
fn decimate_bunny_debug() {
    let stl = surface_core::read_stl("../../fixtures/bunny.stl", surface_core::ReadOptions::STRICT).unwrap();
    let mesh = Mesh::from_stl(&stl, &surface_core::WeldOptions::EXACT).unwrap();
    let e = EditMesh::from_mesh(&mesh).unwrap();
    let lim = EditLimits::DEFAULT;
    let (mut topo, mut geo, mut n) = (0, 0, 0);
    for h in e.edges() {
        n += 1;
        if !e.collapse_is_topologically_ok(h) { topo += 1; continue; }
        if !e.collapse_is_geometrically_ok(h, e.position(e.head(h)), &lim) { geo += 1; }
    }
    eprintln!("edges {n} topo-refused {topo} geo-refused {geo}");
}
#[test]
fn decimate_bunny_check() {
    let stl = surface_core::read_stl("../../fixtures/bunny.stl", surface_core::ReadOptions::STRICT).unwrap();
    let mesh = Mesh::from_stl(&stl, &surface_core::WeldOptions::EXACT).unwrap();
    let d = decimate(&mesh, &DecimateOptions::to(DecimateTarget::Ratio(0.5)), &mut |_, _| {}).unwrap();
    eprintln!("{:?}", d.report);
    let c = d.mesh.connectivity();
    eprintln!("closed {} manifold {} oriented {} vol {} -> {}", c.is_closed(), c.is_manifold(), c.is_oriented(), mesh.measures().volume, d.mesh.measures().volume);
    let tree = surface_bvh::Bvh::new(&mesh).unwrap();
    let mut worst = (0.0, 0);
    for (i, p) in d.mesh.positions().iter().enumerate() { let dd = tree.closest_point(*p).unwrap().distance; if dd > worst.0 { worst = (dd, i); } }
    eprintln!("worst out vertex {:?} at {:?}", worst, d.mesh.positions()[worst.1]);
}
#[test]
fn worst_input_vertex() {
    let stl = surface_core::read_stl("../../fixtures/bunny.stl", surface_core::ReadOptions::STRICT).unwrap();
    let mesh = Mesh::from_stl(&stl, &surface_core::WeldOptions::EXACT).unwrap();
    let mut o = RemeshOptions::MEAN_EDGE;
    o.features.angle_degrees = None;
    o.features.cone_degrees = Some(30.0);
    o.limits.max_deviation = 0.004;
    let r = remesh(&mesh, &o, &mut |_, _| {}).unwrap();
    let out_tree = surface_bvh::Bvh::new(&r.mesh).unwrap();
    let e = EditMesh::from_mesh(&mesh).unwrap();
    let mut d: Vec<(f64, usize)> = mesh.positions().iter().enumerate().map(|(i, p)| (out_tree.closest_point(*p).unwrap().distance, i)).collect();
    d.sort_by(|a, b| b.0.total_cmp(&a.0));
    let in_tree = surface_bvh::Bvh::new(&mesh).unwrap();
    let worst_out = r.mesh.positions().iter().map(|p| in_tree.closest_point(*p).unwrap().distance).fold(0.0, f64::max);
    eprintln!("vertex worst output->input {worst_out:.4} ({:.4} of diag)", worst_out / 15.76);
    for &(dist, i) in &d[..8] {
        let v = i as u32; let p = e.position(v);
        let mut ang = 0.0; for h in e.outgoing(v) { let b = e.position(e.head(h)); let c = e.position(e.tail(e.outgoing(v).find(|_| true).map(|_| h).unwrap())); let _ = c; let _ = b; }
        for h in e.outgoing(v) { let b = e.position(e.head(h)) - p; let nxt = e.neighbours(v).collect::<Vec<_>>(); let _ = nxt; let _ = b; }
        let nb: Vec<u32> = e.neighbours(v).collect();
        for k in 0..nb.len() { let a = e.position(nb[k]) - p; let b = e.position(nb[(k + 1) % nb.len()]) - p; ang += a.angle_between(b); }
        eprintln!("vertex {i} dist {dist:.4} ({:.4} of diag) defect {:.1} deg valence {}", dist / 15.76, (std::f64::consts::TAU - ang).to_degrees(), nb.len());
    }
}
