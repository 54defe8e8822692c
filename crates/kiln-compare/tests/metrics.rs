//! The metrics against values computed by hand on tiny images. FLIP is checked on uniform
//! images, where its feature term is zero and its colour term has a closed form from the
//! paper (sRGB to linear to CIELAB, Hunt's adjustment, the HyAB distance raised to 0.7,
//! normalised by green-to-blue and compressed at 0.4 / 0.95): that pipeline is written out
//! here from the paper, independently of the library.

use kiln_compare::metrics::{HdrFrame, Rgba8Frame, flip, psnr, rel_mse, step_difference};

fn uniform(size: u32, rgb: [u8; 3]) -> Rgba8Frame {
    Rgba8Frame {
        width: size,
        height: size,
        rgba: (0..size * size)
            .flat_map(|_| [rgb[0], rgb[1], rgb[2], 255])
            .collect(),
    }
}

fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_rgb_to_xyz(c: [f64; 3]) -> [f64; 3] {
    [
        0.4124564 * c[0] + 0.3575761 * c[1] + 0.1804375 * c[2],
        0.2126729 * c[0] + 0.7151522 * c[1] + 0.0721750 * c[2],
        0.0193339 * c[0] + 0.1191920 * c[1] + 0.9503041 * c[2],
    ]
}

/// CIELAB against the white of linear RGB (1, 1, 1), then Hunt's adjustment of a* and b*.
fn hunt_lab(linear: [f64; 3]) -> [f64; 3] {
    let white = linear_rgb_to_xyz([1.0; 3]);
    let xyz = linear_rgb_to_xyz(linear);
    let f = |t: f64| {
        let d: f64 = 6.0 / 29.0;
        if t > d * d * d {
            t.cbrt()
        } else {
            t / (3.0 * d * d) + 4.0 / 29.0
        }
    };
    let [fx, fy, fz] = [0, 1, 2].map(|i| f(xyz[i] / white[i]));
    let (l, a, b) = (116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz));
    [l, 0.01 * l * a, 0.01 * l * b]
}

fn hyab(p: [f64; 3], q: [f64; 3]) -> f64 {
    (p[0] - q[0]).abs() + ((p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

/// FLIP between two uniform sRGB colours, from the paper's colour pipeline.
fn flip_of_uniform(a: [u8; 3], b: [u8; 3]) -> f64 {
    let lin = |c: [u8; 3]| c.map(|v| srgb_to_linear(v as f64 / 255.0));
    let (qc, pc, pt) = (0.7, 0.4, 0.95);
    let cmax = hyab(hunt_lab([0.0, 1.0, 0.0]), hunt_lab([0.0, 0.0, 1.0])).powf(qc);
    let e = hyab(hunt_lab(lin(a)), hunt_lab(lin(b))).powf(qc);
    if e < pc * cmax {
        pt / (pc * cmax) * e
    } else {
        pt + (e - pc * cmax) / (cmax - pc * cmax) * (1.0 - pt)
    }
}

#[test]
fn flip_of_identical_frames_is_zero() {
    let a = uniform(16, [90, 140, 200]);
    let f = flip(&a, &a).unwrap();
    assert_eq!((f.mean, f.max), (0.0, 0.0));
}

#[test]
fn flip_of_uniform_frames_matches_the_papers_colour_pipeline() {
    for (a, b) in [
        ([0, 0, 0], [255, 255, 255]),
        ([128, 128, 128], [140, 128, 128]),
        ([20, 60, 200], [200, 60, 20]),
        ([250, 250, 250], [245, 250, 250]),
    ] {
        let expected = flip_of_uniform(a, b);
        let got = flip(&uniform(32, a), &uniform(32, b)).unwrap();
        // Uniform images: every pixel has the same error, borders included.
        assert!(
            (got.mean - expected).abs() < 2e-3 && (got.max - expected).abs() < 2e-3,
            "{a:?} against {b:?}: FLIP {} (max {}), the paper's pipeline {expected}",
            got.mean,
            got.max
        );
    }
}

#[test]
fn the_uniform_flip_check_fails_a_pipeline_without_the_hunt_adjustment() {
    // The same colour pair, with a* and b* left unadjusted: the check above would fail it.
    let (a, b) = ([20u8, 60, 200], [200u8, 60, 20]);
    let got = flip(&uniform(32, a), &uniform(32, b)).unwrap().mean;
    let lin = |c: [u8; 3]| c.map(|v| srgb_to_linear(v as f64 / 255.0));
    let unadjusted = |c: [f64; 3]| {
        let h = hunt_lab(c);
        let l = h[0];
        [l, h[1] / (0.01 * l), h[2] / (0.01 * l)]
    };
    let cmax = hyab(unadjusted([0.0, 1.0, 0.0]), unadjusted([0.0, 0.0, 1.0])).powf(0.7);
    let e = hyab(unadjusted(lin(a)), unadjusted(lin(b))).powf(0.7);
    let wrong = if e < 0.4 * cmax {
        0.95 / (0.4 * cmax) * e
    } else {
        0.95 + (e - 0.4 * cmax) / (cmax - 0.4 * cmax) * 0.05
    };
    assert!((got - wrong).abs() > 2e-3, "{got} {wrong}");
}

#[test]
fn psnr_of_a_known_error() {
    let a = uniform(4, [100, 100, 100]);
    let mut b = a.clone();
    // One channel of one pixel off by 48: MSE = 48² / (16 * 3) = 48.
    b.rgba[0] = 148;
    let expected = 10.0 * (255.0f64 * 255.0 / 48.0).log10();
    assert!((psnr(&a, &b).unwrap() - expected).abs() < 1e-9);
    assert_eq!(psnr(&a, &a).unwrap(), f64::INFINITY);
    // Alpha is not compared.
    let mut c = a.clone();
    c.rgba[3] = 0;
    assert_eq!(psnr(&a, &c).unwrap(), f64::INFINITY);
}

#[test]
fn rel_mse_of_known_values() {
    let r = HdrFrame {
        width: 2,
        height: 1,
        rgb: vec![1.0, 0.0, 10.0, 0.0, 0.0, 0.0],
    };
    let t = HdrFrame {
        width: 2,
        height: 1,
        rgb: vec![1.5, 0.1, 10.0, 0.0, 0.0, 0.0],
    };
    // (0.25 / 1.01 + 0.01 / 0.01 + 0) / 6
    let expected = (0.25 / 1.01 + 1.0) / 6.0;
    assert!((rel_mse(&r, &t).unwrap() - expected).abs() < 1e-7);
    assert_eq!(rel_mse(&r, &r).unwrap(), 0.0);
}

#[test]
fn frames_of_different_sizes_are_refused() {
    assert!(flip(&uniform(4, [0; 3]), &uniform(5, [0; 3])).is_err());
    assert!(psnr(&uniform(4, [0; 3]), &uniform(5, [0; 3])).is_err());
}

#[test]
fn step_difference_is_the_largest_channel_difference() {
    let a = uniform(1, [10, 20, 30]);
    let b = uniform(1, [13, 10, 31]);
    assert_eq!(step_difference(&a, &b).unwrap(), vec![10]);
}
