//! The ray caster on scenes: a scene's world-space triangles, and the BVH's answers against
//! testing every triangle.

mod support;

use glam::{DVec3, Vec3};
use kiln_reference::bvh::{Bvh, Sides};
use kiln_reference::camera::Pinhole;
use kiln_reference::surface::primary_hit;
use kiln_reference::triangles::{Triangle, scene_triangles};
use kiln_reference::watertight::ShearedRay;
use support::{courtyard, scene};

#[test]
fn the_courtyard_gives_every_drawn_triangle_in_world_space() {
    let scene = courtyard();
    let triangles = scene_triangles(&scene);
    // The courtyard has no blended surface, and its masked hedge has alpha 1 above its
    // 0.4 cutoff: every instance's triangles are there.
    let expected: usize = scene
        .entities
        .iter()
        .filter_map(|e| e.mesh)
        .map(|m| {
            scene.meshes[m]
                .primitives
                .iter()
                .map(|p| p.triangle_count())
                .sum::<usize>()
        })
        .sum();
    assert_eq!(triangles.len(), expected);
    let bounds = scene.world_bounds().unwrap();
    let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for t in &triangles {
        for v in t.vertices {
            (min, max) = (min.min(v), max.max(v));
        }
    }
    assert!(
        (min - bounds.min.as_dvec3()).abs().max_element() < 1e-4,
        "{min} {:?}",
        bounds.min
    );
    assert!(
        (max - bounds.max.as_dvec3()).abs().max_element() < 1e-4,
        "{max} {:?}",
        bounds.max
    );
    // The hedge is double-sided in no material, the crates are.
    assert!(triangles.iter().any(|t| t.double_sided));
}

#[test]
fn blended_and_fully_cut_out_surfaces_block_no_ray() {
    let text = |alpha_mode: &str, alpha: f32| {
        format!(
            r#"Scene(materials: {{"m": Material(base_color: (1.0, 1.0, 1.0, {alpha}), alpha_mode: {alpha_mode})}},
            entities: [Entity(name: "p", mesh: Plane(), material: "m")])"#
        )
    };
    assert_eq!(scene_triangles(&scene(&text("Opaque", 1.0))).len(), 2);
    assert_eq!(
        scene_triangles(&scene(&text("Mask(cutoff: 0.5)", 0.6))).len(),
        2
    );
    assert_eq!(
        scene_triangles(&scene(&text("Mask(cutoff: 0.5)", 0.4))).len(),
        0
    );
    assert_eq!(scene_triangles(&scene(&text("Blend", 1.0))).len(), 0);
}

/// The closest hit by testing every triangle.
fn brute_force(triangles: &[Triangle], origin: DVec3, direction: DVec3) -> Option<f64> {
    let ray = ShearedRay::new(origin, direction);
    triangles
        .iter()
        .filter_map(|t| ray.hit(t.vertices, 0.0, f64::INFINITY).map(|(t, _)| t))
        .min_by(f64::total_cmp)
}

#[test]
fn the_bvh_finds_what_testing_every_triangle_finds_on_the_courtyard() {
    let scene = courtyard();
    let bvh = Bvh::of_scene(&scene);
    let (mut hits, mut misses) = (0, 0);
    for i in 0..3000u32 {
        let f = f64::from(i);
        // Origins spread over and above the courtyard, directions over the sphere.
        let origin = DVec3::new(
            (f * 0.731).sin() * 14.0,
            0.05 + (f * 0.377).cos().abs() * 4.0,
            (f * 1.173).sin() * 14.0,
        );
        let direction = DVec3::new((f * 2.1).sin(), (f * 3.7).cos(), (f * 5.3).sin());
        let expected = brute_force(bvh.triangles(), origin, direction);
        let found = bvh.closest_hit(origin, direction, 0.0, f64::INFINITY, Sides::Both);
        assert_eq!(found.map(|h| h.t), expected, "ray {i}");
        assert_eq!(
            bvh.any_hit(origin, direction, 0.0, f64::INFINITY),
            expected.is_some()
        );
        if let Some(t) = expected {
            // A limit short of the hit finds nothing nearer.
            assert!(
                bvh.closest_hit(origin, direction, 0.0, t * 0.999, Sides::Both)
                    .is_none_or(|h| h.t < t * 0.999)
            );
            hits += 1;
        } else {
            misses += 1;
        }
    }
    assert!(hits > 1000 && misses > 200, "{hits} hits, {misses} misses");
}

