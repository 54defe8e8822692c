//! The view group, `@group(3)`: a shader that imports `common/view.wgsl` gets it in its
//! interface; anything else declared in group 3 is an error at the declaration.

mod common;

use common::{check, graph};

const VIEW: &str = include_str!("../../../shaders/common/view.wgsl");

fn pass_graph() -> String {
    graph(
        r#""result": Texture(format: R32Float),"#,
        "Pass(name: \"work\", kind: \"compute\", shader: \"work.wgsl\", entry: \"main\", writes: {\"result\": StorageWrite})",
    )
}

const USES_VIEW: &str = "\
#import common::view::{view, lights}
@group(0) @binding(0) var result: texture_storage_2d<r32float, write>;
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    textureStore(result, vec2<i32>(id.xy), vec4<f32>(view.viewport.x + lights[0].cone.x));
}
";

#[test]
fn importing_the_view_puts_it_in_the_interface() {
    let c = check(
        &pass_graph(),
        &[("work.wgsl", USES_VIEW), ("common/view.wgsl", VIEW)],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
    assert!(c.interface("work").uses_view);
    // Without the import, no view group.
    let plain = USES_VIEW
        .replace("#import common::view::{view, lights}\n", "")
        .replace("view.viewport.x + lights[0].cone.x", "1.0");
    let c = check(&pass_graph(), &[("work.wgsl", &plain)]);
    assert!(c.diags.items.is_empty(), "{}", c.render());
    assert!(!c.interface("work").uses_view);
}

#[test]
fn other_bindings_in_group_3_are_refused_at_their_declaration() {
    for (declaration, read) in [
        (
            "@group(3) @binding(0) var<uniform> view: vec4<f32>;",
            "view.x",
        ),
        (
            "@group(3) @binding(2) var<uniform> extra: vec4<f32>;",
            "extra.x",
        ),
        (
            "@group(3) @binding(1) var<storage, read> lights: array<vec4<f32>>;",
            "lights[0].x",
        ),
        // The cloud noise's bindings, with the other's name, or as a 2D texture.
        (
            "@group(3) @binding(3) var cloud_erosion: texture_3d<f32>;",
            "textureLoad(cloud_erosion, vec3<i32>(0), 0).x",
        ),
        (
            "@group(3) @binding(4) var cloud_erosion: texture_2d<f32>;",
            "textureLoad(cloud_erosion, vec2<i32>(0), 0).x",
        ),
    ] {
        let shader = format!(
            "{declaration}\n@group(0) @binding(0) var result: texture_storage_2d<r32float, write>;\n@compute @workgroup_size(8, 8)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {{\n    textureStore(result, vec2<i32>(id.xy), vec4<f32>({read}));\n}}\n"
        );
        let c = check(&pass_graph(), &[("work.wgsl", &shader)]);
        let d = c
            .diags
            .items
            .iter()
            .find(|d| d.code == "binding-group")
            .unwrap_or_else(|| panic!("{declaration}: {}", c.render()));
        assert!(
            d.message.contains("group 3 holds only the view"),
            "{}",
            d.message
        );
        let (file, line, _) = c.at(d.span.expect("a place in the shader"));
        assert_eq!(
            (file.as_str(), line),
            ("work.wgsl", 1),
            "{declaration}: the error is at the declaration"
        );
    }
}

/// `common/clouds.wgsl`'s extinction reads the view and both noise textures, at bindings 3
/// and 4 of group 3.
#[test]
fn the_cloud_noise_is_part_of_the_view_group() {
    let shader = "\
#import common::clouds::cloud_extinction
@group(0) @binding(0) var result: texture_storage_2d<r32float, write>;
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    textureStore(result, vec2<i32>(id.xy), vec4<f32>(cloud_extinction(vec3<f32>(id), 0.3)));
}
";
    let c = check(
        &pass_graph(),
        &[
            ("work.wgsl", shader),
            ("common/view.wgsl", VIEW),
            (
                "common/clouds.wgsl",
                include_str!("../../../shaders/common/clouds.wgsl"),
            ),
            (
                "common/cloud_noise.wgsl",
                include_str!("../../../shaders/common/cloud_noise.wgsl"),
            ),
            (
                "common/samplers.wgsl",
                include_str!("../../../shaders/common/samplers.wgsl"),
            ),
        ],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
    assert!(c.interface("work").uses_view);
}

/// The example of docs/shader-bindings.md, "Group 3: the view", as written there.
#[test]
fn the_documented_vignette_checks() {
    let doc = include_str!("../../../docs/shader-bindings.md");
    let start = doc.find("// shaders/vignette.wgsl\n").expect("the example")
        + "// shaders/vignette.wgsl\n".len();
    let shader = &doc[start..start + doc[start..].find("```").unwrap()];
    let fullscreen = include_str!("../../../shaders/common/fullscreen.wgsl");
    let c = check(
        &graph(
            r#""ldr_raw": Texture(format: Rgba8Unorm),"#,
            r#"Pass(name: "vignette", kind: "fullscreen", shader: "vignette.wgsl", entry: "fs_main",
     reads: {"ldr_raw": Sampled}, writes: {"ldr": Color(DontCare)})"#,
        ),
        &[
            ("vignette.wgsl", shader),
            ("common/view.wgsl", VIEW),
            ("common/fullscreen.wgsl", fullscreen),
        ],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
    assert!(c.interface("vignette").uses_view);
}
