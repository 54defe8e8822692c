//! Sun visibility by shadow rays against the analytic shadow of a box on a plane, and the
//! misclassification metric on masks that are right, and wrong by a detached shadow.

mod support;

use glam::{DVec2, DVec3};
use kiln_reference::bvh::Bvh;
use kiln_reference::camera::Pinhole;
use kiln_reference::shadows::metrics::misclassified;
use kiln_reference::shadows::{BandSettings, Visibility, sun_direction, sun_visibility};
use kiln_reference::surface::{SurfacePoint, primary_hit};
use support::{courtyard, scene};

const SIZE: (u32, u32) = (128, 128);

fn all_pixels() -> Vec<(u32, u32)> {
    (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .collect()
}

/// The unit direction towards a sun at `elevation` degrees, 30° round from +X towards +Z.
fn towards_sun(elevation: f64) -> DVec3 {
    let (e, a) = (elevation.to_radians(), 30f64.to_radians());
    DVec3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin())
}

/// A unit cube standing on a 200 m plane at the origin, its sun at `elevation`, and a
/// camera `height` metres above the middle of its shadow, looking down.
fn box_scene(elevation: f64, height: f64) -> kiln_scene::scene::Scene {
    let s = towards_sun(elevation) * 10.0;
    let shadow = -towards_sun(elevation) / towards_sun(elevation).y * 0.5;
    scene(&format!(
        r#"Scene(entities: [
            Entity(name: "ground", mesh: Plane(size: (200.0, 200.0))),
            Entity(name: "box", translation: (0.0, 0.5, 0.0), mesh: Cube()),
            Entity(name: "sun", translation: ({}, {}, {}), look_at: (0.0, 0.0, 0.0), light: Directional(illuminance: 10000.0)),
            Entity(name: "c", translation: ({}, {height}, {}), look_at: ({}, 0.0, {}), camera: Perspective(fov_y_degrees: 60.0, near: 0.1)),
        ])"#,
        s.x,
        s.y,
        s.z,
        shadow.x,
        shadow.z + 0.01,
        shadow.x,
        shadow.z
    ))
}

/// The box's shadow on the ground (xz): the convex hull of its base and its top projected
/// along the sun, counter-clockwise.
fn footprint(to_sun: DVec3) -> Vec<DVec2> {
    let mut points = Vec::new();
    for (x, z) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
        points.push(DVec2::new(x, z));
        let top = DVec3::new(x, 1.0, z) - to_sun / to_sun.y;
        points.push(DVec2::new(top.x, top.z));
    }
    convex_hull(points)
}

/// Andrew's monotone chain.
fn convex_hull(mut points: Vec<DVec2>) -> Vec<DVec2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Vec<DVec2> = if pass == 0 {
            points.clone()
        } else {
            points.iter().rev().copied().collect()
        };
        for p in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Signed distance from `p` to the convex polygon's boundary: negative inside.
fn signed_distance(polygon: &[DVec2], p: DVec2) -> f64 {
    let mut inside = true;
    let mut nearest = f64::INFINITY;
    for i in 0..polygon.len() {
        let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
        inside &= (b - a).perp_dot(p - a) > 0.0;
        let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        nearest = nearest.min((a + (b - a) * t - p).length());
    }
    if inside { -nearest } else { nearest }
}

/// Whether the sun lights `s` on the box or the ground, by the box's geometry alone.
fn analytically_lit(s: &SurfacePoint, to_sun: DVec3, shadow: &[DVec2]) -> bool {
    let p = s.position;
    if p.y.abs() > 1e-9 {
        // On the box: a face lit exactly when it faces the sun.
        let normal = if (p.y - 1.0).abs() < 1e-9 {
            DVec3::Y
        } else if (p.x.abs() - 0.5).abs() < 1e-9 {
            DVec3::X * p.x.signum()
        } else {
            DVec3::Z * p.z.signum()
        };
        return normal.dot(to_sun) > 0.0;
    }
    signed_distance(shadow, DVec2::new(p.x, p.z)) > 0.0
}

