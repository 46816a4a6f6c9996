//! A four-wide copy of the [`Bvh`](crate::Bvh)'s shape for closest-point
//! searches: each node holds the boxes of up to four children side by side
//! (structure of arrays), so that one query measures its distance to all of
//! them with a few 4-lane `f32` operations, and a search descends half as
//! many levels as in the binary tree (the collapse of binary trees into wide
//! ones of Wald, Benthin & Boulos, *Getting rid of packets*, IEEE RT 2008).
//!
//! The boxes are copied from the binary nodes, so they are the same outward
//! rounded, padded `f32` boxes, and every box distance is the same true lower
//! bound as there (up to the order of the three additions, whose rounding
//! the pruning margin of `closest` covers).

use glam::{DVec3, Vec3A, Vec4};
use obvhs::bvh2::node::Bvh2Node;

use crate::tree::LeafFacet;

/// A child slot: a node of the wide tree, or a leaf's range of facets (in
/// the binary tree's leaf order).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Child {
    /// The wide node's index when `count` is 0, else the leaf's first facet.
    pub first: u32,
    /// The leaf's number of facets, 0 for a wide node.
    pub count: u32,
}

/// Four children; slots `len..4` are unused.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Quad {
    /// The lower corners of the children's boxes: `lo[axis]` holds that
    /// coordinate for the four slots. Unused slots hold +∞.
    lo: [Vec4; 3],
    /// The upper corners, likewise; unused slots hold +∞, so their distance
    /// is +∞.
    hi: [Vec4; 3],
    /// The children's [`Child::first`], in the binary tree's left-to-right
    /// order.
    first: [u32; 4],
    /// The children's [`Child::count`] (leaves hold at most
    /// [`MAX_LEAF`] facets).
    count: [u16; 4],
    /// The number of used slots, 2 to 4.
    pub len: u16,
}

/// The most facets in a leaf of the binary tree (its build parameter).
pub(crate) const MAX_LEAF: u32 = 4;

impl Quad {
    const EMPTY: Self = Self {
        lo: [Vec4::INFINITY; 3],
        hi: [Vec4::INFINITY; 3],
        first: [0; 4],
        count: [0; 4],
        len: 0,
    };

    /// The node over `children` (2 to 4 binary nodes and what each stands for).
    fn over(children: &[(&Bvh2Node, Child)]) -> Self {
        let mut lo = [[f32::INFINITY; 4]; 3];
        let mut hi = [[f32::INFINITY; 4]; 3];
        let (mut first, mut count) = ([0; 4], [0; 4]);
        for (slot, (node, child)) in children.iter().enumerate() {
            for axis in 0..3 {
                lo[axis][slot] = node.min[axis];
                hi[axis][slot] = node.max[axis];
            }
            first[slot] = child.first;
            count[slot] = u16::try_from(child.count).expect("obvhs keeps leaves to MAX_LEAF facets");
        }
        Self {
            lo: lo.map(Vec4::from_array),
            hi: hi.map(Vec4::from_array),
            first,
            count,
            len: children.len() as u16,
        }
    }

    /// The child in `slot`.
    #[inline(always)]
    pub(crate) fn child(&self, slot: usize) -> Child {
        Child {
            first: self.first[slot],
            count: u32::from(self.count[slot]),
        }
    }

    /// The squared distances from `p` to the four boxes, in `f32`
    /// (`(x² + y²) + z²` of the per-axis gaps; +∞ for unused slots).
    #[inline(always)]
    pub(crate) fn distances_squared(&self, p: &[Vec4; 3]) -> Vec4 {
        let gap = |axis: usize| {
            (self.lo[axis] - p[axis])
                .max(p[axis] - self.hi[axis])
                .max(Vec4::ZERO)
        };
        let (x, y, z) = (gap(0), gap(1), gap(2));
        x * x + y * y + z * z
    }
}

