// Forward PBR: each fragment's surface (scene/surface.wgsl) lit at once by the shared
// lighting (scene/lighting.wgsl), with the AO and sun-shadow inputs when the graph binds
// them, plus the material's emission.
//
// Blended materials come out premultiplied, for the transparent pass's blend
// (One, OneMinusSrcAlpha): the color is the light the fragment adds, its alpha the part of
// what is behind that it hides. A transmissive material (KHR_materials_transmission) hides
// less than its coverage: the light it transmits, tinted by its base color and its volume,
// lets the background through. The blend can weigh the background by one number only, so
// the tint's mean stands in for its color (docs/scene-format.md, "Reflectance and
// transmission").

#import scene::frame::{view, VertexIn}
#import scene::material::{material, material_sampler, is_unlit, is_blended, alpha_is_coverage}
#import scene::surface::{SurfaceVarying, surface_varying, surface_at}
#import scene::lighting::{ShadingPoint, exposed_radiance, ao_texture, shadows}

@vertex
fn vs_main(v: VertexIn) -> SurfaceVarying {
    return surface_varying(v);
}

fn shade(in: SurfaceVarying, front: bool) -> vec4<f32> {
    let s = surface_at(in, front);
    // Masked materials are cut at their cutoff (negative for the others).
    if s.base.a < material.emissive_cutoff.a {
        discard;
    }
    // KHR_materials_unlit: the base color is shown as is, display-referred like emission.
    if is_unlit() {
        return premultiplied(s.base, 0.0);
    }
    var p: ShadingPoint;
    p.pixel = in.clip.xy;
    p.world = in.world;
    p.geometric = s.geometric;
    p.n = s.normal;
    p.base = s.base.rgb;
    p.metallic = s.metallic;
    p.perceptual = clamp(s.roughness, shadows.shading.x, 1.0);
    p.f0_dielectric = s.f0_dielectric;
    p.f90_dielectric = s.f90_dielectric;
    // The transmitted part of the dielectric: metals transmit nothing.
    let transmitted = s.transmission * (1.0 - s.metallic);
    p.transmission = s.transmission;
    let screen_uv = in.clip.xy / view.viewport_exposure_lights.xy;
    let ssao = textureSampleLevel(ao_texture, material_sampler, screen_uv, 0.0).r;
    p.ao = s.occlusion * ssao;
    let through = transmitted * dot(s.transmitted_tint, vec3<f32>(1.0 / 3.0));
    return premultiplied(vec4<f32>(exposed_radiance(p) + s.emissive, s.base.a), through);
}

// What a fragment writes: as is for opaque and masked materials; for blended ones the color
// times the coverage (the base color's alpha in alpha mode Blend, else 1) and, as alpha,
// the coverage less the fraction `through` of the light from behind that passes.
fn premultiplied(c: vec4<f32>, through: f32) -> vec4<f32> {
    if !is_blended() {
        return c;
    }
    let coverage = select(1.0, c.a, alpha_is_coverage());
    return vec4<f32>(c.rgb * coverage, coverage * (1.0 - through));
}

@fragment
fn fs_main(in: SurfaceVarying, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade(in, front);
}