#[test]
fn the_shadow_of_a_box_matches_its_analytic_footprint_at_45_and_2_degrees() {
    // Cone half-angles of a PCF filter a few centimetres wide at the box's distance.
    for (elevation, height, cone) in [(45.0, 5.0, 0.01), (2.0, 20.0, 0.002)] {
        let scene = box_scene(elevation, height);
        let to_sun = sun_direction(&scene).unwrap();
        assert!((to_sun - towards_sun(elevation)).length() < 1e-6);
        let band = BandSettings {
            cone_half_angle: cone,
            samples: 8,
        };
        let pixels = all_pixels();
        let visibility = sun_visibility(&scene, SIZE.0, SIZE.1, &pixels, &band);
        let bvh = Bvh::of_scene(&scene);
        let camera = Pinhole::of_scene(&scene, SIZE.0, SIZE.1).unwrap();
        let shadow = footprint(to_sun);
        let wrong_sun = footprint(towards_sun(elevation + 3.0));
        // A tilt of the sun by the cone's angle moves a shadow edge cast from distance
        // D ≤ 1 / sin e by D tan θ across the ray, tan θ / sin² e on the ground.
        let band_width = cone.tan() / elevation.to_radians().sin().powi(2);
        let (mut counts, mut wrong, mut wrong_with_other_sun) = ([0usize; 3], 0, 0);
        for (&p, v) in pixels.iter().zip(&visibility) {
            let s = primary_hit(&bvh, &camera, p, SIZE.0, SIZE.1).unwrap();
            let v = v.expect("every pixel sees the ground or the box");
            let on_ground = s.position.y.abs() <= 1e-9;
            match v {
                Visibility::Band => {
                    counts[2] += 1;
                    assert!(on_ground, "a box face in the band at {p:?}");
                    let d = signed_distance(&shadow, DVec2::new(s.position.x, s.position.z));
                    assert!(
                        d.abs() <= band_width,
                        "{p:?} in the band {d} m from the edge, beyond {band_width}"
                    );
                }
                Visibility::Lit | Visibility::Shadowed => {
                    let lit = v == Visibility::Lit;
                    counts[usize::from(!lit)] += 1;
                    wrong += usize::from(lit != analytically_lit(&s, to_sun, &shadow));
                    wrong_with_other_sun +=
                        usize::from(lit != analytically_lit(&s, to_sun, &wrong_sun));
                }
            }
        }
        println!(
            "sun at {elevation}°: {} lit, {} shadowed, {} in the band; {wrong_with_other_sun} differ from a sun 3° higher",
            counts[0], counts[1], counts[2]
        );
        assert_eq!(wrong, 0, "sun at {elevation}°");
        assert!(counts[0] > 1000 && counts[1] > 100, "{counts:?}");
        // Known-bad: the footprint of a sun 3° higher.
        assert!(
            wrong_with_other_sun > 0,
            "a sun 3° higher passes at {elevation}°"
        );
    }
}

#[test]
fn a_shadow_detached_by_half_a_metre_misclassifies_more_than_one_percent() {
    let scene = box_scene(45.0, 5.0);
    let to_sun = sun_direction(&scene).unwrap();
    let band = BandSettings {
        cone_half_angle: 0.01,
        samples: 8,
    };
    let pixels = all_pixels();
    let reference = sun_visibility(&scene, SIZE.0, SIZE.1, &pixels, &band);
    let bvh = Bvh::of_scene(&scene);
    let camera = Pinhole::of_scene(&scene, SIZE.0, SIZE.1).unwrap();
    // Peter-panning: the shadow moved 0.5 m away from the box, along the sun's azimuth.
    let away = -DVec2::new(to_sun.x, to_sun.z).normalize() * 0.5;
    let shadow = footprint(to_sun);
    let detached: Vec<DVec2> = shadow.iter().map(|p| *p + away).collect();
    let surfaces: Vec<SurfacePoint> = pixels
        .iter()
        .map(|&p| primary_hit(&bvh, &camera, p, SIZE.0, SIZE.1).unwrap())
        .collect();
    let exact: Vec<bool> = surfaces
        .iter()
        .map(|s| analytically_lit(s, to_sun, &shadow))
        .collect();
    let panned: Vec<bool> = surfaces
        .iter()
        .map(|s| analytically_lit(s, to_sun, &detached))
        .collect();
    let right = misclassified(&reference, &exact);
    let off = misclassified(&reference, &panned);
    println!(
        "exact mask {:?}, detached {:?} ({:.2}%)",
        right,
        off,
        off.fraction() * 100.0
    );
    assert_eq!(right.wrong, 0);
    assert!(off.fraction() > 0.01, "{off:?}");
}

#[test]
fn the_courtyard_has_lit_and_shadowed_ground() {
    let scene = courtyard();
    let (w, h) = (64, 36);
    let pixels: Vec<(u32, u32)> = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).collect();
    let band = BandSettings {
        cone_half_angle: 0.005,
        samples: 8,
    };
    let v = sun_visibility(&scene, w, h, &pixels, &band);
    let count = |k: Visibility| v.iter().filter(|x| **x == Some(k)).count();
    let (lit, shadowed, in_band) = (
        count(Visibility::Lit),
        count(Visibility::Shadowed),
        count(Visibility::Band),
    );
    println!("courtyard: {lit} lit, {shadowed} shadowed, {in_band} in the band");
    assert!(lit > shadowed && shadowed > 0 && in_band > 0 && in_band < (lit + shadowed) / 4);
}
