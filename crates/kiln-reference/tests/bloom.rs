//! The f64 bloom chain against the properties the GPU chain is tested for: a DC gain of 1
//! at every level, the 13 bilinear taps at a 2:1 step, an impulse that passes the same light
//! wherever it is, impulse responses that are their own mirror images and centred on the
//! impulse at odd and even sizes, isotropy within a stated bound, and non-finite texels
//! that reach no other texel. Each bound is shown to catch a chain built wrong.

use kiln_reference::bloom::filters::downsample;
use kiln_reference::bloom::measure::{
    ANISOTROPY_BOUND, CENTROID_BOUND_TEXELS, DC_GAIN_BOUND, LIGHT_BOUND, anisotropy, block,
    centroid_error, dc_gain_error, light, relative_difference,
};
use kiln_reference::bloom::sampling::{bilinear_clamp, texel_centre_uv};
use kiln_reference::bloom::{BloomChain, DownFilter, Image, Levels, UpFilter, level_size};

/// Sizes whose levels are odd and even, and one whose last levels are a single texel.
const SIZES: [(usize, usize); 4] = [(160, 90), (161, 91), (97, 75), (5, 3)];

fn every_level(levels: &Levels) -> impl Iterator<Item = &Image> {
    levels.down.iter().chain(&levels.up)
}

fn worst_dc_error(chain: &BloomChain, width: usize, height: usize) -> f64 {
    let value = 0.7;
    let levels = chain.run(&Image::constant(width, height, [value; 3]));
    every_level(&levels)
        .map(|l| dc_gain_error(l, value))
        .fold(0.0, f64::max)
}

#[test]
fn level_sizes_round_up_as_scaled_sizes_do() {
    assert_eq!(
        (1..=5).map(|k| level_size(97, k)).collect::<Vec<_>>(),
        [49, 25, 13, 7, 4]
    );
    assert_eq!(level_size(5, 5), 1);
    let levels = BloomChain::forward_plus().run(&Image::constant(97, 75, [1.0; 3]));
    assert_eq!((levels.down[4].width, levels.down[4].height), (4, 3));
    assert_eq!((levels.up[0].width, levels.up[0].height), (49, 38));
}

/// The 13 bilinear taps of Jimenez's downsample, sampled as a GPU does, at texel (x, y) of
/// a level `width` x `height`: five groups of four, the inner one 1/2, the others 1/8.
fn thirteen_taps(source: &Image, width: usize, height: usize, x: usize, y: usize) -> f64 {
    let cx = texel_centre_uv(x, width) * source.width as f64;
    let cy = texel_centre_uv(y, height) * source.height as f64;
    let tap = |dx: f64, dy: f64| bilinear_clamp(source, cx + dx, cy + dy)[0];
    let group = |x0: f64, y0: f64| {
        (tap(x0, y0) + tap(x0 + 2.0, y0) + tap(x0, y0 + 2.0) + tap(x0 + 2.0, y0 + 2.0)) / 4.0
    };
    0.5 * group(-1.0, -1.0)
        + 0.125 * (group(-2.0, -2.0) + group(0.0, -2.0) + group(-2.0, 0.0) + group(0.0, 0.0))
}

fn thirteen_tap_level(source: &Image, width: usize, height: usize) -> Image {
    let mut out = Image::constant(width, height, [0.0; 3]);
    for y in 0..height {
        for x in 0..width {
            out.set(x, y, [thirteen_taps(source, width, height, x, y); 3]);
        }
    }
    out
}

#[test]
fn at_a_2_to_1_step_the_boxes_are_the_13_bilinear_taps() {
    let input = frame(160, 90);
    let boxes = downsample(&input, 80, 45, &DownFilter::jimenez(), false);
    let taps = thirteen_tap_level(&input, 80, 45);
    let d = boxes
        .texels
        .iter()
        .zip(&taps.texels)
        .map(|(a, b)| (a[0] - b[0]).abs())
        .fold(0.0, f64::max);
    assert!(d <= 1e-12, "{d:e}");
}

/// The light, at every level, of impulses at 24 positions near the centre, each against
/// the impulse's: the largest departure.
fn worst_light_error(chain: &BloomChain, width: usize, height: usize) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..24 {
        let (x, y) = (width / 2 - 12 + i, height / 2 - 12 + (i * 7) % 24);
        let levels = chain.run(&Image::impulse(width, height, x, y, [0.01; 3]));
        for level in every_level(&levels) {
            worst = worst.max((light(level, width, height) / 0.01 - 1.0).abs());
        }
    }
    worst
}

