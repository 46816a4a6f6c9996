//! [`Smoother`]: validation, pins, and the run of a [`Method`].

#[cfg(test)]
mod against_reference;
mod cache;
mod outcome;

use std::ops::ControlFlow;
use std::sync::{Mutex, OnceLock};

use glam::DVec3;
use rayon::prelude::*;
use surface_core::{Aabb, DegenerateRule, Mesh};

use crate::uniform::{Limits, Uniform, Work};
use crate::{
    Implicit, Method, Parameter, Progress, SmoothError, SmoothOptions, SmoothReport, Status, implicit,
};

pub use cache::SmootherCache;
use outcome::{diagonal, volume_and_centroid};

/// A smoother for one mesh and one set of options.
///
/// Building it checks the options and finds the pinned vertices; the
/// uniform-Laplacian arrays are built on first use (or by [`Smoother::prepare`]).
/// It can then smooth any positions of that mesh, any number of times. To
/// keep those arrays beyond the borrow of the mesh, for the next smoother of
/// the same topology, take them with [`Smoother::into_cache`] and hand them
/// to [`Smoother::with_cache`].
#[derive(Debug)]
pub struct Smoother<'m> {
    mesh: &'m Mesh,
    options: SmoothOptions,
    /// Original vertex index → whether it must stay in place.
    pinned: Vec<bool>,
    /// The degenerate-facet rule, from the mesh's box.
    rule: DegenerateRule,
    uniform: OnceLock<Uniform>,
    /// Working buffers of the uniform methods, kept between runs (a run that
    /// finds them taken by another thread allocates its own).
    work: Mutex<Option<Work>>,
    /// When the uniform methods sweep several applications at once.
    limits: Limits,
    /// Whether `uniform` came from a [`SmootherCache`].
    reused: bool,
}

impl<'m> Smoother<'m> {
    /// Checks `options` against `mesh` and finds the pinned vertices: the
    /// same as [`Smoother::with_cache`] with an empty cache.
    ///
    /// # Errors
    /// [`SmoothError`] for an empty surface or bad options.
    pub fn new(mesh: &'m Mesh, options: &SmoothOptions) -> Result<Self, SmoothError> {
        Self::with_cache(mesh, options, SmootherCache::new())
    }

    /// Builds what `method` needs before the first run (the neighbour arrays
    /// in locality order and the working buffers for the uniform methods), so
    /// that a run measures the smoothing alone; what is built already (by an
    /// earlier run or `prepare`, or taken from a [`SmootherCache`]) is kept.
    /// The Smoother keeps both (64 bytes per vertex for the buffers, and up
    /// to 1 MiB per thread for the rings of multi-application sweeps) until
    /// it is dropped or turned into a cache.
    pub fn prepare(&self, method: &Method) {
        let Some(applications) = applications(method) else {
            return;
        };
        let u = self.uniform();
        let mut slot = self
            .work
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *slot = Some(Work::prepared(slot.take(), u, applications, self.limits));
    }

    /// Makes the uniform methods sweep as `limits` say (for tests that
    /// force sweeps or plain applications).
    #[cfg(test)]
    pub(crate) fn set_limits(&mut self, limits: Limits) {
        self.limits = limits;
    }

    fn uniform(&self) -> &Uniform {
        self.uniform.get_or_init(|| Uniform::new(self.mesh, &self.pinned))
    }

    /// Smooths `positions` (one per vertex of the mesh) in place.
    ///
    /// # Errors
    /// [`SmoothError`] for bad parameters; `positions` are then untouched.
    pub fn smooth(&self, method: &Method, positions: &mut [DVec3]) -> Result<SmoothReport, SmoothError> {
        self.smooth_observed(method, positions, &mut |_| ControlFlow::Continue(()))
    }

