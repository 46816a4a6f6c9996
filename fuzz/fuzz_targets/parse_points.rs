//! Fuzzes the points-file parser of `surface distance` and `surface winding`
//! with arbitrary bytes.
//!
//! A successful parse must give only finite points, no more than the text
//! has lines, and the same points again from the text the command's own
//! shortest round-trip printing makes of them; a failure must name a line
//! that exists.
//!
//! ```text
//! cargo +nightly fuzz run parse_points -- -max_total_time=600
//! ```

#![no_main]

use libfuzzer_sys::fuzz_target;
use surface_core::points::parse_points;

fuzz_target!(|data: &[u8]| {
    let lines = data.split(|&b| b == b'\n').count();
    match parse_points(data) {
        Ok(points) => {
            assert!(points.len() <= lines, "{} points from {lines} lines", points.len());
            assert!(points.iter().all(|p| p.is_finite()), "a non-finite point was accepted");
            let text: String = points
                .iter()
                .map(|p| format!("{:?} {:?},{:?}\n", p.x, p.y, p.z))
                .collect();
            let again = parse_points(text.as_bytes()).expect("printed points parse");
            let bits = |v: &[surface_core::glam::DVec3]| -> Vec<[u64; 3]> {
                v.iter().map(|p| p.to_array().map(f64::to_bits)).collect()
            };
            assert_eq!(bits(&again), bits(&points), "printed points came back other");
        }
        Err(e) => {
            assert!(e.line >= 1 && e.line <= lines, "line {} of {lines}", e.line);
            assert!(e.to_string().starts_with(&format!("line {}: ", e.line)));
        }
    }
});