/// The wide tree: [`Quad`]s and the root.
#[derive(Clone, Debug, Default)]
pub(crate) struct Wide {
    /// The nodes; every wide child index is below `quads.len()`, each node
    /// but `quads[0]` is the child of exactly one slot, and each slot's box
    /// is that of the binary node it stands for.
    pub quads: Vec<Quad>,
    /// Where a search starts: `quads[0]`, or the only leaf of a tree whose
    /// binary root is a leaf. `None` for an empty tree.
    pub root: Option<Child>,
    /// The number of wide nodes on the longest path from the root.
    pub depth: usize,
}

/// The point's coordinates, each in all four lanes.
#[inline(always)]
pub(crate) fn splat(p: Vec3A) -> [Vec4; 3] {
    [Vec4::splat(p.x), Vec4::splat(p.y), Vec4::splat(p.z)]
}

/// Half the surface area of a node's box: the collapse opens the largest
/// child first.
fn half_area(node: &Bvh2Node) -> f32 {
    let d = node.max - node.min;
    d.x * d.y + d.y * d.z + d.z * d.x
}

impl Wide {
    /// Collapses a binary tree (children of an inner node at `first_index`
    /// and `first_index + 1`, leaves with `prim_count > 0`): each wide node
    /// takes a binary node's two children and replaces, while it has fewer
    /// than four, the inner one with the largest box by its two children.
    pub(crate) fn new(nodes: &[Bvh2Node]) -> Self {
        let Some(root) = nodes.first() else {
            return Self::default();
        };
        if root.is_leaf() {
            let leaf = Child {
                first: root.first_index,
                count: root.prim_count,
            };
            return Self {
                quads: Vec::new(),
                root: Some(leaf),
                depth: 0,
            };
        }
        // Each wide node stands for at least one inner binary node; a wide
        // node for every four binary nodes is typical.
        let mut quads = Vec::with_capacity(nodes.len() / 4 + 1);
        quads.push(Quad::EMPTY);
        let mut depth = 1;
        // (binary node, wide node, wide depth)
        let mut pending = vec![(0usize, 0usize, 1usize)];
        while let Some((b, q, d)) = pending.pop() {
            depth = depth.max(d);
            let n = &nodes[b];
            let mut kids = [0usize; 4];
            kids[..2].copy_from_slice(&[n.first_index as usize, n.first_index as usize + 1]);
            let mut len = 2;
            while len < 4 {
                let open = (0..len).filter(|&k| !nodes[kids[k]].is_leaf()).max_by(|&i, &j| {
                    half_area(&nodes[kids[i]])
                        .total_cmp(&half_area(&nodes[kids[j]]))
                        .then(j.cmp(&i))
                });
                let Some(k) = open else { break };
                let inner = nodes[kids[k]].first_index as usize;
                kids.copy_within(k + 1..len, k + 2);
                kids[k] = inner;
                kids[k + 1] = inner + 1;
                len += 1;
            }
            let mut children = [(&nodes[0], Child::default()); 4];
            for (slot, &k) in kids[..len].iter().enumerate() {
                let node = &nodes[k];
                let child = if node.is_leaf() {
                    Child {
                        first: node.first_index,
                        count: node.prim_count,
                    }
                } else {
                    let index = quads.len();
                    quads.push(Quad::EMPTY);
                    pending.push((k, index, d + 1));
                    Child {
                        first: index as u32,
                        count: 0,
                    }
                };
                children[slot] = (node, child);
            }
            quads[q] = Quad::over(&children[..len]);
        }
        Self {
            quads,
            root: Some(Child { first: 0, count: 0 }),
            depth,
        }
    }

