//! A bounding volume hierarchy over world-space triangles, in f64, built with binned SAH
//! (Wald 2007, "On fast Construction of SAH-based Bounding Volume Hierarchies"), and the
//! two queries the references ask of it: the closest hit and whether anything is hit.
//!
//! Written here rather than taken from a crate: see `docs/design-notes.md`, "Ray casts for
//! the references". Boxes and rays are f64 like the triangles, so a ray from 1 km away or
//! at a grazing angle loses nothing to the hierarchy.

use crate::triangles::Triangle;
use crate::watertight::ShearedRay;
use glam::DVec3;

/// What a ray meets first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the ray, in units of its direction's length.
    pub t: f64,
    /// Index into [`Bvh::triangles`].
    pub triangle: usize,
    /// Whether the ray meets the triangle's front (counter-clockwise) side.
    pub front: bool,
}

/// Which sides of a triangle a closest-hit query sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sides {
    /// Both: occlusion comes from either side of a surface.
    Both,
    /// What the rasterizer draws: the front of every triangle, the back of double-sided
    /// ones only.
    Drawn,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    min: DVec3,
    max: DVec3,
    /// Leaf: the first of `count` entries of `order`. Interior (`count == 0`): the index of
    /// the left child; the right one follows it.
    first: u32,
    count: u32,
}

pub struct Bvh {
    triangles: Vec<Triangle>,
    /// Triangle indices, in leaf order.
    order: Vec<u32>,
    nodes: Vec<Node>,
}

/// Few enough triangles that testing each beats splitting further.
const LEAF_SIZE: usize = 4;
const BINS: usize = 16;

/// Box-distance rounding: the far distance of a slab test grows by this factor so that
/// rounding never culls a box the ray touches (Ize 2013, "Robust BVH Ray Traversal").
const ROBUST_FAR: f64 = 1.0 + 4.0 * f64::EPSILON;

impl Bvh {
    pub fn new(triangles: Vec<Triangle>) -> Bvh {
        let mut bvh = Bvh {
            order: (0..triangles.len() as u32).collect(),
            triangles,
            nodes: Vec::new(),
        };
        let centroids: Vec<DVec3> = bvh
            .triangles
            .iter()
            .map(|t| (t.vertices[0] + t.vertices[1] + t.vertices[2]) / 3.0)
            .collect();
        bvh.nodes.push(Node {
            min: DVec3::ZERO,
            max: DVec3::ZERO,
            first: 0,
            count: 0,
        });
        bvh.build(0, 0, bvh.triangles.len(), &centroids);
        bvh
    }

    pub fn of_scene(scene: &kiln_scene::scene::Scene) -> Bvh {
        Bvh::new(crate::triangles::scene_triangles(scene))
    }

    pub fn triangles(&self) -> &[Triangle] {
        &self.triangles
    }

    /// Fills node `index` with `order[start..end]`, splitting it where the binned surface
    /// area heuristic says, until leaves are small or no split helps.
    fn build(&mut self, index: usize, start: usize, end: usize, centroids: &[DVec3]) {
        let (min, max) = self.bounds(start, end);
        self.nodes[index] = Node {
            min,
            max,
            first: start as u32,
            count: (end - start) as u32,
        };
        if end - start <= LEAF_SIZE {
            return;
        }
        let Some(mid) = self.sah_split(start, end, area(min, max), centroids) else {
            return;
        };
        let left = self.nodes.len();
        let placeholder = self.nodes[index];
        self.nodes.push(placeholder);
        self.nodes.push(placeholder);
        self.nodes[index].first = left as u32;
        self.nodes[index].count = 0;
        self.build(left, start, mid, centroids);
        self.build(left + 1, mid, end, centroids);
    }

    /// The box around the triangles `order[start..end]`.
    fn bounds(&self, start: usize, end: usize) -> (DVec3, DVec3) {
        let mut min = DVec3::INFINITY;
        let mut max = DVec3::NEG_INFINITY;
        for &i in &self.order[start..end] {
            for p in self.triangles[i as usize].vertices {
                min = min.min(p);
                max = max.max(p);
            }
        }
        (min, max)
    }