#[test]
fn an_impulse_passes_the_same_light_wherever_it_is() {
    let chain = BloomChain::forward_plus();
    // Sizes with odd levels, large enough for the coarsest level to stay off the edges.
    for (w, h) in [(640, 360), (641, 361), (333, 187)] {
        let error = worst_light_error(&chain, w, h);
        println!("{w}x{h}: an impulse's light kept within {error:.4}");
        assert!(error <= LIGHT_BOUND, "{w}x{h}: {error}");
    }
}

#[test]
fn bilinear_taps_at_an_odd_size_fail_the_light_bound() {
    // The 13 taps sampled as bilinear taps where a level is not half the one before: at the
    // centre of a 97-texel row they land on texel centres, where their kernel is zero at
    // every other texel.
    let (w, h) = (97, 75);
    let light_at = |x: usize, y: usize| {
        let input = Image::impulse(w, h, x, y, [1.0; 3]);
        light(
            &thirteen_tap_level(&input, level_size(w, 1), level_size(h, 1)),
            w,
            h,
        )
    };
    let centre = light_at(w / 2, h / 2);
    assert!((centre - 1.0).abs() > LIGHT_BOUND, "{centre}");
    // And it moves with the position (the measure of the GPU test).
    let beside = light_at(w / 2 + 1, h / 2);
    assert!(
        (beside - centre).abs() / beside.max(centre) > LIGHT_BOUND,
        "{centre} {beside}"
    );
}

#[test]
fn a_constant_image_keeps_its_value_at_every_level() {
    for karis in [true, false] {
        let chain = BloomChain {
            karis,
            ..BloomChain::forward_plus()
        };
        for (w, h) in SIZES {
            let error = worst_dc_error(&chain, w, h);
            assert!(
                error <= 1e-12,
                "{w}x{h}, karis {karis}: DC gain off by {error:e}"
            );
        }
    }
}

/// The root-mean-square distance of an image's light from the centre of the frame, in
/// texels of the `width`-wide input.
fn rms_radius(image: &Image, width: usize) -> f64 {
    let texel = width as f64 / image.width as f64;
    let (cx, cy) = (image.width as f64 / 2.0, image.height as f64 / 2.0);
    let (mut sum, mut moment) = (0.0, 0.0);
    for y in 0..image.height {
        for x in 0..image.width {
            let v = image.texels[y * image.width + x][0];
            let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
            sum += v;
            moment += v * (dx * dx + dy * dy) * texel * texel;
        }
    }
    (moment / sum).sqrt()
}

#[test]
fn fewer_levels_keep_the_dc_gain_and_the_light_and_spread_it_less_widely() {
    // What a bloom sweep over levels changes (docs/sweeps/bloom/levels_*.graph.ron, which
    // end the chain early): the result still has a DC gain of 1 and passes an impulse's
    // light, since every level does; only the reach of the blur shrinks.
    let (w, h) = (640, 360);
    let mut radii = Vec::new();
    for levels in 1..=5 {
        let chain = BloomChain {
            levels,
            ..BloomChain::forward_plus()
        };
        for (sw, sh) in SIZES {
            let error = worst_dc_error(&chain, sw, sh);
            assert!(
                error <= 1e-12,
                "{levels} levels, {sw}x{sh}: DC gain off by {error:e}"
            );
        }
        let result = chain
            .run(&Image::impulse(w, h, w / 2, h / 2, [0.01; 3]))
            .result()
            .clone();
        let kept = light(&result, w, h) / 0.01;
        assert!((kept - 1.0).abs() <= LIGHT_BOUND, "{levels} levels: {kept}");
        radii.push(rms_radius(&result, w));
    }
    println!("rms radius of an impulse's bloom by levels 1..5: {radii:.1?} texels");
    assert!(radii.windows(2).all(|r| r[1] > r[0] * 1.3), "{radii:?}");
}

#[test]
fn an_unnormalised_upsample_fails_the_dc_bound() {
    // Call of Duty's upsample adds the levels; without dividing, the gain grows per level.
    let additive = BloomChain {
        up: UpFilter {
            detail_weight: 1.0,
            coarse_weight: 1.0,
            ..UpFilter::tent()
        },
        ..BloomChain::forward_plus()
    };
    assert!(worst_dc_error(&additive, 97, 75) > 1.0);
    // A tent whose weights sum to 17/16.
    let mut heavy = UpFilter::tent();
    heavy.taps[4].1 += 1.0 / 16.0;
    let heavy = BloomChain {
        up: heavy,
        ..BloomChain::forward_plus()
    };
    let error = worst_dc_error(&heavy, 97, 75);
    assert!(error > DC_GAIN_BOUND, "{error:e}");
}

