//! The tone curves and color helpers: known values worked by hand from the published
//! formulas, the range and monotonicity a display curve must have, and the inputs that
//! break curves (zero, subnormal-sized, the half-float maximum, huge, inf, NaN, negative).

use kiln_reference::tonemap::{
    HALF_MAX, Operator, aces_fitted, agx, exposure_scale, pbr_neutral, sanitize_hdr, srgb_encode,
    tonemap,
};
use proptest::prelude::*;

const OPERATORS: [Operator; 3] = [Operator::Aces, Operator::Agx, Operator::PbrNeutral];

fn close(got: f64, want: f64, tolerance: f64) -> bool {
    (got - want).abs() <= tolerance
}

fn assert_display_range(op: Operator, rgb: [f64; 3]) {
    let out = tonemap(op, rgb);
    for c in out {
        assert!(
            c.is_finite() && (0.0..=1.0).contains(&c),
            "{op:?} of {rgb:?} is {out:?}"
        );
    }
}

#[test]
fn operator_indices_follow_the_shader() {
    assert_eq!(Operator::from_index(0), Operator::Aces);
    assert_eq!(Operator::from_index(1), Operator::Agx);
    assert_eq!(Operator::from_index(2), Operator::PbrNeutral);
    assert_eq!(Operator::from_index(3), Operator::Aces);
    assert_eq!(Operator::from_index(u32::MAX), Operator::Aces);
    for op in OPERATORS {
        assert_eq!(Operator::from_index(op.index()), op);
    }
}

#[test]
fn aces_of_middle_grey_is_the_fit_by_hand() {
    // Both rows of the input matrix sum to 1, so grey stays 0.18 in AP1. Then
    //   a = 0.18 (0.18 + 0.0245786) - 0.000090537 = 0.036824148 - 0.000090537 = 0.036733611
    //   b = 0.18 (0.983729 · 0.18 + 0.432951) + 0.238081 = 0.1098039996 + 0.238081
    //     = 0.3478849996
    //   a / b = 0.105591247228930...
    // The output rows sum to 1, 1 and 0.99999.
    let fit = 0.036733611 / 0.3478849996;
    assert!(close(fit, 0.10559124722893, 1e-13));
    let out = aces_fitted([0.18; 3]);
    assert!(close(out[0], fit, 1e-12), "{out:?}");
    assert!(close(out[1], fit, 1e-12), "{out:?}");
    assert!(close(out[2], 0.99999 * fit, 1e-12), "{out:?}");
    assert!(close(out[0], 0.105591247, 1e-9));
}

#[test]
fn aces_saturates_to_white_and_black() {
    // For large v the fit tends to 1 / 0.983729 > 1, which the saturate clips.
    assert_eq!(aces_fitted([1e30; 3]), [1.0; 3]);
    // The fit is -0.000090537 / 0.238081 < 0 at 0, which the saturate clips.
    assert_eq!(aces_fitted([0.0; 3]), [0.0; 3]);
}

#[test]
fn agx_of_middle_grey_is_the_curve_by_hand() {
    // Inset (columns as written): channel 0 is 0.18 · (0.842479062253094 +
    // 0.0784335999999992 + 0.0792237451477643) = 0.180024553332154; its log2 is
    // -2.47373440747253, which the range [-12.47393, 4.026069] maps to 0.606072497; the
    // polynomial gives 0.496755104195487. The outset's first row (0.496755 · 1.196879 -
    // 0.496724 · 0.098021 - 0.496722 · 0.099030) is 0.496676189399006, and its 2.2 power
    // 0.214467430707203.
    let out = agx([0.18; 3]);
    let want = [0.2144674307072033, 0.2145326686205483, 0.21453672826813272];
    for c in 0..3 {
        assert!(close(out[c], want[c], 1e-12), "{out:?}");
    }
    let ev0 = (0.18f64 * (0.842479062253094 + 0.0784335999999992 + 0.0792237451477643)).log2();
    assert!(close(ev0, -2.4737344074725325, 1e-12));
}

