// G-buffer: the opaque and masked surfaces' attributes for deferred lighting, read from the
// material with the forward pass's code (scene/surface.wgsl), and their emission straight
// into the HDR target, which deferred lighting then adds its light onto. The position is
// @invariant and computed by the shared clip_position(), as in every scene pass.

#import scene::frame::{view, VertexIn}
#import scene::material::{material, is_unlit}
#import scene::surface::{SurfaceVarying, surface_varying, surface_at}
#import scene::octahedral::octahedral

struct GBufferOut {
    // rgb: base color (stored as sRGB); a: 0 for unlit surfaces, which deferred lighting
    // leaves as the emission target holds them, and for lit ones (1 + 254 F90) / 255, the
    // dielectric's reflectance at grazing incidence (its specular strength) in the 254
    // steps above 0.
    @location(0) albedo: vec4<f32>,
    // rg: the shading normal in view space, octahedrally encoded, as the prepass writes.
    @location(1) normal: vec4<f32>,
    // r: metallic; g: perceptual roughness; b: the square root of the dielectric's
    // reflectance at normal incidence, the mean of its color (the square root spends the
    // 8 bits where dielectrics are, and stores glTF's 4% exactly as 51/255); a: the
    // material's occlusion.
    @location(2) attributes: vec4<f32>,
    // rgb: display-referred emission, into the HDR target.
    @location(3) emission: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> SurfaceVarying {
    return surface_varying(v);
}

@fragment
fn fs_main(in: SurfaceVarying, @builtin(front_facing) front: bool) -> GBufferOut {
    let s = surface_at(in, front);
    // Masked materials are cut where forward shading cuts them (the cutoff is negative
    // for the others).
    if s.base.a < material.emissive_cutoff.a {
        discard;
    }
    var out: GBufferOut;
    out.albedo = vec4<f32>(s.base.rgb, (1.0 + 254.0 * clamp(s.f90_dielectric, 0.0, 1.0)) / 255.0);
    // A rotation keeps the length; the encoding divides by it anyway.
    let n = (view.view_from_world * vec4<f32>(s.normal, 0.0)).xyz;
    out.normal = vec4<f32>(octahedral(n), 0.0, 1.0);
    let f0 = dot(s.f0_dielectric, vec3<f32>(1.0 / 3.0));
    out.attributes = vec4<f32>(s.metallic, clamp(s.roughness, 0.0, 1.0), sqrt(f0), s.occlusion);
    out.emission = vec4<f32>(s.emissive, 1.0);
    // KHR_materials_unlit: the base color goes out as the pixel's emission, and lighting
    // adds nothing to it (as in forward shading).
    if is_unlit() {
        out.albedo.a = 0.0;
        out.emission = vec4<f32>(s.base.rgb, 1.0);
    }
    return out;
}
