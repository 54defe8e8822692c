//! The material extensions read from glTF: KHR_materials_emissive_strength,
//! KHR_materials_unlit, KHR_materials_ior, KHR_materials_specular,
//! KHR_materials_transmission, KHR_materials_volume, and KHR_texture_transform on every
//! texture slot with its texCoord override; hostile values of each are refused with an error
//! naming the material and the property. Each file is the triangle fixture with one material
//! changed.

mod support;

use glam::{Vec2, Vec3};
use kiln_scene::{ColorSpace, Material, SceneErrorKind, Specular, Transmission, UvTransform, load};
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

/// The 1x1 PNG of the texture tests, in a data: URI.
const PNG: &str = "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg==";

/// The triangle fixture whose material carries `extensions`, each listed as used, with
/// `images` images (the 1x1 PNG), one texture each.
fn with_extensions(extensions: serde_json::Value, images: usize) -> serde_json::Value {
    let mut g = triangle_gltf();
    let used: Vec<String> = extensions.as_object().unwrap().keys().cloned().collect();
    g["extensionsUsed"] = json!(used);
    g["materials"][0]["extensions"] = extensions;
    if images > 0 {
        g["images"] = json!(vec![json!({"uri": PNG}); images]);
        g["textures"] = json!(
            (0..images)
                .map(|i| json!({"source": i}))
                .collect::<Vec<_>>()
        );
    }
    g
}

#[test]
fn ior_specular_transmission_and_volume_default_to_plain_gltf() {
    let plain = material("plain-reflectance", &triangle_gltf());
    assert_eq!(plain.specular, Specular::default());
    assert_eq!(plain.specular.ior, 1.5);
    // Exactly the f32 nearest 0.04, the constant this replaced.
    assert_eq!(plain.specular.f0_of_ior(), 0.04);
    assert_eq!(
        (plain.specular.factor, plain.specular.color_factor),
        (1.0, Vec3::ONE)
    );
    assert_eq!(plain.transmission, Transmission::default());
    assert!(!plain.transmission.transmits());
    assert_eq!(plain.transmission.attenuation_distance, f32::INFINITY);
    // Present but empty, each extension gives its schema's defaults.
    let empty = material(
        "empty-extensions",
        &with_extensions(
            json!({
                "KHR_materials_ior": {},
                "KHR_materials_specular": {},
                "KHR_materials_transmission": {},
                "KHR_materials_volume": {},
            }),
            0,
        ),
    );
    assert_eq!(empty.specular, plain.specular);
    assert_eq!(empty.transmission, plain.transmission);
}

#[test]
fn ior_specular_transmission_and_volume_are_read_with_their_textures() {
    let info = |index: usize, tex_coord: u32| json!({"index": index, "texCoord": tex_coord});
    let g = with_extensions(
        json!({
            "KHR_materials_ior": {"ior": 2.0},
            "KHR_materials_specular": {
                "specularFactor": 0.5,
                "specularTexture": info(0, 1),
                "specularColorFactor": [1.0, 0.5, 2.0],
                "specularColorTexture": info(1, 0),
            },
            "KHR_materials_transmission": {
                "transmissionFactor": 0.75,
                "transmissionTexture": info(2, 1),
            },
            "KHR_materials_volume": {
                "thicknessFactor": 0.25,
                "thicknessTexture": info(3, 0),
                "attenuationDistance": 2.0,
                "attenuationColor": [0.9, 0.5, 0.1],
            },
        }),
        4,
    );
    let dir = scratch("every-reflectance-field");
    let scene = load(&write_gltf(&dir, "m.gltf", &g)).unwrap_or_else(|e| panic!("{e}"));
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let m = &scene.materials[0];
    let s = m.specular;
    assert_eq!(
        (s.ior, s.factor, s.color_factor),
        (2.0, 0.5, Vec3::new(1.0, 0.5, 2.0))
    );
    assert!((s.f0_of_ior() - 1.0 / 9.0).abs() < 1e-7);
    let t = m.transmission;
    assert_eq!(t.factor, 0.75);
    assert!(t.transmits());
    assert_eq!(
        (
            t.thickness_factor,
            t.attenuation_distance,
            t.attenuation_color
        ),
        (0.25, 2.0, Vec3::new(0.9, 0.5, 0.1))
    );
    // Each slot reads its texture, its UV set and its color space: only the specular color
    // is sRGB.
    let slots = [
        (s.texture, 1, ColorSpace::Linear),
        (s.color_texture, 0, ColorSpace::Srgb),
        (t.texture, 1, ColorSpace::Linear),
        (t.thickness_texture, 0, ColorSpace::Linear),
    ];
    for (i, (slot, uv_set, color_space)) in slots.into_iter().enumerate() {
        let slot = slot.unwrap_or_else(|| panic!("slot {i} is missing"));
        assert_eq!(slot.uv_set, uv_set, "slot {i}");
        assert_eq!(
            scene.textures[slot.texture].color_space, color_space,
            "slot {i}"
        );
    }
    assert_eq!(m.textures().count(), 4);
}

