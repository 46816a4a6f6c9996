//! Project chores, run as `cargo xtask <command>`.
//!
//! - `check-deps`: the dependency direction of ARCHITECTURE.md holds
//!   (core ← bvh, core ← smooth, {core, bvh, smooth} ← surface ← {cli, capi}), read
//!   from `cargo tree`, normal dependencies only.
//! - `make-doc-images [--check]`: writes `fixtures/bunny-noisy.stl` and the
//!   figures of `docs/images/` (noisy bunny, Taubin, explicit, implicit, the
//!   transfer functions); with `--check`,
//!   fails when the committed files differ from what would be written.
//! - `docs-check`: every command the docs show runs, and the docs name every
//!   option of the command; see [`docs`].
//! - `tidy`: the conventions the compiler does not check (`SAFETY:` comments,
//!   `# Safety` sections, file lengths, no timings in rustdoc); see [`tidy`].
//! - `whole-process --meshes DIR --python PYTHON`: whole commands timed beside
//!   trimesh, Open3D and pymeshlab doing the same jobs; see [`whole`].
//! - `bindings [--check]`: writes (or checks) `bindings/c/surface.h`, the C
//!   header of surface-capi, with cbindgen; see [`bindings`].
//! - `fortran`, `c-examples`: the Fortran module's examples (through CMake)
//!   and the C programs built, run and checked against the facade; see
//!   [`foreign`].

mod bindings;
mod docs;
mod foreign;
mod noise;
mod plot;
mod render;
mod reshape_figures;
mod tidy;
mod whole;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use surface::core::{Mesh, ReadOptions, StlFormat, WeldOptions, read_stl, read_stl_bytes};
use surface::smooth::{CurvatureOptions, Explicit, Implicit, Method, SmoothOptions, Taubin, smooth};

