//! Import names and file paths are one and the same: `#import common::color` loads
//! `common/color.wgsl` below the shader root. Shaders need no `#define_import_path`; a file
//! that has one must give the name its path implies, so that a file can be found from its
//! name and a name from its file.

/// The file an import name refers to: `common::color` is `common/color.wgsl`.
pub fn module_file(module: &str) -> String {
    format!("{}.wgsl", module.replace("::", "/"))
}

/// The import name of a file, or `None` when some part of its path is not a WGSL
/// identifier (such a file can still be a pass's shader, but cannot be imported).
pub fn file_module(path: &str) -> Option<String> {
    let stem = path.strip_suffix(".wgsl")?;
    let parts: Vec<&str> = stem.split('/').collect();
    parts
        .iter()
        .all(|p| is_identifier(p))
        .then(|| parts.join("::"))
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_paths_correspond() {
        assert_eq!(module_file("common::color"), "common/color.wgsl");
        assert_eq!(
            file_module("common/color.wgsl").as_deref(),
            Some("common::color")
        );
        assert_eq!(file_module("tonemap.wgsl").as_deref(), Some("tonemap"));
        assert_eq!(file_module("bilateral-upsample.wgsl"), None);
        assert_eq!(file_module("notes.txt"), None);
    }
}
