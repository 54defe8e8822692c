// The shared samplers of generic passes. The executor binds the same group 2 to every
// pass, so each sampler's binding is fixed; see docs/shader-bindings.md. Only the samplers
// a shader uses end up in its interface.

// Linear filtering (min, mag, mip), clamped to the edge.
@group(2) @binding(0) var linear_clamp: sampler;
// Nearest texel, clamped to the edge.
@group(2) @binding(1) var point_clamp: sampler;
// Linear filtering, repeating.
@group(2) @binding(2) var linear_repeat: sampler;
// Nearest texel, repeating.
@group(2) @binding(3) var point_repeat: sampler;
// `LessEqual` comparison with linear filtering (2x2 PCF), for shadow maps that store
// standard depth, cleared to 1.0.
@group(2) @binding(4) var shadow_compare: sampler_comparison;
