//! The forward pass over the prepass's depth, with or without tiled light culling, for the
//! culling tests and the light-count benchmark alike.

/// The forward pass over the prepass's depth, shading the tiles' lights (`culled`) or every
/// light.
pub fn shading_graph(culled: bool) -> String {
    let (cull, grid_read, grid_slot) = if culled {
        (
            r#"Pass(name: "light_cull", kind: "compute", shader: "tiled_lights.wgsl", entry: "main",
             reads: {"depth": Sampled(Depth)}, writes: {"light_grid": StorageWrite},
             params: {"max_lights_per_tile": 254}, dispatch: PerTile("depth", 16)),"#,
            r#", "light_grid": Optional(StorageRead)"#,
            r#""light_grid": "light_grid""#,
        )
    } else {
        ("", "", "")
    };
    format!(
        r#"Graph(name: "shade", output: "hdr", resources: {{
        "depth": Texture(format: Depth32Float, size: Output),
        "light_grid": Buffer(size: PerTile(tile: 16, bytes_per_tile: 512)),
        "hdr": Texture(format: Rgba16Float, size: Output),
    }}, passes: [
        Pass(name: "prepass", kind: "depth_prepass", writes: {{"depth": Depth(Clear(0.0))}}),
        {cull}
        Pass(name: "forward", kind: "forward_pbr",
             reads: {{"depth": DepthReadOnly{grid_read}}},
             writes: {{"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}},
             slots: {{{grid_slot}}}),
    ])"#
    )
}
