//! Byte ranges: every buffer view inside its buffer, every accessor inside its view. The
//! `gltf` crate validates indices but not these, and its readers then return nothing or
//! panic.

use crate::error::{SceneError, SceneErrorKind};
use gltf::accessor::sparse::IndexType;
use std::path::Path;

/// Accessors with no buffer view (all zeros plus sparse values) allocate `count` elements
/// from nothing; more than this is refused rather than exhausting memory.
const MAX_VIEWLESS_COUNT: usize = 1 << 24;

pub fn check(
    document: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    path: &Path,
) -> Result<(), SceneError> {
    let out_of_range = |m: String| SceneError::new(path, SceneErrorKind::OutOfRange(m));
    for view in document.views() {
        let len = buffers.get(view.buffer().index()).map_or(0, |b| b.0.len());
        let end = view.offset().checked_add(view.length());
        if end.is_none_or(|end| end > len) {
            return Err(out_of_range(format!(
                "buffer view {} covers bytes {}..{} of buffer {}, which has {len}",
                view.index(),
                view.offset(),
                view.offset().saturating_add(view.length()),
                view.buffer().index()
            )));
        }
    }
    for accessor in document.accessors() {
        let i = accessor.index();
        let count = accessor.count();
        if count == 0 {
            return Err(SceneError::new(
                path,
                SceneErrorKind::Gltf(format!("accessor {i} has count 0")),
            ));
        }
        let element = accessor.size();
        match accessor.view() {
            Some(view) => {
                let stride = view.stride().unwrap_or(element);
                if stride < element {
                    return Err(SceneError::new(
                        path,
                        SceneErrorKind::Gltf(format!(
                            "accessor {i} has {element}-byte elements but buffer view {} has a byteStride of {stride}",
                            view.index()
                        )),
                    ));
                }
                let end = (count - 1)
                    .checked_mul(stride)
                    .and_then(|s| s.checked_add(element))
                    .and_then(|s| s.checked_add(accessor.offset()));
                if end.is_none_or(|end| end > view.length()) {
                    return Err(out_of_range(format!(
                        "accessor {i} ({count} elements of {element} bytes from offset {}) reads past the end of buffer view {}, which has {} bytes",
                        accessor.offset(),
                        view.index(),
                        view.length()
                    )));
                }
            }
            None if count > MAX_VIEWLESS_COUNT => {
                return Err(SceneError::new(
                    path,
                    SceneErrorKind::Gltf(format!(
                        "accessor {i} has no buffer view and {count} elements (at most {MAX_VIEWLESS_COUNT})"
                    )),
                ));
            }
            None => {}
        }
        if let Some(sparse) = accessor.sparse() {
            let n = sparse.count();
            if n == 0 {
                return Err(SceneError::new(
                    path,
                    SceneErrorKind::Gltf(format!("accessor {i} has a sparse count of 0")),
                ));
            }
            let index_size = match sparse.indices().index_type() {
                IndexType::U8 => 1,
                IndexType::U16 => 2,
                IndexType::U32 => 4,
            };
            for (what, view, offset, size) in [
                (
                    "indices",
                    sparse.indices().view(),
                    sparse.indices().offset(),
                    index_size,
                ),
                (
                    "values",
                    sparse.values().view(),
                    sparse.values().offset(),
                    element,
                ),
            ] {
                let end = n.checked_mul(size).and_then(|s| s.checked_add(offset));
                if end.is_none_or(|end| end > view.length()) {
                    return Err(out_of_range(format!(
                        "the sparse {what} of accessor {i} read past the end of buffer view {}",
                        view.index()
                    )));
                }
            }
        }
    }
    Ok(())
}
