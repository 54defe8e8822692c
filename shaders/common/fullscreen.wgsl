// The vertex stage of every fullscreen pass: one triangle that covers the whole target, so
// no vertex buffer is needed and no diagonal seam crosses the image. Draw 3 vertices.
//
// Fragment entry points of fullscreen passes may read `uv` at location 0, with (0, 0) at
// the top-left corner of the target and (1, 1) at the bottom-right, like texture
// coordinates, and `@builtin(position)`, the pixel center in target pixels.

struct FullscreenVertex {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> FullscreenVertex {
    // Vertices 0, 1, 2 sit at uv (0, 0), (2, 0) and (0, 2); the parts of the triangle
    // beyond the target are clipped away.
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: FullscreenVertex;
    out.position = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}