    /// [`Smoother::smooth`], telling `observe` how far the run has come
    /// after every block of steps (a few Laplacian applications, or one
    /// implicit solve; never more often than the work itself allows, and
    /// at most a few hundred times a second on large surfaces). When
    /// `observe` returns [`ControlFlow::Break`] before the last step, the
    /// run stops with [`SmoothError::Interrupted`] and `positions` are as
    /// they were: this is how a long run is shown and cancelled.
    ///
    /// ```
    /// use std::ops::ControlFlow;
    /// use surface_smooth::{Method, SmoothError, SmoothOptions, Smoother, Taubin};
    /// # let mesh = surface_core::Mesh::from_indexed(
    /// #     vec![glam::DVec3::ZERO, glam::DVec3::X, glam::DVec3::Y, glam::DVec3::Z],
    /// #     vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    /// # ).unwrap();
    /// let smoother = Smoother::new(&mesh, &SmoothOptions::NONE)?;
    /// let mut positions = mesh.positions().to_vec();
    /// let method = Method::Taubin(Taubin::DEFAULT.with_iterations(1000));
    /// let stop_halfway = &mut |p: surface_smooth::Progress| {
    ///     if 2 * p.done >= p.total { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    /// };
    /// let stopped = smoother.smooth_observed(&method, &mut positions, stop_halfway);
    /// assert!(matches!(stopped, Err(SmoothError::Interrupted { total: 2000, .. })));
    /// assert_eq!(positions, mesh.positions());
    /// # Ok::<(), SmoothError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Smoother::smooth`], and [`SmoothError::Interrupted`].
    pub fn smooth_observed(
        &self,
        method: &Method,
        positions: &mut [DVec3],
        observe: &mut dyn FnMut(Progress) -> ControlFlow<()>,
    ) -> Result<SmoothReport, SmoothError> {
        method.validate()?;
        let n = self.mesh.positions().len();
        if positions.len() != n {
            return Err(SmoothError::PositionCount {
                positions: positions.len(),
                vertices: n,
            });
        }
        match method {
            Method::Implicit(imp) => self.run_implicit(imp, positions, observe),
            _ => self.run_uniform(method, positions, observe),
        }
    }

    /// Fails with [`SmoothError::NoVolume`] unless the surface is closed and
    /// oriented and `volume`, its volume, is not zero.
    fn enclosed(&self, volume: f64) -> Result<f64, SmoothError> {
        let c = self.mesh.connectivity();
        if c.is_closed() && c.is_oriented() && volume != 0.0 {
            Ok(volume)
        } else {
            Err(SmoothError::NoVolume)
        }
    }

    /// Runs the implicit method, and the volume rescale if asked, in the
    /// mesh's order.
    fn run_implicit(
        &self,
        imp: &Implicit,
        positions: &mut [DVec3],
        observe: &mut dyn FnMut(Progress) -> ControlFlow<()>,
    ) -> Result<SmoothReport, SmoothError> {
        if !positions.par_iter().all(|p| p.is_finite()) {
            return Err(not_finite(positions));
        }
        // The volume before, and the reference point its sums were taken about.
        let before = if self.options.preserve_volume {
            let r = Aabb::of_points(positions).map_or(DVec3::ZERO, |b| b.center());
            let (v, _) = volume_and_centroid(self.mesh.facets(), positions, r, false);
            Some((self.enclosed(v)?, r))
        } else {
            None
        };
        let d0 = diagonal(positions.par_iter().copied());
        let moving: Vec<bool> = self.pinned.iter().map(|&p| !p).collect();
        let (degenerate, pinned) = implicit::run(
            self.mesh,
            positions,
            &moving,
            imp,
            self.options.degenerate_area,
            observe,
        )?;
        let volume = before.map(|(v0, r)| {
            let (v1, centre) = volume_and_centroid(self.mesh.facets(), positions, r, true);
            (v0, r, v1, centre)
        });
        let steps = usize::from(degenerate > 0);
        let report = started(met(degenerate, steps), 0, imp.iterations as usize, pinned);
        Ok(self.finish(positions, report, d0, volume))
    }

