//! `cargo xtask whole-process`: whole commands, ours beside the peers
//! doing the same job end to end, as a user runs them (each a fresh
//! process: start-up, reading, the work, writing, exit).
//!
//! ```text
//! cargo xtask whole-process --meshes DIR --python PYTHON [--rounds 10] [--level 8]
//! ```
//!
//! `DIR` holds the peers' harness inputs (`icoL_noisy.stl`,
//! `queries_near_icoL.txt`, from `bench_peers.py --meshes-only`); `PYTHON`
//! is an interpreter with trimesh, Open3D and pymeshlab (a peer that does
//! not import is left out). Rounds alternate ours and the peers job by job,
//! so that a slow stretch of the machine hits every tool alike. Prints a
//! Markdown table of medians, the peers' time as a multiple of ours, and
//! the peak memory of each (from `/usr/bin/time`).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// One way of doing a job: a label and the command line.
struct Tool {
    label: &'static str,
    program: PathBuf,
    args: Vec<String>,
}

/// A job and the tools that do it, ours first.
struct Job {
    name: String,
    tools: Vec<Tool>,
}

const TRIMESH_INFO: &str = "import sys, trimesh\nm = trimesh.load(sys.argv[1])\nprint(len(m.faces), len(m.edges_unique), m.is_watertight)";
const OPEN3D_INFO: &str = "import sys, open3d as o3d\nm = o3d.io.read_triangle_mesh(sys.argv[1])\nprint(len(m.triangles), m.is_edge_manifold(), m.is_watertight())";
const PYMESHLAB_INFO: &str = "import sys, pymeshlab\nms = pymeshlab.MeshSet()\nms.load_new_mesh(sys.argv[1])\nprint(ms.get_topological_measures()['edges_number'])";
// Five λ|μ pairs, λ 0.5, μ −0.53, as `surface smooth` does by default
// (trimesh counts single steps; `nu` is |μ|).
const TRIMESH_SMOOTH: &str = "import sys, trimesh\nm = trimesh.load(sys.argv[1])\ntrimesh.smoothing.filter_taubin(m, lamb=0.5, nu=0.53, iterations=10)\nm.export(sys.argv[2])";
const OPEN3D_SMOOTH: &str = "import sys, open3d as o3d\nm = o3d.io.read_triangle_mesh(sys.argv[1])\nm = m.filter_smooth_taubin(number_of_iterations=5, lambda_filter=0.5, mu=-0.53)\nm.compute_triangle_normals()\no3d.io.write_triangle_mesh(sys.argv[2], m)";
const PYMESHLAB_SMOOTH: &str = "import sys, pymeshlab\nms = pymeshlab.MeshSet()\nms.load_new_mesh(sys.argv[1])\nms.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=5)\nms.save_current_mesh(sys.argv[2])";
const OPEN3D_DISTANCE: &str = "import sys, numpy as np, open3d as o3d\nm = o3d.t.io.read_triangle_mesh(sys.argv[1])\nq = np.loadtxt(sys.argv[2], dtype=np.float32)\ns = o3d.t.geometry.RaycastingScene()\ns.add_triangles(m)\nd = s.compute_signed_distance(o3d.core.Tensor(q)).numpy()\nnp.savetxt(sys.argv[3], d)";

