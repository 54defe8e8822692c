//! Ray-traced AO through a scene's camera: planes seen head-on, at grazing angles and from
//! 1 km, a camera inside a closed box, and the courtyard.

mod support;

use glam::DVec3;
use kiln_reference::ao::{AoSettings, ao_from, traced, traced_with};
use kiln_reference::bvh::Bvh;
use kiln_reference::camera::Pinhole;
use kiln_reference::surface::primary_hit;
use support::{courtyard, scene};

const SIZE: (u32, u32) = (48, 27);

fn all_pixels() -> Vec<(u32, u32)> {
    (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .collect()
}

/// A plane 100 km wide in 64 x 64 squares, seen from `eye` looking at `target`.
fn plane_scene(eye: DVec3, target: DVec3) -> kiln_scene::scene::Scene {
    scene(&format!(
        r#"Scene(entities: [
            Entity(name: "ground", mesh: Plane(size: (100000.0, 100000.0), subdivisions: 64)),
            Entity(name: "c", translation: ({}, {}, {}), look_at: ({}, {}, {}), camera: Perspective(fov_y_degrees: 30.0, near: 0.1)),
        ])"#,
        eye.x, eye.y, eye.z, target.x, target.y, target.z
    ))
}

#[test]
fn an_open_plane_is_unoccluded_head_on_at_grazing_angles_and_from_1_km() {
    let views = [
        // Head-on, from 3 m.
        (DVec3::new(0.0, 3.0, 0.01), DVec3::ZERO),
        // Grazing: 5 cm above the plane, looking 100 m ahead (1.7° down at the center).
        (DVec3::new(0.3, 0.05, 0.0), DVec3::new(0.0, 0.0, -100.0)),
        // 1 km away, 37° down, and 10 m up at 1 km, 0.57° down.
        (DVec3::new(0.0, 600.0, 800.0), DVec3::ZERO),
        (DVec3::new(0.0, 10.0, 1000.0), DVec3::ZERO),
    ];
    for (eye, target) in views {
        let scene = plane_scene(eye, target);
        let ao = traced(
            &scene,
            SIZE.0,
            SIZE.1,
            &all_pixels(),
            &AoSettings::XEGTAO_DEFAULT,
        );
        let seen: Vec<f64> = ao.iter().flatten().copied().collect();
        assert!(
            seen.len() > ao.len() / 3,
            "{} of {} pixels see the plane from {eye}",
            seen.len(),
            ao.len()
        );
        assert!(
            seen.iter().all(|&a| a == 1.0),
            "self-occlusion seen from {eye}"
        );
        // Known-bad: rays that start on the hit point itself, not off the surface.
        let bvh = Bvh::of_scene(&scene);
        let camera = Pinhole::of_scene(&scene, SIZE.0, SIZE.1).unwrap();
        let occluded = all_pixels()
            .into_iter()
            .filter_map(|p| primary_hit(&bvh, &camera, p, SIZE.0, SIZE.1))
            .filter(|s| ao_from(&bvh, s.position, s.normal, &AoSettings::XEGTAO_DEFAULT, 0) < 0.99)
            .count();
        println!("from {eye}: {occluded} pixels occlude themselves when rays start on the surface");
        assert!(occluded > 0, "rays from the surface itself pass from {eye}");
    }
}

/// A 4 m cube with the camera at its center, `double_sided` or not.
fn box_scene(double_sided: bool) -> kiln_scene::scene::Scene {
    scene(&format!(
        r#"Scene(
            materials: {{"m": Material(double_sided: {double_sided})}},
            entities: [
                Entity(name: "room", mesh: Cube(size: (4.0, 4.0, 4.0)), material: "m"),
                Entity(name: "c", translation: (0.3, 0.2, 0.1), look_at: (1.0, 0.0, -2.0), camera: Perspective(fov_y_degrees: 90.0, near: 0.1)),
            ])"#
    ))
}

#[test]
fn a_camera_inside_a_closed_box_sees_full_occlusion_within_the_radius() {
    // Every ray from an inner wall meets another wall within the cube's diagonal, 6.93 m:
    // with weight 1 at every hit (an infinite radius, or full weight up to 38.5 m), AO is 0
    // at every pixel.
    let inside = box_scene(true);
    for settings in [
        AoSettings {
            radius: f64::INFINITY,
            ..AoSettings::XEGTAO_DEFAULT
        },
        AoSettings {
            radius: 100.0,
            ..AoSettings::XEGTAO_DEFAULT
        },
    ] {
        let ao = traced(&inside, SIZE.0, SIZE.1, &all_pixels(), &settings);
        assert!(ao.iter().all(|a| *a == Some(0.0)), "{settings:?}: {ao:?}");
    }
    // With XeGTAO's 0.5 m, only walls within 0.5 m occlude: the middle of a wall, 4 m from
    // the one across, is unoccluded; pixels near the box's edges are not.
    let ao = traced(
        &inside,
        SIZE.0,
        SIZE.1,
        &all_pixels(),
        &AoSettings::XEGTAO_DEFAULT,
    );
    let values: Vec<f64> = ao.iter().flatten().copied().collect();
    assert_eq!(values.len(), ao.len());
    assert!(values.contains(&1.0) && values.iter().any(|&a| a < 0.9));
    // Single-sided faces seen from inside are culled, as the rasterizer culls them: the
    // camera sees no surface at all.
    let culled = traced(
        &box_scene(false),
        SIZE.0,
        SIZE.1,
        &all_pixels(),
        &AoSettings::XEGTAO_DEFAULT,
    );
    assert!(culled.iter().all(Option::is_none));
}

#[test]
fn the_courtyard_has_occluded_contact_points_and_open_ground() {
    let scene = courtyard();
    let pixels = all_pixels();
    let ao = traced(&scene, SIZE.0, SIZE.1, &pixels, &AoSettings::XEGTAO_DEFAULT);
    let values: Vec<f64> = ao.iter().flatten().copied().collect();
    assert!(
        values.len() > pixels.len() / 2,
        "{} pixels show a surface",
        values.len()
    );
    assert!(values.iter().all(|a| (0.0..=1.0).contains(a)));
    let open = values.iter().filter(|&&a| a == 1.0).count();
    let occluded = values.iter().filter(|&&a| a < 0.8).count();
    println!(
        "courtyard: {open} open, {occluded} below 0.8, of {}",
        values.len()
    );
    assert!(
        open > values.len() / 4 && occluded > 0,
        "{open} open, {occluded} occluded"
    );
    // Each pixel's result depends on the pixel alone, not on the list it is part of.
    let reversed: Vec<(u32, u32)> = pixels.iter().rev().copied().collect();
    let bvh = Bvh::of_scene(&scene);
    let camera = Pinhole::of_scene(&scene, SIZE.0, SIZE.1).unwrap();
    let again = traced_with(
        &bvh,
        &camera,
        SIZE.0,
        SIZE.1,
        &reversed,
        &AoSettings::XEGTAO_DEFAULT,
    );
    assert!(again.iter().rev().eq(ao.iter()));
}
