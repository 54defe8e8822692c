//! `shaders/common/height_fog.wgsl` and `shaders/common/phase.wgsl` on the GPU against
//! their f64 ground truth: the optical depth of height fog over the sweep of falloffs,
//! view angles and distances the fog must hold up to, beside the textbook form it
//! replaces; and the energy of the Henyey–Greenstein phase up to g = 0.999.
//!
//! Each shared file is compiled as it ships, with a small test kernel appended that writes
//! the function's values for a list of inputs to a storage buffer.

mod support;

use kiln_reference::fog::height::HeightFog;
use kiln_reference::fog::phase::henyey_greenstein;
use kiln_reference::quadrature::gauss_legendre_on;
use support::{gpu, root};
use wgpu::util::DeviceExt;

const KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> outputs: array<vec2<f32>>;

struct Fixed { density: f32, base: f32, g: f32, pad: f32 }
@group(0) @binding(2) var<uniform> fixed: Fixed;

// inputs: falloff, h0, dir_y, distance; outputs: the stable and the naive optical depth.
@compute @workgroup_size(64)
fn depths(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&inputs) { return; }
    let i = inputs[id.x];
    outputs[id.x] = vec2<f32>(
        optical_depth(fixed.density, i.x, fixed.base, i.y, i.z, i.w),
        optical_depth_naive(fixed.density, i.x, fixed.base, i.y, i.z, i.w));
}

// The textbook Henyey–Greenstein, 1 + g^2 - 2 g cos in the denominator: the known-bad
// input of the energy bound.
fn henyey_greenstein_textbook(c: f32, g: f32) -> f32 {
    let denom = 1.0 + g * g - 2.0 * g * c;
    return (1.0 - g * g) / (4.0 * 3.14159265 * denom * sqrt(denom));
}

// inputs: x the cosine; outputs: the shipped and the textbook phase at `fixed.g`.
@compute @workgroup_size(64)
fn phases(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&inputs) { return; }
    let c = inputs[id.x].x;
    outputs[id.x] = vec2<f32>(henyey_greenstein(c, fixed.g), henyey_greenstein_textbook(c, fixed.g));
}
"#;

fn shared(name: &str) -> String {
    std::fs::read_to_string(root().join("shaders/common").join(name)).unwrap()
}

