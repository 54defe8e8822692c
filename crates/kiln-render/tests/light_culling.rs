//! Tiled light culling on lavapipe against the lights' exact reach on the CPU: every light
//! that lights a pixel must be listed in the pixel's tile (no false negatives), on scenes
//! of 1 to 1,024 point and spot lights placed to break culling: behind the camera, across
//! the near plane, far larger than the screen, outside the frustum but lighting what is in
//! it, and long thin spot cones. The tests also measure how many listed lights light
//! nothing in their tile, and show that an overfull tile is counted, never silent.

#[path = "support/shading_graph.rs"]
mod shading_graph;
mod support;

use glam::{DMat4, DVec3, DVec4};
use kiln_render::FrameView;
use kiln_render::light_grid::{LightGrid, read_light_grid};
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_scene::light::LightKind;
use kiln_scene::scene::Scene;
use shading_graph::shading_graph;
use support::{courtyard_text, executor_reading, gpu, scene_from_text};

const SIZE: (u32, u32) = (320, 180);

fn culling_graph(max_lights_per_tile: u32) -> String {
    format!(
        r#"Graph(name: "cull", output: "depth", resources: {{
        "depth": Texture(format: Depth32Float, size: Output),
        "light_grid": Buffer(size: PerTile(tile: 16, bytes_per_tile: 512)),
    }}, passes: [
        Pass(name: "prepass", kind: "depth_prepass", writes: {{"depth": Depth(Clear(0.0))}}),
        Pass(name: "light_cull", kind: "compute", shader: "tiled_lights.wgsl", entry: "main",
             reads: {{"depth": Sampled(Depth)}}, writes: {{"light_grid": StorageWrite}},
             params: {{"max_lights_per_tile": {max_lights_per_tile}}}, dispatch: PerTile("depth", 16),
             side_effect: true),
    ])"#
    )
}

/// A small deterministic generator, so each scene is the same on every run.
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
}

/// The lights that make culling hard, for the courtyard's camera at (9, 5, 12) looking at
/// (0, 1, -2).
const HARD_LIGHTS: &[&str] = &[
    // Across the near plane: 5 cm in front of the eye, reaching the ground in view, 7.3 m away.
    r#"Entity(name: "at_the_eye", translation: (8.96, 4.98, 11.95), light: Point(color: (1.0, 0.2, 0.2), intensity: 5.0, range: 9.0)),"#,
    // Behind the camera, reaching the ground in front of it.
    r#"Entity(name: "behind", translation: (11.0, 3.0, 15.0), light: Point(color: (0.2, 1.0, 0.2), intensity: 80.0, range: 12.0)),"#,
    // Far larger than the screen.
    r#"Entity(name: "huge", translation: (0.0, 2.0, 0.0), light: Point(color: (0.2, 0.2, 1.0), intensity: 50.0, range: 1000.0)),"#,
    // Outside the frustum (far to the left, below the ground's edge of view), lighting the
    // ground that is in view.
    r#"Entity(name: "off_screen", translation: (-20.0, 1.0, 14.0), light: Point(color: (1.0, 1.0, 0.2), intensity: 300.0, range: 16.0)),"#,
    // Unlimited range: it lights everything.
    r#"Entity(name: "unlimited", translation: (2.0, 8.0, 2.0), light: Point(color: (1.0, 1.0, 1.0), intensity: 20.0)),"#,
    // Long thin cones, one aimed from behind the camera.
    r#"Entity(name: "needle", translation: (-8.0, 6.0, -8.0), look_at: (4.0, 0.0, 4.0), light: Spot(color: (1.0, 0.5, 1.0), intensity: 3000.0, range: 40.0, inner_cone_degrees: 0.5, outer_cone_degrees: 1.0)),"#,
    r#"Entity(name: "needle_back", translation: (14.0, 6.0, 20.0), look_at: (0.0, 0.0, -4.0), light: Spot(color: (0.5, 1.0, 1.0), intensity: 3000.0, range: 60.0, inner_cone_degrees: 1.0, outer_cone_degrees: 2.0)),"#,
    r#"Entity(name: "wide_spot", translation: (0.0, 10.0, 0.0), look_at: (0.0, 0.0, 0.0), light: Spot(color: (1.0, 1.0, 1.0), intensity: 3000.0, inner_cone_degrees: 30.0, outer_cone_degrees: 60.0)),"#,
];

