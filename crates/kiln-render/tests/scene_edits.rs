//! Scene edits on an uploaded scene render exactly what the same scene renders when loaded
//! from a file that already holds the edit (compared bit for bit on lavapipe, whose frames
//! are deterministic). Each case also checks that the edit changed the frame, so a stale
//! upload cannot pass, and that edits which change the scene's features ask for a re-plan.

mod support;

use kiln_render::scene_gpu::GpuScene;
use kiln_render::scene_gpu::edit::SceneEdit;
use kiln_render::{Executor, FrameView, Gpu};
use kiln_scene::scene::Scene;
use std::path::Path;
use support::{courtyard_text as courtyard, differing, gpu, ldr, shipped_graph};

const SIZE: (u32, u32) = (160, 96);

fn executor(gpu: &Gpu, scene: &Scene, gpu_scene: &GpuScene) -> Executor {
    support::executor(
        gpu,
        &shipped_graph("minimal.graph.ron"),
        Some((scene, gpu_scene)),
        SIZE,
    )
}

fn frame(gpu: &Gpu, exec: &mut Executor, scene: &GpuScene) -> Vec<u8> {
    let view = FrameView::of_scene(scene, SIZE.0, SIZE.1);
    exec.render(gpu, Some(scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    ldr(gpu, exec)
}

/// A plane and a ball under a sun, with no local light.
const SUNLIT: &str = r#"Scene(
    materials: {"ball": Material(base_color: (0.8, 0.3, 0.2, 1.0), roughness: 0.4)},
    entities: [
        Entity(name: "ground", mesh: Plane(size: (10.0, 10.0))),
        Entity(name: "ball", translation: (0.0, 1.0, 0.0), mesh: Sphere(radius: 1.0), material: "ball"),
        Entity(name: "sun", translation: (3.0, 5.0, 2.0), look_at: (0.0, 0.0, 0.0),
            light: Directional(illuminance: 20000.0)),
        Entity(name: "camera", translation: (0.0, 2.5, 6.0), look_at: (0.0, 0.8, 0.0),
            camera: Perspective(fov_y_degrees: 50.0, near: 0.1)),
    ],
)"#;

fn load_text(dir: &Path, name: &str, text: &str) -> Scene {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    kiln_scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` is not in the scene");
    text.replacen(from, to, 1)
}

fn entity(s: &Scene, name: &str) -> usize {
    s.entities
        .iter()
        .position(|e| e.name == name)
        .unwrap_or_else(|| panic!("no entity `{name}`"))
}

fn light_on(s: &Scene, name: &str) -> usize {
    s.entities[entity(s, name)].light.expect("a light")
}

fn material(s: &Scene, name: &str) -> usize {
    s.materials.iter().position(|m| m.name == name).unwrap()
}

/// Bring `live`'s document to `edited`'s for one change, and name the edits to apply.
type Change = fn(&mut Scene, &Scene) -> Vec<SceneEdit>;

struct Case {
    name: &'static str,
    base: fn() -> String,
    edit: fn(&str) -> String,
    change: Change,
    replan: bool,
}

fn move_entity(live: &mut Scene, edited: &Scene, name: &str) -> Vec<SceneEdit> {
    let i = entity(live, name);
    live.entities[i].local = edited.entities[i].local;
    live.update_world_transforms().unwrap();
    vec![SceneEdit::Transform(i)]
}

fn copy_light(live: &mut Scene, edited: &Scene, on: &str) -> Vec<SceneEdit> {
    let i = light_on(live, on);
    live.lights[i] = edited.lights[i].clone();
    vec![SceneEdit::Light(i)]
}

fn copy_material(live: &mut Scene, edited: &Scene, name: &str) -> Vec<SceneEdit> {
    let i = material(live, name);
    live.materials[i] = edited.materials[i].clone();
    vec![SceneEdit::Material(i)]
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "the pillar moves, its orb with it",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "translation: (0.0, 1.25, -6.0)",
                    "translation: (1.5, 1.25, -4.5)",
                )
            },
            change: |l, e| move_entity(l, e, "pillar"),
            replan: false,
        },
        Case {
            name: "a lantern moves with its light",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "translation: (-6.0, 2.2, 3.0)",
                    "translation: (-3.0, 1.2, 2.0)",
                )
            },
            change: |l, e| move_entity(l, e, "lantern_west"),
            replan: false,
        },
        Case {
            name: "the camera moves",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "translation: (9.0, 5.0, 12.0)",
                    "translation: (-7.0, 4.0, 11.0)",
                )
            },
            change: |l, e| move_entity(l, e, "camera"),
            replan: false,
        },
        Case {
            name: "a lantern's colour, intensity and range",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "light: Point(color: (1.0, 0.8, 0.5), intensity: 400.0, range: 12.0)",
                    "light: Point(color: (0.2, 1.0, 0.3), intensity: 1500.0, range: 8.0)",
                )
            },
            change: |l, e| copy_light(l, e, "lantern_west"),
            replan: false,
        },
        Case {
            name: "the spot's cone",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "inner_cone_degrees: 12.0, outer_cone_degrees: 20.0",
                    "inner_cone_degrees: 25.0, outer_cone_degrees: 40.0",
                )
            },
            change: |l, e| copy_light(l, e, "spot_pillar"),
            replan: false,
        },
        Case {
            name: "the sun stops casting shadows",
            base: courtyard,
            edit: |t| {
                let start = t.find("shadows: Shadows(").unwrap();
                let end = start + t[start..].find("),").unwrap() + 2;
                format!("{}{}", &t[..start], &t[end..])
            },
            change: |l, e| copy_light(l, e, "sun"),
            replan: true,
        },
        Case {
            // The sky's sky-view table is made again for the new sun angle (its key), in
            // the frame after the edit.
            name: "the sun sinks towards the horizon",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "translation: (20.0, 30.0, 15.0),\n            look_at: (0.0, 0.0, 0.0),",
                    "translation: (20.0, 4.0, 15.0),\n            look_at: (0.0, 0.0, 0.0),",
                )
            },
            change: |l, e| {
                let mut edits = move_entity(l, e, "sun");
                edits.extend(copy_light(l, e, "sun"));
                edits
            },
            replan: false,
        },
        Case {
            // The sky-view table holds azimuths from the sun's and is keyed by its
            // elevation alone: after a turn the frame must still be the edited file's.
            name: "the sun turns about the vertical",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "translation: (20.0, 30.0, 15.0),\n            look_at: (0.0, 0.0, 0.0),",
                    "translation: (15.0, 30.0, -20.0),\n            look_at: (0.0, 0.0, 0.0),",
                )
            },
            change: |l, e| {
                let mut edits = move_entity(l, e, "sun");
                edits.extend(copy_light(l, e, "sun"));
                edits
            },
            replan: false,
        },
        Case {
            name: "gold becomes rough copper",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "base_color: (1.0, 0.77, 0.34, 1.0), metallic: 1.0, roughness: 0.25",
                    "base_color: (0.95, 0.64, 0.54, 1.0), metallic: 1.0, roughness: 0.6",
                )
            },
            change: |l, e| copy_material(l, e, "gold"),
            replan: false,
        },
        Case {
            name: "the hedge becomes blended",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "base_color: (0.1, 0.35, 0.08, 1.0),\n            roughness: 0.95,\n            alpha_mode: Mask(cutoff: 0.4),",
                    "base_color: (0.1, 0.35, 0.08, 0.5),\n            roughness: 0.95,\n            alpha_mode: Blend,",
                )
            },
            change: |l, e| copy_material(l, e, "hedge"),
            replan: true,
        },
        Case {
            name: "a hazier sky",
            base: courtyard,
            edit: |t| replace_once(t, "Sky(turbidity: 2.5,", "Sky(turbidity: 9.0,"),
            change: |l, e| {
                l.environment = e.environment.clone();
                vec![SceneEdit::Environment]
            },
            replan: false,
        },
        Case {
            name: "a dimmer sky",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "ground_albedo: (0.3, 0.3, 0.3), intensity: 1.0)",
                    "ground_albedo: (0.3, 0.3, 0.3), intensity: 0.4)",
                )
            },
            change: |l, e| {
                l.environment = e.environment.clone();
                vec![SceneEdit::Environment]
            },
            replan: false,
        },
        Case {
            name: "a crate is added",
            base: courtyard,
            edit: |t| {
                replace_once(
                    t,
                    "    ],\n    environment:",
                    "        Entity(name: \"new_crate\", translation: (1.0, 0.75, 3.5), mesh: Cube(size: (1.5, 1.5, 1.5)), material: \"brick\"),\n    ],\n    environment:",
                )
            },
            change: |l, e| {
                l.meshes.push(e.meshes.last().unwrap().clone());
                let mut crate_entity = e.entities.last().unwrap().clone();
                crate_entity.mesh = Some(l.meshes.len() - 1);
                l.add_entity(crate_entity, None);
                l.update_world_transforms().unwrap();
                vec![SceneEdit::Entities]
            },
            replan: false,
        },
        Case {
            name: "the chrome ball is removed",
            base: courtyard,
            edit: |t| {
                let start = t
                    .find("        Entity(\n            name: \"ball_chrome\"")
                    .unwrap();
                let end = start + t[start..].find("        ),\n").unwrap() + "        ),\n".len();
                format!("{}{}", &t[..start], &t[end..])
            },
            change: |l, _| {
                let i = entity(l, "ball_chrome");
                l.remove_entity(i).unwrap();
                vec![SceneEdit::Entities]
            },
            replan: false,
        },
        Case {
            name: "the first local light",
            base: || SUNLIT.to_string(),
            edit: |t| {
                replace_once(
                    t,
                    "        Entity(name: \"camera\"",
                    "        Entity(name: \"lamp\", translation: (1.5, 1.5, 1.5), light: Point(color: (1.0, 0.5, 0.2), intensity: 300.0, range: 10.0)),\n        Entity(name: \"camera\"",
                )
            },
            change: |l, e| {
                // The lamp goes before the camera in the file; in the live document it is
                // appended, so it is copied with its light and the camera keeps its index.
                let lamp = entity(e, "lamp");
                let mut lamp_entity = e.entities[lamp].clone();
                lamp_entity.light = Some(l.lights.len());
                let index = l.add_entity(lamp_entity, None);
                let mut light = e.lights[e.entities[lamp].light.unwrap()].clone();
                light.entity = index;
                l.lights.push(light);
                l.update_world_transforms().unwrap();
                vec![SceneEdit::Entities]
            },
            replan: true,
        },
    ]
}

#[test]
fn every_edit_renders_what_the_edited_file_renders() {
    let gpu = gpu();
    let dir = std::env::temp_dir().join(format!("kiln-scene-edits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for case in cases() {
        let base = (case.base)();
        let mut live = load_text(&dir, "live.scene.ron", &base);
        let edited = load_text(&dir, "edited.scene.ron", &(case.edit)(&base));
        let mut live_gpu = GpuScene::new(&gpu, &live);
        let mut live_exec = executor(&gpu, &live, &live_gpu);
        let before = frame(&gpu, &mut live_exec, &live_gpu);

        let mut replanned = false;
        for edit in (case.change)(&mut live, &edited) {
            let outcome = live_gpu
                .apply(&gpu, &live, &edit)
                .unwrap_or_else(|e| panic!("{}: {e}", case.name));
            replanned |= outcome.replan;
        }
        assert_eq!(
            live.features(),
            edited.features(),
            "{}: features",
            case.name
        );
        assert_eq!(replanned, case.replan, "{}: re-plan asked for", case.name);
        if replanned {
            live_exec = executor(&gpu, &live, &live_gpu);
        }
        let after = frame(&gpu, &mut live_exec, &live_gpu);

        let edited_gpu = GpuScene::new(&gpu, &edited);
        let mut edited_exec = executor(&gpu, &edited, &edited_gpu);
        let want = frame(&gpu, &mut edited_exec, &edited_gpu);

        let changed = differing(&before, &after);
        let off = differing(&after, &want);
        println!(
            "{}: {changed} pixels changed by the edit, {off} differ from the edited file",
            case.name
        );
        if changed == 0 {
            failures.push(format!("{}: the edit changed nothing on screen", case.name));
        }
        if off != 0 {
            failures.push(format!(
                "{}: {off} pixels differ from the edited file",
                case.name
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn edits_naming_what_is_not_there_are_errors() {
    let gpu = gpu();
    let dir = std::env::temp_dir().join(format!("kiln-scene-edits-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut scene = load_text(&dir, "s.scene.ron", SUNLIT);
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    for edit in [
        SceneEdit::Transform(99),
        SceneEdit::Light(5),
        SceneEdit::Material(3),
    ] {
        let err = gpu_scene.apply(&gpu, &scene, &edit).unwrap_err();
        assert!(err.to_string().contains("has no"), "{err}");
    }
    // Entities removed without telling the GPU copy: a transform edit is refused rather
    // than writing rows for the wrong entities.
    scene.remove_entity(1).unwrap();
    let err = gpu_scene
        .apply(&gpu, &scene, &SceneEdit::Transform(0))
        .unwrap_err();
    assert!(err.to_string().contains("SceneEdit::Entities"), "{err}");
    assert!(gpu_scene.apply(&gpu, &scene, &SceneEdit::Entities).is_ok());
    // Meshes removed from a live scene: refused.
    scene.meshes.clear();
    scene.entities.iter_mut().for_each(|e| e.mesh = None);
    let err = gpu_scene
        .apply(&gpu, &scene, &SceneEdit::Entities)
        .unwrap_err();
    assert!(err.to_string().contains("meshes"), "{err}");
}

#[test]
fn adding_fog_or_clouds_asks_for_a_re_plan() {
    let gpu = gpu();
    let dir = std::env::temp_dir().join(format!("kiln-scene-edits-volumes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut scene = load_text(&dir, "s.scene.ron", SUNLIT);
    let foggy = load_text(
        &dir,
        "fog.scene.ron",
        &SUNLIT.replace(
            "\n)",
            "\n    fog: Fog(density: 0.02),\n    clouds: Clouds(),\n)",
        ),
    );
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    scene.fog = foggy.fog;
    let outcome = gpu_scene.apply(&gpu, &scene, &SceneEdit::Volumes).unwrap();
    assert!(outcome.replan);
    assert!(outcome.features.has(kiln_graph::SceneFeature::Fog));
    scene.clouds = foggy.clouds;
    let outcome = gpu_scene.apply(&gpu, &scene, &SceneEdit::Volumes).unwrap();
    assert!(outcome.replan && outcome.features.has(kiln_graph::SceneFeature::Clouds));
    // Nothing changed since: no re-plan.
    let outcome = gpu_scene.apply(&gpu, &scene, &SceneEdit::Volumes).unwrap();
    assert!(!outcome.replan);
}
