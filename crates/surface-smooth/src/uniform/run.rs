//! The schedule of a run of uniform applications: blocks of several
//! applications swept at once ([`wavefront`](super::wavefront)) while no
//! facet is degenerate, one plain application at a time after a sweep meets
//! one, and an observer told of the progress between blocks.

use std::ops::ControlFlow;

use glam::DVec3;
use surface_core::{DegenerateRule, Mesh};

use super::wavefront::{Limits, Rings, Target};
use super::{P4, Uniform};
use crate::smooth::{interrupted, progress};
use crate::{Progress, SmoothError};

/// What a run of the uniform methods keeps for the next: the engine-order
/// positions and scratch, and the sweeps' ring buffers.
#[derive(Debug)]
pub(crate) struct Work {
    /// Engine-order positions and scratch.
    positions: [Vec<P4>; 2],
    /// The sweeps' ring buffers (empty until a run sweeps).
    rings: Rings,
}

/// What a run met: the degenerate facets of its steps, and where its result is.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RunStats {
    /// The largest number of degenerate facets met in one application.
    pub(crate) worst: usize,
    /// The applications that met degenerate facets.
    pub(crate) degenerate_steps: usize,
    /// Whether the result went straight to the caller's positions; if not,
    /// [`Uniform::scatter_result`] writes it there.
    pub(crate) written: bool,
}

impl Work {
    /// Buffers for `u`, without rings.
    pub(crate) fn new(u: &Uniform) -> Self {
        Self {
            positions: u.buffers(),
            rings: Vec::new(),
        }
    }

    /// These buffers (or new ones) with the rings that `applications`
    /// applications on the current threads sweep with under `limits`.
    pub(crate) fn prepared(this: Option<Self>, u: &Uniform, applications: usize, limits: Limits) -> Self {
        let Self { positions, rings } = this.unwrap_or_else(|| Self::new(u));
        let rings = u
            .plan(applications, rayon::current_num_threads(), limits, rings)
            .into_rings();
        Self { positions, rings }
    }
}

impl Uniform {
    /// Copies `positions` into the current buffer of `work`; returns whether
    /// they are all finite.
    pub(crate) fn load(&self, positions: &[DVec3], work: &mut Work) -> bool {
        self.gather(positions, &mut work.positions[0])
    }

    /// [`Uniform::volume`] of the current buffer of `work`.
    pub(crate) fn volume_of(&self, work: &Work, r: DVec3, centroid: bool) -> (f64, DVec3) {
        self.volume(&work.positions[0], r, centroid)
    }

    /// Writes the current buffer of `work` to `positions`, in their order.
    pub(crate) fn scatter_result(&self, work: &Work, positions: &mut [DVec3]) {
        self.scatter(&work.positions[0], positions, |p| p);
    }

    /// Makes `applications` applications, of step factor `factor(k)` for
    /// the `k`-th, on the positions loaded in `work` ([`Uniform::load`]),
    /// leaving out the edges whose facets are all degenerate by `rule`, with
    /// the sweeps that `limits` allow. If `direct`, a final sweep writes the
    /// result straight into `positions`. Tells `observe` the progress after
    /// every block but the last, and stops with [`SmoothError::Interrupted`]
    /// when it says so (`positions` then untouched).
    #[allow(clippy::too_many_arguments, reason = "the run's state, passed down once")]
    pub(crate) fn run(
        &self,
        mesh: &Mesh,
        applications: usize,
        factor: &dyn Fn(usize) -> f64,
        rule: DegenerateRule,
        limits: Limits,
        work: &mut Work,
        positions: &mut [DVec3],
        direct: bool,
        observe: &mut dyn FnMut(Progress) -> ControlFlow<()>,
    ) -> Result<RunStats, SmoothError> {
        let [cur, next] = &mut work.positions;
        let mut stats = RunStats {
            worst: 0,
            degenerate_steps: 0,
            written: false,
        };
        let mut plan = self.plan(
            applications,
            rayon::current_num_threads(),
            limits,
            std::mem::take(&mut work.rings),
        );
        // Blocks of equal length (the last may be shorter); after a sweep
        // meets a degenerate facet, the rest goes one plain application at a
        // time (such facets tend to stay).
        let blocks = applications.div_ceil(plan.block);
        let mut block = applications.div_ceil(blocks.max(1));
        let mut k = 0;
        while k < applications {
            let len = block.min(applications - k);
            let mut swept = false;
            if len >= 2 {
                let factors: Vec<f64> = (k..k + len).map(factor).collect();
                // The last sweep writes the caller's positions; if it meets a
                // degenerate facet, they are all written again at the end.
                let end = direct && k + len == applications;
                let target = if end {
                    Target::Caller(&mut *positions)
                } else {
                    Target::Engine(next)
                };
                if self.sweep(&mut plan, cur, target, &factors, rule) {
                    if end {
                        stats.written = true;
                    } else {
                        std::mem::swap(cur, next);
                    }
                    if !self.collapsed().is_empty() {
                        stats.worst = stats.worst.max(self.collapsed().len());
                        stats.degenerate_steps += len;
                    }
                    swept = true;
                } else {
                    block = 1;
                }
            }
            if !swept {
                for k in k..k + len {
                    let degenerate = self.step(mesh, cur, next, factor(k), rule);
                    if !degenerate.is_empty() {
                        stats.worst = stats.worst.max(degenerate.len());
                        stats.degenerate_steps += 1;
                    }
                    std::mem::swap(cur, next);
                }
            }
            k += len;
            if k < applications && observe(progress(k, applications)).is_break() {
                work.rings = plan.into_rings();
                return Err(interrupted(k, applications));
            }
        }
        work.rings = plan.into_rings();
        Ok(stats)
    }
}