pub(crate) fn whole_process(root: &Path, args: &[String]) -> Result<(), String> {
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let meshes = PathBuf::from(value("--meshes").ok_or("--meshes DIR is required")?);
    let python = PathBuf::from(value("--python").ok_or("--python PYTHON is required")?);
    let rounds: usize = value("--rounds")
        .map_or(Ok(10), |r| r.parse())
        .map_err(|e| format!("--rounds: {e}"))?;
    let level = value("--level").unwrap_or_else(|| "8".into());
    let surface = root.join("target/release/surface");
    if !surface.is_file() {
        return Err(format!(
            "{}: build it first (cargo build --release -p surface-cli)",
            surface.display()
        ));
    }
    let scratch = std::env::temp_dir().join(format!("surface-whole-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    let mesh = meshes.join(format!("ico{level}_noisy.stl"));
    let points = meshes.join(format!("queries_near_ico{level}.txt"));
    let ascii = scratch.join("ascii.stl");
    let ours = |args: &[&str]| Tool {
        label: "ours",
        program: surface.clone(),
        args: args.iter().map(ToString::to_string).collect(),
    };
    let peer = |label: &'static str, script: &str, args: &[&Path]| Tool {
        label,
        program: python.clone(),
        args: ["-c", script]
            .into_iter()
            .map(str::to_string)
            .chain(args.iter().map(|p| p.display().to_string()))
            .collect(),
    };
    let m = mesh.display().to_string();
    let out = scratch.join("out.stl");
    let out_ply = scratch.join("out.ply");
    let o = out.display().to_string();
    let converted = run(
        &surface,
        &["convert", &m, "-o", &ascii.display().to_string(), "--to", "ascii"],
    )?;
    if !converted.0 {
        return Err(format!("{}: could not be converted to ASCII", mesh.display()));
    }
    let a = ascii.display().to_string();
    let q = points.display().to_string();
    let d = scratch.join("d.txt");
    let jobs = vec![
        Job {
            name: format!("info ico{level} (binary)"),
            tools: vec![
                ours(&["info", &m, "--json"]),
                peer("trimesh", TRIMESH_INFO, &[&mesh]),
                peer("Open3D", OPEN3D_INFO, &[&mesh]),
                peer("pymeshlab", PYMESHLAB_INFO, &[&mesh]),
            ],
        },
        Job {
            name: format!("info ico{level} (ASCII)"),
            tools: vec![
                ours(&["info", &a, "--json"]),
                peer("trimesh", TRIMESH_INFO, &[&ascii]),
                peer("Open3D", OPEN3D_INFO, &[&ascii]),
            ],
        },
        Job {
            name: format!("smooth ico{level}: read, Taubin 5 pairs, write"),
            tools: vec![
                ours(&["smooth", &m, "-o", &o]),
                peer("trimesh", TRIMESH_SMOOTH, &[&mesh, &out]),
                peer("Open3D", OPEN3D_SMOOTH, &[&mesh, &out]),
                peer("pymeshlab", PYMESHLAB_SMOOTH, &[&mesh, &out_ply]),
            ],
        },
        Job {
            name: format!("signed distance ico{level}, 100k points near the surface"),
            tools: vec![
                Tool {
                    label: "ours",
                    program: surface.clone(),
                    args: ["distance", &m, "--points", &q, "--signed", "--output-to"]
                        .iter()
                        .map(ToString::to_string)
                        .collect(),
                },
                peer("Open3D", OPEN3D_DISTANCE, &[&mesh, &points, &d]),
            ],
        },
    ];
    println!("| job | tool | median s | × ours | peak MB | runs |");
    println!("|---|---|---:|---:|---:|---:|");
    for job in jobs {
        let mut times: Vec<Vec<f64>> = vec![Vec::new(); job.tools.len()];
        let mut peaks: Vec<u64> = vec![0; job.tools.len()];
        let mut usable = vec![true; job.tools.len()];
        for _ in 0..rounds {
            for (t, tool) in job.tools.iter().enumerate() {
                if !usable[t] {
                    continue;
                }
                let mut args: Vec<String> = tool.args.clone();
                // Ours writes its distances to a file, as the peer does.
                let redirect = args.last().is_some_and(|a| a == "--output-to");
                if redirect {
                    args.pop();
                }
                let (ok, seconds, peak) = timed(&tool.program, &args, redirect.then_some(d.as_path()))?;
                if !ok {
                    usable[t] = false;
                    eprintln!("xtask: {} could not do `{}`; left out", tool.label, job.name);
                    continue;
                }
                times[t].push(seconds);
                peaks[t] = peaks[t].max(peak);
            }
        }
        let ours_median = median(&times[0]);
        for (t, tool) in job.tools.iter().enumerate() {
            if !usable[t] {
                continue;
            }
            let m = median(&times[t]);
            println!(
                "| {} | {} | {:.3} | {:.1} | {} | {} |",
                job.name,
                tool.label,
                m,
                m / ours_median,
                peaks[t] / 1024,
                times[t].len()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    Ok(())
}

/// Runs `program args` once, its output discarded: whether it succeeded.
fn run(program: &Path, args: &[&str]) -> Result<(bool, ()), String> {
    let status = Command::new(program)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map_err(|e| format!("{}: {e}", program.display()))?;
    Ok((status.success(), ()))
}

/// Runs `program args` under `/usr/bin/time`, standard output to `stdout`
/// (or discarded): success, wall seconds, and peak resident kilobytes.
fn timed(program: &Path, args: &[String], stdout: Option<&Path>) -> Result<(bool, f64, u64), String> {
    let report = std::env::temp_dir().join(format!("surface-whole-time-{}", std::process::id()));
    let out = match stdout {
        Some(p) => Stdio::from(std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?),
        None => Stdio::null(),
    };
    let start = Instant::now();
    let status = Command::new("/usr/bin/time")
        .arg("-f")
        .arg("%M")
        .arg("-o")
        .arg(&report)
        .arg(program)
        .args(args)
        .stdout(out)
        .stderr(Stdio::null())
        .status()
        .map_err(|e| format!("/usr/bin/time: {e}"))?;
    let seconds = start.elapsed().as_secs_f64();
    let peak = std::fs::read_to_string(&report)
        .ok()
        .and_then(|t| t.lines().last().and_then(|l| l.trim().parse().ok()))
        .unwrap_or(0);
    Ok((status.success(), seconds, peak))
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}
