//! The plan's transient buffers as wgpu buffers. The compiler places them in one arena,
//! sharing bytes between buffers whose lifetimes do not overlap. wgpu tracks usage per
//! buffer object, not per range: a pass that reads one transient buffer and writes another
//! would use one buffer as read-only and read-write storage at once, which wgpu refuses.
//! So the arena is split into groups, each its own wgpu buffer covering its members'
//! arena ranges, and two buffers that one pass uses are never in the same group. Buffers
//! that share bytes are never used by one pass, so they can stay together and keep their
//! aliasing.

use kiln_graph::plan::{Plan, ResourceShape};

/// One wgpu buffer of the arena: it holds arena bytes `base..base + size`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GroupSpec {
    pub base: u64,
    pub size: u64,
    /// The plan resources in it.
    pub members: Vec<usize>,
}

/// The groups, and for each plan resource the group it is in.
pub fn group_buffers(plan: &Plan) -> (Vec<GroupSpec>, Vec<Option<usize>>) {
    // The passes that use each transient buffer, in schedule order.
    let index: std::collections::HashMap<&str, usize> = plan
        .resources
        .iter()
        .enumerate()
        .map(|(i, r)| (&*r.name, i))
        .collect();
    let mut users: Vec<Vec<usize>> = vec![Vec::new(); plan.resources.len()];
    for (p, pass) in plan.passes.iter().enumerate() {
        let names = pass
            .accesses
            .iter()
            .map(|a| &a.resource)
            .chain(pass.slots.iter().map(|(_, r)| r));
        for name in names {
            if let Some(&i) = index.get(&**name)
                && users[i].last() != Some(&p)
            {
                users[i].push(p);
            }
        }
    }
    let shares_a_pass = |a: &[usize], b: &[usize]| {
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].cmp(&b[j]) {
                std::cmp::Ordering::Equal => return true,
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
            }
        }
        false
    };
    let mut groups: Vec<GroupSpec> = Vec::new();
    let mut group_of = vec![None; plan.resources.len()];
    for (i, r) in plan.resources.iter().enumerate() {
        let (Some(offset), ResourceShape::Buffer { size }) = (r.arena_offset, &r.desc) else {
            continue;
        };
        let end = offset + size;
        let fits = groups.iter().position(|g| {
            g.members
                .iter()
                .all(|&m| !shares_a_pass(&users[m], &users[i]))
        });
        let g = match fits {
            Some(g) => g,
            None => {
                groups.push(GroupSpec {
                    base: offset,
                    size: 0,
                    members: Vec::new(),
                });
                groups.len() - 1
            }
        };
        let group = &mut groups[g];
        let group_end = (group.base + group.size).max(end);
        group.base = group.base.min(offset);
        group.size = group_end - group.base;
        group.members.push(i);
        group_of[i] = Some(g);
    }
    (groups, group_of)
}
