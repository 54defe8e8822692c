// Forward PBR: each fragment's surface (scene/surface.wgsl) lit at once by the shared
// lighting (scene/lighting.wgsl), with the AO and sun-shadow inputs when the graph binds
// them, plus the material's emission.

#import scene::frame::{view, VertexIn}
#import scene::material::{material, material_sampler, is_unlit}
#import scene::surface::{SurfaceVarying, surface_varying, surface_at}
#import scene::lighting::{ShadingPoint, exposed_radiance, ao_texture, shadows}

@vertex
fn vs_main(v: VertexIn) -> SurfaceVarying {
    return surface_varying(v);
}

fn shade(in: SurfaceVarying, front: bool) -> vec4<f32> {
    let s = surface_at(in, front);
    // KHR_materials_unlit: the base color is shown as is, display-referred like emission.
    if is_unlit() {
        return s.base;
    }
    var p: ShadingPoint;
    p.pixel = in.clip.xy;
    p.world = in.world;
    p.geometric = s.geometric;
    p.n = s.normal;
    p.base = s.base.rgb;
    p.metallic = s.metallic;
    p.perceptual = clamp(s.roughness, shadows.shading.x, 1.0);
    // glTF's dielectric reflectance: 4%.
    p.f0_dielectric = 0.04;
    let screen_uv = in.clip.xy / view.viewport_exposure_lights.xy;
    let ssao = textureSampleLevel(ao_texture, material_sampler, screen_uv, 0.0).r;
    p.ao = s.occlusion * ssao;
    return vec4<f32>(exposed_radiance(p) + s.emissive, s.base.a);
}

@fragment
fn fs_main(in: SurfaceVarying, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let c = shade(in, front);
    if c.a < material.emissive_cutoff.a {
        discard;
    }
    return c;
}