/// For each crate, the packages that must not appear among its normal dependencies.
const FORBIDDEN: &[(&str, &[&str])] = &[
    (
        "surface-core",
        &[
            "obvhs",
            "faer",
            "surface-bvh",
            "surface-smooth",
            "surface-remesh",
            "surface",
            "surface-cli",
            "surface-capi",
        ],
    ),
    (
        "surface-bvh",
        &[
            "faer",
            "surface-smooth",
            "surface-remesh",
            "surface",
            "surface-cli",
            "surface-capi",
        ],
    ),
    (
        "surface-smooth",
        &[
            "obvhs",
            "surface-bvh",
            "surface-remesh",
            "surface",
            "surface-cli",
            "surface-capi",
        ],
    ),
    (
        "surface-remesh",
        &["faer", "surface-smooth", "surface", "surface-cli", "surface-capi"],
    ),
    ("surface", &["surface-cli", "surface-capi"]),
    ("surface-capi", &["surface-cli"]),
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("check-deps") => check_deps(),
        Some("make-doc-images") => make_doc_images(args.iter().any(|a| a == "--check")),
        Some("tidy") => tidy::tidy(&root()),
        Some("docs-check") => docs::docs_check(&root()),
        Some("whole-process") => whole::whole_process(&root(), &args[1..]),
        Some("fortran") => foreign::fortran(&root()),
        Some("c-examples") => foreign::c_examples(&root()),
        Some("bindings") => bindings::bindings(&root(), args.iter().any(|a| a == "--check")),
        _ => Err(
            "usage: cargo xtask check-deps | make-doc-images [--check] | tidy | docs-check | whole-process --meshes DIR --python PYTHON [--rounds N] [--level L] | bindings [--check] | fortran | c-examples"
                .to_string(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The package names in the normal-dependency tree of `krate` (itself excluded).
fn dependencies(krate: &str) -> Result<Vec<String>, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "tree",
            "--package",
            krate,
            "--edges",
            "normal",
            "--prefix",
            "none",
            "--format",
            "{p}",
        ])
        .output()
        .map_err(|e| format!("cannot run cargo tree: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo tree -p {krate} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .skip(1)
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect())
}

fn check_deps() -> Result<(), String> {
    let mut broken = Vec::new();
    for (krate, forbidden) in FORBIDDEN {
        let deps = dependencies(krate)?;
        for f in *forbidden {
            if deps.iter().any(|d| d == f) {
                broken.push(format!("{krate} depends on {f}"));
            }
        }
        println!("check-deps: {krate}: {} dependencies, none forbidden", deps.len());
    }
    if broken.is_empty() {
        Ok(())
    } else {
        Err(format!("dependency direction broken: {}", broken.join("; ")))
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// The seed of the doc figures' noise.
const SEED: u64 = 2026;
/// The noise amplitude, relative to the bounding-box diagonal.
const NOISE: f64 = 0.01;

/// The noisy bunny as its STL bytes (`f32`, as every reader will see it).
fn noisy_bunny(clean: &Mesh) -> Result<Vec<u8>, String> {
    let diagonal = surface::core::Aabb::of_points(clean.positions())
        .ok_or("empty bunny")?
        .diagonal();
    let mut noise = noise::Noise::new(SEED);
    let positions: Vec<_> = clean
        .positions()
        .iter()
        .map(|&p| {
            let d = noise.direction();
            p + d * (noise.gaussian() * NOISE * diagonal)
        })
        .collect();
    let noisy = Mesh::from_indexed(positions, clean.facets().to_vec()).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    let name = format!("bunny with 1% Gaussian noise, seed {SEED}");
    surface::core::stl::write_stl_to(&mut bytes, &name, noisy.pool().iter_facets(), StlFormat::Binary)
        .map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// The clean bunny coloured by mean curvature (mixed Voronoi areas), blue
/// → white → red over the 5th..95th percentiles, as `surface curvature`'s
/// PLY colours it; each facet takes the mean of its vertices' values, and
/// a facet with a vertex without a value is grey.
fn curvature_figure(clean: &Mesh) -> Vec<u8> {
    let h = surface::smooth::mean_curvature(clean, &CurvatureOptions::DEFAULT);
    let mut known: Vec<f64> = h.iter().flatten().copied().collect();
    known.sort_by(f64::total_cmp);
    let at = |q: f64| known[((known.len() as f64 - 1.0) * q) as usize];
    let (lo, hi) = (at(0.05), at(0.95));
    let colour = |i: usize| {
        let f = clean.facets()[i];
        let values: Option<Vec<f64>> = f.iter().map(|&v| h[v as usize]).collect();
        let Some(values) = values else {
            return [0.6, 0.6, 0.6];
        };
        let t = ((values.iter().sum::<f64>() / 3.0 - lo) / (hi - lo)).clamp(0.0, 1.0);
        if t < 0.5 {
            [2.0 * t, 2.0 * t, 1.0]
        } else {
            [1.0, 2.0 - 2.0 * t, 2.0 - 2.0 * t]
        }
    };
    let view = render::View::framing(clean, 0.45, 420, 420);
    render::png(view.width, view.height, &view.render_coloured(clean, &colour))
}

/// A file the xtask writes: its path in the workspace and its bytes.
type Figure = (String, Vec<u8>);

/// The corpus's CAD cube (`fossil-cube-04.stl`, 3,072 facets) after 20
/// Taubin pairs, the filter alone, without and with a 40° feature lock;
/// `None` when the shared corpus is not there.
fn cad_figures(root: &Path) -> Result<Option<Vec<Figure>>, String> {
    let corpus =
        std::env::var_os("SURFACE_CORPUS").map_or_else(|| root.join("../shared/corpus"), PathBuf::from);
    let path = corpus.join("meshes/fossil-cube-04.stl");
    if !path.exists() {
        return Ok(None);
    }
    let stl = read_stl(&path, ReadOptions::STRICT).map_err(|e| e.to_string())?;
    let cube = Mesh::from_stl(&stl, &WeldOptions::EXACT).map_err(|e| e.to_string())?;
    let method = Method::Taubin(Taubin::new(0.5, -0.53, 20));
    let view = render::View::framing_tilted(&cube, 0.6, 0.5, 320, 320);
    let mut out = Vec::new();
    for (name, options) in [
        ("cad-taubin", SmoothOptions::NONE),
        ("cad-feature-angle", SmoothOptions::NONE.with_feature_angle(40.0)),
    ] {
        let (p, _) = smooth(&cube, &method, &options).map_err(|e| e.to_string())?;
        let m = Mesh::from_indexed(p, cube.facets().to_vec()).map_err(|e| e.to_string())?;
        out.push((
            format!("docs/images/{name}.png"),
            render::png(view.width, view.height, &view.render(&m, [0.62, 0.70, 0.82])),
        ));
    }
    Ok(Some(out))
}

fn make_doc_images(check: bool) -> Result<(), String> {
    let root = root();
    let stl = read_stl(root.join("fixtures/bunny.stl"), ReadOptions::STRICT).map_err(|e| e.to_string())?;
    let clean = Mesh::from_stl(&stl, &WeldOptions::EXACT).map_err(|e| e.to_string())?;
    let noisy_bytes = noisy_bunny(&clean)?;
    let noisy_stl = read_stl_bytes(&noisy_bytes, ReadOptions::STRICT).map_err(|e| e.to_string())?;
    let noisy = Mesh::from_stl(&noisy_stl, &WeldOptions::EXACT).map_err(|e| e.to_string())?;
    let taubin = Method::Taubin(Taubin::DEFAULT);
    let explicit = Method::Explicit(Explicit::new(0.5, taubin.laplacian_applications() as u32));
    let mut figures = vec![("fixtures/bunny-noisy.stl".to_string(), noisy_bytes)];
    let view = render::View::framing(&noisy, 0.45, 420, 420);
    let colour = [0.86, 0.72, 0.55];
    figures.push((
        "docs/images/bunny-noisy.png".into(),
        render::png(view.width, view.height, &view.render(&noisy, colour)),
    ));
    println!(
        "noisy:    volume {:.6}, area {:.6}",
        noisy.measures().volume,
        noisy.measures().area
    );
    let implicit = Method::Implicit(Implicit::DEFAULT);
    for (name, method) in [("taubin", taubin), ("explicit", explicit), ("implicit", implicit)] {
        let (p, report) = smooth(&noisy, &method, &SmoothOptions::NONE).map_err(|e| e.to_string())?;
        let m = Mesh::from_indexed(p, noisy.facets().to_vec()).map_err(|e| e.to_string())?;
        let (v0, a0) = (noisy.measures().volume, noisy.measures().area);
        let (v, a) = (m.measures().volume, m.measures().area);
        println!(
            "{name:9} volume {v:.6} ({:+.3}%), area {a:.6} ({:+.3}%), {} applications, {}",
            100.0 * (v - v0) / v0,
            100.0 * (a - a0) / a0,
            report.laplacian_applications,
            report.status.as_str()
        );
        figures.push((
            format!("docs/images/bunny-{name}.png"),
            render::png(view.width, view.height, &view.render(&m, colour)),
        ));
    }
    figures.push(("docs/images/transfer.svg".into(), plot::transfer_svg()));
    match cad_figures(&root)? {
        Some(cad) => figures.extend(cad),
        None => println!("no corpus at ../shared/corpus (or SURFACE_CORPUS): the CAD figures are skipped"),
    }
    figures.push(("docs/images/bunny-curvature.png".into(), curvature_figure(&clean)));
    let corpus =
        std::env::var_os("SURFACE_CORPUS").map_or_else(|| root.join("../shared/corpus"), PathBuf::from);
    figures.extend(reshape_figures::figures(&corpus, &clean)?);
    let mut stale = Vec::new();
    for (path, bytes) in &figures {
        let full = root.join(path);
        if check {
            if std::fs::read(&full).ok().as_deref() != Some(bytes.as_slice()) {
                stale.push(path.clone());
            }
        } else {
            if let Some(dir) = full.parent() {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            std::fs::write(&full, bytes).map_err(|e| format!("{}: {e}", full.display()))?;
            println!("wrote {path} ({} bytes)", bytes.len());
        }
    }
    if stale.is_empty() {
        if check {
            println!("make-doc-images --check: {} files up to date", figures.len());
        }
        Ok(())
    } else {
        Err(format!(
            "stale (run `cargo xtask make-doc-images`): {}",
            stale.join(", ")
        ))
    }
}
