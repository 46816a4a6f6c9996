//! A small z-buffer rasterizer with flat Lambert shading, for the doc figures.
//!
//! Orthographic view along −z after a rotation about the vertical axis; 3×3
//! supersampling, averaged down. Sequential and made of IEEE operations only,
//! so an image's bytes depend on the mesh alone.

use surface::core::Mesh;
use surface::glam::{DMat3, DVec3};

/// The view shared by the figures, so that sizes compare between them.
pub(crate) struct View {
    rotation: DMat3,
    centre: DVec3,
    /// World units per output pixel.
    scale: f64,
    pub(crate) width: u32,
    pub(crate) height: u32,
}

const SUPER: u32 = 3;

/// A segment drawn over a rendering.
pub(crate) struct Line {
    /// Its ends, in the mesh's coordinates.
    pub(crate) ends: [DVec3; 2],
    /// Its colour.
    pub(crate) colour: [f64; 3],
    /// Drawn three samples wide instead of one.
    pub(crate) bold: bool,
}

impl View {
    /// A view that frames `mesh` with a margin, turned `yaw` radians about +y.
    pub(crate) fn framing(mesh: &Mesh, yaw: f64, width: u32, height: u32) -> Self {
        Self::framing_rotated(mesh, DMat3::from_rotation_y(yaw), width, height)
    }

    /// A view that frames `mesh` turned `yaw` about +y, then tilted `pitch`
    /// about +x (so that the top shows).
    pub(crate) fn framing_tilted(mesh: &Mesh, yaw: f64, pitch: f64, width: u32, height: u32) -> Self {
        let rotation = DMat3::from_rotation_x(pitch) * DMat3::from_rotation_y(yaw);
        Self::framing_rotated(mesh, rotation, width, height)
    }

    fn framing_rotated(mesh: &Mesh, rotation: DMat3, width: u32, height: u32) -> Self {
        let rotated: Vec<DVec3> = mesh.positions().iter().map(|&p| rotation * p).collect();
        let b = surface::core::Aabb::of_points(&rotated).expect("a mesh with vertices");
        let extent = b.max - b.min;
        let scale = (extent.x / f64::from(width)).max(extent.y / f64::from(height)) * 1.15;
        Self {
            rotation,
            centre: b.center(),
            scale,
            width,
            height,
        }
    }

    /// RGB bytes of `mesh` seen from this view, in one colour.
    pub(crate) fn render(&self, mesh: &Mesh, colour: [f64; 3]) -> Vec<u8> {
        self.render_coloured(mesh, &|_| colour)
    }

    /// RGB bytes of `mesh` seen from this view, facet `i` in `colour(i)`.
    pub(crate) fn render_coloured(&self, mesh: &Mesh, colour: &dyn Fn(usize) -> [f64; 3]) -> Vec<u8> {
        self.render_with_lines(mesh, colour, &[])
    }

    /// RGB bytes of `mesh` seen from this view, facet `i` in `colour(i)`,
    /// with the visible parts of `lines` (segments and their colours) drawn
    /// over it, a supersample wide, and three wide for the colours given as
    /// `bold`.
    pub(crate) fn render_with_lines(
        &self,
        mesh: &Mesh,
        colour: &dyn Fn(usize) -> [f64; 3],
        lines: &[Line],
    ) -> Vec<u8> {
        let (w, h) = (self.width * SUPER, self.height * SUPER);
        let s = self.scale / f64::from(SUPER);
        let mut depth = vec![f64::NEG_INFINITY; (w * h) as usize];
        // The lit colour of each sample; `None` shows the background.
        let mut shade: Vec<Option<[f64; 3]>> = vec![None; (w * h) as usize];
        let light = DVec3::new(-0.4, 0.6, 1.0).normalize();
        let to_screen = |p: DVec3| {
            let q = self.rotation * p - self.centre;
            DVec3::new(q.x / s + f64::from(w) / 2.0, f64::from(h) / 2.0 - q.y / s, q.z)
        };
        for i in 0..mesh.facets().len() {
            let f = mesh.facet(i);
            let Some(n) = f.try_normal() else { continue };
            let n = self.rotation * n;
            // Two-sided: back faces are lit as if they faced the viewer.
            let lambert = n.dot(light).abs();
            let value = 0.18 + 0.82 * lambert;
            let lit = colour(i).map(|c| value * c);
            let [a, b, c] = f.vertices.map(to_screen);
            let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            if area == 0.0 {
                continue;
            }
            let (x0, x1) = (
                a.x.min(b.x).min(c.x).floor().max(0.0),
                a.x.max(b.x).max(c.x).ceil().min(f64::from(w - 1)),
            );
            let (y0, y1) = (
                a.y.min(b.y).min(c.y).floor().max(0.0),
                a.y.max(b.y).max(c.y).ceil().min(f64::from(h - 1)),
            );
            if x0 > x1 || y0 > y1 {
                continue;
            }
            for py in y0 as u32..=y1 as u32 {
                for px in x0 as u32..=x1 as u32 {
                    let (x, y) = (f64::from(px) + 0.5, f64::from(py) + 0.5);
                    let w0 = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) / area;
                    let w1 = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) / area;
                    let w2 = 1.0 - w0 - w1;
                    if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                        continue;
                    }
                    let z = w0 * a.z + w1 * b.z + w2 * c.z;
                    let at = (py * w + px) as usize;
                    if z > depth[at] {
                        depth[at] = z;
                        shade[at] = Some(lit);
                    }
                }
            }
        }
        for line in lines {
            let (a, b) = (to_screen(line.ends[0]), to_screen(line.ends[1]));
            let steps = (2.0 * (b.x - a.x).abs().max((b.y - a.y).abs())).ceil().max(1.0) as u32;
            let reach: i64 = if line.bold { 1 } else { 0 };
            for k in 0..=steps {
                let q = a.lerp(b, f64::from(k) / f64::from(steps));
                for dy in -reach..=reach {
                    for dx in -reach..=reach {
                        let (px, py) = (q.x.floor() as i64 + dx, q.y.floor() as i64 + dy);
                        if px < 0 || py < 0 || px >= i64::from(w) || py >= i64::from(h) {
                            continue;
                        }
                        let at = (py as u32 * w + px as u32) as usize;
                        // Visible where no facet lies in front by more than
                        // two samples' width (the line's own facets lie at it).
                        if q.z >= depth[at] - 2.0 * s {
                            shade[at] = Some(line.colour);
                        }
                    }
                }
            }
        }
        let mut rgb = Vec::with_capacity((self.width * self.height * 3) as usize);
        let background = [0.97, 0.97, 0.96];
        for oy in 0..self.height {
            for ox in 0..self.width {
                let mut sum = [0.0f64; 3];
                for sy in 0..SUPER {
                    for sx in 0..SUPER {
                        let v = shade[((oy * SUPER + sy) * w + ox * SUPER + sx) as usize];
                        let c = v.unwrap_or(background);
                        for k in 0..3 {
                            sum[k] += c[k];
                        }
                    }
                }
                for s in sum {
                    let value = s / f64::from(SUPER * SUPER);
                    rgb.push((value.clamp(0.0, 1.0) * 255.0).round() as u8);
                }
            }
        }
        rgb
    }
}

/// PNG bytes of an RGB image, with fixed compression and filter.
pub(crate) fn png(width: u32, height: u32, rgb: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Balanced);
        encoder.set_filter(png::Filter::Paeth);
        let mut writer = encoder.write_header().expect("in-memory PNG header");
        writer.write_image_data(rgb).expect("in-memory PNG data");
    }
    out
}
