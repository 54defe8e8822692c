//! `kiln validate`'s check of a graph for every scene it could meet: it is compiled with
//! every feature on (which checks every pass), then checked once per combination of scene
//! features, so that a frame that breaks only for some scenes (its output culled, say) is
//! reported too.
//!
//! Features change only which passes culling keeps, so the stages before culling run once,
//! and each scene runs the part of culling that decides whether the output is still
//! written: the stages after it report nothing a scene can change. Scenes under which
//! every `when:` comes out the same cull the same passes, so only the first of them is
//! checked. A graph without conditions costs one compile.
//!
//! Which scenes agree is read from each distinct condition's truth table over the 256
//! scenes, built once with bitwise operations: evaluating every pass's `when:` for every
//! scene cost as much as a compile on a graph of 20,000 conditional passes.

use super::{
    CompileOptions, LimitsProfile, StageTimes, back, check_output_for_scene, cull_for_scene, front,
};
use crate::desc::GraphDesc;
use crate::diagnostic::Diagnostics;
use crate::features::{Condition, SceneFeature, SceneFeatures};
use crate::hash::FxHashSet;
use std::collections::HashSet;

/// One bit per scene in a [`truth_table`].
const SCENES: usize = 1 << SceneFeature::ALL.len();
const WORDS: usize = SCENES.div_ceil(64);

/// Bit `mask` (word `mask / 64`, bit `mask % 64`) is set when a condition holds for
/// `scene(mask)`.
type Table = [u64; WORDS];

fn holds_at(t: &Table, mask: usize) -> bool {
    (t[mask / 64] >> (mask % 64)) & 1 == 1
}

fn combine(a: Table, b: Table, f: impl Fn(u64, u64) -> u64) -> Table {
    std::array::from_fn(|i| f(a[i], b[i]))
}

/// Each distinct problem is reported once, with the first feature set that shows it.
pub fn validate_for_all_scenes(desc: &GraphDesc, limits: LimitsProfile, diags: &mut Diagnostics) {
    let all = CompileOptions {
        limits,
        ..CompileOptions::default()
    };
    let times = &mut StageTimes::default();
    let Some(front) = front(desc, &all, diags, times) else {
        return;
    };
    let Some(culled) = cull_for_scene(&front, all.features, diags, times) else {
        return;
    };
    if back(&front, front.params.clone(), &all, &culled, diags, times).is_none() {
        return;
    }
    let mut seen: HashSet<(&'static str, String)> = HashSet::new();
    for features in scene_classes(desc).into_iter().skip(1) {
        let mut scene_diags = Diagnostics::default();
        check_output_for_scene(&front, features, &mut scene_diags);
        for mut d in scene_diags.items.into_iter().filter(|d| d.is_error()) {
            if !seen.insert((d.code, d.message.clone())) {
                continue;
            }
            d.message = format!("{} (for a scene with features: {features})", d.message);
            diags.push(d);
        }
    }
}

/// One scene for each way the graph's `when:` conditions can come out: every feature on
/// first, then, in mask order, the first scene of each other combination. Scenes in one
/// class cull the same passes, so they compile to the same plan.
pub(crate) fn scene_classes(desc: &GraphDesc) -> Vec<SceneFeatures> {
    let tables = distinct_truth_tables(desc);
    let conditions =
        |mask: usize| -> Vec<bool> { tables.iter().map(|t| holds_at(t, mask)).collect() };
    let mut checked: HashSet<Vec<bool>> = HashSet::from([conditions(SCENES - 1)]);
    let mut out = vec![scene(SCENES - 1)];
    out.extend(
        (0..SCENES)
            .filter(|&mask| checked.insert(conditions(mask)))
            .map(scene),
    );
    out
}

/// The scene whose features are the bits of `mask` (bit i: `SceneFeature::ALL[i]`).
fn scene(mask: usize) -> SceneFeatures {
    SceneFeature::ALL
        .into_iter()
        .enumerate()
        .filter(|(i, _)| mask & (1 << i) != 0)
        .map(|(_, f)| f)
        .collect()
}

/// Each distinct truth table of the graph's `when:` conditions, in a fixed order: two
/// scenes cull alike when every table has the same bit for both.
fn distinct_truth_tables(desc: &GraphDesc) -> Vec<Table> {
    let mut tables: Vec<Table> = desc
        .passes
        .iter()
        .filter_map(|p| p.when.as_ref())
        .map(|w| truth_table(&w.value))
        .collect::<FxHashSet<Table>>()
        .into_iter()
        .collect();
    tables.sort_unstable();
    tables
}

/// Bit `mask` is set when the condition holds for `scene(mask)`.
fn truth_table(c: &Condition) -> Table {
    match c {
        Condition::Has(f) => {
            let i = SceneFeature::ALL
                .iter()
                .position(|x| x == f)
                .expect("every feature is in ALL");
            let mut t = [0; WORDS];
            for m in (0..SCENES).filter(|m| m & (1 << i) != 0) {
                t[m / 64] |= 1 << (m % 64);
            }
            t
        }
        Condition::All(cs) => cs.iter().fold([u64::MAX; WORDS], |t, c| {
            combine(t, truth_table(c), |a, b| a & b)
        }),
        Condition::Any(cs) => cs
            .iter()
            .fold([0; WORDS], |t, c| combine(t, truth_table(c), |a, b| a | b)),
        Condition::Not(c) => truth_table(c).map(|w| !w),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truth_tables_agree_with_evaluating_each_scene() {
        let f = SceneFeature::ALL;
        let conditions = [
            Condition::Has(f[4]),
            Condition::Not(Box::new(Condition::Has(f[0]))),
            Condition::All(vec![Condition::Has(f[1]), Condition::Has(f[6])]),
            Condition::Not(Box::new(Condition::Has(f[7]))),
            Condition::Any(vec![
                Condition::Has(f[2]),
                Condition::Not(Box::new(Condition::All(vec![
                    Condition::Has(f[3]),
                    Condition::Has(f[5]),
                ]))),
            ]),
            Condition::All(vec![]),
            Condition::Any(vec![]),
        ];
        for c in &conditions {
            let t = truth_table(c);
            for mask in 0..SCENES {
                assert_eq!(holds_at(&t, mask), c.holds(scene(mask)), "{c} at {mask}");
            }
        }
    }
}
