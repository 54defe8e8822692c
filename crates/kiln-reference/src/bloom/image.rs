//! An f64 RGB image, row-major, texel (0, 0) at the top-left.

#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<[f64; 3]>,
}

impl Image {
    /// Every texel `rgb`.
    pub fn constant(width: usize, height: usize, rgb: [f64; 3]) -> Image {
        Image {
            width,
            height,
            texels: vec![rgb; width * height],
        }
    }

    /// Black but for texel (`x`, `y`), which is `rgb`.
    pub fn impulse(width: usize, height: usize, x: usize, y: usize, rgb: [f64; 3]) -> Image {
        let mut image = Image::constant(width, height, [0.0; 3]);
        image.set(x, y, rgb);
        image
    }

    pub fn get(&self, x: usize, y: usize) -> [f64; 3] {
        self.texels[y * self.width + x]
    }

    pub fn set(&mut self, x: usize, y: usize, rgb: [f64; 3]) {
        self.texels[y * self.width + x] = rgb;
    }

    /// The image mirrored left to right (`horizontal`) or top to bottom.
    pub fn mirrored(&self, horizontal: bool) -> Image {
        let mut out = self.clone();
        for y in 0..self.height {
            for x in 0..self.width {
                let (sx, sy) = if horizontal {
                    (self.width - 1 - x, y)
                } else {
                    (x, self.height - 1 - y)
                };
                out.set(x, y, self.get(sx, sy));
            }
        }
        out
    }

    /// The largest channel value of any texel.
    pub fn max_channel(&self) -> f64 {
        self.texels
            .iter()
            .flatten()
            .fold(f64::NEG_INFINITY, |m, &c| m.max(c))
    }
}