#[test]
fn ior_zero_is_a_full_reflectance_and_ior_one_none() {
    let with_ior = |ior: f64| with_extensions(json!({"KHR_materials_ior": {"ior": ior}}), 0);
    let zero = material("ior-zero", &with_ior(0.0));
    assert_eq!(zero.specular.ior, 0.0);
    assert_eq!(zero.specular.f0_of_ior(), 1.0);
    let one = material("ior-one", &with_ior(1.0));
    assert_eq!(one.specular.f0_of_ior(), 0.0);
}

/// Loading `gltf` fails with a glTF error whose message names the material and `mentions`.
fn refused(test: &str, gltf: &serde_json::Value, mentions: &str) {
    let dir = scratch(test);
    let path = write_gltf(&dir, "bad.gltf", gltf);
    let e = match load(&path) {
        Ok(_) => panic!("{test}: a bad value must be refused"),
        Err(e) => e,
    };
    assert_eq!(e.file, path, "{test}: the error names the file");
    let text = e.to_string();
    assert!(matches!(e.kind, SceneErrorKind::Gltf(_)), "{test}: {text}");
    assert!(text.contains("material 0 (`m`)"), "{test}: {text}");
    assert!(text.contains(mentions), "{test}: {text}");
}

#[test]
fn hostile_values_are_refused_with_the_property_named() {
    // 1e39 overflows f32 to infinity; JSON has no NaN.
    for (ior, why) in [
        (0.5, "below 1"),
        (-1.5, "negative"),
        (1e39, "infinite"),
        (0.999, "just below 1"),
    ] {
        refused(
            &format!("ior-{why}"),
            &with_extensions(json!({"KHR_materials_ior": {"ior": ior}}), 0),
            "KHR_materials_ior ior",
        );
    }
    let specular = |field: &str, value: serde_json::Value| {
        with_extensions(json!({"KHR_materials_specular": {field: value}}), 0)
    };
    for (field, value) in [
        ("specularFactor", json!(-0.5)),
        ("specularFactor", json!(1.5)),
        ("specularFactor", json!(1e39)),
        ("specularColorFactor", json!([1.0, -0.1, 1.0])),
        ("specularColorFactor", json!([1.0, 1e39, 1.0])),
    ] {
        refused(
            &format!("specular-{field}-{value}"),
            &specular(field, value),
            field,
        );
    }
    let transmission = |value: f64| {
        with_extensions(
            json!({"KHR_materials_transmission": {"transmissionFactor": value}}),
            0,
        )
    };
    for value in [-0.25, 2.0, 1e39] {
        refused(
            &format!("transmission-{value}"),
            &transmission(value),
            "transmissionFactor",
        );
    }
    let volume = |field: &str, value: serde_json::Value| {
        with_extensions(
            json!({"KHR_materials_transmission": {"transmissionFactor": 1.0},
                   "KHR_materials_volume": {field: value}}),
            0,
        )
    };
    for (field, value) in [
        ("thicknessFactor", json!(-1.0)),
        ("thicknessFactor", json!(1e39)),
        ("attenuationDistance", json!(0.0)),
        ("attenuationDistance", json!(-3.0)),
        ("attenuationColor", json!([0.5, 1.5, 0.5])),
        ("attenuationColor", json!([0.5, -0.5, 0.5])),
    ] {
        refused(
            &format!("volume-{field}-{value}"),
            &volume(field, value),
            field,
        );
    }
}