/// The courtyard with `count` lights: the hard ones first, then random point and spot lights
/// over the courtyard.
fn scene_with_lights(count: usize) -> Scene {
    let mut rng = Lcg(count as u64 * 7919 + 1);
    let mut entities = String::new();
    for i in 0..count {
        if let Some(hard) = HARD_LIGHTS.get(i) {
            entities.push_str(hard);
            continue;
        }
        let (x, y, z) = (
            rng.range(-14.0, 14.0),
            rng.range(0.1, 4.0),
            rng.range(-14.0, 14.0),
        );
        let color = (rng.unit(), rng.unit(), rng.unit());
        let range = rng.range(0.5, 4.0);
        if rng.unit() < 0.25 {
            let (tx, tz) = (x + rng.range(-3.0, 3.0), z + rng.range(-3.0, 3.0));
            let outer = rng.range(3.0, 40.0);
            entities.push_str(&format!(
                "Entity(name: \"spot_{i}\", translation: ({x}, {y}, {z}), look_at: ({tx}, 0.0, {tz}), light: Spot(color: ({}, {}, {}), intensity: 40.0, range: {range}, inner_cone_degrees: {}, outer_cone_degrees: {outer})),\n",
                color.0,
                color.1,
                color.2,
                outer * 0.5
            ));
        } else {
            entities.push_str(&format!(
                "Entity(name: \"point_{i}\", translation: ({x}, {y}, {z}), light: Point(color: ({}, {}, {}), intensity: 10.0, range: {range})),\n",
                color.0, color.1, color.2
            ));
        }
    }
    let text = courtyard_text().replace(
        "    ],\n    environment:",
        &format!("{entities}    ],\n    environment:"),
    );
    scene_from_text("light-culling", &format!("lights_{count}.scene.ron"), &text)
}

/// A point or spot light as shading sees it, and whether it lights a world point: inside
/// its range (the window function is 0 from the range on) and inside its outer cone.
struct Reach {
    position: DVec3,
    range: Option<f64>,
    cone: Option<(DVec3, f64)>,
}

impl Reach {
    fn lights(&self, p: DVec3) -> bool {
        let to_point = p - self.position;
        if let Some(range) = self.range
            && to_point.length() >= range
        {
            return false;
        }
        match self.cone {
            Some((axis, cos_outer)) => to_point.normalize().dot(axis) > cos_outer,
            None => true,
        }
    }
}

/// The scene's local lights in the order of the GPU's light list.
fn reaches(scene: &Scene) -> Vec<Reach> {
    scene
        .lights
        .iter()
        .filter_map(|l| {
            let (range, cone) = match l.kind {
                LightKind::Directional { .. } => return None,
                LightKind::Point { range } => (range, None),
                LightKind::Spot {
                    range, outer_cone, ..
                } => (
                    range,
                    Some((
                        l.direction.as_dvec3().normalize(),
                        f64::from(outer_cone.cos()),
                    )),
                ),
            };
            Some(Reach {
                position: l.position.as_dvec3(),
                range: range.map(f64::from),
                cone,
            })
        })
        .collect()
}

struct Culled {
    grid: LightGrid,
    /// World position of each pixel's surface; None for the sky.
    surfaces: Vec<Option<DVec3>>,
}