/// The largest difference between the response to an impulse at (x, y) and the mirror
/// image (both axes) of the response to the mirrored impulse, at every level.
fn mirror_difference(chain: &BloomChain, width: usize, height: usize, x: usize, y: usize) -> f64 {
    let a = chain.run(&Image::impulse(width, height, x, y, [1.0; 3]));
    let b = chain.run(&Image::impulse(
        width,
        height,
        width - 1 - x,
        height - 1 - y,
        [1.0; 3],
    ));
    every_level(&a)
        .zip(every_level(&b))
        .map(|(p, q)| relative_difference(p, &q.mirrored(true).mirrored(false)))
        .fold(0.0, f64::max)
}

#[test]
fn an_impulse_response_is_the_mirror_image_of_the_mirrored_impulse() {
    let chain = BloomChain::forward_plus();
    // Odd sizes: the centre texel is its own mirror image. Even ones: the texel beside the
    // centre. And one off the centre in both.
    for (w, h) in [(161, 121), (160, 120), (97, 75)] {
        for (x, y) in [(w / 2, h / 2), (w / 3, h / 4)] {
            let d = mirror_difference(&chain, w, h, x, y);
            assert!(d <= 1e-12, "{w}x{h} at ({x}, {y}): {d:e}");
        }
    }
}

/// Every box moved by (`dx`, `dy`) destination texels.
fn shifted_boxes(dx: f64, dy: f64) -> DownFilter {
    let mut down = DownFilter::jimenez();
    for group in &mut down.groups {
        group.centre = [group.centre[0] + dx, group.centre[1] + dy];
    }
    down
}

#[test]
fn a_half_texel_shift_fails_the_mirror_test() {
    // Boxes placed from the texel's corner instead of its centre.
    let shifted = BloomChain {
        down: shifted_boxes(0.25, 0.25),
        ..BloomChain::forward_plus()
    };
    let d = mirror_difference(&shifted, 161, 121, 80, 60);
    assert!(d > 0.1, "{d:e}");
    // One box of five moved a twentieth of a texel.
    let mut down = DownFilter::jimenez();
    down.groups[1].centre[0] += 0.05;
    let one_tap = BloomChain {
        down,
        ..BloomChain::forward_plus()
    };
    let d = mirror_difference(&one_tap, 160, 120, 80, 60);
    assert!(d > 1e-3, "{d:e}");
}

/// The largest centroid error, in level texels, of any level's response to a 32 x 32 block
/// off the centre of a `width` x `height` frame; and of a single impulse, at 24 phases.
fn centroid_errors(chain: &BloomChain, width: usize, height: usize) -> (f64, f64) {
    let (input, centre) = block(width, height, width / 2 - 50, height / 2 - 40, 32, [1.0; 3]);
    let levels = chain.run(&input);
    let block_error = every_level(&levels)
        .map(|l| centroid_error(l, centre))
        .fold(0.0, f64::max);
    let mut impulse_error = 0.0f64;
    for i in 0..24 {
        let (x, y) = (width / 2 - 12 + i, height / 2 - 12 + (i * 7) % 24);
        let levels = chain.run(&Image::impulse(width, height, x, y, [0.01; 3]));
        let uv = [
            (x as f64 + 0.5) / width as f64,
            (y as f64 + 0.5) / height as f64,
        ];
        for level in every_level(&levels) {
            impulse_error = impulse_error.max(centroid_error(level, uv));
        }
    }
    (block_error, impulse_error)
}

#[test]
fn a_response_is_centred_on_its_input_at_odd_and_even_sizes() {
    let chain = BloomChain::forward_plus();
    for (w, h) in [(320, 240), (321, 241), (321, 240), (333, 187)] {
        let (block_error, impulse_error) = centroid_errors(&chain, w, h);
        println!(
            "{w}x{h}: block centroid within {block_error:.4} level texels, \
             single impulses within {impulse_error:.4}"
        );
        assert!(
            block_error <= CENTROID_BOUND_TEXELS,
            "{w}x{h}: {block_error}"
        );
    }
}

#[test]
fn a_tenth_of_a_texel_shift_fails_the_centroid_bound() {
    let shifted = BloomChain {
        down: shifted_boxes(0.1, 0.0),
        ..BloomChain::forward_plus()
    };
    let (block_error, impulse_error) = centroid_errors(&shifted, 320, 240);
    assert!(block_error > CENTROID_BOUND_TEXELS, "{block_error}");
    assert!(impulse_error > CENTROID_BOUND_TEXELS, "{impulse_error}");
}