#[test]
fn a_nan_written_as_null_is_a_parse_error() {
    // JSON has no NaN: writers that meet one write null (serde_json does).
    assert_eq!(json!(f64::NAN), serde_json::Value::Null);
    for extension in [
        json!({"KHR_materials_ior": {"ior": f64::NAN}}),
        json!({"KHR_materials_specular": {"specularFactor": f64::NAN}}),
        json!({"KHR_materials_transmission": {"transmissionFactor": f64::NAN}}),
        json!({"KHR_materials_volume": {"attenuationDistance": f64::NAN}}),
    ] {
        let g = with_extensions(extension.clone(), 0);
        let dir = scratch("nan-as-null");
        let e = match load(&write_gltf(&dir, "bad.gltf", &g)) {
            Ok(_) => panic!("{extension}: null for a number must be refused"),
            Err(e) => e,
        };
        let text = e.to_string();
        assert!(
            matches!(e.kind, SceneErrorKind::Gltf(_)),
            "{extension}: {text}"
        );
        assert!(text.contains("null"), "{extension}: {text}");
    }
}

#[test]
fn a_missing_extension_texture_is_an_out_of_range_error() {
    for (extension, slot) in [
        ("KHR_materials_specular", "specularTexture"),
        ("KHR_materials_specular", "specularColorTexture"),
        ("KHR_materials_transmission", "transmissionTexture"),
        ("KHR_materials_volume", "thicknessTexture"),
    ] {
        // One texture in the file; the slot names texture 7.
        let g = with_extensions(json!({extension: {slot: {"index": 7}}}), 1);
        let dir = scratch(&format!("missing-{slot}"));
        let e = match load(&write_gltf(&dir, "bad.gltf", &g)) {
            Ok(_) => panic!("{slot}: a texture past the end must be refused"),
            Err(e) => e,
        };
        let text = e.to_string();
        assert!(
            matches!(e.kind, SceneErrorKind::OutOfRange(_)),
            "{slot}: {text}"
        );
        assert!(text.contains(slot), "{slot}: {text}");
    }
}

#[test]
fn clearcoat_and_sheen_load_with_a_warning_each() {
    let g = with_extensions(
        json!({
            "KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.1},
            "KHR_materials_sheen": {"sheenColorFactor": [1.0, 0.0, 0.0], "sheenRoughnessFactor": 0.5},
            "KHR_materials_ior": {"ior": 1.4},
        }),
        0,
    );
    let dir = scratch("clearcoat-sheen");
    let scene = load(&write_gltf(&dir, "m.gltf", &g)).unwrap_or_else(|e| panic!("{e}"));
    let messages: Vec<&str> = scene.warnings.iter().map(|w| w.message.as_str()).collect();
    assert_eq!(messages.len(), 2, "{messages:?}");
    for ext in ["KHR_materials_clearcoat", "KHR_materials_sheen"] {
        assert!(
            messages
                .iter()
                .any(|m| m.contains(&format!("`{ext}` is not supported"))),
            "{ext}: {messages:?}"
        );
    }
    // The supported extension beside them is read.
    assert_eq!(scene.materials[0].specular.ior, 1.4);
}
