//! The material extensions read from glTF: KHR_materials_emissive_strength,
//! KHR_materials_unlit, and KHR_texture_transform on every texture slot with its texCoord
//! override. Each file is the triangle fixture with one material changed.

mod support;

use glam::Vec2;
use kiln_scene::{Material, UvTransform, load};
use serde_json::json;
use support::{scratch, triangle_gltf, write_gltf};

fn material(test: &str, gltf: &serde_json::Value) -> Material {
    let dir = scratch(test);
    let scene = load(&write_gltf(&dir, "m.gltf", gltf)).unwrap_or_else(|e| panic!("{e}"));
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    scene.materials[0].clone()
}

#[test]
fn emissive_strength_and_unlit_are_read_and_default_to_plain() {
    let plain = material("plain", &triangle_gltf());
    assert_eq!(plain.emissive_strength, 1.0);
    assert!(!plain.unlit);

    let mut g = triangle_gltf();
    g["extensionsUsed"] = json!(["KHR_materials_emissive_strength", "KHR_materials_unlit"]);
    g["materials"][0]["emissiveFactor"] = json!([1.0, 0.5, 0.25]);
    g["materials"][0]["extensions"] = json!({
        "KHR_materials_emissive_strength": {"emissiveStrength": 5.0},
        "KHR_materials_unlit": {},
    });
    let m = material("extended", &g);
    assert_eq!(m.emissive_strength, 5.0);
    assert_eq!(m.emissive_factor, glam::Vec3::new(1.0, 0.5, 0.25));
    assert!(m.unlit);
}

#[test]
fn texture_transforms_on_every_slot_with_their_tex_coord_override() {
    // The image is a 1x1 PNG in a data: URI.
    let png = "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg==";
    let mut g = triangle_gltf();
    g["extensionsUsed"] = json!(["KHR_texture_transform"]);
    g["images"] = json!([{"uri": png}]);
    g["textures"] = json!([{"source": 0}]);
    let info = |k: f32, tex_coord: Option<u32>| {
        let mut t = json!({"offset": [k, -k], "rotation": k * 0.1, "scale": [1.0 + k, 2.0]});
        if let Some(set) = tex_coord {
            t["texCoord"] = json!(set);
        }
        json!({"index": 0, "texCoord": 0, "extensions": {"KHR_texture_transform": t}})
    };
    g["materials"][0] = json!({
        "pbrMetallicRoughness": {
            "baseColorTexture": info(1.0, Some(1)),
            "metallicRoughnessTexture": info(2.0, None),
        },
        "normalTexture": info(3.0, Some(1)),
        "occlusionTexture": info(4.0, None),
        "emissiveTexture": info(5.0, Some(1)),
    });
    let m = material("every-slot", &g);
    let slots = [
        m.base_color_texture,
        m.metallic_roughness_texture,
        m.normal_texture,
        m.occlusion_texture,
        m.emissive_texture,
    ];
    for (i, slot) in slots.iter().enumerate() {
        let slot = slot.unwrap_or_else(|| panic!("slot {i}"));
        let k = (i + 1) as f32;
        assert_eq!(
            slot.transform,
            UvTransform {
                offset: Vec2::new(k, -k),
                rotation: k * 0.1,
                scale: Vec2::new(1.0 + k, 2.0),
            },
            "slot {i}"
        );
        assert_eq!(slot.uv_set, if i % 2 == 0 { 1 } else { 0 }, "slot {i}");
    }
}

/// The transform reads the texture at T * R * S * uv with the extension's matrices; worked
/// by hand for a quarter turn: S takes (1, 0) to (2, 0), R (rows [[0, 1], [-1, 0]]) to
/// (0, -2), T to (0.5, -1.75).
#[test]
fn the_transform_composes_scale_then_rotation_then_offset() {
    let t = UvTransform {
        offset: Vec2::new(0.5, 0.25),
        rotation: std::f32::consts::FRAC_PI_2,
        scale: Vec2::new(2.0, 3.0),
    };
    let read = t.apply(Vec2::new(1.0, 0.0));
    assert!((read - Vec2::new(0.5, -1.75)).length() < 1e-6, "{read}");
    // (0, 1): S to (0, 3), R to (3, 0), T to (3.5, 0.25).
    let read = t.apply(Vec2::new(0.0, 1.0));
    assert!((read - Vec2::new(3.5, 0.25)).length() < 1e-6, "{read}");
    assert_eq!(
        UvTransform::IDENTITY.apply(Vec2::new(0.3, 0.7)),
        Vec2::new(0.3, 0.7)
    );
}