#[test]
fn agx_white_is_the_polynomial_at_one() {
    // Past 4.026069 EV every channel clamps to the top of the curve: contrast(1) =
    // 15.5 - 40.14 + 31.96 - 6.868 + 0.4298 + 0.1191 - 0.00232 = 0.99858, then the outset
    // rows (sums 0.99982838, 0.99986250, 0.99986385 as columns are written) and 2.2.
    let top = 15.5 - 40.14 + 31.96 - 6.868 + 0.4298 + 0.1191 - 0.00232;
    assert!(close(top, 0.99858, 1e-12));
    let rows = [
        1.19687900512017 - 0.0980208811401368 - 0.0990297440797205,
        -0.0528968517574562 + 1.15190312990417 - 0.0989611768448433,
        -0.0529716355144438 - 0.0980434501171241 + 1.15107367264116,
    ];
    let out = agx([HALF_MAX; 3]);
    for c in 0..3 {
        let want = (top * rows[c]).powf(2.2);
        assert!(close(out[c], want, 1e-12), "{out:?} vs {want}");
    }
    // AgX's white is slightly below 1.
    assert!(out.iter().all(|&c| c > 0.996 && c < 0.998), "{out:?}");
}

#[test]
fn agx_black_is_black() {
    // Below -12.47393 EV the curve gives contrast(0) = -0.00232, and after the outset a
    // negative value that the saturate clips to 0 before the power.
    assert_eq!(agx([0.0; 3]), [0.0; 3]);
    assert_eq!(agx([1e-30; 3]), [0.0; 3]);
}

#[test]
fn pbr_neutral_is_the_identity_minus_the_offset_below_compression() {
    // min 0.3 ≥ 0.08: offset 0.04; peak 0.66 < 0.76: no compression.
    let out = pbr_neutral([0.3, 0.5, 0.7]);
    let want = [0.26, 0.46, 0.66];
    for c in 0..3 {
        assert!(close(out[c], want[c], 1e-15), "{out:?}");
    }
    // min 0.04 < 0.08: offset 0.04 - 6.25 · 0.04² = 0.03.
    let out = pbr_neutral([0.04, 0.5, 0.6]);
    let want = [0.01, 0.47, 0.57];
    for c in 0..3 {
        assert!(close(out[c], want[c], 1e-15), "{out:?}");
    }
    // The offset's two pieces meet at 0.08: 0.08 - 6.25 · 0.0064 = 0.04.
    let below = pbr_neutral([0.08 - 1e-12; 3])[0];
    let at = pbr_neutral([0.08; 3])[0];
    assert!(close(below, at, 1e-11), "{below} vs {at}");
}

#[test]
fn pbr_neutral_compresses_the_peak_by_hand() {
    // Grey 2.0: offset 0.04, peak 1.96; d = 0.24, new peak = 1 - 0.0576 / (1.96 + 0.24 -
    // 0.76) = 1 - 0.04 = 0.96. Grey stays grey whatever the desaturation.
    let out = pbr_neutral([2.0; 3]);
    for c in out {
        assert!(close(c, 0.96, 1e-15), "{out:?}");
    }
    // A saturated color moves toward grey: the mix weight is
    // g = 1 - 1 / (0.15 (peak - new_peak) + 1).
    let out = pbr_neutral([4.0, 0.1, 0.1]);
    let (peak, d) = (3.96, 0.24);
    let new_peak = 1.0 - d * d / (peak + d - 0.76);
    let g = 1.0 - 1.0 / (0.15 * (peak - new_peak) + 1.0);
    let scaled = 0.06 * new_peak / peak;
    assert!(close(out[0], new_peak, 1e-15), "{out:?}");
    assert!(
        close(out[1], scaled + (new_peak - scaled) * g, 1e-15),
        "{out:?}"
    );
}

#[test]
fn curves_stay_in_range_on_hard_inputs() {
    let values = [0.0, 1e-30, 1e-10, 0.18, 1.0, 100.0, 65504.0, 1e30];
    for op in OPERATORS {
        for r in values {
            for g in values {
                for b in values {
                    assert_display_range(op, [r, g, b]);
                }
            }
        }
    }
}

#[test]
fn curves_stay_in_range_after_sanitizing_specials() {
    let values = [
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        -0.0,
        -1e-300,
        1e30,
        0.5,
    ];
    for op in OPERATORS {
        for r in values {
            for g in values {
                for b in values {
                    assert_display_range(op, sanitize_hdr([r, g, b]));
                }
            }
        }
    }
}

