//! Buffer data: the GLB binary chunk, `data:` URIs and files next to the glTF.

use crate::error::{SceneError, SceneErrorKind};
use gltf::buffer::{Data, Source};
use std::path::Path;

pub fn load(
    document: &gltf::Document,
    mut blob: Option<Vec<u8>>,
    base: &Path,
    path: &Path,
) -> Result<Vec<Data>, SceneError> {
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let i = buffer.index();
        let data = match buffer.source() {
            Source::Bin => blob.take().map(Data).ok_or_else(|| {
                SceneError::new(
                    path,
                    SceneErrorKind::Gltf(format!(
                        "buffer {i} refers to the GLB binary chunk, but there is none"
                    )),
                )
            })?,
            source @ Source::Uri(uri) => read_uri(source, uri, base, path, &format!("buffer {i}"))?,
        };
        if data.0.len() < buffer.length() {
            return Err(SceneError::new(
                path,
                SceneErrorKind::Gltf(format!(
                    "buffer {i} declares {} bytes but holds only {}",
                    buffer.length(),
                    data.0.len()
                )),
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// The bytes behind a buffer or image URI. A file that cannot be read is reported with its
/// path; a bad `data:` URI or an unsupported scheme as invalid glTF.
pub fn read_uri(
    source: Source<'_>,
    uri: &str,
    base: &Path,
    path: &Path,
    what: &str,
) -> Result<Data, SceneError> {
    Data::from_source(source, Some(base)).map_err(|e| match e {
        gltf::Error::Io(error) => SceneError::new(
            path,
            SceneErrorKind::MissingFile {
                what: what.to_string(),
                path: base.join(uri),
                error,
            },
        ),
        other => SceneError::new(
            path,
            SceneErrorKind::Gltf(format!("{what}: cannot read its URI: {other}")),
        ),
    })
}
