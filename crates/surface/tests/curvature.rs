//! The facade's curvature calls: the options reach the library, and the
//! values are the library's on the surface's mesh, bit for bit.

use surface::prelude::*;
use surface::smooth;
use surface_testkit::icosphere;

fn bits(v: &[Option<f64>]) -> Vec<Option<u64>> {
    v.iter().map(|x| x.map(f64::to_bits)).collect()
}

#[test]
fn curvature_calls_pass_the_options_through() {
    let mesh = icosphere(3, 2.0);
    let surface = Surface::from_mesh("sphere".into(), mesh.clone()).unwrap();
    for options in [CurvatureOptions::DEFAULT, CurvatureOptions::BARYCENTRIC] {
        let h = surface.mean_curvature(&options);
        assert_eq!(bits(&h), bits(&smooth::mean_curvature(&mesh, &options)));
        let k = surface.gaussian_curvature(&options);
        assert_eq!(bits(&k), bits(&smooth::gaussian_curvature(&mesh, &options)));
        let all: Vec<Curvature> = surface
            .curvature(&options)
            .into_iter()
            .map(Option::unwrap)
            .collect();
        assert_eq!(
            all,
            smooth::curvature(&mesh, &options)
                .into_iter()
                .map(Option::unwrap)
                .collect::<Vec<_>>()
        );
        for (c, h) in all.iter().zip(&h) {
            assert_eq!(c.mean.to_bits(), h.unwrap().to_bits());
            assert!(c.k1 >= c.k2 && (c.mean * 2.0 - 1.0).abs() < 0.15, "{c:?}");
        }
    }
    // Mixed Voronoi is the default, and another mass than the barycentric one.
    assert_eq!(CurvatureOptions::default(), CurvatureOptions::DEFAULT);
    assert_eq!(CurvatureOptions::DEFAULT.mass, Mass::MixedVoronoi);
    assert_ne!(
        bits(&surface.mean_curvature(&CurvatureOptions::DEFAULT)),
        bits(&surface.mean_curvature(&CurvatureOptions::BARYCENTRIC))
    );
}
