//! Times each stage of loading an STL file: `cargo run --release -p surface-core --example load -- FILE`.

use std::time::Instant;

use surface_core::{Connectivity, Measures, ReadOptions, VertexPool, WeldOptions, read_stl};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: load FILE.stl")?;
    for round in 0..3 {
        let t0 = Instant::now();
        let stl = read_stl(&path, ReadOptions::STRICT)?;
        let t1 = Instant::now();
        let pool = VertexPool::weld_f32(&stl.facets, &WeldOptions::EXACT)?;
        drop(stl);
        let t2 = Instant::now();
        let connectivity = Connectivity::new(&pool);
        let t3 = Instant::now();
        let measures = Measures::of(&pool);
        let t4 = Instant::now();
        println!(
            "round {round}: read {:.1} ms, weld {:.1} ms, connectivity {:.1} ms (total {:.1} ms); measures {:.1} ms; {} facets, {} vertices, {} edges, closed {}, area {}",
            ms(t1 - t0),
            ms(t2 - t1),
            ms(t3 - t2),
            ms(t3 - t0),
            ms(t4 - t3),
            pool.facet_count(),
            pool.vertex_count(),
            connectivity.edge_count(),
            connectivity.is_closed(),
            measures.area
        );
    }
    Ok(())
}

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}
