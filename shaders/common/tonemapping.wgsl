// Tone curves from scene-linear HDR (Rec. 709 primaries) to display-linear [0, 1], for an
// sRGB target to encode. Inputs must be finite and non-negative (`color::sanitize_hdr`).

// Operator indices, the `operator` parameter of tonemap passes.
const ACES: u32 = 0u;
const AGX: u32 = 1u;
const PBR_NEUTRAL: u32 = 2u;

// Apply operator `index`; unknown indices use ACES.
fn apply(color: vec3<f32>, index: u32) -> vec3<f32> {
    switch index {
        case AGX: {
            return agx(color);
        }
        case PBR_NEUTRAL: {
            return pbr_neutral(color);
        }
        default: {
            return aces_fitted(color);
        }
    }
}

// ACES filmic: Stephen Hill's fit of the ACES RRT and ODT (BakingLab, ACES.hlsl). The input
// matrix takes sRGB to AP1 and includes the RRT's saturation; the output matrix takes AP1
// back to sRGB. The matrices are written row by row, as in the original, so they multiply
// as `v * M` (WGSL constructors take columns).
const ACES_INPUT: mat3x3<f32> = mat3x3<f32>(
    vec3<f32>(0.59719, 0.35458, 0.04823),
    vec3<f32>(0.07600, 0.90834, 0.01566),
    vec3<f32>(0.02840, 0.13383, 0.83777),
);
const ACES_OUTPUT: mat3x3<f32> = mat3x3<f32>(
    vec3<f32>(1.60475, -0.53108, -0.07367),
    vec3<f32>(-0.10208, 1.10813, -0.00605),
    vec3<f32>(-0.00327, -0.07276, 1.07602),
);

fn rrt_and_odt_fit(v: vec3<f32>) -> vec3<f32> {
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return a / b;
}

fn aces_fitted(color: vec3<f32>) -> vec3<f32> {
    let ap1 = color * ACES_INPUT;
    return saturate(rrt_and_odt_fit(ap1) * ACES_OUTPUT);
}

// AgX, Troy Sobotka's base curve, as in Benjamin Wrensch's minimal implementation: inset to
// the AgX working space, encode log2 over [AGX_MIN_EV, AGX_MAX_EV], the 6th-order
// polynomial fit of the default contrast curve, outset, then the 2.2 display EOTF to get
// back to linear. The GLSL original's column-major constructors carry over as written.
const AGX_INSET: mat3x3<f32> = mat3x3<f32>(
    vec3<f32>(0.842479062253094, 0.0423282422610123, 0.0423756549057051),
    vec3<f32>(0.0784335999999992, 0.878468636469772, 0.0784336),
    vec3<f32>(0.0792237451477643, 0.0791661274605434, 0.879142973793104),
);
const AGX_OUTSET: mat3x3<f32> = mat3x3<f32>(
    vec3<f32>(1.19687900512017, -0.0528968517574562, -0.0529716355144438),
    vec3<f32>(-0.0980208811401368, 1.15190312990417, -0.0980434501171241),
    vec3<f32>(-0.0990297440797205, -0.0989611768448433, 1.15107367264116),
);
const AGX_MIN_EV: f32 = -12.47393;
const AGX_MAX_EV: f32 = 4.026069;

fn agx_contrast(x: vec3<f32>) -> vec3<f32> {
    let x2 = x * x;
    let x4 = x2 * x2;
    return 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2
        + 0.1191 * x - 0.00232;
}

fn agx(color: vec3<f32>) -> vec3<f32> {
    let inset = AGX_INSET * color;
    // log2(0) is -inf; the floor keeps black finite before the clamp.
    let ev = clamp(log2(max(inset, vec3<f32>(1e-10))), vec3<f32>(AGX_MIN_EV), vec3<f32>(AGX_MAX_EV));
    let encoded = agx_contrast((ev - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV));
    // The outset can dip just below 0 near black; pow of a negative number is NaN.
    return pow(saturate(AGX_OUTSET * encoded), vec3<f32>(2.2));
}

// Khronos PBR Neutral (KhronosGroup/ToneMapping, reference GLSL): colors up to 0.76 pass
// unchanged apart from a small offset near black; brighter ones compress toward white with
// a little desaturation, so the base colors of PBR materials survive.
fn pbr_neutral(color_in: vec3<f32>) -> vec3<f32> {
    const start_compression = 0.8 - 0.04;
    const desaturation = 0.15;
    let x = min(color_in.r, min(color_in.g, color_in.b));
    let offset = select(0.04, x - 6.25 * x * x, x < 0.08);
    let color = color_in - offset;
    let peak = max(color.r, max(color.g, color.b));
    if peak < start_compression {
        return color;
    }
    const d = 1.0 - start_compression;
    let new_peak = 1.0 - d * d / (peak + d - start_compression);
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(color * (new_peak / peak), vec3<f32>(new_peak), g);
}
