//! Decoding the images that materials use, once per image and color space. A material asks
//! for its textures as it is converted and gets their indices at once; the decoding itself
//! waits until every material has asked (`decode_pending`), and then runs on several
//! threads: PNG and JPEG decoding is most of a textured model's import.

use super::GltfFile;
use super::buffers::read_uri;
use crate::error::{SceneError, SceneErrorKind};
use crate::scene::Scene;
use crate::texture::{ColorSpace, Texture, decode_rgba8};
use std::collections::HashMap;

/// Scene texture indices of the images asked for so far, and those still to decode.
#[derive(Default)]
pub struct ImageCache {
    decoded: HashMap<(usize, ColorSpace), usize>,
    pending: Vec<Pending>,
}

/// An image whose bytes are read and whose scene texture index is given out, but which is
/// not decoded yet.
struct Pending {
    texture: usize,
    bytes: Vec<u8>,
    name: String,
    label: String,
    color_space: ColorSpace,
    /// The first request for its image (in either color space): its unit of the count.
    counts: bool,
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
        // An image read in both color spaces is one unit of the count.
        let counts = !self.decoded.keys().any(|(i, _)| *i == image.index());
        // The index is given out now and the texture filled in by `decode_pending`.
        scene.textures.push(Texture {
            name: name.clone(),
            width: 0,
            height: 0,
            color_space,
            rgba8: Vec::new(),
        });
        let index = scene.textures.len() - 1;
        self.decoded.insert(key, index);
        self.pending.push(Pending {
            texture: index,
            bytes,
            name,
            label,
            color_space,
            counts,
        });
        Ok(index)
    }

    /// Decode every image asked for, on up to `threads` threads; the first failure in the
    /// order they were asked for is the error.
    pub fn decode_pending(
        &mut self,
        file: &GltfFile,
        scene: &mut Scene,
        threads: usize,
    ) -> Result<(), SceneError> {
        let pending = std::mem::take(&mut self.pending);
        if pending.is_empty() {
            return Ok(());
        }
        let decode = |p: &Pending| {
            let texture = decode_rgba8(&p.bytes, &p.name, p.color_space).map_err(|message| {
                SceneError::new(
                    file.path,
                    SceneErrorKind::BadImage {
                        image: format!("{} (`{}`)", p.label, p.name),
                        message,
                    },
                )
            });
            if p.counts {
                file.progress.begin(format!("decoded {}", p.name));
                file.progress.finish_one();
            }
            texture
        };
        let threads = threads.clamp(1, pending.len());
        let per_thread = pending.len().div_ceil(threads);
        let decoded: Vec<Result<Texture, SceneError>> = if threads == 1 {
            pending.iter().map(decode).collect()
        } else {
            std::thread::scope(|s| {
                let workers: Vec<_> = pending
                    .chunks(per_thread)
                    .map(|chunk| s.spawn(move || chunk.iter().map(decode).collect::<Vec<_>>()))
                    .collect();
                workers
                    .into_iter()
                    .flat_map(|w| {
                        w.join().unwrap_or_else(|_| {
                            vec![Err(SceneError::new(
                                file.path,
                                SceneErrorKind::Panicked("an image decoder thread panicked".into()),
                            ))]
                        })
                    })
                    .collect()
            })
        };
        for (p, texture) in pending.iter().zip(decoded) {
            scene.textures[p.texture] = texture?;
        }
        Ok(())
    }
}

/// Threads for decoding a model's images: every core the machine offers.
pub fn decode_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
