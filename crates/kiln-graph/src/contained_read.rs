//! Reads of the files a graph names (`extends` bases, shaders and their imports). Graph
//! files come from pull requests, so each such read stays inside a root folder, with every
//! symlink resolved first; only regular files are read (never a directory, a device such as
//! `/dev/zero`, a FIFO or a socket); and no read takes more than a size limit. A refused
//! file is never opened, so no diagnostic can show its bytes.

use std::fmt;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// The largest graph file read, by default.
pub const DEFAULT_MAX_GRAPH_BYTES: u64 = 16 * 1024 * 1024;
/// The largest shader file read, by default.
pub const DEFAULT_MAX_SHADER_BYTES: u64 = 4 * 1024 * 1024;

/// Why a file was not read.
#[derive(Debug)]
pub enum ReadRefusal {
    /// The path, with symlinks resolved, lies outside the root.
    OutsideRoot {
        resolved: PathBuf,
        root: PathBuf,
    },
    /// A directory, a device, a FIFO or a socket: `what` says which.
    NotAFile {
        what: &'static str,
    },
    /// Larger than the limit, in bytes.
    TooLarge {
        limit: u64,
    },
    NotFound,
    /// Any other failure (permissions, invalid UTF-8 for text).
    Io(String),
}

impl ReadRefusal {
    /// The diagnostic code for a refusal of a path a graph names. `NotFound` and `Io` have
    /// codes that depend on what was read (`extends-missing`, `missing-shader`).
    pub fn code(&self) -> Option<&'static str> {
        match self {
            ReadRefusal::OutsideRoot { .. } => Some("path-outside-root"),
            ReadRefusal::NotAFile { .. } => Some("not-a-file"),
            ReadRefusal::TooLarge { .. } => Some("file-too-large"),
            ReadRefusal::NotFound | ReadRefusal::Io(_) => None,
        }
    }

    pub fn hint(&self) -> Option<&'static str> {
        match self {
            ReadRefusal::OutsideRoot { .. } => Some(
                "paths in a graph stay inside its project (the nearest folder above it with \
                 `graphs/` or `shaders/`); `--root` names another root",
            ),
            ReadRefusal::NotAFile { .. } => Some("name a regular file"),
            ReadRefusal::TooLarge { .. } => {
                Some("`--max-graph-bytes` and `--max-shader-bytes` raise the limits")
            }
            ReadRefusal::NotFound | ReadRefusal::Io(_) => None,
        }
    }
}

impl fmt::Display for ReadRefusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadRefusal::OutsideRoot { resolved, root } => write!(
                f,
                "it resolves to `{}`, outside the root `{}`",
                resolved.display(),
                root.display()
            ),
            ReadRefusal::NotAFile { what } => write!(f, "it is {what}, not a regular file"),
            ReadRefusal::TooLarge { limit } => {
                write!(f, "it is larger than the limit of {limit} bytes")
            }
            ReadRefusal::NotFound => write!(f, "there is no such file"),
            ReadRefusal::Io(e) => write!(f, "{e}"),
        }
    }
}

impl From<std::io::Error> for ReadRefusal {
    fn from(e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::NotFound {
            ReadRefusal::NotFound
        } else {
            ReadRefusal::Io(e.to_string())
        }
    }
}

/// The root a graph's reads stay in when none is given: the nearest folder, from the
/// graph's own folder up, that holds `graphs/` or `shaders/` (the project), or else the
/// graph's own folder. Canonical when the graph's folder exists.
pub fn project_root(graph: &Path) -> PathBuf {
    let folder = graph.parent().unwrap_or(Path::new(""));
    let folder = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    let Ok(own) = std::fs::canonicalize(folder) else {
        return folder.to_path_buf();
    };
    own.ancestors()
        .find(|dir| dir.join("graphs").is_dir() || dir.join("shaders").is_dir())
        .unwrap_or(&own)
        .to_path_buf()
}

/// The bytes of `path` if, with every symlink resolved, it is a regular file inside `root`
/// of at most `max_bytes`. `root` need not be canonical.
pub fn read_inside(path: &Path, root: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadRefusal> {
    let root = std::fs::canonicalize(root)?;
    let resolved = std::fs::canonicalize(path)?;
    if !resolved.starts_with(&root) {
        return Err(ReadRefusal::OutsideRoot { resolved, root });
    }
    read_regular(&resolved, max_bytes)
}

/// The bytes of `path` if it is a regular file of at most `max_bytes`; for a file named on
/// the command line, which needs no root.
pub fn read_regular(path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadRefusal> {
    // Checked before opening: opening a FIFO for reading waits for a writer.
    check_regular(&std::fs::metadata(path)?, max_bytes)?;
    let file = std::fs::File::open(path)?;
    // And again on what was opened, in case the path changed in between.
    check_regular(&file.metadata()?, max_bytes)?;
    let mut bytes = Vec::new();
    // One byte past the limit tells a file that grew after the check.
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadRefusal::TooLarge { limit: max_bytes });
    }
    Ok(bytes)
}

fn check_regular(meta: &std::fs::Metadata, max_bytes: u64) -> Result<(), ReadRefusal> {
    let kind = meta.file_type();
    if !kind.is_file() {
        return Err(ReadRefusal::NotAFile {
            what: describe(kind),
        });
    }
    if meta.len() > max_bytes {
        return Err(ReadRefusal::TooLarge { limit: max_bytes });
    }
    Ok(())
}

fn describe(kind: std::fs::FileType) -> &'static str {
    if kind.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "a device";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Containment for files held in memory, where nothing can be resolved: `path` with `.`
/// and `..` folded away stays below `root` folded the same way. A `..` above the start of a
/// relative path leaves any root.
pub fn lexically_inside(path: &Path, root: &Path) -> bool {
    match (fold(path), fold(root)) {
        (Some(p), Some(r)) => p.starts_with(r),
        _ => false,
    }
}

/// `path` with `.` and `..` folded away by its text alone; `None` when a `..` climbs above
/// its start.
pub fn fold(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            other => out.push(other),
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lexical_containment_folds_dots() {
        let root = Path::new("graphs");
        assert!(lexically_inside(Path::new("graphs/./a.graph.ron"), root));
        assert!(lexically_inside(Path::new("graphs/x/../a.graph.ron"), root));
        assert!(!lexically_inside(
            Path::new("graphs/../../etc/passwd"),
            root
        ));
        assert!(!lexically_inside(Path::new("/etc/passwd"), root));
        assert!(lexically_inside(Path::new("a.graph.ron"), Path::new("")));
        assert!(!lexically_inside(
            Path::new("../a.graph.ron"),
            Path::new("")
        ));
    }

    #[test]
    fn devices_and_directories_are_refused_before_reading() {
        let dir = std::env::temp_dir();
        assert!(matches!(
            read_regular(&dir, 1024),
            Err(ReadRefusal::NotAFile {
                what: "a directory"
            })
        ));
        #[cfg(unix)]
        assert!(matches!(
            read_regular(Path::new("/dev/zero"), 1024),
            Err(ReadRefusal::NotAFile { what: "a device" })
        ));
    }
}
