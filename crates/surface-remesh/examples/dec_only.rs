//! Scratch: time decimation stages.
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};
use surface_remesh::*;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let stl = read_stl(&path, ReadOptions::STRICT).unwrap();
    let mesh = Mesh::from_stl(&stl, &WeldOptions::EXACT).unwrap();
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let e = EditMesh::from_mesh(&mesh).unwrap();
        let t1 = t.elapsed();
        drop(e);
        let t = std::time::Instant::now();
        let d = decimate(
            &mesh,
            &DecimateOptions::to(DecimateTarget::Ratio(0.1)),
            &mut |_, _| {},
        )
        .unwrap();
        let total = t.elapsed();
        let t = std::time::Instant::now();
        let tree = surface_bvh::Bvh::new(&mesh).unwrap();
        let h = hausdorff(&mesh, &tree, &d.mesh).unwrap();
        let th = t.elapsed();
        let t = std::time::Instant::now();
        let _q = Quality::of(&d.mesh, None);
        println!(
            "edit build {t1:?} decimate total {total:?} facets {} (hausdorff {th:?} = {h:.4}, quality {:?})",
            d.report.facets_after,
            t.elapsed()
        );
    }
}
#[allow(dead_code)]
fn unused() {}