#[test]
fn primary_rays_cull_the_back_of_single_sided_faces_only() {
    // A single-sided and a double-sided square facing away from a camera at z = 5.
    let text = |double_sided: bool| {
        format!(
            r#"Scene(materials: {{"m": Material(double_sided: {double_sided})}},
            entities: [
                Entity(name: "p", rotation: Euler(pitch: -90.0), mesh: Plane(size: (4.0, 4.0)), material: "m"),
                Entity(name: "c", translation: (0.0, 0.0, 5.0), look_at: (0.0, 0.0, 0.0), camera: Perspective(fov_y_degrees: 30.0, near: 0.1)),
            ])"#
        )
    };
    for double_sided in [false, true] {
        let scene = scene(&text(double_sided));
        let bvh = Bvh::of_scene(&scene);
        let camera = Pinhole::of_scene(&scene, 9, 9).unwrap();
        let seen = primary_hit(&bvh, &camera, (4, 4), 9, 9);
        assert_eq!(seen.is_some(), double_sided);
        if let Some(s) = seen {
            // The back is shown, with its normal towards the camera.
            assert!((s.normal - DVec3::Z).length() < 1e-6, "{}", s.normal);
            assert!((s.distance - 5.0).abs() < 1e-6);
        }
    }
}

/// A plane 100 km wide and a camera `eye`, looking at the origin.
fn far_plane_scene(eye: Vec3) -> kiln_scene::scene::Scene {
    scene(&format!(
        r#"Scene(entities: [
            Entity(name: "ground", mesh: Plane(size: (100000.0, 100000.0), subdivisions: 64)),
            Entity(name: "c", translation: ({}, {}, {}), look_at: (0.0, 0.0, 0.0), camera: Perspective(fov_y_degrees: 20.0, near: 0.1)),
        ])"#,
        eye.x, eye.y, eye.z
    ))
}

#[test]
fn hits_seen_from_1_km_land_on_the_plane_within_a_nanometre() {
    // From 1 km, looking down at 37° and at a grazing 0.57°.
    for eye in [Vec3::new(0.0, 600.0, 800.0), Vec3::new(0.0, 10.0, 1000.0)] {
        let scene = far_plane_scene(eye);
        let bvh = Bvh::of_scene(&scene);
        let (w, h) = (64, 36);
        let camera = Pinhole::of_scene(&scene, w, h).unwrap();
        let (mut worst, mut worst_f32, mut seen) = (0.0f64, 0.0f64, 0);
        for y in 0..h {
            for x in 0..w {
                let Some(s) = primary_hit(&bvh, &camera, (x, y), w, h) else {
                    continue;
                };
                seen += 1;
                worst = worst.max(s.position.y.abs());
                assert!((s.normal - DVec3::Y).length() < 1e-12);
                // Known-bad: the same hit in f32 arithmetic.
                let d = camera.ray(x, y, w, h).as_vec3();
                let at = camera.eye().as_vec3() + d * (s.distance as f32);
                worst_f32 = worst_f32.max(f64::from(at.y.abs()));
            }
        }
        assert!(
            seen > (w * h / 3) as usize,
            "{seen} pixels see the plane from {eye}"
        );
        println!("from {eye}: f64 hits {worst} m off the plane, f32 {worst_f32} m");
        assert!(worst < 1e-9, "from {eye}: {worst} m off the plane");
        assert!(
            worst_f32 > 1e-9,
            "f32 from {eye} lands within {worst_f32} m: the bound tells nothing"
        );
    }
}

#[test]
fn the_scene_camera_keeps_its_own_aspect_ratio_or_takes_the_image_s() {
    let text = |aspect: &str| {
        format!(
            r#"Scene(entities: [Entity(name: "c", translation: (1.0, 2.0, 3.0), look_at: (0.0, 0.0, 0.0),
            camera: Perspective(fov_y_degrees: 40.0, near: 0.1{aspect}))])"#
        )
    };
    let own = Pinhole::of_scene(&scene(&text(", aspect_ratio: 2.0")), 320, 180).unwrap();
    assert_eq!(own.aspect, 2.0);
    let image = Pinhole::of_scene(&scene(&text("")), 320, 180).unwrap();
    assert!((image.aspect - 320.0 / 180.0).abs() < 1e-15);
    assert!((image.fov_y - 40f64.to_radians()).abs() < 1e-6);
    assert!((image.eye() - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-6);
    // The center pixel of an odd image looks at the target.
    let center = image.ray(160, 90, 321, 181);
    assert!(
        (center + DVec3::new(1.0, 2.0, 3.0).normalize()).length() < 1e-6,
        "{center}"
    );
}
