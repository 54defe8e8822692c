//! Decoded textures: RGBA8 pixels, their size, and whether the values are sRGB-encoded.

use crate::guard::catch_panic;
use serde::Serialize;

/// How the texel values are to be read. Color textures (base color, emissive) are sRGB; data
/// textures (normal, metallic-roughness, occlusion) are linear.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum ColorSpace {
    Srgb,
    Linear,
}

#[derive(Clone, PartialEq, Eq)]
pub struct Texture {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub color_space: ColorSpace,
    /// `width * height * 4` bytes, rows top to bottom.
    pub rgba8: Vec<u8>,
}

impl std::fmt::Debug for Texture {
    // The pixels would drown every other field.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Texture")
            .field("name", &self.name)
            .field("width", &self.width)
            .field("height", &self.height)
            .field("color_space", &self.color_space)
            .finish_non_exhaustive()
    }
}

impl Texture {
    /// The RGBA8 value at column `x`, row `y` (row 0 is the top of the image). Panics outside
    /// the image.
    pub fn texel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba8[i],
            self.rgba8[i + 1],
            self.rgba8[i + 2],
            self.rgba8[i + 3],
        ]
    }
}

/// Decodes PNG or JPEG bytes (the format is read from the bytes, not the name) into RGBA8.
/// Errors and decoder panics come back as a message.
pub fn decode_rgba8(bytes: &[u8], name: &str, color_space: ColorSpace) -> Result<Texture, String> {
    let decoded = catch_panic(|| image::load_from_memory(bytes))
        .map_err(|panic| format!("the decoder failed: {panic}"))?
        .map_err(|e| e.to_string())?;
    let rgba = decoded.into_rgba8();
    Ok(Texture {
        name: name.to_string(),
        width: rgba.width(),
        height: rgba.height(),
        color_space,
        rgba8: rgba.into_raw(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2x1 PNG: red then half-transparent blue.
    pub(crate) fn tiny_png() -> Vec<u8> {
        let img = image::RgbaImage::from_raw(2, 1, vec![255, 0, 0, 255, 0, 0, 255, 128]).unwrap();
        let mut out = std::io::Cursor::new(Vec::new());
        img.write_to(&mut out, image::ImageFormat::Png).unwrap();
        out.into_inner()
    }

    #[test]
    fn decodes_png_to_rgba8() {
        let t = decode_rgba8(&tiny_png(), "tiny", ColorSpace::Srgb).unwrap();
        assert_eq!((t.width, t.height), (2, 1));
        assert_eq!(t.texel(0, 0), [255, 0, 0, 255]);
        assert_eq!(t.texel(1, 0), [0, 0, 255, 128]);
        assert_eq!(t.rgba8.len(), 8);
    }

    #[test]
    fn corrupt_bytes_are_an_error() {
        let mut png = tiny_png();
        let keep = png.len() / 2;
        png.truncate(keep);
        assert!(decode_rgba8(&png, "cut", ColorSpace::Linear).is_err());
        let mut png = tiny_png();
        for b in &mut png[40..] {
            *b ^= 0x5a;
        }
        assert!(decode_rgba8(&png, "scrambled", ColorSpace::Linear).is_err());
        assert!(decode_rgba8(b"not an image", "text", ColorSpace::Linear).is_err());
    }
}