fn cull(scene: &Scene, max_lights_per_tile: u32) -> Culled {
    let gpu = gpu();
    let gpu_scene = GpuScene::new(&gpu, scene);
    let mut exec = executor_reading(
        &gpu,
        &culling_graph(max_lights_per_tile),
        Some((scene, &gpu_scene)),
        SIZE,
        &["depth", "light_grid"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    let grid = read_light_grid(&gpu, &exec, "light_grid").unwrap();
    let depth = read_texture(&gpu, exec.texture("depth").unwrap()).unwrap();
    let world_from_clip = view.matrices().clip_from_world.as_dmat4().inverse();
    let surfaces = depth
        .bytes
        .chunks_exact(4)
        .enumerate()
        .map(|(i, b)| {
            let d = f64::from(f32::from_le_bytes(b.try_into().unwrap()));
            (d > 0.0).then(|| pixel_world(&world_from_clip, i as u32, d))
        })
        .collect();
    Culled { grid, surfaces }
}

fn pixel_world(world_from_clip: &DMat4, i: u32, depth: f64) -> DVec3 {
    let (x, y) = (i % SIZE.0, i / SIZE.0);
    let ndc = DVec4::new(
        (f64::from(x) + 0.5) / f64::from(SIZE.0) * 2.0 - 1.0,
        1.0 - (f64::from(y) + 0.5) / f64::from(SIZE.1) * 2.0,
        depth,
        1.0,
    );
    let w = *world_from_clip * ndc;
    w.truncate() / w.w
}

/// For each tile, the lights that light at least one of its pixels.
fn lit_by(culled: &Culled, reaches: &[Reach]) -> Vec<Vec<u32>> {
    let mut tiles = vec![Vec::new(); culled.grid.tile_count()];
    for (i, surface) in culled.surfaces.iter().enumerate() {
        let Some(p) = surface else { continue };
        let tile = culled.grid.tile_at(i as u32 % SIZE.0, i as u32 / SIZE.0);
        for (index, reach) in reaches.iter().enumerate() {
            if reach.lights(*p) && !tiles[tile].contains(&(index as u32)) {
                tiles[tile].push(index as u32);
            }
        }
    }
    for t in &mut tiles {
        t.sort_unstable();
    }
    tiles
}

/// Lights that light a pixel of a tile but are not in its list, over tiles that did not
/// overflow, as (tile, light).
fn false_negatives(grid: &LightGrid, lit: &[Vec<u32>]) -> Vec<(usize, u32)> {
    let mut missing = Vec::new();
    for (tile, lights) in lit.iter().enumerate() {
        let listed = grid.listed(tile);
        if grid.touching(tile) as usize > listed.len() {
            continue;
        }
        missing.extend(
            lights
                .iter()
                .filter(|l| listed.binary_search(l).is_err())
                .map(|&l| (tile, l)),
        );
    }
    missing
}

#[test]
fn every_light_that_lights_a_pixel_is_listed_in_its_tile() {
    for count in [1, 64, 256, 1024] {
        let scene = scene_with_lights(count);
        let reaches = reaches(&scene);
        // The courtyard's own lights come first.
        let own = reaches.len() - count;
        assert_eq!(own, 4);
        let culled = cull(&scene, 254);
        let lit = lit_by(&culled, &reaches);
        let missing = false_negatives(&culled.grid, &lit);
        let listed: usize = (0..culled.grid.tile_count())
            .map(|t| culled.grid.listed(t).len())
            .sum();
        let lighting: usize = lit.iter().map(Vec::len).sum();
        let overflow = culled.grid.overflow();
        println!(
            "{count} lights: {listed} listed light-tile pairs for {lighting} that light a pixel \
             (false-positive ratio {:.2}); {} tiles overflowed, the fullest touched by {}",
            listed as f64 / lighting.max(1) as f64,
            overflow.tiles,
            overflow.worst
        );
        assert!(
            missing.is_empty(),
            "{count} lights: {} lights light a pixel of a tile that does not list them, e.g. {:?}",
            missing.len(),
            &missing[..missing.len().min(8)]
        );
        for (tile, lights) in lit.iter().enumerate() {
            let listed = culled.grid.listed(tile);
            assert!(
                listed.windows(2).all(|w| w[0] < w[1]),
                "tile {tile} out of order"
            );
            assert!(listed.iter().all(|&l| (l as usize) < reaches.len()));
            // Each overflowed tile still counts every light that lights it.
            assert!(culled.grid.touching(tile) as usize >= lights.len());
        }
        // Every hard light lights something in view, so each is a real test.
        for (index, name) in HARD_LIGHTS.iter().enumerate().take(count) {
            assert!(
                lit.iter().any(|t| t.contains(&((own + index) as u32))),
                "{name} lights no pixel"
            );
        }
    }
}

#[test]
fn the_check_catches_a_grid_that_drops_a_light() {
    // The known-bad input: the same frame's grid with one listed light taken out of one
    // tile must fail the check.
    let scene = scene_with_lights(64);
    let reaches = reaches(&scene);
    let culled = cull(&scene, 254);
    let lit = lit_by(&culled, &reaches);
    let tile = (0..lit.len()).find(|&t| !lit[t].is_empty()).unwrap();
    let mut lessened = lit.clone();
    // A grid listing one light fewer is the same as a frame with one more light lighting
    // the tile than the grid lists.
    lessened[tile].push(reaches.len() as u32);
    assert_eq!(
        false_negatives(&culled.grid, &lessened),
        vec![(tile, reaches.len() as u32)]
    );
}

#[test]
fn an_overfull_tile_is_counted_and_keeps_the_lowest_numbered_lights() {
    // 64 lights that all reach everywhere, into tiles that hold 16.
    let mut entities = String::new();
    for i in 0..64 {
        entities.push_str(&format!(
            "Entity(name: \"flood_{i}\", translation: ({}, 3.0, 0.0), light: Point(color: (1.0, 1.0, 1.0), intensity: 1.0, range: 500.0)),\n",
            f64::from(i) * 0.1
        ));
    }
    let text = courtyard_text().replace(
        "    ],\n    environment:",
        &format!("{entities}    ],\n    environment:"),
    );
    let scene = scene_from_text("light-culling", "flood.scene.ron", &text);
    let culled = cull(&scene, 16);
    let overflow = culled.grid.overflow();
    let geometry_tiles = (0..culled.grid.tile_count())
        .filter(|&t| culled.grid.touching(t) > 0)
        .count();
    println!("flood: {overflow:?} over {geometry_tiles} tiles with geometry");
    // The courtyard's 4 lights come first and reach part of the frame, so each tile with
    // geometry is touched by the 64 floods and some of the 4.
    assert!(geometry_tiles > 100);
    assert_eq!(overflow.tiles, geometry_tiles);
    assert_eq!(overflow.worst, 68);
    let mut dropped = 0;
    for tile in 0..culled.grid.tile_count() {
        let touching = culled.grid.touching(tile);
        if touching == 0 {
            continue;
        }
        assert!((64..=68).contains(&touching), "tile {tile}: {touching}");
        dropped += u64::from(touching) - 16;
        // The list is the 16 lowest-numbered lights: the courtyard's that touch the tile,
        // then the first floods in order.
        let listed = culled.grid.listed(tile);
        let own = listed.iter().filter(|&&l| l < 4).count() as u32;
        let floods: Vec<u32> = listed.iter().copied().filter(|&l| l >= 4).collect();
        assert_eq!(
            floods,
            (4..4 + 16 - own).collect::<Vec<u32>>(),
            "tile {tile}"
        );
    }
    assert_eq!(overflow.dropped, dropped);
}

fn shaded(scene: &Scene, culled: bool) -> Vec<u8> {
    let gpu = gpu();
    let gpu_scene = GpuScene::new(&gpu, scene);
    let mut exec = executor_reading(
        &gpu,
        &shading_graph(culled),
        Some((scene, &gpu_scene)),
        SIZE,
        &["hdr"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    read_texture(&gpu, exec.texture("hdr").unwrap())
        .unwrap()
        .bytes
}

#[test]
fn the_frame_with_culling_equals_the_frame_that_shades_every_light() {
    // Lists keep the lights' order and leave out only lights that add exactly 0, so the
    // two frames are equal bit for bit: the target's rounding allows nothing more.
    for count in [1, 64, 256, 1024] {
        let scene = scene_with_lights(count);
        let culled = shaded(&scene, true);
        let every = shaded(&scene, false);
        let differing = culled
            .chunks_exact(8)
            .zip(every.chunks_exact(8))
            .filter(|(a, b)| a != b)
            .count();
        println!(
            "{count} lights: {differing} of {} pixels differ",
            SIZE.0 * SIZE.1
        );
        assert_eq!(differing, 0, "{count} lights");
    }
}

#[test]
fn a_grid_that_drops_lights_changes_the_frame() {
    // The known-bad grid: tiles that hold 2 lights drop most of the 64-light scene's, and
    // the equality check sees it.
    let scene = scene_with_lights(64);
    let every = shaded(&scene, false);
    let starved = {
        let gpu = gpu();
        let gpu_scene = GpuScene::new(&gpu, &scene);
        let text = shading_graph(true).replace(
            r#""max_lights_per_tile": 254"#,
            r#""max_lights_per_tile": 2"#,
        );
        let mut exec = executor_reading(&gpu, &text, Some((&scene, &gpu_scene)), SIZE, &["hdr"]);
        let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
        exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
        read_texture(&gpu, exec.texture("hdr").unwrap())
            .unwrap()
            .bytes
    };
    let differing = starved
        .chunks_exact(8)
        .zip(every.chunks_exact(8))
        .filter(|(a, b)| a != b)
        .count();
    println!("2 lights a tile: {differing} pixels differ");
    assert!(differing > 1000);
}
