//! Times set-up and smoothing on an STL file:
//! `cargo run --release -p surface-smooth --example timing -- FILE [taubin|explicit|implicit]`.

use std::time::Instant;

use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};
use surface_smooth::{Explicit, Implicit, Method, SmoothOptions, Smoother, Taubin};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: timing FILE [taubin|explicit|implicit]")?;
    let method = match args.next().as_deref() {
        None | Some("taubin") => Method::Taubin(Taubin::DEFAULT),
        Some("explicit") => Method::Explicit(Explicit::new(0.5, 10)),
        Some("implicit") => Method::Implicit(Implicit::DEFAULT),
        Some(other) => return Err(format!("unknown method {other}").into()),
    };
    let mesh = Mesh::from_stl(&read_stl(&path, ReadOptions::STRICT)?, &WeldOptions::EXACT)?;
    for round in 0..3 {
        let t0 = Instant::now();
        let smoother = Smoother::new(&mesh, &SmoothOptions::NONE)?;
        smoother.prepare(&method);
        let t1 = Instant::now();
        let mut p = mesh.positions().to_vec();
        let report = smoother.smooth(&method, &mut p)?;
        let t2 = Instant::now();
        let apps = report.laplacian_applications.max(1) as f64;
        println!(
            "round {round}: setup {:.1} ms, smooth {:.1} ms ({:.0} M facet-applications/s), {:?}",
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            mesh.facets().len() as f64 * apps / (t2 - t1).as_secs_f64() / 1e6,
            report.status
        );
    }
    Ok(())
}