    /// Checks the invariants documented on the fields against the binary
    /// tree it was collapsed from: every wide node is reached once, every
    /// facet of the leaves once, and each slot's box holds its subtree's
    /// facets' boxes (those of the leaves below it).
    pub(crate) fn validate(&self, nodes: &[Bvh2Node], facets: &[LeafFacet]) -> Result<(), String> {
        let Some(root) = self.root else {
            return if self.quads.is_empty() && nodes.is_empty() {
                Ok(())
            } else {
                Err("an empty wide tree has nodes".into())
            };
        };
        if root.count > 0 && !self.quads.is_empty() {
            return Err("a wide tree whose root is a leaf has nodes".into());
        }
        let mut seen = vec![false; self.quads.len()];
        let mut facet_seen = vec![false; facets.len()];
        let mut covered = 0usize;
        let mut deepest = 0;
        let mut stack = vec![(root, None::<(Vec3A, Vec3A)>, 1usize)];
        while let Some((child, parent_box, d)) = stack.pop() {
            if child.count > MAX_LEAF {
                return Err(format!(
                    "a leaf holds {} facets, more than {MAX_LEAF}",
                    child.count
                ));
            }
            if child.count > 0 {
                let range = child.first as usize..child.first as usize + child.count as usize;
                let leaf = facets
                    .get(range.clone())
                    .ok_or(format!("a leaf's facets {range:?} are out of range"))?;
                if let Some((lo, hi)) = parent_box {
                    let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
                    let inside = |c: &DVec3| c.cmpge(lo).all() && c.cmple(hi).all();
                    if let Some(f) = leaf.iter().find(|f| !f.corners.iter().all(inside)) {
                        return Err(format!("facet {} sticks out of its wide leaf box", f.facet));
                    }
                }
                if let Some(i) = range
                    .clone()
                    .find(|&i| std::mem::replace(&mut facet_seen[i], true))
                {
                    return Err(format!("facet position {i} is in two wide leaves"));
                }
                covered += leaf.len();
                continue;
            }
            deepest = deepest.max(d);
            let i = child.first as usize;
            let quad = self.quads.get(i).ok_or(format!("wide node {i} does not exist"))?;
            if std::mem::replace(&mut seen[i], true) {
                return Err(format!("wide node {i} is reached twice"));
            }
            if !(2..=4).contains(&quad.len) {
                return Err(format!("wide node {i} has {} children", quad.len));
            }
            for slot in 0..4 {
                let lo = Vec3A::new(quad.lo[0][slot], quad.lo[1][slot], quad.lo[2][slot]);
                let hi = Vec3A::new(quad.hi[0][slot], quad.hi[1][slot], quad.hi[2][slot]);
                if slot >= quad.len as usize {
                    if lo != Vec3A::INFINITY || hi != Vec3A::INFINITY {
                        return Err(format!("wide node {i}: unused slot {slot} has a box"));
                    }
                    continue;
                }
                let nested = parent_box.is_none_or(|(plo, phi)| lo.cmpge(plo).all() && hi.cmple(phi).all());
                if !nested {
                    return Err(format!("wide node {i}: slot {slot} is not inside its parent"));
                }
                stack.push((quad.child(slot), Some((lo, hi)), d + 1));
            }
        }
        if seen.iter().any(|s| !s) {
            return Err("a wide node is not reachable".into());
        }
        if covered != facets.len() {
            return Err(format!("wide leaves cover {covered} facets of {}", facets.len()));
        }
        if deepest != self.depth {
            return Err(format!(
                "wide depth is {} but the tree is {deepest} deep",
                self.depth
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use surface_testkit::uv_sphere;

    use super::Quad;
    use crate::Bvh;

    #[test]
    fn a_node_fills_two_cache_lines() {
        assert_eq!((size_of::<Quad>(), align_of::<Quad>()), (128, 64));
    }

    #[test]
    fn the_collapse_keeps_every_leaf_and_fills_nodes_above_the_leaves() {
        let mesh = uv_sphere(40, 20);
        let bvh = Bvh::new(&mesh).unwrap();
        assert_eq!(bvh.validate(), Ok(()));
        let wide = bvh.wide();
        // A node has fewer than four children only when all of them are leaves.
        for q in &wide.quads {
            let inner = (0..q.len as usize).any(|slot| q.child(slot).count == 0);
            assert!(q.len == 4 || !inner, "{q:?}");
        }
        assert!(
            wide.depth * 2 <= bvh.depth() + 1,
            "{} {}",
            wide.depth,
            bvh.depth()
        );

        let mut broken = bvh.clone();
        broken.wide_mut().quads[1].lo[0][2] += 1.0;
        assert!(broken.validate().unwrap_err().contains("wide"));
        let mut lost = bvh.clone();
        lost.wide_mut().quads[0].len = 3;
        assert!(lost.validate().is_err());
    }
}
