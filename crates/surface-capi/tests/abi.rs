//! The C ABI against the facade it wraps: every answer the same bit for
//! bit, every refusal a status and a message with nothing changed.

use std::ffi::{CStr, CString, c_char};
use std::ptr::{null, null_mut};

use surface::Surface;
use surface::bvh::{SignOptions, WindingAccuracy};
use surface::glam::DVec3;
use surface::prelude::*;
use surface::smooth::Status;
use surface_capi::*;
use surface_testkit::{Rng, Scratch, fixture};

/// A handle on `path` (asserting the load succeeds).
fn open(path: &std::path::Path) -> *mut SurfaceHandle {
    let c = CString::new(path.to_str().unwrap()).unwrap();
    let mut h = null_mut();
    // SAFETY: `c` is NUL-terminated and `h` writable.
    let status = unsafe { surface_new_from_file(c.as_ptr(), SURFACE_FORMAT_GUESS, &mut h) };
    assert_eq!(status, SURFACE_OK, "{}", message(null()));
    assert!(!h.is_null());
    h
}

/// The last error of `h` (or of the thread, for null).
fn message(h: *const SurfaceHandle) -> String {
    let mut buffer = vec![0 as c_char; 4096];
    let mut length = 0;
    // SAFETY: `buffer` holds its length in bytes; `length` is writable.
    let status = unsafe { surface_last_error(h, buffer.as_mut_ptr(), buffer.len(), &mut length) };
    assert_eq!(status, SURFACE_OK);
    // SAFETY: `surface_last_error` NUL-terminates what it writes.
    let text = unsafe { CStr::from_ptr(buffer.as_ptr()) }
        .to_str()
        .unwrap()
        .to_string();
    assert_eq!(text.len(), length);
    text
}

/// Points as `x y z` triples.
fn flat(points: &[DVec3]) -> Vec<f64> {
    points.iter().flat_map(|p| p.to_array()).collect()
}

fn positions(h: *const SurfaceHandle) -> Vec<f64> {
    let mut n = 0;
    // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
    assert_eq!(unsafe { surface_vertex_count(h, &mut n) }, SURFACE_OK);
    let mut out = vec![0.0; 3 * n];
    // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
    assert_eq!(unsafe { surface_positions(h, out.as_mut_ptr(), n) }, SURFACE_OK);
    out
}

fn bunny() -> (Surface, *mut SurfaceHandle) {
    let path = fixture("bunny-noisy.stl");
    (Surface::load_from_file(&path).unwrap(), open(&path))
}

/// Points in and around the box of `s`, a few on its vertices.
fn probes(s: &Surface, n: usize) -> Vec<DVec3> {
    let b = s.bounding_box().unwrap();
    let mut rng = Rng::new(19);
    let mut points: Vec<DVec3> = (0..n)
        .map(|_| b.min + (b.max - b.min) * (rng.cube() * 0.7 + DVec3::splat(0.5)))
        .collect();
    points.extend(s.positions().iter().step_by(97).copied());
    points
}

