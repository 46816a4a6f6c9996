//! Scratch runner: remesh and decimate a file, print the reports.
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};
use surface_remesh::*;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let stl = read_stl(&path, ReadOptions::STRICT).unwrap();
    let mesh = Mesh::from_stl(&stl, &WeldOptions::EXACT).unwrap();
    let t = std::time::Instant::now();
    let r = remesh(&mesh, &RemeshOptions::MEAN_EDGE, &mut |_, _| {});
    match r { Ok(r) => println!("remesh {:?} {:#?}", t.elapsed(), r.report), Err(e) => println!("remesh error {e}") }
    let t = std::time::Instant::now();
    let d = decimate(&mesh, &DecimateOptions::to(DecimateTarget::Ratio(0.1)), &mut |_, _| {});
    match d { Ok(d) => println!("decimate {:?} {:#?}", t.elapsed(), d.report), Err(e) => println!("decimate error {e}") }
}
