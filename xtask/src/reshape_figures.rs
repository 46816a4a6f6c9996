//! The figures of `docs/remeshing.md`: a CAD part of the corpus before and
//! after remeshing, its feature lines drawn bold, and the bunny decimated
//! to 10% and 1% of its facets, every edge drawn.

use std::path::Path;

use surface::core::Mesh;
use surface::remesh::{DecimateOptions, DecimateTarget, EditMesh, RemeshOptions, decimate, remesh};

use crate::render::{Line, View, png};

/// A figure: its path in the project and its bytes.
type Figure = (String, Vec<u8>);

/// Thin edges in this colour.
const EDGE: [f64; 3] = [0.25, 0.27, 0.32];
/// Feature lines in this colour, bold.
const FEATURE: [f64; 3] = [0.80, 0.12, 0.10];
/// The surface's colour.
const SURFACE: [f64; 3] = [0.80, 0.84, 0.90];

/// Every edge of `mesh` as a thin line, then `features` (vertex pairs) bold.
fn lines(mesh: &Mesh, features: &[[u32; 2]]) -> Vec<Line> {
    let p = mesh.positions();
    let segment = |&[a, b]: &[u32; 2]| [p[a as usize], p[b as usize]];
    let mut out: Vec<Line> = mesh
        .connectivity()
        .edges()
        .iter()
        .map(|e| Line {
            ends: segment(e),
            colour: EDGE,
            bold: false,
        })
        .collect();
    out.extend(features.iter().map(|e| Line {
        ends: segment(e),
        colour: FEATURE,
        bold: true,
    }));
    out
}

/// The CAD figures (`None` without the corpus) and the decimated bunnies.
pub(crate) fn figures(corpus: &Path, bunny: &Mesh) -> Result<Vec<Figure>, String> {
    let mut out = Vec::new();
    let part = corpus.join("meshes/trimesh-box.stl");
    if part.exists() {
        let stl =
            surface::core::read_stl(&part, surface::core::ReadOptions::STRICT).map_err(|e| e.to_string())?;
        let input = Mesh::from_stl(&stl, &surface::core::WeldOptions::EXACT).map_err(|e| e.to_string())?;
        let options = RemeshOptions::MEAN_EDGE;
        let mut edit = EditMesh::from_mesh(&input).map_err(|e| e.to_string())?;
        edit.mark_features(&options.features).map_err(|e| e.to_string())?;
        let (_, _, input_features) = edit.to_mesh_with_features().map_err(|e| e.to_string())?;
        let remeshed = remesh(&input, &options, &mut |_, _| {}).map_err(|e| e.to_string())?;
        let r = &remeshed.report;
        println!(
            "box remeshed: {} -> {} facets, {:.1}% of edges in band, {:.1}% of facets >= 30 degrees, Hausdorff {:.4}%",
            r.facets_before,
            r.facets_after,
            100.0 * r.quality.edges_in_band.unwrap_or(0.0),
            100.0 * r.quality.min_angle_at_least_30,
            100.0 * r.hausdorff_relative
        );
        let view = View::framing_tilted(&input, 0.5, 0.9, 520, 520);
        for (name, mesh, features) in [
            ("remesh-cad-before", &input, &input_features),
            ("remesh-cad-after", &remeshed.mesh, &remeshed.features),
        ] {
            let rgb = view.render_with_lines(mesh, &|_| SURFACE, &lines(mesh, features));
            out.push((
                format!("docs/images/{name}.png"),
                png(view.width, view.height, &rgb),
            ));
        }
    } else {
        println!("no corpus: the remeshing figures are skipped");
    }
    let view = View::framing(bunny, 0.45, 360, 360);
    for (name, ratio) in [("bunny-decimated-10", 0.1), ("bunny-decimated-1", 0.01)] {
        let d = decimate(
            bunny,
            &DecimateOptions::to(DecimateTarget::Ratio(ratio)),
            &mut |_, _| {},
        )
        .map_err(|e| e.to_string())?;
        println!(
            "bunny decimated to {ratio}: {} facets, Hausdorff {:.3}% of the diagonal",
            d.report.facets_after,
            100.0 * d.report.hausdorff_relative
        );
        let rgb = view.render_with_lines(&d.mesh, &|_| [0.86, 0.72, 0.55], &lines(&d.mesh, &[]));
        out.push((
            format!("docs/images/{name}.png"),
            png(view.width, view.height, &rgb),
        ));
    }
    Ok(out)
}