#[test]
fn measures_and_flags_are_the_facades() {
    let (s, h) = bunny();
    let (mut facets, mut vertices, mut volume, mut area) = (0, 0, 0.0, 0.0);
    let (mut centroid, mut min, mut max) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let (mut closed, mut manifold, mut oriented) = (false, false, false);
    // SAFETY: live handle and writable outputs of the sizes documented.
    unsafe {
        assert_eq!(surface_facet_count(h, &mut facets), SURFACE_OK);
        assert_eq!(surface_vertex_count(h, &mut vertices), SURFACE_OK);
        assert_eq!(surface_volume(h, &mut volume), SURFACE_OK);
        assert_eq!(surface_area(h, &mut area), SURFACE_OK);
        assert_eq!(surface_centroid(h, centroid.as_mut_ptr()), SURFACE_OK);
        assert_eq!(
            surface_bounding_box(h, min.as_mut_ptr(), max.as_mut_ptr()),
            SURFACE_OK
        );
        assert_eq!(surface_is_closed(h, &mut closed), SURFACE_OK);
        assert_eq!(surface_is_manifold(h, &mut manifold), SURFACE_OK);
        assert_eq!(surface_is_oriented(h, &mut oriented), SURFACE_OK);
    }
    assert_eq!((facets, vertices), (s.facet_count(), s.vertex_count()));
    assert_eq!(volume.to_bits(), s.volume().to_bits());
    assert_eq!(area.to_bits(), s.area().to_bits());
    assert_eq!(DVec3::from(centroid), s.centroid());
    let b = s.bounding_box().unwrap();
    assert_eq!((DVec3::from(min), DVec3::from(max)), (b.min, b.max));
    assert_eq!(
        (closed, manifold, oriented),
        (s.is_closed(), s.is_manifold(), s.is_oriented())
    );
    assert_eq!(positions(h), flat(s.positions()));
    let mut indices = vec![0u32; 3 * facets];
    // SAFETY: `indices` holds 3 values per facet.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_facets(h, indices.as_mut_ptr(), facets) },
        SURFACE_OK
    );
    assert_eq!(indices, s.facets().as_flattened());
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn smoothing_is_the_facades_bit_for_bit_and_keeps_the_numbering() {
    let (mut s, h) = bunny();
    let mut params = SurfaceSmoothParams {
        method: 0,
        iterations: 0,
        lambda: 0.0,
        mu: 0.0,
        tau: 0.0,
        feature_angle: 0.0,
        fixed_boundary: 0,
        lock_features: 0,
        preserve_volume: 0,
    };
    for method in [
        SURFACE_SMOOTH_TAUBIN,
        SURFACE_SMOOTH_EXPLICIT,
        SURFACE_SMOOTH_IMPLICIT,
    ] {
        // SAFETY: `params` is writable.
        assert_eq!(
            // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
            unsafe { surface_smooth_params_default(method, &mut params) },
            SURFACE_OK
        );
        params.lock_features = 1;
        params.preserve_volume = 1;
        let mut report = std::mem::MaybeUninit::<SurfaceSmoothReport>::uninit();
        // SAFETY: live handle, readable params, writable report.
        let status = unsafe { surface_smooth(h, &params, report.as_mut_ptr()) };
        assert_eq!(status, SURFACE_OK, "{}", message(h));
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        let report = unsafe { report.assume_init() };
        let m = match method {
            SURFACE_SMOOTH_TAUBIN => Method::Taubin(Taubin::DEFAULT),
            SURFACE_SMOOTH_EXPLICIT => Method::Explicit(Explicit::DEFAULT),
            _ => Method::Implicit(Implicit::DEFAULT),
        };
        let options = SmoothOptions::NONE
            .with_feature_angle(40.0)
            .with_preserve_volume(true);
        let expected = s.smooth(&m, &options).unwrap();
        assert_eq!(positions(h), flat(s.positions()), "method {method}");
        assert_eq!(
            report.laplacian_applications,
            expected.laplacian_applications as u64
        );
        assert_eq!(report.solves, expected.solves as u64);
        assert_eq!(report.pinned_vertices, expected.pinned_vertices as u64);
        assert_eq!(report.volume_scaled, expected.volume_scale.is_some());
        assert_eq!(report.volume_scale, expected.volume_scale.unwrap_or(1.0));
        assert_eq!(report.status == SURFACE_SMOOTH_OK, expected.status == Status::Ok);
    }
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn a_band_pass_violation_is_refused_and_changes_nothing() {
    let (_, h) = bunny();
    let before = positions(h);
    let mut params = std::mem::MaybeUninit::<SurfaceSmoothParams>::uninit();
    // SAFETY: `params` is writable and filled on success.
    let mut params = unsafe {
        assert_eq!(
            surface_smooth_params_default(SURFACE_SMOOTH_TAUBIN, params.as_mut_ptr()),
            SURFACE_OK
        );
        params.assume_init()
    };
    params.mu = -0.4;
    // SAFETY: live handle, readable params, no report wanted.
    let status = unsafe { surface_smooth(h, &params, null_mut()) };
    assert_eq!(status, SURFACE_ERROR_BAD_PARAMETERS);
    assert!(
        message(h).contains("mu = -0.4 must be less than -lambda = -0.5"),
        "{}",
        message(h)
    );
    assert_eq!(positions(h), before);
    params.mu = -0.53;
    params.iterations = 0;
    // SAFETY: as above.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_smooth(h, &params, null_mut()) },
        SURFACE_ERROR_BAD_PARAMETERS
    );
    assert!(message(h).contains("iterations"));
    params.method = 9;
    // SAFETY: as above.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_smooth(h, &params, null_mut()) },
        SURFACE_ERROR_INVALID_ARGUMENT
    );
    assert!(message(h).contains("method 9"));
    assert_eq!(positions(h), before);
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn missing_and_malformed_files_give_a_read_status_naming_the_problem() {
    let dir = Scratch::new("capi-read");
    let missing = CString::new(dir.path("nowhere.stl").to_str().unwrap()).unwrap();
    let mut h = null_mut();
    // SAFETY: NUL-terminated path, writable handle slot.
    let status = unsafe { surface_new_from_file(missing.as_ptr(), SURFACE_FORMAT_GUESS, &mut h) };
    assert_eq!(status, SURFACE_ERROR_READ);
    assert!(h.is_null());
    assert!(message(null()).contains("nowhere.stl"), "{}", message(null()));

    let bad = dir.path("bad.stl");
    std::fs::write(&bad, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n").unwrap();
    let bad = CString::new(bad.to_str().unwrap()).unwrap();
    // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
    let status = unsafe { surface_new_from_file(bad.as_ptr(), SURFACE_FORMAT_GUESS, &mut h) };
    assert_eq!(status, SURFACE_ERROR_READ);
    assert!(message(null()).contains("line 4"), "{}", message(null()));

    // A load into a live handle that fails keeps the handle's surface.
    let (s, h) = bunny();
    // SAFETY: live handle, NUL-terminated path.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_load(h, bad.as_ptr(), SURFACE_FORMAT_ASCII) },
        SURFACE_ERROR_READ
    );
    assert!(message(h).contains("line 4"));
    assert_eq!(positions(h), flat(s.positions()));
    // SAFETY: live handle; an unknown format code.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_load(h, bad.as_ptr(), 5) },
        SURFACE_ERROR_INVALID_ARGUMENT
    );
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn a_null_handle_or_pointer_is_a_status_never_a_crash() {
    let mut x = 0.0;
    let mut n = 0;
    let p = [0.0; 3];
    // SAFETY: every call is given a null handle, which the ABI refuses.
    unsafe {
        assert_eq!(surface_volume(null(), &mut x), SURFACE_ERROR_NULL_POINTER);
        assert_eq!(surface_facet_count(null(), &mut n), SURFACE_ERROR_NULL_POINTER);
        assert_eq!(
            surface_distance(null(), p.as_ptr(), &mut x),
            SURFACE_ERROR_NULL_POINTER
        );
        assert_eq!(
            surface_smooth(null_mut(), null(), null_mut()),
            SURFACE_ERROR_NULL_POINTER
        );
        assert_eq!(
            surface_save(null(), c"x.stl".as_ptr(), 1),
            SURFACE_ERROR_NULL_POINTER
        );
        surface_free(null_mut());
    }
    assert_eq!(message(null()), "the surface handle is a null pointer");
    let (_, h) = bunny();
    // SAFETY: a live handle with null outputs, which the ABI refuses.
    unsafe {
        assert_eq!(surface_volume(h, null_mut()), SURFACE_ERROR_NULL_POINTER);
        assert_eq!(surface_distance(h, null(), &mut x), SURFACE_ERROR_NULL_POINTER);
        assert_eq!(
            surface_distances(h, null(), 4, &mut x),
            SURFACE_ERROR_NULL_POINTER
        );
        assert_eq!(surface_load(h, null(), 0), SURFACE_ERROR_NULL_POINTER);
    }
    assert!(message(h).contains("null pointer"), "{}", message(h));
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn one_point_and_array_queries_are_the_facades() {
    let (s, h) = bunny();
    let points = probes(&s, 500);
    let n = points.len();
    let xyz = flat(&points);
    let (mut d, mut sd, mut w) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut cp, mut cf, mut cd) = (vec![0.0; 3 * n], vec![0usize; n], vec![0.0; n]);
    let mut inside = vec![false; n];
    // SAFETY: live handle; every array holds what its count says.
    unsafe {
        assert_eq!(surface_distances(h, xyz.as_ptr(), n, d.as_mut_ptr()), SURFACE_OK);
        assert_eq!(
            surface_signed_distances(h, xyz.as_ptr(), n, sd.as_mut_ptr()),
            SURFACE_OK
        );
        assert_eq!(
            surface_winding_numbers(h, xyz.as_ptr(), n, w.as_mut_ptr()),
            SURFACE_OK
        );
        assert_eq!(
            surface_contains(h, xyz.as_ptr(), n, inside.as_mut_ptr()),
            SURFACE_OK
        );
        let status = surface_closest_points(
            h,
            xyz.as_ptr(),
            n,
            cp.as_mut_ptr(),
            cf.as_mut_ptr(),
            cd.as_mut_ptr(),
        );
        assert_eq!(status, SURFACE_OK);
    }
    assert_eq!(sd, s.signed_distances(&points, &SignOptions::AUTO).unwrap());
    assert_eq!(w, s.winding_numbers(&points, WindingAccuracy::FAST));
    for (i, &p) in points.iter().enumerate() {
        let (mut one_d, mut one_sd, mut one_w, mut one_in) = (0.0, 0.0, 0.0, false);
        let (mut one_p, mut one_f, mut one_cd) = ([0.0; 3], 0usize, 0.0);
        // SAFETY: live handle, three readable doubles, writable outputs.
        unsafe {
            let q = p.to_array();
            assert_eq!(surface_distance(h, q.as_ptr(), &mut one_d), SURFACE_OK);
            assert_eq!(surface_signed_distance(h, q.as_ptr(), &mut one_sd), SURFACE_OK);
            assert_eq!(surface_winding_number(h, q.as_ptr(), &mut one_w), SURFACE_OK);
            assert_eq!(surface_is_inside(h, q.as_ptr(), &mut one_in), SURFACE_OK);
            let status = surface_closest_point(h, q.as_ptr(), one_p.as_mut_ptr(), &mut one_f, &mut one_cd);
            assert_eq!(status, SURFACE_OK);
        }
        let c = s.closest_point(p).unwrap();
        assert_eq!((one_d, d[i]), (c.distance, c.distance), "point {i}");
        assert_eq!(one_sd, sd[i]);
        assert_eq!((one_w, one_in), (w[i], inside[i]));
        assert_eq!(inside[i], s.is_inside(p));
        assert_eq!(
            (DVec3::from(one_p), one_f, one_cd),
            (c.point, c.facet, c.distance)
        );
        assert_eq!((&cp[3 * i..3 * i + 3], cf[i], cd[i]), (&one_p[..], one_f, one_cd));
    }
    // A point that is not finite is refused with its index, and nothing written.
    let mut bad = xyz.to_vec();
    bad[3 * 7 + 1] = f64::NAN;
    let mut out = vec![-1.0; n];
    // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
    let status = unsafe { surface_signed_distances(h, bad.as_ptr(), n, out.as_mut_ptr()) };
    assert_eq!(status, SURFACE_ERROR_INVALID_ARGUMENT);
    assert!(message(h).contains("query point 7"));
    assert!(out.iter().all(|&o| o == -1.0));
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn outputs_may_overlap_the_points_and_may_be_uninitialised() {
    let (s, h) = bunny();
    let points = probes(&s, 300);
    let n = points.len();
    let expected: Vec<f64> = flat(
        &points
            .iter()
            .map(|&p| s.closest_point(p).unwrap().point)
            .collect::<Vec<_>>(),
    );
    let mut xyz = flat(&points);
    // SAFETY: the handle is live (made here, not yet freed) and `xyz` holds 3n
    // doubles, read before the closest points are written over them.
    let (input, output) = (xyz.as_ptr(), xyz.as_mut_ptr());
    // SAFETY: as the comment above says: one buffer, read whole before it is written.
    let status = unsafe { surface_closest_points(h, input, n, output, null_mut(), null_mut()) };
    assert_eq!(status, SURFACE_OK);
    assert_eq!(xyz, expected);
    // Distances written over the first n doubles of the points they came from.
    let mut xyz = flat(&points);
    let want = s.distances(&points).unwrap();
    // SAFETY: as above; the n results fit in the 3n doubles.
    let status = unsafe { surface_distances(h, xyz.as_ptr(), n, xyz.as_mut_ptr()) };
    assert_eq!(status, SURFACE_OK);
    assert_eq!(&xyz[..n], &want[..]);
    // An output buffer never initialised.
    let mut raw: Vec<std::mem::MaybeUninit<f64>> = Vec::with_capacity(n);
    let xyz = flat(&points);
    // SAFETY: `raw` has room for n doubles, written by the call before `set_len`.
    unsafe {
        assert_eq!(
            surface_winding_numbers(h, xyz.as_ptr(), n, raw.as_mut_ptr().cast()),
            SURFACE_OK
        );
        raw.set_len(n);
    }
    // SAFETY: every slot was written by the call.
    let got: Vec<f64> = raw.into_iter().map(|w| unsafe { w.assume_init() }).collect();
    assert_eq!(got, s.winding_numbers(&points, WindingAccuracy::FAST));
    // A count whose bytes pass the address space is refused, not read.
    let mut d = 0.0;
    // SAFETY: the ABI refuses the count before it makes any slice.
    let status = unsafe { surface_distances(h, xyz.as_ptr(), usize::MAX / 3, &mut d) };
    assert_eq!(status, SURFACE_ERROR_INVALID_ARGUMENT);
    assert!(message(h).contains("do not fit in memory"), "{}", message(h));
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn queries_from_several_threads_share_one_handle() {
    let (s, h) = bunny();
    let points = probes(&s, 2000);
    let expected = s.signed_distances(&points, &SignOptions::AUTO).unwrap();
    let shared = h as usize;
    std::thread::scope(|scope| {
        for t in 0..4 {
            let (points, expected) = (&points, &expected);
            scope.spawn(move || {
                let h = shared as *const SurfaceHandle;
                for (i, p) in points.iter().enumerate().skip(t).step_by(4) {
                    let mut d = 0.0;
                    // SAFETY: the handle lives until the scope ends; queries share it.
                    let status = unsafe { surface_signed_distance(h, p.to_array().as_ptr(), &mut d) };
                    assert_eq!((status, d), (SURFACE_OK, expected[i]));
                }
            });
        }
    });
    // SAFETY: made above, freed once, after every thread ended.
    unsafe { surface_free(h) };
}

#[test]
fn positions_in_and_out_keep_the_numbering_and_refusals_change_nothing() {
    let (s, h) = bunny();
    let moved: Vec<f64> = s.positions().iter().flat_map(|p| (*p * 2.0).to_array()).collect();
    let n = s.vertex_count();
    // SAFETY: live handle, 3n readable doubles.
    assert_eq!(unsafe { surface_set_positions(h, moved.as_ptr(), n) }, SURFACE_OK);
    assert_eq!(positions(h), moved);
    let mut volume = 0.0;
    // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
    assert_eq!(unsafe { surface_volume(h, &mut volume) }, SURFACE_OK);
    assert!((volume / s.volume() - 8.0).abs() < 1e-12);
    let mut wrong = moved.clone();
    wrong[4] = f64::INFINITY;
    // SAFETY: as above.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_set_positions(h, wrong.as_ptr(), n) },
        SURFACE_ERROR_MESH
    );
    // SAFETY: as above (fewer vertices than the surface has).
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_set_positions(h, moved.as_ptr(), n - 1) },
        SURFACE_ERROR_MESH
    );
    assert_eq!(positions(h), moved);

    let mut copy = null_mut();
    // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
    assert_eq!(unsafe { surface_clone(h, &mut copy) }, SURFACE_OK);
    // SAFETY: `h` is freed once; the copy lives on.
    unsafe { surface_free(h) };
    assert_eq!(positions(copy), moved);
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(copy) };
}

