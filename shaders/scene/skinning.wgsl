// The posing pre-pass: a skinned or morphed primitive's bind-pose vertices, morphed by the
// entity's weights and then skinned by its joint matrices (glTF's order), written as posed
// vertices in the same 72-byte layout the scene passes draw (scene/frame.wgsl's VertexIn).
// Joint matrices take bind-pose mesh space to posed mesh space, so the instance transform
// still places the result. A primitive whose normals were made flat gets the face normals
// of its posed triangles, one invocation per triangle.

struct Params {
    vertex_count: u32,
    target_count: u32,
    // 1 when the entity has a skin and the primitive joint influences.
    skinned: u32,
    // 1 when each triangle owns its three vertices and their face normal.
    flat_normals: u32,
    joint_count: u32,
};

struct Influence {
    joints: vec4<u32>,
    // Non-negative, summing to 1; all zero for a vertex that is not skinned.
    weights: vec4<f32>,
};

// Floats per vertex: position 3, normal 3, tangent 4, two UV sets 2 + 2, color 4.
const STRIDE: u32 = 18u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> source: array<f32>;
@group(0) @binding(2) var<storage, read> influences: array<Influence>;
// Per target, per vertex: the position, normal and tangent offsets (xyz).
@group(0) @binding(3) var<storage, read> offsets: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> morph_weights: array<f32>;
@group(0) @binding(5) var<storage, read> joints: array<mat4x4<f32>>;
@group(0) @binding(6) var<storage, read_write> posed: array<f32>;

struct Posed {
    position: vec3<f32>,
    normal: vec3<f32>,
    tangent: vec3<f32>,
};

fn read3(v: u32, at: u32) -> vec3<f32> {
    let i = v * STRIDE + at;
    return vec3<f32>(source[i], source[i + 1u], source[i + 2u]);
}

fn pose_vertex(v: u32) -> Posed {
    var p = read3(v, 0u);
    var n = read3(v, 3u);
    var t = read3(v, 6u);
    for (var k = 0u; k < params.target_count; k++) {
        let w = morph_weights[k];
        let o = 3u * (k * params.vertex_count + v);
        p += w * offsets[o].xyz;
        n += w * offsets[o + 1u].xyz;
        t += w * offsets[o + 2u].xyz;
    }
    let influence = influences[v];
    if params.skinned == 1u && dot(influence.weights, vec4<f32>(1.0)) > 0.0 {
        var m = mat4x4<f32>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
        for (var k = 0u; k < 4u; k++) {
            let w = influence.weights[k];
            if w > 0.0 {
                m += joints[min(influence.joints[k], params.joint_count - 1u)] * w;
            }
        }
        let c0 = m[0].xyz;
        let c1 = m[1].xyz;
        let c2 = m[2].xyz;
        p = (m * vec4<f32>(p, 1.0)).xyz;
        // Normals by the inverse transpose: the cofactor matrix, with the determinant's
        // sign so a mirroring blend does not turn them inside out.
        let det = dot(c0, cross(c1, c2));
        n = (n.x * cross(c1, c2) + n.y * cross(c2, c0) + n.z * cross(c0, c1)) * select(1.0, -1.0, det < 0.0);
        t = c0 * t.x + c1 * t.y + c2 * t.z;
    }
    var out: Posed;
    out.position = p;
    out.normal = unit_or(n, vec3<f32>(0.0, 1.0, 0.0));
    out.tangent = unit_or(t, vec3<f32>(1.0, 0.0, 0.0));
    return out;
}

fn unit_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let len = length(v);
    if len > 0.0 {
        return v / len;
    }
    return fallback;
}

fn write(v: u32, q: Posed) {
    let i = v * STRIDE;
    posed[i] = q.position.x;
    posed[i + 1u] = q.position.y;
    posed[i + 2u] = q.position.z;
    posed[i + 3u] = q.normal.x;
    posed[i + 4u] = q.normal.y;
    posed[i + 5u] = q.normal.z;
    posed[i + 6u] = q.tangent.x;
    posed[i + 7u] = q.tangent.y;
    posed[i + 8u] = q.tangent.z;
    // The tangent's sign, the UV sets and the color are not posed.
    for (var k = 9u; k < STRIDE; k++) {
        posed[i + k] = source[i + k];
    }
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if params.flat_normals == 0u {
        if id.x < params.vertex_count {
            write(id.x, pose_vertex(id.x));
        }
        return;
    }
    let first = 3u * id.x;
    if first + 2u >= params.vertex_count {
        return;
    }
    var a = pose_vertex(first);
    var b = pose_vertex(first + 1u);
    var c = pose_vertex(first + 2u);
    let face = unit_or(cross(b.position - a.position, c.position - a.position), vec3<f32>(0.0, 1.0, 0.0));
    a.normal = face;
    b.normal = face;
    c.normal = face;
    write(first, a);
    write(first + 1u, b);
    write(first + 2u, c);
}
