//! Errors and warnings. Every error names the file it is about; errors in a `*.scene.ron`
//! also carry the line and column they point at.

use std::fmt;
use std::path::{Path, PathBuf};

/// A place in a text file, both counted from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// What went wrong.
#[derive(Debug)]
pub enum SceneErrorKind {
    /// The file itself could not be read (it is missing, or unreadable).
    Read(std::io::Error),
    /// A file the scene refers to (a model, a texture, a buffer, an environment map) could
    /// not be read. `what` says which reference it was.
    MissingFile {
        what: String,
        path: PathBuf,
        error: std::io::Error,
    },
    /// The path does not end in `.scene.ron`, `.ron`, `.gltf` or `.glb`.
    UnknownFileType,
    /// RON syntax or a value of the wrong shape.
    Ron(String),
    /// A value that is well formed but not allowed: an unknown material, a cone angle out of
    /// range, a count too large.
    Invalid(String),
    /// NaN or infinity in a transform or another number that must be finite.
    NonFinite(String),
    /// Malformed glTF: bad JSON, a bad GLB container, or a glTF validation failure.
    Gltf(String),
    /// The glTF lists extensions in `extensionsRequired` that this loader does not implement.
    UnsupportedExtensions(Vec<String>),
    /// An index that points past the end of what it indexes (accessors, buffer views,
    /// materials, vertices, nodes...).
    OutOfRange(String),
    /// An image that could not be decoded.
    BadImage { image: String, message: String },
    /// A dependency panicked on this input; the panic was caught.
    Panicked(String),
}

/// Where a scene file refers to the file an error is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reference {
    pub scene: PathBuf,
    pub position: Option<Position>,
}

/// An error about one file.
#[derive(Debug)]
pub struct SceneError {
    pub file: PathBuf,
    pub position: Option<Position>,
    pub kind: SceneErrorKind,
    /// Set when `file` was loaded because a scene file referred to it. Boxed: it is rare,
    /// and errors travel in every `Result` of the loaders.
    pub referenced_from: Option<Box<Reference>>,
}

impl SceneError {
    pub fn new(file: &Path, kind: SceneErrorKind) -> Self {
        SceneError {
            file: file.to_path_buf(),
            position: None,
            kind,
            referenced_from: None,
        }
    }

    pub fn at(file: &Path, position: Option<Position>, kind: SceneErrorKind) -> Self {
        SceneError {
            position,
            ..Self::new(file, kind)
        }
    }

    pub fn invalid(file: &Path, message: impl Into<String>) -> Self {
        Self::new(file, SceneErrorKind::Invalid(message.into()))
    }

    /// True when the file named on the command line could not be read at all, as opposed to
    /// an error in its contents or in a file it refers to. The CLI maps this to exit code 2.
    pub fn is_unreadable_input(&self) -> bool {
        matches!(self.kind, SceneErrorKind::Read(_)) && self.referenced_from.is_none()
    }

    pub(crate) fn referenced_from(mut self, scene: &Path, position: Option<Position>) -> Self {
        if self.referenced_from.is_none() {
            self.referenced_from = Some(Box::new(Reference {
                scene: scene.to_path_buf(),
                position,
            }));
        }
        self
    }
}

impl fmt::Display for SceneErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneErrorKind::Read(e) => write!(f, "cannot read the file: {e}"),
            SceneErrorKind::MissingFile { what, path, error } => {
                write!(f, "cannot read {what} `{}`: {error}", path.display())
            }
            SceneErrorKind::UnknownFileType => write!(
                f,
                "unknown scene file type (expected `.scene.ron`, `.gltf` or `.glb`)"
            ),
            SceneErrorKind::Ron(m) => write!(f, "{m}"),
            SceneErrorKind::Invalid(m) => write!(f, "{m}"),
            SceneErrorKind::NonFinite(m) => write!(f, "{m}"),
            SceneErrorKind::Gltf(m) => write!(f, "invalid glTF: {m}"),
            SceneErrorKind::UnsupportedExtensions(names) => {
                let list: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
                write!(
                    f,
                    "requires unsupported glTF extension(s) {} (listed in extensionsRequired)",
                    list.join(", ")
                )
            }
            SceneErrorKind::OutOfRange(m) => write!(f, "index out of range: {m}"),
            SceneErrorKind::BadImage { image, message } => {
                write!(f, "cannot decode image {image}: {message}")
            }
            SceneErrorKind::Panicked(m) => write!(f, "the loader failed on this input: {m}"),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(p) = self.position {
            write!(f, ":{p}")?;
        }
        write!(f, ": {}", self.kind)?;
        if let Some(r) = &self.referenced_from {
            write!(f, " (referenced from {}", r.scene.display())?;
            if let Some(p) = r.position {
                write!(f, ":{p}")?;
            }
            write!(f, ")")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            SceneErrorKind::Read(e) => Some(e),
            SceneErrorKind::MissingFile { error, .. } => Some(error),
            _ => None,
        }
    }
}

/// Something the loader skipped or could not represent, with the file it is about. Loading
/// goes on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    pub file: PathBuf,
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.file.display(), self.message)
    }
}