    /// [`outcome::finish`] for this smoother's mesh and rule.
    fn finish(
        &self,
        positions: &mut [DVec3],
        report: SmoothReport,
        d0: f64,
        volume: Option<(f64, DVec3, f64, DVec3)>,
    ) -> SmoothReport {
        outcome::finish(self.mesh.facets(), self.rule, positions, report, d0, volume)
    }

    /// Runs an explicit or Taubin method, and the volume rescale if asked,
    /// in the engine's order.
    fn run_uniform(
        &self,
        method: &Method,
        positions: &mut [DVec3],
        observe: &mut dyn FnMut(Progress) -> ControlFlow<()>,
    ) -> Result<SmoothReport, SmoothError> {
        let u = self.uniform();
        let kept = self.work.try_lock().ok().and_then(|mut w| w.take());
        let mut work = kept.unwrap_or_else(|| Work::new(u));
        let result = self.run_uniform_with(u, method, positions, &mut work, observe);
        if let Ok(mut w) = self.work.try_lock() {
            *w = Some(work);
        }
        result
    }

    /// [`Smoother::run_uniform`] with its working buffers.
    fn run_uniform_with(
        &self,
        u: &Uniform,
        method: &Method,
        positions: &mut [DVec3],
        work: &mut Work,
        observe: &mut dyn FnMut(Progress) -> ControlFlow<()>,
    ) -> Result<SmoothReport, SmoothError> {
        // The step factors, one per application, without a list: `iterations`
        // may be large.
        let factor: Box<dyn Fn(usize) -> f64> = match *method {
            Method::Explicit(e) => Box::new(move |_| e.lambda),
            Method::Taubin(t) => Box::new(move |k| if k % 2 == 0 { t.lambda } else { t.mu }),
            Method::Implicit(_) => unreachable!("handled by the caller"),
        };
        let applications = applications(method).expect("a uniform method");
        if !u.load(positions, work) {
            return Err(not_finite(positions));
        }
        // The volume before, and the reference point its sums were taken about.
        let before = if self.options.preserve_volume {
            let r = Aabb::of_points(positions).map_or(DVec3::ZERO, |b| b.center());
            Some((self.enclosed(u.volume_of(work, r, false).0)?, r))
        } else {
            None
        };
        let d0 = diagonal(positions.par_iter().copied());
        let stats = u.run(
            self.mesh,
            applications,
            &factor,
            self.rule,
            self.limits,
            work,
            positions,
            before.is_none(),
            observe,
        )?;
        // The volume and centroid in engine order (the fast order), then
        // the result in the caller's.
        let volume = before.map(|(v0, r)| {
            debug_assert!(!stats.written, "the result stays in engine order");
            let (v1, centre) = u.volume_of(work, r, true);
            (v0, r, v1, centre)
        });
        if !stats.written {
            u.scatter_result(work, positions);
        }
        let status = met(stats.worst, stats.degenerate_steps);
        let report = started(status, applications, 0, u.pinned_count());
        Ok(self.finish(positions, report, d0, volume))
    }
}

/// The status of the steps of a run: [`Status::Degenerate`] if `steps` of
/// them met degenerate triangles (`triangles` at the most in one), else
/// [`Status::Ok`].
fn met(triangles: usize, steps: usize) -> Status {
    if steps == 0 {
        Status::Ok
    } else {
        Status::Degenerate { triangles, steps }
    }
}

/// The report of a run before [`outcome::finish`] completes it.
fn started(
    status: Status,
    laplacian_applications: usize,
    solves: usize,
    pinned_vertices: usize,
) -> SmoothReport {
    SmoothReport {
        status,
        laplacian_applications,
        solves,
        pinned_vertices,
        volume_scale: None,
        degenerate_facets: 0,
    }
}

/// `done` of `total` steps.
pub(crate) fn progress(done: usize, total: usize) -> Progress {
    Progress { done, total }
}

/// The error of a run its observer stopped after `done` of `total` steps.
pub(crate) fn interrupted(done: usize, total: usize) -> SmoothError {
    SmoothError::Interrupted { done, total }
}

