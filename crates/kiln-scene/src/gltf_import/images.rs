//! Decoding the images that materials use, once per image and color space.

use super::GltfFile;
use super::buffers::read_uri;
use crate::error::{SceneError, SceneErrorKind};
use crate::scene::Scene;
use crate::texture::{ColorSpace, decode_rgba8};
use std::collections::HashMap;

/// Scene texture indices of the images decoded so far.
#[derive(Default)]
pub struct ImageCache {
    decoded: HashMap<(usize, ColorSpace), usize>,
}

impl ImageCache {
    /// An image no material uses is never decoded: its unit of the count is done.
    pub fn count_unused_as_done(&self, file: &GltfFile) {
        for image in file.document.images() {
            if !self.decoded.keys().any(|(i, _)| *i == image.index()) {
                file.progress.finish_one();
            }
        }
    }

    /// The scene texture for `image` read in `color_space`, decoding it on first use.
    pub fn texture(
        &mut self,
        file: &GltfFile,
        image: gltf::Image,
        color_space: ColorSpace,
        scene: &mut Scene,
    ) -> Result<usize, SceneError> {
        let key = (image.index(), color_space);
        if let Some(&t) = self.decoded.get(&key) {
            return Ok(t);
        }
        let label = match image.name() {
            Some(name) => format!("{} (`{name}`)", image.index()),
            None => image.index().to_string(),
        };
        // `source()` unwraps these; report them instead.
        if let Some(json) = file.document.as_json().images.get(image.index()) {
            let problem = match (&json.buffer_view, &json.uri, &json.mime_type) {
                (Some(_), _, None) => Some("is in a buffer view but has no mimeType"),
                (None, None, _) => Some("has neither a uri nor a bufferView"),
                _ => None,
            };
            if let Some(problem) = problem {
                return Err(SceneError::new(
                    file.path,
                    SceneErrorKind::Gltf(format!("image {label} {problem}")),
                ));
            }
        }
        let (bytes, name) = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let buffer = &file.buffers[view.buffer().index()].0;
                let bytes = buffer
                    .get(view.offset()..view.offset() + view.length())
                    .ok_or_else(|| {
                        SceneError::new(
                            file.path,
                            SceneErrorKind::OutOfRange(format!(
                                "image {label} lies outside its buffer"
                            )),
                        )
                    })?
                    .to_vec();
                let name = image
                    .name()
                    .map_or_else(|| format!("image {}", image.index()), str::to_string);
                (bytes, name)
            }
            gltf::image::Source::Uri { uri, .. } => {
                let what = format!("image {label}");
                let data = read_uri(
                    gltf::buffer::Source::Uri(uri),
                    uri,
                    file.base,
                    file.path,
                    &what,
                )?;
                let name = if uri.starts_with("data:") {
                    format!("image {}", image.index())
                } else {
                    uri.to_string()
                };
                (data.0, name)
            }
        };
        file.progress.begin(format!("decoding {name}"));
        let texture = decode_rgba8(&bytes, &name, color_space).map_err(|message| {
            SceneError::new(
                file.path,
                SceneErrorKind::BadImage {
                    image: format!("{label} (`{name}`)"),
                    message,
                },
            )
        })?;
        // An image read in both color spaces is one unit of the count.
        if !self.decoded.keys().any(|(i, _)| *i == image.index()) {
            file.progress.finish_one();
        }
        scene.textures.push(texture);
        let index = scene.textures.len() - 1;
        self.decoded.insert(key, index);
        Ok(index)
    }
}