/// Run `entry` of the kernel over `inputs`; the two values it writes per input.
fn run(entry: &str, inputs: &[[f32; 4]], fixed: [f32; 4]) -> Vec<[f32; 2]> {
    let gpu = gpu();
    let device = &gpu.device;
    let source = format!(
        "{}\n{}\n{KERNEL}",
        shared("height_fog.wgsl"),
        shared("phase.wgsl")
    );
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("height fog test"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module: &module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    });
    let bytes = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("inputs"),
        contents: &bytes(&inputs.concat()),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (inputs.len() * 8) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("outputs"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("fixed"),
        contents: &bytes(&fixed),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("staging"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: uniform.as_entire_binding(),
            },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups((inputs.len() as u32).div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
    gpu.queue.submit([encoder.finish()]);
    staging
        .slice(..)
        .map_async(wgpu::MapMode::Read, |r| r.unwrap());
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let data = staging.slice(..).get_mapped_range().unwrap();
    data.chunks_exact(8)
        .map(|c| {
            [
                f32::from_le_bytes(c[0..4].try_into().unwrap()),
                f32::from_le_bytes(c[4..8].try_into().unwrap()),
            ]
        })
        .collect()
}

fn log_spaced(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
}

const DENSITY: f32 = 0.02;
const BASE: f32 = 0.0;

struct SweepError {
    /// Largest and mean relative error of the shipped form, then of the naive one.
    stable_max: f64,
    stable_mean: f64,
    naive_max: f64,
    naive_mean: f64,
    /// Cases where the naive form is off by more than 0.1%.
    naive_failing: usize,
    cases: usize,
    /// Cases whose optical depth is past f32's range (transmittance exactly 0 in both).
    out_of_range: usize,
}

/// The issue's sweep: falloff 1e-7 to 10 per metre, view rays from −90° to 90° (with
/// the near-horizontal ones where the naive form cancels), distances 0.01 m to 100 km,
/// from a camera 1.5 m above the fog's base. Inputs are rounded to f32 first and the
/// reference takes the rounded values, so only the formula's error is measured.
fn sweep() -> SweepError {
    let mut angles: Vec<f64> = (-18..=18).map(|i| f64::from(i) * 5.0).collect();
    angles.extend([-1.0, -0.1, -0.01, -0.001, 0.001, 0.01, 0.1, 1.0]);
    let mut inputs = Vec::new();
    for k in log_spaced(1e-7, 10.0, 17) {
        for a in &angles {
            for d in log_spaced(0.01, 1e5, 15) {
                inputs.push([k as f32, 1.5, a.to_radians().sin() as f32, d as f32]);
            }
        }
    }
    let out = run("depths", &inputs, [DENSITY, BASE, 0.0, 0.0]);
    let mut e = SweepError {
        stable_max: 0.0,
        stable_mean: 0.0,
        naive_max: 0.0,
        naive_mean: 0.0,
        naive_failing: 0,
        cases: 0,
        out_of_range: 0,
    };
    for (i, o) in inputs.iter().zip(&out) {
        let fog = HeightFog {
            density: f64::from(DENSITY),
            height_falloff: f64::from(i[0]),
            base_height: f64::from(BASE),
            albedo: glam::DVec3::ONE,
        };
        let want = fog.optical_depth(f64::from(i[1]), f64::from(i[2]), f64::from(i[3]));
        if want > f64::from(f32::MAX) * 1e-3 {
            e.out_of_range += 1;
            continue;
        }
        let rel = |got: f32| {
            let got = f64::from(got);
            if got.is_finite() {
                (got - want).abs() / want
            } else {
                f64::INFINITY
            }
        };
        let (s, n) = (rel(o[0]), rel(o[1]));
        e.stable_max = e.stable_max.max(s);
        e.naive_max = e.naive_max.max(n);
        e.stable_mean += s;
        e.naive_mean += n.min(1.0);
        e.naive_failing += usize::from(n > 1e-3);
        e.cases += 1;
    }
    e.stable_mean /= e.cases as f64;
    e.naive_mean /= e.cases as f64;
    e
}

/// Target: at most 0.1% relative error over the sweep. The naive form is the known-bad
/// input: it must fail the same bound, or the sweep misses the cases that matter.
#[test]
fn optical_depth_within_a_tenth_of_a_percent_over_the_sweep() {
    let e = sweep();
    println!(
        "height fog optical depth, {} cases ({} past f32's range left out): stable max {:.3e} mean {:.3e}; naive max {:.3e} mean (each capped at 1) {:.3e}, {} cases over 0.1%",
        e.cases,
        e.out_of_range,
        e.stable_max,
        e.stable_mean,
        e.naive_max,
        e.naive_mean,
        e.naive_failing
    );
    assert!(e.stable_max <= 1e-3, "stable form: {:.3e}", e.stable_max);
    assert!(
        e.naive_max > 1e-3,
        "the naive form passes: {:.3e}",
        e.naive_max
    );
}

/// Gauss–Legendre nodes on [−1, 1], graded geometrically towards ±1 down to 1e-14.
fn cosine_nodes() -> Vec<(f64, f64)> {
    let mut edges = vec![-1.0, 0.0, 1.0];
    let mut gap: f64 = 1.0;
    while gap > 1e-14 {
        gap *= 0.5;
        edges.push(1.0 - gap);
        edges.push(gap - 1.0);
    }
    edges.sort_by(f64::total_cmp);
    edges
        .windows(2)
        .flat_map(|e| gauss_legendre_on(16, e[0], e[1]))
        .collect()
}

/// ∫ p dΩ of the GPU's phase at `g`: the shipped form and the textbook one.
fn gpu_energy(g: f32) -> (f64, f64) {
    let nodes = cosine_nodes();
    let inputs: Vec<[f32; 4]> = nodes
        .iter()
        .map(|(c, _)| [*c as f32, 0.0, 0.0, 0.0])
        .collect();
    let out = run("phases", &inputs, [0.0, 0.0, g, 0.0]);
    let mut sums = (0.0, 0.0);
    for ((_, w), o) in nodes.iter().zip(&out) {
        sums.0 += w * f64::from(o[0]);
        sums.1 += w * f64::from(o[1]);
    }
    let tau = 2.0 * std::f64::consts::PI;
    (tau * sums.0, tau * sums.1)
}

/// The shipped phase holds its energy within 1% up to g = 0.999 (the f32 cosine itself
/// quantizes the lobe there, 5e-7 wide, to steps of 6e-8); the textbook form in f32 does
/// not, which shows the bound catches the cancellation. The f64 phase integrates to 1
/// (kiln-reference's own test), so the quadrature is not what is measured.
#[test]
fn phase_energy_up_to_g_0999() {
    for g in [0.0f32, 0.5, 0.9, 0.99, 0.999] {
        let (shipped, textbook) = gpu_energy(g);
        let reference: f64 = cosine_nodes()
            .iter()
            .map(|(c, w)| w * henyey_greenstein(*c, f64::from(g)))
            .sum::<f64>()
            * 2.0
            * std::f64::consts::PI;
        println!(
            "HG energy at g = {g}: shipped {shipped:.6}, textbook {textbook:.6}, f64 {reference:.9}"
        );
        assert!((shipped - 1.0).abs() <= 0.01, "g {g}: {shipped}");
        if g == 0.999 {
            assert!(
                (textbook - 1.0).abs() > 0.01,
                "textbook form at g {g}: {textbook}"
            );
        }
    }
}