fn result_anisotropy(chain: &BloomChain, n: usize, amplitude: f64) -> f64 {
    let levels = chain.run(&Image::impulse(n, n, n / 2, n / 2, [amplitude; 3]));
    let result = levels.result();
    anisotropy(result, result.width / 2, result.height / 2)
}

#[test]
fn the_response_is_round_within_the_stated_bound() {
    let mut worst = 0.0f64;
    // Odd sizes, so that the impulse sits at the centre of every level; amplitudes where the
    // Karis average is nearly linear, and a bright one without it.
    for n in [257, 321, 513] {
        for (amplitude, karis) in [(0.01, true), (1.0, true), (100.0, false)] {
            let chain = BloomChain {
                karis,
                ..BloomChain::forward_plus()
            };
            worst = worst.max(result_anisotropy(&chain, n, amplitude));
        }
    }
    let firefly = result_anisotropy(&BloomChain::forward_plus(), 321, 100.0);
    println!("anisotropy at most {worst:.4}; a firefly of 100 with the Karis average {firefly:.4}");
    assert!(worst <= ANISOTROPY_BOUND, "{worst}");
}

#[test]
fn square_upsamples_fail_the_isotropy_bound() {
    // Radius 0: the tent collapses to one bilinear tap, a separable product of tents.
    let bilinear = BloomChain {
        radius: 0.0,
        ..BloomChain::forward_plus()
    };
    let a = result_anisotropy(&bilinear, 321, 1.0);
    assert!(a > ANISOTROPY_BOUND, "{a}");
    // The tent's weight put on its diagonals.
    let mut diagonal = UpFilter::tent();
    diagonal.taps = vec![
        ([0.0, 0.0], 0.25),
        ([1.0, 1.0], 0.1875),
        ([-1.0, 1.0], 0.1875),
        ([1.0, -1.0], 0.1875),
        ([-1.0, -1.0], 0.1875),
    ];
    let crossed = BloomChain {
        up: diagonal,
        ..BloomChain::forward_plus()
    };
    let a = result_anisotropy(&crossed, 321, 1.0);
    assert!(a > ANISOTROPY_BOUND, "{a}");
}

/// A frame with structure everywhere: a gradient and a few bright texels.
fn frame(width: usize, height: usize) -> Image {
    let mut image = Image::constant(width, height, [0.0; 3]);
    for y in 0..height {
        for x in 0..width {
            let g = 0.05 + (x + 2 * y) as f64 / (width + 2 * height) as f64;
            image.set(x, y, [g, 0.5 * g, 2.0 * g]);
        }
    }
    image.set(width / 4, height / 3, [40.0, 30.0, 20.0]);
    image.set(width / 2 + 1, height / 2, [500.0, 500.0, 500.0]);
    image
}

const NON_FINITE: [[f64; 3]; 4] = [
    [f64::NAN, f64::NAN, f64::NAN],
    [f64::INFINITY, f64::INFINITY, f64::INFINITY],
    [f64::NEG_INFINITY, 1.0, 1.0],
    [1.0, f64::NAN, 1.0],
];

#[test]
fn a_non_finite_texel_is_black_to_the_chain() {
    let chain = BloomChain::forward_plus();
    for (w, h) in [(97, 75), (64, 36)] {
        let (x, y) = (w / 2, h / 2);
        let mut black = frame(w, h);
        black.set(x, y, [0.0; 3]);
        let want = chain.run(&black);
        for bad in NON_FINITE {
            let mut input = frame(w, h);
            input.set(x, y, bad);
            let got = chain.run(&input);
            for (g, b) in every_level(&got).zip(every_level(&want)) {
                assert!(g.texels.iter().flatten().all(|c| c.is_finite()));
                assert_eq!(g, b, "{w}x{h} with {bad:?}");
            }
        }
    }
}

#[test]
fn without_sanitizing_a_non_finite_texel_spreads() {
    let chain = BloomChain {
        sanitize: false,
        ..BloomChain::forward_plus()
    };
    let mut input = frame(97, 75);
    input.set(48, 37, [f64::NAN, 0.0, 0.0]);
    let levels = chain.run(&input);
    let spread = levels
        .result()
        .texels
        .iter()
        .filter(|t| t[0].is_nan())
        .count();
    assert!(spread > 1, "{spread}");
}