/// The error for the first position that is not finite.
fn not_finite(positions: &[DVec3]) -> SmoothError {
    let bad = positions
        .iter()
        .find(|p| !p.is_finite())
        .copied()
        .unwrap_or_default();
    // The component that is not finite.
    let value = bad
        .to_array()
        .into_iter()
        .find(|c| !c.is_finite())
        .unwrap_or(f64::NAN);
    SmoothError::NotFinite {
        parameter: Parameter::Positions,
        value,
    }
}

/// The Laplacian applications of a uniform method; `None` for the implicit one.
fn applications(method: &Method) -> Option<usize> {
    match *method {
        Method::Explicit(e) => Some(e.iterations as usize),
        Method::Taubin(t) => Some(2 * t.iterations as usize),
        Method::Implicit(_) => None,
    }
}

/// Smooths a copy of the mesh's positions; returns them with the report.
///
/// # Errors
/// [`SmoothError`] for an empty surface or bad parameters.
pub fn smooth(
    mesh: &Mesh,
    method: &Method,
    options: &SmoothOptions,
) -> Result<(Vec<DVec3>, SmoothReport), SmoothError> {
    let smoother = Smoother::new(mesh, options)?;
    let mut positions = mesh.positions().to_vec();
    let report = smoother.smooth(method, &mut positions)?;
    Ok((positions, report))
}

#[cfg(test)]
mod tests {
    use surface_testkit::{jittered, uv_sphere};

    use super::*;
    use crate::Taubin;

    /// Runs Taubin with the given limits on `threads` threads.
    fn run(
        mesh: &Mesh,
        options: &SmoothOptions,
        limits: Limits,
        threads: usize,
    ) -> (Vec<DVec3>, SmoothReport) {
        let mut smoother = Smoother::new(mesh, options).expect("valid options");
        smoother.set_limits(limits);
        let mut p = mesh.positions().to_vec();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool");
        let report = pool
            .install(|| smoother.smooth(&Method::Taubin(Taubin::DEFAULT), &mut p))
            .expect("smooths");
        (p, report)
    }

    /// A noisy UV sphere with a collapsed facet, and optionally a flat one.
    fn sphere(flat: bool) -> Mesh {
        let base = uv_sphere(120, 160);
        let mut p = jittered(&base, 0.01, 11);
        let mut f = base.facets().to_vec();
        let [a, b, _] = f[f.len() / 3];
        f.push([a, a, b]);
        if flat {
            let [a, b, _] = f[f.len() / 2];
            p.push((p[a as usize] + p[b as usize]) / 2.0);
            let mid = (p.len() - 1) as u32;
            f.push([a, mid, b]);
        }
        Mesh::from_indexed(p, f).expect("a valid mesh")
    }

    #[test]
    fn sweeps_and_plain_applications_give_the_same_bits_and_report() {
        let sweep = Limits {
            cached_bytes: 0,
            max_halo: f64::INFINITY,
            ..Limits::DEFAULT
        };
        let plain = Limits {
            cached_bytes: usize::MAX,
            ..Limits::DEFAULT
        };
        for flat in [false, true] {
            let mesh = sphere(flat);
            let n = mesh.positions().len();
            let options = SmoothOptions {
                mask: Some((0..n).map(|v| v % 7 != 0).collect()),
                ..SmoothOptions::NONE
            };
            let pins = vec![false; n];
            for threads in [1, 8] {
                assert!(
                    Uniform::new(&mesh, &pins)
                        .plan(10, threads, sweep, Vec::new())
                        .block
                        >= 2,
                    "the test sweeps"
                );
            }
            let reference = run(&mesh, &options, plain, 1);
            assert!(matches!(reference.1.status, Status::Degenerate { .. }));
            for threads in [1, 2, 8] {
                assert!(
                    run(&mesh, &options, sweep, threads) == reference,
                    "flat {flat}, {threads} threads"
                );
                assert!(
                    run(&mesh, &options, plain, threads) == reference,
                    "flat {flat}, {threads} threads"
                );
            }
        }
    }
}
