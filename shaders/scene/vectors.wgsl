// Vector helpers the scene shaders share.

// Normalize, guarded against zero vectors (Filament's clamp).
fn safe_normalize(v: vec3<f32>) -> vec3<f32> {
    return v * inverseSqrt(max(dot(v, v), 1e-20));
}