#[test]
fn grey_ramps_never_darken() {
    // 1e-6 to 1e4, 4,000 steps a decade.
    let steps = 40_000;
    for op in OPERATORS {
        let mut last = [0.0; 3];
        let mut first = None;
        for i in 0..=steps {
            let x = 10f64.powf(-6.0 + 10.0 * i as f64 / steps as f64);
            let out = tonemap(op, [x; 3]);
            for c in 0..3 {
                assert!(
                    out[c] >= last[c],
                    "{op:?} darkens at {x}: channel {c} {} after {}",
                    out[c],
                    last[c]
                );
            }
            first.get_or_insert(out);
            last = out;
        }
        // And it is not flat: the ramp spans most of the display range.
        let first = first.unwrap();
        assert!(last[0] - first[0] > 0.9, "{op:?}: {first:?} to {last:?}");
    }
}

#[test]
fn sanitize_follows_the_shader() {
    let cases = [
        (f64::NAN, 0.0),
        (-f64::NAN, 0.0),
        (f64::NEG_INFINITY, 0.0),
        (-1.0, 0.0),
        (-0.0, 0.0),
        (f64::INFINITY, HALF_MAX),
        (1e5, HALF_MAX),
        (HALF_MAX, HALF_MAX),
        (0.5, 0.5),
        (1e-310, 1e-310),
    ];
    for (x, want) in cases {
        let got = sanitize_hdr([x, 0.25, x])[0];
        assert_eq!(
            got.to_bits(),
            want.to_bits(),
            "{x} became {got}, not {want}"
        );
        assert_eq!(sanitize_hdr([x, 0.25, x])[1], 0.25);
    }
}

#[test]
fn exposure_doubles_per_stop() {
    assert_eq!(exposure_scale(0.0), 1.0);
    assert_eq!(exposure_scale(1.0), 2.0);
    assert_eq!(exposure_scale(-3.0), 0.125);
    assert!(close(exposure_scale(0.5), std::f64::consts::SQRT_2, 1e-15));
}

#[test]
fn srgb_encoding_is_the_iec_curve() {
    assert_eq!(srgb_encode(0.0), 0.0);
    assert!(close(srgb_encode(1.0), 1.0, 1e-15));
    // 1.055 · 0.18^(1/2.4) - 0.055.
    assert!(close(srgb_encode(0.18), 0.46135612950044164, 1e-12));
    // The linear toe.
    assert!(close(srgb_encode(0.001), 0.01292, 1e-15));
    // The two pieces meet at 0.0031308 to within the standard's rounding.
    let toe = 12.92 * 0.0031308;
    let power = 1.055 * 0.0031308f64.powf(1.0 / 2.4) - 0.055;
    assert!((toe - power).abs() < 3e-8, "{toe} vs {power}");
    // The unorm target clamps.
    assert_eq!(srgb_encode(-0.5), 0.0);
    assert!(close(srgb_encode(7.0), 1.0, 1e-15));
    // And the inverse (IEC 61966-2-1 decoding) brings it back.
    for i in 0..=1000 {
        let x = i as f64 / 1000.0;
        let e = srgb_encode(x);
        let back = if e <= 0.04045 {
            e / 12.92
        } else {
            ((e + 0.055) / 1.055).powf(2.4)
        };
        assert!(close(back, x, 1e-12), "{x} -> {e} -> {back}");
    }
}

proptest! {
    #[test]
    fn any_finite_non_negative_color_maps_into_the_display_range(
        r in -40.0f64..40.0,
        g in -40.0f64..40.0,
        b in -40.0f64..40.0,
        op in 0u32..3,
    ) {
        // Log-uniform magnitudes from 1e-40 to 1e40.
        let rgb = [r, g, b].map(|e| 10f64.powf(e));
        let out = tonemap(Operator::from_index(op), rgb);
        for c in out {
            prop_assert!(c.is_finite() && (0.0..=1.0).contains(&c), "{:?} -> {:?}", rgb, out);
        }
    }

    #[test]
    fn any_bit_pattern_survives_sanitize_and_curve(
        bits in prop::array::uniform3(any::<u64>()),
        op in 0u32..3,
    ) {
        let rgb = sanitize_hdr(bits.map(f64::from_bits));
        for c in rgb {
            prop_assert!(c.is_finite() && (0.0..=HALF_MAX).contains(&c));
        }
        let out = tonemap(Operator::from_index(op), rgb);
        for c in out {
            prop_assert!(c.is_finite() && (0.0..=1.0).contains(&c), "{:?} -> {:?}", rgb, out);
        }
    }
}
