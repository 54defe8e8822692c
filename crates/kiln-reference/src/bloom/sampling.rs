//! Texture addressing as a GPU does it, in f64. Positions are in texels of the image read:
//! texel (i, j) covers [i, i + 1] x [j, j + 1], so its centre is (i + 0.5, j + 0.5), and a
//! uv coordinate u is the position u * width.

use super::image::Image;

/// Clamp-to-edge bilinear filtering at position (`x`, `y`): the sum over texels of each
/// texel times the tent max(0, 1 - |d|) of its centre's distance along each axis, where a
/// texel beyond the edge takes the value of the edge texel (clamp to edge).
pub fn bilinear_clamp(image: &Image, x: f64, y: f64) -> [f64; 3] {
    let mut sum = [0.0; 3];
    let (cx, cy) = (x - 0.5, y - 0.5);
    // Only centres within one texel of the position have a non-zero tent.
    for j in (cy.floor() as i64)..=(cy.floor() as i64 + 1) {
        let wy = (1.0 - (cy - j as f64).abs()).max(0.0);
        for i in (cx.floor() as i64)..=(cx.floor() as i64 + 1) {
            let wx = (1.0 - (cx - i as f64).abs()).max(0.0);
            let texel = image.get(clamp(i, image.width), clamp(j, image.height));
            for c in 0..3 {
                // A zero weight skips the texel, as the hardware's interpolation does not
                // read it either.
                if wx * wy != 0.0 {
                    sum[c] += wx * wy * texel[c];
                }
            }
        }
    }
    sum
}

fn clamp(i: i64, n: usize) -> usize {
    i.clamp(0, n as i64 - 1) as usize
}

/// The centre of texel `i` of a level `n` texels wide, in uv.
pub fn texel_centre_uv(i: usize, n: usize) -> f64 {
    (i as f64 + 0.5) / n as f64
}
