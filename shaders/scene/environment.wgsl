// The scene's equirectangular environment map: how a world direction finds its texel.
// v = 0 is +Y; u = 0.5 looks down -Z; `rotation` (radians) turns the map about +Y.
// kiln-render's `ibl::equirect_direction` is the inverse, for the CPU side of the
// image-based lighting.

const TAU: f32 = 6.28318530718;
const PI: f32 = 3.14159265359;

fn equirect_uv(dir: vec3<f32>, rotation: f32) -> vec2<f32> {
    let angle = atan2(dir.x, -dir.z) + rotation;
    let u = fract(angle / TAU + 0.5);
    let v = acos(clamp(dir.y, -1.0, 1.0)) / PI;
    return vec2<f32>(u, v);
}