#[test]
fn curvature_is_the_facades_with_its_undefined_vertices_flagged() {
    let (s, h) = bunny();
    let n = s.vertex_count();
    let (mut values, mut defined) = (vec![0.0; n], vec![false; n]);
    // SAFETY: n doubles and n flags.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_mean_curvature(h, values.as_mut_ptr(), defined.as_mut_ptr(), n) },
        SURFACE_OK
    );
    for (i, c) in s.mean_curvature(&CurvatureOptions::DEFAULT).iter().enumerate() {
        assert_eq!(defined[i], c.is_some());
        assert_eq!(values[i].to_bits(), c.unwrap_or(f64::NAN).to_bits());
    }
    // SAFETY: n doubles; no flags wanted.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_gaussian_curvature(h, values.as_mut_ptr(), null_mut(), n) },
        SURFACE_OK
    );
    let gaussian = s.gaussian_curvature(&CurvatureOptions::DEFAULT);
    assert!(
        values
            .iter()
            .zip(&gaussian)
            .all(|(v, g)| v.to_bits() == g.unwrap_or(f64::NAN).to_bits())
    );
    // SAFETY: a wrong count is refused before anything is written.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_mean_curvature(h, values.as_mut_ptr(), null_mut(), n + 1) },
        SURFACE_ERROR_INVALID_ARGUMENT
    );
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn saves_are_atomic_and_round_trip() {
    let (s, h) = bunny();
    let dir = Scratch::new("capi-save");
    for format in [SURFACE_FORMAT_BINARY, SURFACE_FORMAT_ASCII] {
        let path = dir.path(&format!("out{format}.stl"));
        let c = CString::new(path.to_str().unwrap()).unwrap();
        // SAFETY: live handle, NUL-terminated path.
        assert_eq!(
            // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
            unsafe { surface_save(h, c.as_ptr(), format) },
            SURFACE_OK,
            "{}",
            message(h)
        );
        let again = Surface::load_from_file(&path).unwrap();
        assert_eq!(again.positions(), s.positions());
    }
    let inside_missing = dir.path("no/such/folder/out.stl");
    let c = CString::new(inside_missing.to_str().unwrap()).unwrap();
    // SAFETY: as above.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_save(h, c.as_ptr(), SURFACE_FORMAT_BINARY) },
        SURFACE_ERROR_WRITE
    );
    assert!(message(h).contains("out.stl"), "{}", message(h));
    // SAFETY: a save needs an explicit format.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_save(h, c.as_ptr(), SURFACE_FORMAT_GUESS) },
        SURFACE_ERROR_INVALID_ARGUMENT
    );
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}

