//! `kiln validate`'s check of a graph for every scene it could meet: it is compiled with
//! every feature on (which checks every pass), then checked once per combination of scene
//! features, so that a frame that breaks only for some scenes (its output culled, say) is
//! reported too.
//!
//! Features change only which passes culling keeps, so the stages before culling run once,
//! and each scene runs culling alone: the stages after it report nothing a scene can
//! change. Scenes under which every `when:` comes out the same cull the same passes, so
//! only the first of them is checked. A graph without conditions costs one compile.

use super::{CompileOptions, LimitsProfile, StageTimes, back, cull_for_scene, front};
use crate::desc::GraphDesc;
use crate::diagnostic::Diagnostics;
use crate::features::{SceneFeature, SceneFeatures};
use std::collections::HashSet;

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
    if back(&front, &all, &culled, diags, times).is_none() {
        return;
    }
    let mut checked: HashSet<Vec<bool>> = HashSet::from([conditions(desc, all.features)]);
    let mut seen: HashSet<(&'static str, String)> = HashSet::new();
    let count = SceneFeature::ALL.len();
    for mask in 0u32..(1 << count) {
        let features: SceneFeatures = SceneFeature::ALL
            .into_iter()
            .enumerate()
            .filter(|(i, _)| mask & (1 << i) != 0)
            .map(|(_, f)| f)
            .collect();
        if !checked.insert(conditions(desc, features)) {
            continue;
        }
        let mut scene_diags = Diagnostics::default();
        cull_for_scene(&front, features, &mut scene_diags, times);
        for mut d in scene_diags.items.into_iter().filter(|d| d.is_error()) {
            if !seen.insert((d.code, d.message.clone())) {
                continue;
            }
            d.message = format!("{} (for a scene with features: {features})", d.message);
            diags.push(d);
        }
    }
}

/// Whether each pass's `when:` holds for `features`: all that culling reads of them.
fn conditions(desc: &GraphDesc, features: SceneFeatures) -> Vec<bool> {
    desc.passes
        .iter()
        .filter_map(|p| p.when.as_ref())
        .map(|w| w.value.holds(features))
        .collect()
}
