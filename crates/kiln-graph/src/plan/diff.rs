//! Two plans compared structurally (`kiln diff`): passes added, removed, culled in one and
//! not the other, moved and changed; resources added, removed and changed with their bytes;
//! transitions and dependency edges added and removed; every memory figure with its delta.
//! A pure function of the two plans. Passes and resources are matched by name, never by
//! index, so a pass removed early in the frame does not make every later one look changed.

use super::access::Hazard;
use super::{EdgeCause, Lifetime, Name, Plan, PlannedPass, PlannedResource, State};
use crate::desc::{Access, Origin};
use serde::Serialize;
use std::collections::{HashMap, HashSet};

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanDiff {
    pub a: Side,
    pub b: Side,
    /// No section below reports a difference.
    pub equal: bool,
    pub passes: PassesDiff,
    pub resources: ResourcesDiff,
    pub transitions: TransitionsDiff,
    pub edges: EdgesDiff,
    pub memory: MemoryDiff,
    /// Plan fields that differ and have no section of their own, by their JSON name
    /// (`width`, `features`, `schedule_choice`, `physical_textures`, `declared_passes` for
    /// the declaration order alone, ...).
    pub other: Vec<&'static str>,
}

/// What one plan was compiled from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Side {
    pub graph: String,
    pub width: u32,
    pub height: u32,
    pub features: Vec<String>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PassesDiff {
    /// Declared by B, not by A, in B's declaration order.
    pub added: Vec<DeclaredPass>,
    /// Declared by A, not by B, in A's declaration order.
    pub removed: Vec<DeclaredPass>,
    /// Declared by both, run by one and culled by the other, in A's declaration order.
    pub culling: Vec<CullingChange>,
    /// Run by both, but not in the same order: see [`moved_passes`].
    pub reordered: Vec<MovedPass>,
    /// Run by both, with fields that differ, in B's order.
    pub changed: Vec<PassChange>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DeclaredPass {
    pub name: Name,
    /// Whether the plan that declares it runs it (false: culled).
    pub kept: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CullingChange {
    pub name: Name,
    /// The plan that runs it.
    pub kept_in: Which,
    /// Why the other plan culled it: the culled pass's `code` and `reason`.
    pub code: &'static str,
    pub reason: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Which {
    A,
    B,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MovedPass {
    pub name: Name,
    /// Its step (index in `passes`) in each plan.
    pub step_a: usize,
    pub step_b: usize,
    /// The pass both plans run that precedes it in B; `None` when it comes first.
    pub after_in_b: Option<Name>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassChange {
    pub name: Name,
    /// The plan fields of the pass that differ: `kind`, `shader`, `entry`, `label`,
    /// `group`, `side_effect`, `params`, `slots`, `defaulted`, `accesses`, `dispatch`.
    pub fields: Vec<&'static str>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ResourcesDiff {
    /// Used by B's passes, not by A's, in B's order.
    pub added: Vec<ResourceEntry>,
    /// Used by A's passes, not by B's, in A's order.
    pub removed: Vec<ResourceEntry>,
    /// Used by both, with fields that differ, in B's order.
    pub changed: Vec<ResourceChange>,
    /// Declared and used by no pass in B, but not so in A (used, or not declared).
    pub unused_added: Vec<Name>,
    /// Declared and used by no pass in A, but not so in B.
    pub unused_removed: Vec<Name>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResourceEntry {
    pub name: Name,
    pub origin: Origin,
    pub bytes: u64,
    pub heap_bytes: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResourceChange {
    pub name: Name,
    pub bytes: Change,
    pub heap_bytes: Change,
    /// The plan fields that differ: `origin`, `desc`, `usages`, `bytes`, `heap_bytes`,
    /// `lifetime` (its first or last pass, by name: a shift of steps alone is not a
    /// change), `transient_attachment`, `physical_texture` (the resources it shares one
    /// with, by name: slot numbers alone are not compared), `arena_offset`, `heap_offset`.
    pub fields: Vec<&'static str>,
}

/// A figure in A and in B, and B minus A.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Change {
    pub a: u64,
    pub b: u64,
    pub delta: i128,
}

impl Change {
    pub fn new(a: u64, b: u64) -> Self {
        Change {
            a,
            b,
            delta: i128::from(b) - i128::from(a),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TransitionsDiff {
    /// In B and not in A (each pass's transitions compared as a multiset), in B's order.
    pub added: Vec<PassTransition>,
    /// In A and not in B, in A's order.
    pub removed: Vec<PassTransition>,
}

/// One transition before one pass.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassTransition {
    pub pass: Name,
    pub resource: Name,
    pub access: Access,
    pub before: State,
    pub after: State,
    pub hazard: Option<Hazard>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct EdgesDiff {
    /// Dependency edges in B and not in A, compared by pass and resource names.
    pub added: Vec<NamedEdge>,
    pub removed: Vec<NamedEdge>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct NamedEdge {
    pub from: Name,
    pub to: Name,
    pub cause: EdgeCause,
    pub resource: Option<Name>,
    pub orders: bool,
    pub keeps_alive: bool,
}

/// Every memory figure of the plans, whether it changed or not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct MemoryDiff {
    pub naive_bytes: Change,
    pub lower_bound_bytes: Change,
    pub heap_bytes: Change,
    pub physical_bytes: Change,
    pub transient_attachment_bytes: Change,
    pub tiled_lower_bound_bytes: Change,
    pub buffer_arena_bytes: Change,
    /// `stats.persistent_bytes`: imported and history resources.
    pub persistent_bytes: Change,
}

impl MemoryDiff {
    /// The figures by their JSON names, in the order above.
    pub fn figures(&self) -> [(&'static str, Change); 8] {
        [
            ("naive_bytes", self.naive_bytes),
            ("lower_bound_bytes", self.lower_bound_bytes),
            ("heap_bytes", self.heap_bytes),
            ("physical_bytes", self.physical_bytes),
            (
                "transient_attachment_bytes",
                self.transient_attachment_bytes,
            ),
            ("tiled_lower_bound_bytes", self.tiled_lower_bound_bytes),
            ("buffer_arena_bytes", self.buffer_arena_bytes),
            ("persistent_bytes", self.persistent_bytes),
        ]
    }
}

pub fn diff_plans(a: &Plan, b: &Plan) -> PlanDiff {
    let passes = passes_diff(a, b);
    let resources = resources_diff(a, b);
    let transitions = transitions_diff(a, b);
    let edges = edges_diff(a, b);
    let memory = memory_diff(a, b);
    let other = other_fields(a, b);
    let equal = passes == PassesDiff::default()
        && resources == ResourcesDiff::default()
        && transitions == TransitionsDiff::default()
        && edges == EdgesDiff::default()
        && memory.figures().iter().all(|(_, c)| c.delta == 0)
        && other.is_empty();
    PlanDiff {
        a: side(a),
        b: side(b),
        equal,
        passes,
        resources,
        transitions,
        edges,
        memory,
        other,
    }
}

fn side(p: &Plan) -> Side {
    Side {
        graph: p.graph.clone(),
        width: p.width,
        height: p.height,
        features: p.features.clone(),
    }
}

fn by_name<T>(items: &[T], name: impl Fn(&T) -> &Name) -> HashMap<&str, &T> {
    items.iter().map(|x| (name(x).as_ref(), x)).collect()
}

fn passes_diff(a: &Plan, b: &Plan) -> PassesDiff {
    let declared_a: HashSet<&str> = a.declared_passes.iter().map(|n| n.as_ref()).collect();
    let declared_b: HashSet<&str> = b.declared_passes.iter().map(|n| n.as_ref()).collect();
    let kept_a = by_name(&a.passes, |p| &p.name);
    let kept_b = by_name(&b.passes, |p| &p.name);
    let only = |plan: &Plan, other: &HashSet<&str>, kept: &HashMap<&str, &PlannedPass>| {
        plan.declared_passes
            .iter()
            .filter(|n| !other.contains(n.as_ref()))
            .map(|n| DeclaredPass {
                name: n.clone(),
                kept: kept.contains_key(n.as_ref()),
            })
            .collect()
    };
    let culled_a = by_name(&a.culled, |c| &c.pass);
    let culled_b = by_name(&b.culled, |c| &c.pass);
    let culling = a
        .declared_passes
        .iter()
        .filter(|n| declared_b.contains(n.as_ref()))
        .filter_map(|n| {
            let (kept_in, culled) = match (culled_a.get(n.as_ref()), culled_b.get(n.as_ref())) {
                (None, Some(c)) => (Which::A, c),
                (Some(c), None) => (Which::B, c),
                _ => return None,
            };
            Some(CullingChange {
                name: n.clone(),
                kept_in,
                code: culled.code,
                reason: culled.reason.clone(),
            })
        })
        .collect();
    let changed = b
        .passes
        .iter()
        .filter_map(|pb| {
            let pa = kept_a.get(pb.name.as_ref())?;
            let fields = pass_fields(pa, pb);
            (!fields.is_empty()).then(|| PassChange {
                name: pb.name.clone(),
                fields,
            })
        })
        .collect();
    PassesDiff {
        added: only(b, &declared_a, &kept_b),
        removed: only(a, &declared_b, &kept_a),
        culling,
        reordered: moved_passes(a, b),
        changed,
    }
}

fn pass_fields(a: &PlannedPass, b: &PlannedPass) -> Vec<&'static str> {
    let checks = [
        ("kind", a.kind == b.kind),
        ("shader", a.shader == b.shader),
        ("entry", a.entry == b.entry),
        ("label", a.label == b.label),
        ("group", a.group == b.group),
        ("side_effect", a.side_effect == b.side_effect),
        ("params", a.params == b.params),
        ("slots", a.slots == b.slots),
        ("defaulted", a.defaulted == b.defaulted),
        ("accesses", a.accesses == b.accesses),
        ("dispatch", a.dispatch == b.dispatch),
    ];
    checks
        .into_iter()
        .filter(|(_, same)| !same)
        .map(|(f, _)| f)
        .collect()
}

/// The passes both plans run whose order changed. Of the passes run by both, the longest
/// sequence that runs in the same relative order in A and in B is taken as standing
/// still; every other common pass is reported as moved. One pass moved anywhere is one
/// entry, and so is a swap of two neighbours. Passes run by one plan only do not count:
/// removing a pass moves nothing. In B's order.
pub fn moved_passes(a: &Plan, b: &Plan) -> Vec<MovedPass> {
    let step_a: HashMap<&str, usize> = a
        .passes
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_ref(), i))
        .collect();
    // The common passes in B's order, with their steps in A.
    let common: Vec<(usize, usize)> = b
        .passes
        .iter()
        .enumerate()
        .filter_map(|(sb, p)| step_a.get(p.name.as_ref()).map(|&sa| (sb, sa)))
        .collect();
    let still = longest_increasing(&common.iter().map(|c| c.1).collect::<Vec<_>>());
    common
        .iter()
        .enumerate()
        .filter(|(k, _)| !still[*k])
        .map(|(k, &(sb, sa))| MovedPass {
            name: b.passes[sb].name.clone(),
            step_a: sa,
            step_b: sb,
            after_in_b: k
                .checked_sub(1)
                .map(|prev| b.passes[common[prev].0].name.clone()),
        })
        .collect()
}

/// Which items of `xs` (distinct) make up one longest strictly increasing subsequence:
/// patience sorting, O(n log n). Of several, the one the sweep ends on, which is fixed by
/// the input.
fn longest_increasing(xs: &[usize]) -> Vec<bool> {
    // tails[k]: the index of the smallest last item of an increasing run of length k + 1.
    let mut tails: Vec<usize> = Vec::new();
    let mut prev: Vec<Option<usize>> = vec![None; xs.len()];
    for (i, &x) in xs.iter().enumerate() {
        let k = tails.partition_point(|&t| xs[t] < x);
        prev[i] = k.checked_sub(1).map(|j| tails[j]);
        if k == tails.len() {
            tails.push(i);
        } else {
            tails[k] = i;
        }
    }
    let mut member = vec![false; xs.len()];
    let mut at = tails.last().copied();
    while let Some(i) = at {
        member[i] = true;
        at = prev[i];
    }
    member
}

fn resources_diff(a: &Plan, b: &Plan) -> ResourcesDiff {
    let used_a = by_name(&a.resources, |r| &r.name);
    let used_b = by_name(&b.resources, |r| &r.name);
    let entry = |r: &PlannedResource| ResourceEntry {
        name: r.name.clone(),
        origin: r.origin,
        bytes: r.bytes,
        heap_bytes: r.heap_bytes,
    };
    let only = |plan: &Plan, other: &HashMap<&str, &PlannedResource>| -> Vec<ResourceEntry> {
        plan.resources
            .iter()
            .filter(|r| !other.contains_key(r.name.as_ref()))
            .map(entry)
            .collect()
    };
    let (sharing_a, sharing_b) = (Sharing::of(a), Sharing::of(b));
    let changed = b
        .resources
        .iter()
        .filter_map(|rb| {
            let ra = used_a.get(rb.name.as_ref())?;
            let fields = resource_fields((a, &sharing_a, ra), (b, &sharing_b, rb));
            (!fields.is_empty()).then(|| ResourceChange {
                name: rb.name.clone(),
                bytes: Change::new(ra.bytes, rb.bytes),
                heap_bytes: Change::new(ra.heap_bytes, rb.heap_bytes),
                fields,
            })
        })
        .collect();
    let unused_a: HashSet<&str> = a.unused_resources.iter().map(|n| n.as_ref()).collect();
    let unused_b: HashSet<&str> = b.unused_resources.iter().map(|n| n.as_ref()).collect();
    let newly = |plan: &Plan, other: &HashSet<&str>| -> Vec<Name> {
        plan.unused_resources
            .iter()
            .filter(|n| !other.contains(n.as_ref()))
            .cloned()
            .collect()
    };
    ResourcesDiff {
        added: only(b, &used_a),
        removed: only(a, &used_b),
        changed,
        unused_added: newly(b, &unused_a),
        unused_removed: newly(a, &unused_b),
    }
}

/// Which resources share each physical texture, by slot: slots are numbered in the order
/// textures are made, so one texture fewer renumbers the rest, and a slot's number alone
/// says nothing.
struct Sharing<'p>(HashMap<u32, Vec<&'p str>>);

impl<'p> Sharing<'p> {
    fn of(p: &'p Plan) -> Self {
        Sharing(
            p.physical_textures
                .iter()
                .map(|t| {
                    let mut names: Vec<&str> = t.resources.iter().map(|n| n.as_ref()).collect();
                    names.sort_unstable();
                    (t.slot, names)
                })
                .collect(),
        )
    }

    /// The resources in `r`'s physical texture (itself included); `None` for a resource
    /// with none (a buffer, an imported texture).
    fn of_resource(&self, r: &PlannedResource) -> Option<&[&'p str]> {
        r.physical_slot
            .and_then(|s| self.0.get(&s))
            .map(Vec::as_slice)
    }
}

fn resource_fields(
    (pa, sa, a): (&Plan, &Sharing, &PlannedResource),
    (pb, sb, b): (&Plan, &Sharing, &PlannedResource),
) -> Vec<&'static str> {
    let span = |p: &Plan, l: Lifetime| {
        let name = |s: u32| p.passes.get(s as usize).map(|x| x.name.clone());
        (name(l.first), name(l.last))
    };
    let checks = [
        ("origin", a.origin == b.origin),
        ("desc", a.desc == b.desc),
        ("usages", a.usages == b.usages),
        ("bytes", a.bytes == b.bytes),
        ("heap_bytes", a.heap_bytes == b.heap_bytes),
        ("lifetime", span(pa, a.lifetime) == span(pb, b.lifetime)),
        (
            "transient_attachment",
            a.transient_attachment == b.transient_attachment,
        ),
        ("physical_texture", sa.of_resource(a) == sb.of_resource(b)),
        ("arena_offset", a.arena_offset == b.arena_offset),
        ("heap_offset", a.heap_offset == b.heap_offset),
    ];
    checks
        .into_iter()
        .filter(|(_, same)| !same)
        .map(|(f, _)| f)
        .collect()
}

fn transitions_diff(a: &Plan, b: &Plan) -> TransitionsDiff {
    let all = |p: &Plan| -> Vec<PassTransition> {
        p.passes
            .iter()
            .flat_map(|pass| {
                pass.transitions.iter().map(|t| PassTransition {
                    pass: pass.name.clone(),
                    resource: t.resource.clone(),
                    access: t.access,
                    before: t.before,
                    after: t.after,
                    hazard: t.hazard,
                })
            })
            .collect()
    };
    let (ta, tb) = (all(a), all(b));
    TransitionsDiff {
        added: multiset_minus(&tb, &ta),
        removed: multiset_minus(&ta, &tb),
    }
}

/// The items of `xs` left when each item of `ys` takes away one equal item, grouped by pass
/// so that only one pass's transitions are ever compared with each other.
fn multiset_minus(xs: &[PassTransition], ys: &[PassTransition]) -> Vec<PassTransition> {
    let mut pool: HashMap<&str, Vec<&PassTransition>> = HashMap::new();
    for y in ys {
        pool.entry(y.pass.as_ref()).or_default().push(y);
    }
    xs.iter()
        .filter(|x| {
            let Some(candidates) = pool.get_mut(x.pass.as_ref()) else {
                return true;
            };
            match candidates.iter().position(|y| *y == *x) {
                Some(i) => {
                    candidates.swap_remove(i);
                    false
                }
                None => true,
            }
        })
        .cloned()
        .collect()
}

fn named_edges(p: &Plan) -> Vec<NamedEdge> {
    p.edges
        .iter()
        .map(|e| NamedEdge {
            from: p.declared_passes[e.from as usize].clone(),
            to: p.declared_passes[e.to as usize].clone(),
            cause: e.cause,
            resource: e.resource.map(|r| p.declared_resources[r as usize].clone()),
            orders: e.orders,
            keeps_alive: e.keeps_alive,
        })
        .collect()
}

fn edges_diff(a: &Plan, b: &Plan) -> EdgesDiff {
    let (ea, eb) = (named_edges(a), named_edges(b));
    let set_a: HashSet<&NamedEdge> = ea.iter().collect();
    let set_b: HashSet<&NamedEdge> = eb.iter().collect();
    EdgesDiff {
        added: eb.iter().filter(|e| !set_a.contains(e)).cloned().collect(),
        removed: ea.iter().filter(|e| !set_b.contains(e)).cloned().collect(),
    }
}

fn memory_diff(a: &Plan, b: &Plan) -> MemoryDiff {
    let (ma, mb) = (&a.memory, &b.memory);
    MemoryDiff {
        naive_bytes: Change::new(ma.naive_bytes, mb.naive_bytes),
        lower_bound_bytes: Change::new(ma.lower_bound_bytes, mb.lower_bound_bytes),
        heap_bytes: Change::new(ma.heap_bytes, mb.heap_bytes),
        physical_bytes: Change::new(ma.physical_bytes, mb.physical_bytes),
        transient_attachment_bytes: Change::new(
            ma.transient_attachment_bytes,
            mb.transient_attachment_bytes,
        ),
        tiled_lower_bound_bytes: Change::new(
            ma.tiled_lower_bound_bytes,
            mb.tiled_lower_bound_bytes,
        ),
        buffer_arena_bytes: Change::new(a.buffer_arena_bytes, b.buffer_arena_bytes),
        persistent_bytes: Change::new(a.stats.persistent_bytes, b.stats.persistent_bytes),
    }
}

/// Physical textures as a list in a fixed order, their slot numbers left out.
fn without_slots(textures: &[super::PhysicalTexture]) -> Vec<super::PhysicalTexture> {
    let mut out: Vec<super::PhysicalTexture> = textures
        .iter()
        .map(|t| {
            let mut t = t.clone();
            t.slot = 0;
            t.resources.sort();
            t
        })
        .collect();
    out.sort_by(|x, y| x.resources.cmp(&y.resources));
    out
}

/// The fields no section covers. `graph` (the name) is shown, not compared: two files that
/// compile to the same plan under different names are equal. `stats` are counts of what
/// the sections compare.
fn other_fields(a: &Plan, b: &Plan) -> Vec<&'static str> {
    let same_set = |x: &[Name], y: &[Name]| {
        let (mut x, mut y) = (x.to_vec(), y.to_vec());
        x.sort();
        y.sort();
        x == y
    };
    let checks = [
        ("width", a.width == b.width),
        ("height", a.height == b.height),
        ("features", a.features == b.features),
        ("limits", a.limits == b.limits),
        ("schedule", a.schedule == b.schedule),
        ("schedule_choice", a.schedule_choice == b.schedule_choice),
        (
            "physical_textures",
            without_slots(&a.physical_textures) == without_slots(&b.physical_textures),
        ),
        ("layout", a.layout == b.layout),
        // The sets are compared by the pass and resource sections; here, their order.
        (
            "declared_passes",
            a.declared_passes == b.declared_passes
                || !same_set(&a.declared_passes, &b.declared_passes),
        ),
        (
            "declared_resources",
            a.declared_resources == b.declared_resources
                || !same_set(&a.declared_resources, &b.declared_resources),
        ),
    ];
    checks
        .into_iter()
        .filter(|(_, same)| !same)
        .map(|(f, _)| f)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{CompileOptions, compile, fixture};
    use crate::diagnostic::Diagnostics;

    fn plan(passes: &[(&str, &[&str], &[&str])]) -> Plan {
        let desc = fixture::chain(passes);
        compile(
            &desc,
            &CompileOptions::default(),
            &mut Diagnostics::default(),
        )
        .expect("compiles")
    }

    /// Four independent producers feeding one consumer: any order of them is valid, and the
    /// declaration order is the schedule.
    fn fan(order: &[&'static str]) -> Plan {
        let mut passes: Vec<(&str, &[&str], &[&str])> = order
            .iter()
            .map(|&n| match n {
                "p1" => ("p1", &[][..], &["t1"][..]),
                "p2" => ("p2", &[][..], &["t2"][..]),
                "p3" => ("p3", &[][..], &["t3"][..]),
                _ => ("p4", &[][..], &["t4"][..]),
            })
            .collect();
        passes.push(("out", &["t1", "t2", "t3", "t4"], &["out"]));
        plan(&passes)
    }

    #[test]
    fn a_plan_against_itself_is_equal() {
        let p = fan(&["p1", "p2", "p3", "p4"]);
        let d = diff_plans(&p, &p);
        assert!(d.equal, "{d:?}");
        assert_eq!(d.passes, PassesDiff::default());
        assert!(d.memory.figures().iter().all(|(_, c)| c.delta == 0));
    }

    #[test]
    fn one_pass_moved_is_one_move() {
        let a = fan(&["p1", "p2", "p3", "p4"]);
        // p1 moved to the end: every other pass's step changes, but p1 alone moved.
        let b = fan(&["p2", "p3", "p4", "p1"]);
        let d = diff_plans(&a, &b);
        let moved: Vec<(&str, usize, usize)> = d
            .passes
            .reordered
            .iter()
            .map(|m| (m.name.as_ref(), m.step_a, m.step_b))
            .collect();
        assert_eq!(moved, [("p1", 0, 3)]);
        assert_eq!(d.passes.reordered[0].after_in_b.as_deref(), Some("p4"));
        assert!(!d.equal);
        assert!(d.passes.added.is_empty() && d.passes.removed.is_empty());
        // A swap of neighbours is one move too.
        let c = fan(&["p2", "p1", "p3", "p4"]);
        assert_eq!(diff_plans(&a, &c).passes.reordered.len(), 1);
        // The reverse order keeps one pass in place and moves the other three.
        let r = fan(&["p4", "p3", "p2", "p1"]);
        assert_eq!(diff_plans(&a, &r).passes.reordered.len(), 3);
    }

    #[test]
    fn longest_increasing_is_longest() {
        for (xs, len) in [
            (vec![], 0),
            (vec![0], 1),
            (vec![3, 2, 1, 0], 1),
            (vec![0, 1, 2, 3], 4),
            (vec![1, 2, 3, 0], 3),
            (vec![2, 0, 3, 1, 4], 3),
        ] {
            let m = longest_increasing(&xs);
            let chosen: Vec<usize> = xs
                .iter()
                .zip(&m)
                .filter(|(_, k)| **k)
                .map(|(x, _)| *x)
                .collect();
            assert_eq!(chosen.len(), len, "{xs:?}");
            assert!(
                chosen.windows(2).all(|w| w[0] < w[1]),
                "{xs:?} -> {chosen:?}"
            );
        }
    }

    #[test]
    fn a_removed_pass_takes_its_resources_and_transitions() {
        let a = plan(&[
            ("p", &[], &["t"]),
            ("q", &["t"], &["u"]),
            ("out", &["u"], &["out"]),
        ]);
        let b = plan(&[("p", &[], &["u"]), ("out", &["u"], &["out"])]);
        let d = diff_plans(&a, &b);
        let names = |xs: &[DeclaredPass]| xs.iter().map(|x| x.name.to_string()).collect::<Vec<_>>();
        assert_eq!(names(&d.passes.removed), ["q"]);
        assert!(d.passes.added.is_empty());
        let removed: Vec<&str> = d
            .resources
            .removed
            .iter()
            .map(|r| r.name.as_ref())
            .collect();
        assert_eq!(removed, ["t"]);
        assert!(d.transitions.removed.iter().any(|t| &*t.pass == "q"));
        assert!(
            d.passes
                .changed
                .iter()
                .any(|c| &*c.name == "p" && c.fields == ["accesses"])
        );
        assert_eq!(
            d.memory.naive_bytes.delta,
            -(a.memory.naive_bytes as i128) / 2
        );
        assert!(d.passes.reordered.is_empty(), "{:?}", d.passes.reordered);
    }

    #[test]
    fn a_change_no_section_covers_is_still_a_difference() {
        let a = fan(&["p1", "p2", "p3", "p4"]);
        let mut b = a.clone();
        b.width += 1;
        let d = diff_plans(&a, &b);
        assert!(!d.equal);
        assert_eq!(d.other, ["width"]);
        // The name alone is not compared.
        let mut c = a.clone();
        c.graph = "renamed".into();
        assert!(diff_plans(&a, &c).equal);
    }
}
