// Unit vectors in two channels: the octahedral encoding of Cigolle et al. 2014, which the
// prepass and the G-buffer write into their Rg16Float normals and deferred lighting reads.

// A unit vector on the octahedron, unfolded to [-1, 1]^2.
fn octahedral(n: vec3<f32>) -> vec2<f32> {
    let p = n.xy / max(abs(n.x) + abs(n.y) + abs(n.z), 1e-20);
    if n.z >= 0.0 {
        return p;
    }
    let s = select(vec2<f32>(-1.0), vec2<f32>(1.0), p >= vec2<f32>(0.0));
    return (1.0 - abs(p.yx)) * s;
}

// The unit vector `octahedral` encoded as `e`.
fn from_octahedral(e: vec2<f32>) -> vec3<f32> {
    var n = vec3<f32>(e, 1.0 - abs(e.x) - abs(e.y));
    if n.z < 0.0 {
        let s = select(vec2<f32>(-1.0), vec2<f32>(1.0), n.xy >= vec2<f32>(0.0));
        n = vec3<f32>((1.0 - abs(n.yx)) * s, n.z);
    }
    return normalize(n);
}
