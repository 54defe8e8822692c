//! What one real device offers, for `--limits adapter`: its limits, its features and the
//! features of each texture format on it, read from the device by the caller (kiln-render)
//! and handed to the compiler, so that a plan is held to that device's rules rather than
//! the ones every device guarantees.

use wgpu_types::{Features, Limits, TextureFormat, TextureFormatFeatures};

#[derive(Clone, Debug, PartialEq)]
pub struct AdapterProfile {
    /// The adapter's name, for messages.
    pub name: String,
    pub limits: Limits,
    /// The device's features: formats that need one are allowed when the device has it.
    pub features: Features,
    /// Each format's features on this device; a format left out has the features every
    /// device with `features` guarantees.
    pub formats: Vec<(TextureFormat, TextureFormatFeatures)>,
}

impl AdapterProfile {
    pub fn format_features(&self, format: TextureFormat) -> TextureFormatFeatures {
        self.formats
            .iter()
            .find(|(f, _)| *f == format)
            .map(|(_, features)| *features)
            .unwrap_or_else(|| format.guaranteed_format_features(self.features))
    }
}
