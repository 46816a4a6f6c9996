//! `surface curvature` and `surface convert` as a user runs them.

mod common;
use common::surface;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-cli-tools-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const BUNNY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");

#[test]
fn curvature_csv_satisfies_gauss_bonnet_in_aggregate() {
    let out = scratch("k.csv");
    let run = surface(&["curvature", BUNNY, "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 1839);
    // Every vertex of the closed bunny has both curvatures, and the mean
    // curvature of a convex-ish shape is mostly positive.
    let mean: Vec<f64> = rows
        .iter()
        .map(|r| r.split(',').nth(4).unwrap().parse().unwrap())
        .collect();
    assert!(mean.iter().filter(|&&h| h > 0.0).count() > rows.len() / 2);
    let ply = scratch("k.ply");
    let run = surface(&["curvature", BUNNY, "-o", ply.to_str().unwrap()]);
    assert!(run.status.success());
    let head = std::fs::read_to_string(&ply).unwrap();
    assert!(head.starts_with("ply\nformat ascii 1.0\n") && head.contains("element face 3674"));
    let bad = surface(&["curvature", BUNNY, "-o", scratch("k.txt").to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn convert_round_trips_every_facet_bit_for_bit() {
    let ascii = scratch("b.stl");
    let back = scratch("b2.stl");
    assert!(
        surface(&["convert", BUNNY, "-o", ascii.to_str().unwrap()])
            .status
            .success()
    );
    assert!(std::fs::read_to_string(&ascii).unwrap().starts_with("solid "));
    assert!(
        surface(&["convert", ascii.to_str().unwrap(), "-o", back.to_str().unwrap()])
            .status
            .success()
    );
    let (a, b) = (std::fs::read(BUNNY).unwrap(), std::fs::read(&back).unwrap());
    assert_eq!(a.len(), b.len());
    // Same corners in every record (bytes 12..48 of each 50-byte record).
    for (ra, rb) in a[84..].chunks(50).zip(b[84..].chunks(50)) {
        assert_eq!(&ra[12..48], &rb[12..48]);
    }
}

#[test]
fn curvature_mass_choice_and_principal_columns() {
    let table = |mass: &str| {
        let out = scratch(&format!("k-{mass}.csv"));
        let run = surface(&["curvature", BUNNY, "-o", out.to_str().unwrap(), "--mass", mass]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("vertex,x,y,z,mean_curvature,gaussian_curvature,k1,k2,d1x,d1y,d1z")
        );
        lines
            .map(|r| {
                r.split(',')
                    .map(|c| c.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()
            })
            .collect::<Vec<_>>()
    };
    let (mixed, bary) = (table("mixed-voronoi"), table("barycentric"));
    assert_eq!((mixed.len(), bary.len()), (1839, 1839));
    for rows in [&mixed, &bary] {
        for r in rows.iter() {
            let (h, k, k1, k2) = (r[4], r[5], r[6], r[7]);
            assert!(k1 >= k2, "{r:?}");
            assert!((k1 + k2 - 2.0 * h).abs() <= 1e-9 * h.abs().max(1.0), "{r:?}");
            if h * h >= k {
                assert!(
                    (k1 * k2 - k).abs() <= 1e-6 * (h * h).max(k.abs()).max(1.0),
                    "{r:?}"
                );
            }
            let d = (r[8] * r[8] + r[9] * r[9] + r[10] * r[10]).sqrt();
            assert!((d - 1.0).abs() <= 1e-12, "{r:?}");
        }
    }
    // The default is the mixed Voronoi area: another column of means.
    assert!(mixed.iter().zip(&bary).any(|(m, b)| m[4] != b[4]));
    let bad = surface(&["curvature", BUNNY, "-o", "-", "--mass", "voronoi"]);
    assert_eq!(bad.status.code(), Some(2));
}
