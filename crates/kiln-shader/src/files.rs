//! Where shader text comes from: a folder on disk (`shaders/`), or memory for tests and for
//! the editor's unsaved buffers. Paths are always relative to the shader root and use `/`.

use kiln_graph::contained_read::{self, DEFAULT_MAX_SHADER_BYTES, ReadRefusal};
use std::collections::BTreeMap;
use std::io;
use std::path::{Component, Path, PathBuf};

pub trait ShaderFiles {
    /// The text of `path`, relative to the shader root. A file that does not exist is
    /// [`ReadRefusal::NotFound`]: a graph may name a shader written later.
    fn read(&mut self, path: &str) -> Result<String, ReadRefusal>;

    /// The name diagnostics show for `path`, such as `shaders/tonemap.wgsl`.
    fn display_name(&self, path: &str) -> String;

    /// Every `.wgsl` file below the root, relative and sorted.
    fn list(&mut self) -> io::Result<Vec<String>>;
}

/// Shader files in a folder. Every read (a shader a graph names, or a file it imports)
/// stays inside the folder with symlinks resolved, reads only regular files, and at most
/// `max_bytes` of each.
pub struct FsShaderFiles {
    root: PathBuf,
    max_bytes: u64,
}

impl FsShaderFiles {
    pub fn new(root: impl Into<PathBuf>) -> Self {
        FsShaderFiles {
            root: root.into(),
            max_bytes: DEFAULT_MAX_SHADER_BYTES,
        }
    }

    /// The same folder with another size limit per file.
    pub fn with_max_bytes(mut self, max_bytes: u64) -> Self {
        self.max_bytes = max_bytes;
        self
    }

    pub fn root(&self) -> &Path {
        &self.root
    }
}

impl ShaderFiles for FsShaderFiles {
    fn read(&mut self, path: &str) -> Result<String, ReadRefusal> {
        let bytes = contained_read::read_inside(&self.root.join(path), &self.root, self.max_bytes)?;
        String::from_utf8(bytes).map_err(|e| {
            ReadRefusal::Io(format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ))
        })
    }

    fn display_name(&self, path: &str) -> String {
        self.root.join(path).display().to_string()
    }

    fn list(&mut self) -> io::Result<Vec<String>> {
        let mut out = Vec::new();
        list_wgsl(&self.root, "", &mut out)?;
        out.sort();
        Ok(out)
    }
}

fn list_wgsl(dir: &Path, prefix: &str, out: &mut Vec<String>) -> io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let relative = format!("{prefix}{name}");
        let kind = entry.file_type()?;
        if kind.is_dir() {
            list_wgsl(&entry.path(), &format!("{relative}/"), out)?;
        } else if name.ends_with(".wgsl") {
            out.push(relative);
        }
    }
    Ok(())
}

/// Shader files held in memory, keyed by their relative path.
#[derive(Default, Clone)]
pub struct MemoryShaderFiles {
    files: BTreeMap<String, String>,
}

impl MemoryShaderFiles {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn with(mut self, path: &str, text: &str) -> Self {
        self.insert(path, text);
        self
    }

    pub fn insert(&mut self, path: &str, text: &str) {
        self.files.insert(path.to_string(), text.to_string());
    }
}

impl ShaderFiles for MemoryShaderFiles {
    fn read(&mut self, path: &str) -> Result<String, ReadRefusal> {
        self.files.get(path).cloned().ok_or(ReadRefusal::NotFound)
    }

    fn display_name(&self, path: &str) -> String {
        path.to_string()
    }

    fn list(&mut self) -> io::Result<Vec<String>> {
        Ok(self
            .files
            .keys()
            .filter(|k| k.ends_with(".wgsl"))
            .cloned()
            .collect())
    }
}

/// The canonical form of a shader path written in a graph: relative, `/`-separated, without
/// `.` components. Paths that leave the shader root are refused, so a graph can only name
/// files that belong to the shader library.
pub fn normalize_shader_path(path: &str) -> Result<String, String> {
    if path.is_empty() {
        return Err("the shader path is empty".into());
    }
    let mut parts = Vec::new();
    for component in Path::new(path).components() {
        match component {
            Component::Normal(part) => parts.push(part.to_string_lossy().into_owned()),
            Component::CurDir => {}
            Component::ParentDir => {
                return Err(format!(
                    "`{path}` leaves the shader folder; shader paths are relative to it"
                ));
            }
            Component::RootDir | Component::Prefix(_) => {
                return Err(format!(
                    "`{path}` is absolute; shader paths are relative to the shader folder"
                ));
            }
        }
    }
    if parts.is_empty() {
        return Err(format!("`{path}` names no file"));
    }
    Ok(parts.join("/"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_paths_stay_inside_the_root() {
        assert_eq!(
            normalize_shader_path("./post/tonemap.wgsl").unwrap(),
            "post/tonemap.wgsl"
        );
        assert!(normalize_shader_path("../secrets.wgsl").is_err());
        assert!(normalize_shader_path("/abs.wgsl").is_err());
        assert!(normalize_shader_path("").is_err());
        assert!(normalize_shader_path(".").is_err());
    }
}