#[test]
fn an_empty_surface_answers_counts_and_refuses_distances() {
    let mut h = null_mut();
    // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
    assert_eq!(unsafe { surface_new(&mut h) }, SURFACE_OK);
    let (mut n, mut d) = (7, 0.0);
    let mut c = [0.0; 3];
    // SAFETY: live handle and writable outputs.
    unsafe {
        assert_eq!(surface_facet_count(h, &mut n), SURFACE_OK);
        assert_eq!(n, 0);
        assert_eq!(surface_distance(h, c.as_ptr(), &mut d), SURFACE_ERROR_EMPTY);
        assert_eq!(surface_centroid(h, c.as_mut_ptr()), SURFACE_ERROR_EMPTY);
        assert_eq!(surface_smooth(h, null(), null_mut()), SURFACE_ERROR_EMPTY);
        surface_free(h);
    }
}

#[test]
fn a_long_message_is_truncated_to_the_buffer_and_its_length_told() {
    let (_, h) = bunny();
    let mut params = std::mem::MaybeUninit::<SurfaceSmoothParams>::uninit();
    // SAFETY: writable, filled on success; then a refused run on a live handle.
    unsafe {
        assert_eq!(surface_smooth_params_default(1, params.as_mut_ptr()), SURFACE_OK);
        let mut params = params.assume_init();
        params.lambda = 2.0;
        assert_eq!(
            surface_smooth(h, &params, null_mut()),
            SURFACE_ERROR_BAD_PARAMETERS
        );
    }
    let whole = message(h);
    let mut small = [1 as c_char; 8];
    let mut length = 0;
    // SAFETY: `small` holds 8 bytes.
    assert_eq!(
        // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
        unsafe { surface_last_error(h, small.as_mut_ptr(), 8, &mut length) },
        SURFACE_OK
    );
    assert_eq!(length, whole.len());
    // SAFETY: NUL-terminated within the 8 bytes.
    let cut = unsafe { CStr::from_ptr(small.as_ptr()) }.to_str().unwrap();
    assert_eq!(cut, &whole[..7]);
    // SAFETY: the handle was made in this test and is freed once, never used after.
    unsafe { surface_free(h) };
}