    /// Partitions `order[start..end]` at the cheapest of `BINS - 1` planes per axis over
    /// the centroids' box, returning the first index of the right side; `None` when no
    /// plane beats a leaf.
    fn sah_split(
        &mut self,
        start: usize,
        end: usize,
        node_area: f64,
        centroids: &[DVec3],
    ) -> Option<usize> {
        let mut cmin = DVec3::INFINITY;
        let mut cmax = DVec3::NEG_INFINITY;
        for &i in &self.order[start..end] {
            cmin = cmin.min(centroids[i as usize]);
            cmax = cmax.max(centroids[i as usize]);
        }
        let bin_of = |c: DVec3, axis: usize| {
            let extent = cmax[axis] - cmin[axis];
            (((c[axis] - cmin[axis]) / extent * BINS as f64) as usize).min(BINS - 1)
        };
        let mut best: Option<(f64, usize, usize)> = None;
        for axis in 0..3 {
            if cmax[axis] <= cmin[axis] {
                continue;
            }
            let mut boxes = [(DVec3::INFINITY, DVec3::NEG_INFINITY); BINS];
            let mut counts = [0usize; BINS];
            for &i in &self.order[start..end] {
                let b = bin_of(centroids[i as usize], axis);
                counts[b] += 1;
                for v in self.triangles[i as usize].vertices {
                    boxes[b].0 = boxes[b].0.min(v);
                    boxes[b].1 = boxes[b].1.max(v);
                }
            }
            // Cost of splitting after bin k: area × count on each side.
            let mut right_cost = [0.0; BINS];
            let (mut lo, mut hi, mut n) = (DVec3::INFINITY, DVec3::NEG_INFINITY, 0);
            for k in (1..BINS).rev() {
                (lo, hi, n) = (lo.min(boxes[k].0), hi.max(boxes[k].1), n + counts[k]);
                right_cost[k] = area(lo, hi) * n as f64;
            }
            let (mut lo, mut hi, mut n) = (DVec3::INFINITY, DVec3::NEG_INFINITY, 0);
            for k in 0..BINS - 1 {
                (lo, hi, n) = (lo.min(boxes[k].0), hi.max(boxes[k].1), n + counts[k]);
                let cost = area(lo, hi) * n as f64 + right_cost[k + 1];
                if n > 0 && n < end - start && best.is_none_or(|(c, _, _)| cost < c) {
                    best = Some((cost, axis, k));
                }
            }
        }
        let (cost, axis, k) = best?;
        // A leaf costs one test per triangle; a split, the children's expected tests.
        if cost / node_area >= (end - start) as f64 {
            return None;
        }
        let slice = &mut self.order[start..end];
        let mut mid = 0;
        for j in 0..slice.len() {
            if bin_of(centroids[slice[j] as usize], axis) <= k {
                slice.swap(j, mid);
                mid += 1;
            }
        }
        Some(start + mid)
    }

    /// The first triangle the ray `origin + t·direction` meets with t in (t_min, t_max),
    /// among the `sides` that count.
    pub fn closest_hit(
        &self,
        origin: DVec3,
        direction: DVec3,
        t_min: f64,
        t_max: f64,
        sides: Sides,
    ) -> Option<Hit> {
        let ray = ShearedRay::new(origin, direction);
        let mut best: Option<Hit> = None;
        let mut far = t_max;
        self.traverse(origin, direction, t_min, &mut far, |i, far| {
            let tri = &self.triangles[i];
            if let Some((t, front)) = ray.hit(tri.vertices, t_min, *far)
                && (sides == Sides::Both || front || tri.double_sided)
            {
                *far = t;
                best = Some(Hit {
                    t,
                    triangle: i,
                    front,
                });
            }
            false
        });
        best
    }

    /// Whether the ray meets any triangle, from either side, with t in (t_min, t_max).
    pub fn any_hit(&self, origin: DVec3, direction: DVec3, t_min: f64, t_max: f64) -> bool {
        let ray = ShearedRay::new(origin, direction);
        let mut far = t_max;
        let mut hit = false;
        self.traverse(origin, direction, t_min, &mut far, |i, far| {
            hit = ray.hit(self.triangles[i].vertices, t_min, *far).is_some();
            hit
        });
        hit
    }

    /// Visits the triangles of every leaf whose box the ray enters before `far`, nearer
    /// boxes first; `visit` may shorten `far` and returns true to stop.
    fn traverse(
        &self,
        origin: DVec3,
        direction: DVec3,
        t_min: f64,
        far: &mut f64,
        mut visit: impl FnMut(usize, &mut f64) -> bool,
    ) {
        if self.triangles.is_empty() {
            return;
        }
        let inv = direction.recip();
        let enter = |node: &Node, far: f64| slab(node, origin, inv, t_min, far);
        let mut stack: Vec<u32> = Vec::with_capacity(64);
        if enter(&self.nodes[0], *far).is_some() {
            stack.push(0);
        }
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index as usize];
            if node.count > 0 {
                let first = node.first as usize;
                for &i in &self.order[first..first + node.count as usize] {
                    if visit(i as usize, far) {
                        return;
                    }
                }
                continue;
            }
            let (l, r) = (node.first, node.first + 1);
            let tl = enter(&self.nodes[l as usize], *far);
            let tr = enter(&self.nodes[r as usize], *far);
            // Push the farther child first so the nearer one is visited next.
            match (tl, tr) {
                (Some(a), Some(b)) if a <= b => stack.extend([r, l]),
                (Some(_), Some(_)) => stack.extend([l, r]),
                (Some(_), None) => stack.push(l),
                (None, Some(_)) => stack.push(r),
                (None, None) => {}
            }
        }
    }
}

/// Where the ray enters the node's box, if it does within (t_min, far). A zero direction
/// component gives infinite slab distances (or NaN at a slab's face, which `min` and `max`
/// pass over), so axis-parallel rays work.
fn slab(node: &Node, origin: DVec3, inv: DVec3, t_min: f64, far: f64) -> Option<f64> {
    let t0 = (node.min - origin) * inv;
    let t1 = (node.max - origin) * inv;
    let near = t0.min(t1).max_element().max(t_min);
    let exit = t0.max(t1).min_element().min(far) * ROBUST_FAR;
    (near <= exit).then_some(near)
}

fn area(min: DVec3, max: DVec3) -> f64 {
    let d = (max - min).max(DVec3::ZERO);
    d.x * d.y + d.y * d.z + d.z * d.x
}
