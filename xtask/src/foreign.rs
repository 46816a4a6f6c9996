//! `cargo xtask fortran` and `cargo xtask c-examples`: the programs under
//! `bindings/` built the way their users build them and run on the bundled
//! bunny, with every figure they print checked against the same calls
//! through the Rust facade.
//!
//! - `fortran`: configures and builds the CMake project `bindings/fortran`
//!   with gfortran (which runs cargo for `libsurface_capi.a`) into
//!   `target/fortran`, then runs the four examples and the error test.
//! - `c-examples`: builds `libsurface_capi.a`, compiles the C example and
//!   the C error test with `cc` against `bindings/c/surface.h` (the header
//!   also compiled as C++), and runs them.
//!
//! A printed figure passes when the number printed, read back, is the
//! facade's value: volumes and areas agree to the last digit printed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use surface::Surface;
use surface::bvh::SignOptions;
use surface::core::StlFormat;
use surface::glam::DVec3;
use surface::smooth::{Explicit, Method, SmoothOptions, Taubin};

/// The fixture every program runs on.
const BUNNY: &str = "fixtures/bunny-noisy.stl";

/// Runs `program` with `args`, echoing its output; fails unless it exits 0.
fn run(program: &Path, args: &[&str]) -> Result<String, String> {
    let out = Command::new(program)
        .args(args)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", program.display()))?;
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    println!("$ {} {}\n{stdout}", program.display(), args.join(" "));
    if !out.status.success() {
        return Err(format!(
            "{} failed ({}): {}",
            program.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(stdout)
}

/// Runs a tool (cmake, cc) and fails with its output unless it exits 0.
fn tool(name: &str, args: &[&str], root: &Path) -> Result<(), String> {
    let out = Command::new(name)
        .args(args)
        .current_dir(root)
        .output()
        .map_err(|e| {
            format!("cannot run {name} ({e}); install it (Debian: apt-get install gfortran cmake)")
        })?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{name} {} failed:\n{}{}",
            args.join(" "),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// The printed lines `label value` as label → value text (the last word).
fn figures(output: &str) -> BTreeMap<String, String> {
    output
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            let (label, value) = l.rsplit_once(' ')?;
            Some((label.trim().to_string(), value.to_string()))
        })
        .collect()
}

/// Checks the figures of `program` named in `expected` against it.
struct Checks<'a> {
    program: &'a str,
    printed: BTreeMap<String, String>,
    wrong: Vec<String>,
}

impl<'a> Checks<'a> {
    fn new(program: &'a str, output: &str) -> Self {
        Self {
            program,
            printed: figures(output),
            wrong: Vec::new(),
        }
    }

    fn text(&mut self, label: &str) -> Option<String> {
        let found = self.printed.get(label).cloned();
        if found.is_none() {
            self.wrong
                .push(format!("{}: no line `{label} ...`", self.program));
        }
        found
    }

    /// The printed number is `want` once read back.
    fn real(&mut self, label: &str, want: f64) {
        if let Some(text) = self.text(label) {
            match text.parse::<f64>() {
                Ok(got) if got == want => {}
                _ => self.wrong.push(format!(
                    "{}: {label} printed {text}, the facade gives {want:.16e}",
                    self.program
                )),
            }
        }
    }

    /// The printed word is `want`.
    fn word(&mut self, label: &str, want: &str) {
        if let Some(text) = self.text(label)
            && text != want
        {
            self.wrong.push(format!(
                "{}: {label} printed {text}, expected {want}",
                self.program
            ));
        }
    }

    fn finish(self) -> Result<(), String> {
        if self.wrong.is_empty() {
            println!("{}: every figure is the facade's", self.program);
            Ok(())
        } else {
            Err(self.wrong.join("\n"))
        }
    }
}

/// The bunny through the facade.
fn bunny(root: &Path) -> Result<Surface, String> {
    Surface::load_from_file(root.join(BUNNY)).map_err(|e| format!("{BUNNY}: {e}"))
}

/// Smooths `s` with `method`, failing with the facade's error.
fn smoothed(mut s: Surface, method: Method) -> Result<Surface, String> {
    s.smooth(&method, &SmoothOptions::NONE)
        .map_err(|e| e.to_string())?;
    Ok(s)
}

fn check_taubin(root: &Path, output: &str) -> Result<(), String> {
    let before = bunny(root)?;
    let mut c = Checks::new("taubin_bunny", output);
    c.word("facets", &before.facet_count().to_string());
    c.word("vertices", &before.vertex_count().to_string());
    c.real("volume before", before.volume());
    c.real("area before", before.area());
    let after = smoothed(before, Method::Taubin(Taubin::DEFAULT))?;
    c.real("volume after", after.volume());
    c.real("area after", after.area());
    c.finish()
}

fn check_explicit(root: &Path, output: &str, saved: &Path) -> Result<(), String> {
    let before = bunny(root)?;
    let mut c = Checks::new("explicit_save", output);
    c.real("volume before", before.volume());
    c.real("area before", before.area());
    let after = smoothed(before, Method::Explicit(Explicit::new(0.5, 1)))?;
    c.real("volume after", after.volume());
    c.real("area after", after.area());
    let mut bytes = Vec::new();
    after
        .save_to_writer(&mut bytes, StlFormat::Binary)
        .map_err(|e| e.to_string())?;
    let file = std::fs::read(saved).map_err(|e| format!("{}: {e}", saved.display()))?;
    if file != bytes {
        c.wrong.push(format!(
            "explicit_save: {} differs from the facade's save",
            saved.display()
        ));
    }
    c.finish()
}

fn check_custom(root: &Path, output: &str) -> Result<(), String> {
    let before = bunny(root)?;
    let mut c = Checks::new("custom_parameters", output);
    c.real("volume before", before.volume());
    c.real("area before", before.area());
    let after = smoothed(before, Method::Taubin(Taubin::new(0.7, -0.75, 10)))?;
    c.real("volume after", after.volume());
    c.real("area after", after.area());
    c.word("status lambda 0.7 mu -0.75", "0");
    c.word("status lambda 0.5 mu -0.4", "1");
    c.word("unchanged", "yes");
    c.finish()
}

/// The cell centres of `immersed_boundary.f90`'s block, in its order, by
/// the same arithmetic.
fn cell_centres(s: &Surface, n: [u32; 3]) -> Vec<DVec3> {
    let b = s.bounding_box().expect("the bunny has facets");
    let origin = b.min - 0.1 * (b.max - b.min);
    let spacing = 1.2 * (b.max - b.min) / DVec3::new(n[0].into(), n[1].into(), n[2].into());
    let mut centres = Vec::new();
    for k in 1..=n[2] {
        for j in 1..=n[1] {
            for i in 1..=n[0] {
                let index = DVec3::new(i.into(), j.into(), k.into());
                centres.push(origin + (index - 0.5) * spacing);
            }
        }
    }
    centres
}

fn check_immersed(root: &Path, output: &str) -> Result<(), String> {
    let s = bunny(root)?;
    let n = [24, 24, 24];
    let centres = cell_centres(&s, n);
    let d = s
        .signed_distances(&centres, &SignOptions::AUTO)
        .map_err(|e| e.to_string())?;
    let b = s.bounding_box().expect("the bunny has facets");
    let spacing = 1.2 * (b.max - b.min) / DVec3::new(24.0, 24.0, 24.0);
    let half_diagonal = 0.5 * spacing.length();
    let mut c = Checks::new("immersed_boundary", output);
    c.word("cells", &d.len().to_string());
    c.word("solid cells", &d.iter().filter(|&&x| x < 0.0).count().to_string());
    c.word(
        "cut cells",
        &d.iter().filter(|x| x.abs() <= half_diagonal).count().to_string(),
    );
    c.real("min distance", d.iter().copied().fold(f64::INFINITY, f64::min));
    c.real(
        "max distance",
        d.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    c.real("distance sum", d.iter().fold(0.0, |sum, x| sum + x));
    c.finish()
}

/// The error tests print `N failure(s)` last and exit 0 only for none.
fn check_errors(program: &str, output: &str) -> Result<(), String> {
    if output.lines().last().map(str::trim) == Some("0 failure(s)") {
        println!("{program}: every error path gave its status and message");
        Ok(())
    } else {
        Err(format!("{program}: some error path failed"))
    }
}

pub(crate) fn fortran(root: &Path) -> Result<(), String> {
    let build = root.join("target/fortran");
    let build_dir = build.to_str().ok_or("the target folder is not UTF-8")?;
    tool(
        "cmake",
        &[
            "-S",
            "bindings/fortran",
            "-B",
            build_dir,
            "-DCMAKE_BUILD_TYPE=Release",
            "-DSURFACE_FORTRAN_EXAMPLES=ON",
        ],
        root,
    )?;
    tool("cmake", &["--build", build_dir], root)?;
    let bunny_path = root.join(BUNNY);
    let bunny = bunny_path.to_str().ok_or("the fixture path is not UTF-8")?;
    let scratch = build.join("scratch");
    std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    let saved = scratch.join("explicit.stl");
    let saved_text = saved.to_str().ok_or("the scratch path is not UTF-8")?;
    let scratch_text = scratch.to_str().ok_or("the scratch path is not UTF-8")?;

    check_taubin(root, &run(&build.join("taubin_bunny"), &[bunny])?)?;
    check_explicit(
        root,
        &run(&build.join("explicit_save"), &[bunny, saved_text])?,
        &saved,
    )?;
    check_custom(root, &run(&build.join("custom_parameters"), &[bunny])?)?;
    check_immersed(root, &run(&build.join("immersed_boundary"), &[bunny])?)?;
    check_errors("errors.f90", &run(&build.join("errors"), &[bunny, scratch_text])?)?;
    println!("fortran: 4 examples and the error test built with CMake, run and checked");
    Ok(())
}

/// What a Rust static library needs from the system on Linux (rustc's
/// `--print native-static-libs`).
const NATIVE_LIBS: &[&str] = &["-lgcc_s", "-lutil", "-lrt", "-lpthread", "-lm", "-ldl", "-lc"];

fn compile_c(root: &Path, source: &str, out: &Path, library: &Path) -> Result<(), String> {
    let out_text = out.to_str().ok_or("the target folder is not UTF-8")?;
    let library_text = library.to_str().ok_or("the target folder is not UTF-8")?;
    let mut args = vec![
        "-std=c11",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
        "-O2",
        "-I",
        "bindings/c",
        source,
        "-o",
        out_text,
        library_text,
    ];
    args.extend(NATIVE_LIBS);
    tool("cc", &args, root)
}

pub(crate) fn c_examples(root: &Path) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    tool(
        &cargo,
        &["build", "--release", "--locked", "-p", "surface-capi"],
        root,
    )?;
    let library: PathBuf = root.join("target/release/libsurface_capi.a");
    let build = root.join("target/c");
    std::fs::create_dir_all(&build).map_err(|e| format!("{}: {e}", build.display()))?;
    // The header as C++ too: its `extern "C"` guards and types must compile there.
    tool(
        "c++",
        &[
            "-x",
            "c++",
            "-std=c++17",
            "-fsyntax-only",
            "-Wall",
            "-Werror",
            "bindings/c/surface.h",
        ],
        root,
    )?;
    compile_c(
        root,
        "bindings/c/examples/bunny.c",
        &build.join("bunny"),
        &library,
    )?;
    compile_c(root, "bindings/c/tests/errors.c", &build.join("errors"), &library)?;

    let bunny_path = root.join(BUNNY);
    let bunny_text = bunny_path.to_str().ok_or("the fixture path is not UTF-8")?;
    let output = run(&build.join("bunny"), &[bunny_text])?;
    let before = bunny(root)?;
    let mut c = Checks::new("bunny.c", &output);
    c.word("facets", &before.facet_count().to_string());
    c.word("vertices", &before.vertex_count().to_string());
    c.word("laplacian applications", "10");
    let (v0, a0) = (before.volume(), before.area());
    let after = smoothed(before, Method::Taubin(Taubin::DEFAULT))?;
    // `%.15e` prints 16 significant digits: compare at that many.
    let printed = |x: f64| format!("{x:.15e}");
    for (label, want) in [
        ("before volume", v0),
        ("before area", a0),
        ("after volume", after.volume()),
        ("after area", after.area()),
    ] {
        if let Some(text) = c.text(label) {
            let got = text.parse::<f64>().map(printed).unwrap_or_default();
            if got != printed(want) {
                c.wrong.push(format!(
                    "bunny.c: {label} printed {text}, the facade gives {}",
                    printed(want)
                ));
            }
        }
    }
    c.finish()?;
    let scratch = build.join("scratch");
    std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    let scratch_text = scratch.to_str().ok_or("the scratch path is not UTF-8")?;
    check_errors(
        "errors.c",
        &run(&build.join("errors"), &[bunny_text, scratch_text])?,
    )?;
    println!(
        "c-examples: the header compiles as C and C++; the example and the error test ran and were checked"
    );
    Ok(())
}
