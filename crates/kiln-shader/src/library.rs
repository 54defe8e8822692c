//! The shader library: WGSL files below a root folder, composed with their imports by
//! naga_oil, validated by naga and reflected. Results are cached per shader, so a graph
//! naming one shader in several passes composes it once.

use crate::compose_errors::{OriginalText, composer_error, validation_message};
use crate::declarations::{Declarations, scan_declarations};
use crate::decoration::ItemName;
use crate::files::{FsShaderFiles, ShaderFiles};
use crate::module_path::{file_module, module_file};
use crate::reflect::{ShaderReflection, reflect_module};
use crate::shader_span::{ShaderDiagnostic, ShaderSpan, ShaderTexts};
use kiln_graph::contained_read::ReadRefusal;
use naga::proc::Layouter;
use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};
use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderLanguage, ShaderType,
    get_preprocessor_data,
};
use std::collections::HashMap;
use std::io;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::Arc;

/// What validation allows: every check naga has, and the capabilities wgpu grants a device
/// with WebGPU's default features and downlevel flags (`Capabilities::default()`: cube map
/// arrays and per-sample shading), so a shader that passes here also passes on the web.
pub fn webgpu_validator() -> Validator {
    Validator::new(ValidationFlags::all(), Capabilities::default())
}

/// One shader file as loaded: newlines normalized to `\n`, which is also what naga_oil
/// parses, so offsets agree.
pub struct LoadedFile {
    pub path: String,
    pub display: String,
    pub text: String,
    pub declarations: Declarations,
}

/// A shader composed with its imports and validated.
pub struct ComposedShader {
    pub path: String,
    pub module: naga::Module,
    pub info: ModuleInfo,
    pub layouter: Layouter,
    pub reflection: ShaderReflection,
}

/// The outcome of loading one shader.
#[derive(Clone)]
pub enum ShaderStatus {
    Ready(Arc<ComposedShader>),
    /// The file does not exist (yet).
    Missing,
    /// The path names something that is not read: outside the shader folder, not a regular
    /// file, too large, or unreadable. Reported at the graph's `shader:`.
    Refused(Refusal),
    /// It exists but does not compose or validate; the diagnostics say why.
    Failed(Vec<ShaderDiagnostic>),
}

/// Why a shader file was not read, ready for a diagnostic.
#[derive(Clone, Debug)]
pub struct Refusal {
    pub code: &'static str,
    /// "it is a directory, not a regular file".
    pub why: String,
    pub hint: Option<&'static str>,
}

impl Refusal {
    /// `unreadable` is the code for failures that are no refusal (permissions, not UTF-8).
    fn of(refusal: &ReadRefusal, unreadable: &'static str) -> Refusal {
        let hint = match refusal {
            ReadRefusal::OutsideRoot { .. } => Some(
                "shaders and the files they import stay inside the shader folder (`--shaders`)",
            ),
            other => other.hint(),
        };
        Refusal {
            code: refusal.code().unwrap_or(unreadable),
            why: refusal.to_string(),
            hint,
        }
    }
}

pub struct ShaderLibrary {
    files: Box<dyn ShaderFiles>,
    texts: HashMap<String, LoadedFile>,
    composer: Composer,
    shaders: HashMap<String, ShaderStatus>,
}

impl ShaderLibrary {
    /// The shaders in a folder, such as the repository's `shaders/`.
    pub fn new(shader_root: impl Into<PathBuf>) -> Self {
        Self::with_files(FsShaderFiles::new(shader_root))
    }

    /// Shaders from any source, such as [`crate::MemoryShaderFiles`].
    pub fn with_files(files: impl ShaderFiles + 'static) -> Self {
        ShaderLibrary {
            files: Box::new(files),
            texts: HashMap::new(),
            composer: new_composer(),
            shaders: HashMap::new(),
        }
    }

    /// Forget everything loaded, so edited files are read again.
    pub fn reload(&mut self) {
        self.texts.clear();
        self.shaders.clear();
        self.composer = new_composer();
    }

    /// Forget one edited file, so its next load reads it again: the file's text, the
    /// module composed from it (and those importing it), and every shader whose imports
    /// reach it. Everything else stays composed, so an editor that saves one shader pays
    /// for that shader alone.
    pub fn forget(&mut self, path: &str) {
        let module = crate::module_path::file_module(path);
        let affected: Vec<String> = self
            .shaders
            .keys()
            .filter(|k| {
                k.as_str() == path
                    || module
                        .as_deref()
                        .is_some_and(|m| self.imports_reach(k, m, &mut Vec::new()))
            })
            .cloned()
            .collect();
        for k in affected {
            self.shaders.remove(&k);
        }
        if let Some(m) = &module {
            self.composer.remove_composable_module(m);
        }
        self.texts.remove(path);
    }

    /// Whether `file`'s imports, followed through the files read so far, reach `module`.
    fn imports_reach(&self, file: &str, module: &str, seen: &mut Vec<String>) -> bool {
        let Some(loaded) = self.texts.get(file) else {
            return false;
        };
        imported_modules(&loaded.text).into_iter().any(|m| {
            if m == module {
                return true;
            }
            let next = crate::module_path::module_file(&m);
            if seen.contains(&next) {
                return false;
            }
            seen.push(next.clone());
            self.imports_reach(&next, module, seen)
        })
    }

    /// Every `.wgsl` file of the library, relative to its root.
    pub fn shader_paths(&mut self) -> io::Result<Vec<String>> {
        self.files.list()
    }

    pub fn file(&self, path: &str) -> Option<&LoadedFile> {
        self.texts.get(path)
    }

    /// Load, compose, validate and reflect the shader at `path` (relative to the root,
    /// already normalized by [`crate::files::normalize_shader_path`]).
    pub fn load(&mut self, path: &str) -> ShaderStatus {
        if let Some(status) = self.shaders.get(path) {
            return status.clone();
        }
        let status = self.compose(path);
        self.shaders.insert(path.to_string(), status.clone());
        status
    }

    /// Read the shader at `path` (normalized) without composing it: `Ok` when it can be,
    /// else [`ShaderStatus::Missing`] or [`ShaderStatus::Refused`]. The path checks that
    /// `kiln compile` runs; [`ShaderLibrary::load`] runs them too.
    pub fn check_readable(&mut self, path: &str) -> Result<(), ShaderStatus> {
        match self.read(path) {
            Ok(_) => Ok(()),
            Err(ReadRefusal::NotFound) => Err(ShaderStatus::Missing),
            Err(e) => Err(ShaderStatus::Refused(Refusal::of(&e, "shader-io"))),
        }
    }

    fn read(&mut self, path: &str) -> Result<&LoadedFile, ReadRefusal> {
        if !self.texts.contains_key(path) {
            let raw = self.files.read(path)?;
            let text = raw.replace("\r\n", "\n").replace('\r', "\n");
            let file = LoadedFile {
                path: path.to_string(),
                display: self.files.display_name(path),
                declarations: scan_declarations(&text),
                text,
            };
            self.texts.insert(path.to_string(), file);
        }
        Ok(&self.texts[path])
    }

    fn compose(&mut self, path: &str) -> ShaderStatus {
        if let Err(status) = self.check_readable(path) {
            return status;
        }
        let text = self.texts[path].text.clone();

        let mut diags = Vec::new();
        for module in imported_modules(&text) {
            self.ensure_module(&module, path, &mut Vec::new(), &mut diags);
        }
        if !diags.is_empty() {
            return ShaderStatus::Failed(diags);
        }

        let composed = self.guarded(|composer| {
            composer
                .make_naga_module(NagaModuleDescriptor {
                    source: &text,
                    file_path: path,
                    shader_type: ShaderType::Wgsl,
                    ..Default::default()
                })
                .map_err(Box::new)
        });
        let module = match composed {
            Ok(Ok(module)) => module,
            Ok(Err(e)) => {
                let d = composer_error(&e, &self.composer, &FileTexts(&self.texts));
                return ShaderStatus::Failed(vec![d]);
            }
            Err(ComposerPanicked) => return ShaderStatus::Failed(vec![composer_panicked()]),
        };

        // naga_oil validated with the same validator; this run keeps the module info
        // (which entry point uses which global), which naga_oil drops.
        let at_top = ShaderSpan::new(path, 0..0);
        let info = match webgpu_validator().validate(&module) {
            Ok(info) => info,
            Err(e) => {
                return ShaderStatus::Failed(vec![ShaderDiagnostic::error(
                    "shader-invalid",
                    at_top,
                    validation_message(e.as_inner()),
                )]);
            }
        };
        let mut layouter = Layouter::default();
        if let Err(e) = layouter.update(module.to_ctx()) {
            return ShaderStatus::Failed(vec![ShaderDiagnostic::error(
                "shader-invalid",
                at_top,
                format!("cannot lay out the shader's types: {e}"),
            )]);
        }
        let locate = FileLocator {
            texts: &self.texts,
            shader: path,
        };
        let reflection = reflect_module(path, &module, &info, &layouter, &locate);
        ShaderStatus::Ready(Arc::new(ComposedShader {
            path: path.to_string(),
            module,
            info,
            layouter,
            reflection,
        }))
    }

    /// Make `module` (imported by the file `importer`) available to the composer: load its
    /// file and, first, the modules it imports. Returns whether it is available.
    fn ensure_module(
        &mut self,
        module: &str,
        importer: &str,
        chain: &mut Vec<String>,
        diags: &mut Vec<ShaderDiagnostic>,
    ) -> bool {
        if self.composer.contains_module(module) {
            return true;
        }
        let import_span = self
            .texts
            .get(importer)
            .map(|f| import_span(&f.text, module))
            .unwrap_or(0..0);
        let at_import = ShaderSpan::new(importer, import_span);
        if chain.iter().any(|m| m == module) {
            let cycle = chain
                .iter()
                .chain(std::iter::once(&module.to_string()))
                .cloned()
                .collect::<Vec<_>>()
                .join(" → ");
            diags.push(
                ShaderDiagnostic::error(
                    "import-cycle",
                    at_import,
                    format!("imports form a cycle: {cycle}"),
                )
                .with_hint("move what both files need into a third file that imports neither"),
            );
            return false;
        }
        let path = module_file(module);
        let text = match self.read_import(module, at_import.clone()) {
            Ok(text) => text,
            Err(d) => {
                diags.push(*d);
                return false;
            }
        };
        if let Some(declared) = declared_import_path(&text)
            && declared != module
        {
            let line = line_containing(&text, "#define_import_path");
            diags.push(
                ShaderDiagnostic::error(
                    "import-path",
                    ShaderSpan::new(&path, line),
                    format!(
                        "`{path}` declares `#define_import_path {declared}`, but its path makes it `{module}`"
                    ),
                )
                .with_hint("remove the line: a file's import name is its path"),
            );
            return false;
        }
        if file_module(&path).as_deref() != Some(module) {
            diags.push(ShaderDiagnostic::error(
                "missing-import",
                at_import,
                format!("`{module}` does not name a file"),
            ));
            return false;
        }

        chain.push(module.to_string());
        let mut ok = true;
        for inner in imported_modules(&text) {
            ok &= self.ensure_module(&inner, &path, chain, diags);
        }
        chain.pop();
        if !ok {
            return false;
        }

        let added = self.guarded(|composer| {
            composer
                .add_composable_module(ComposableModuleDescriptor {
                    source: &text,
                    file_path: &path,
                    language: ShaderLanguage::Wgsl,
                    as_name: Some(module.to_string()),
                    ..Default::default()
                })
                .map(|_| ())
                .map_err(Box::new)
        });
        match added {
            Ok(Ok(())) => true,
            Ok(Err(e)) => {
                diags.push(composer_error(&e, &self.composer, &FileTexts(&self.texts)));
                false
            }
            Err(ComposerPanicked) => {
                diags.push(composer_panicked());
                false
            }
        }
    }

    /// The text of the file `module` names, or the error at the `#import` (`at_import`).
    fn read_import(
        &mut self,
        module: &str,
        at_import: ShaderSpan,
    ) -> Result<String, Box<ShaderDiagnostic>> {
        let path = module_file(module);
        match self.read(&path) {
            Ok(file) => Ok(file.text.clone()),
            Err(e) => {
                let refusal = Refusal::of(&e, "missing-import");
                let hint = refusal.hint.unwrap_or(
                    "an import names a file below the shader folder: `common::color` is `common/color.wgsl`",
                );
                Err(Box::new(
                    ShaderDiagnostic::error(
                        refusal.code,
                        at_import,
                        format!("cannot import `{module}`: `{path}`: {}", refusal.why),
                    )
                    .with_hint(hint),
                ))
            }
        }
    }

    /// Every file the shader at `path` imports, directly or not, read with the same checks
    /// as a shader (inside the folder, regular files, size limit) but not composed: the
    /// import half of `kiln compile`'s path checks. Each file is visited once.
    pub fn check_import_paths(&mut self, path: &str) -> Vec<ShaderDiagnostic> {
        let mut diags = Vec::new();
        let mut seen: Vec<String> = vec![path.to_string()];
        let mut stack = vec![path.to_string()];
        while let Some(importer) = stack.pop() {
            let Some(text) = self.texts.get(&importer).map(|f| f.text.clone()) else {
                continue;
            };
            for module in imported_modules(&text) {
                let file = module_file(&module);
                if seen.contains(&file) {
                    continue;
                }
                seen.push(file.clone());
                let at_import = ShaderSpan::new(&importer, import_span(&text, &module));
                match self.read_import(&module, at_import) {
                    Ok(_) => stack.push(file),
                    Err(d) => diags.push(*d),
                }
            }
        }
        diags
    }

    /// Run the composer, turning a panic inside it into an error (and a fresh composer, as
    /// the old one may be half-updated), so that no shader text can crash the caller.
    fn guarded<T>(&mut self, f: impl FnOnce(&mut Composer) -> T) -> Result<T, ComposerPanicked> {
        let composer = &mut self.composer;
        catch_unwind(AssertUnwindSafe(|| f(composer))).map_err(|_| {
            self.composer = new_composer();
            ComposerPanicked
        })
    }
}

/// The composer panicked; see [`ShaderLibrary::guarded`].
struct ComposerPanicked;

fn composer_panicked() -> ShaderDiagnostic {
    ShaderDiagnostic::global("shader-compose", "the shader composer failed on this input")
}

fn new_composer() -> Composer {
    Composer::default().with_capabilities(Capabilities::default())
}

/// Modules a file imports, as naga_oil resolves them (`common::color`).
fn imported_modules(text: &str) -> Vec<String> {
    let (_, imports, _) = get_preprocessor_data(text);
    let mut names: Vec<String> = imports.into_iter().map(|i| i.import).collect();
    names.dedup();
    names
}

fn declared_import_path(text: &str) -> Option<String> {
    get_preprocessor_data(text).0
}

/// Where a file imports `module`: the `#import` line naming it, else the first `#import`.
fn import_span(text: &str, module: &str) -> std::ops::Range<usize> {
    let last = module.rsplit("::").next().unwrap_or(module);
    let mut first = None;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if trimmed.starts_with("#import") {
            let content = line.trim_end();
            let start = offset + (line.len() - trimmed.len());
            if let Some(at) = content.find(module).or_else(|| content.find(last)) {
                let name_len = if content[at..].starts_with(module) {
                    module.len()
                } else {
                    last.len()
                };
                return offset + at..offset + at + name_len;
            }
            first.get_or_insert(start..offset + content.len());
        }
        offset += line.len();
    }
    first.unwrap_or(0..0)
}

fn line_containing(text: &str, needle: &str) -> std::ops::Range<usize> {
    let Some(at) = text.find(needle) else {
        return 0..0;
    };
    let end = text[at..].find('\n').map_or(text.len(), |e| at + e);
    at..end
}

struct FileTexts<'a>(&'a HashMap<String, LoadedFile>);

impl OriginalText for FileTexts<'_> {
    fn original_text(&self, path: &str) -> Option<&str> {
        self.0.get(path).map(|f| f.text.as_str())
    }
}

impl ShaderTexts for ShaderLibrary {
    fn display_and_text(&self, path: &str) -> Option<(&str, &str)> {
        self.texts
            .get(path)
            .map(|f| (f.display.as_str(), f.text.as_str()))
    }
}

/// Finds declarations in the shader's file and the files it imports.
struct FileLocator<'a> {
    texts: &'a HashMap<String, LoadedFile>,
    shader: &'a str,
}

impl crate::reflect::Locate for FileLocator<'_> {
    fn global(&self, item: &ItemName) -> Option<ShaderSpan> {
        let path = match &item.module {
            Some(module) => module_file(module),
            None => self.shader.to_string(),
        };
        let d = self.texts.get(&path)?.declarations.global(&item.name)?;
        Some(ShaderSpan::new(&path, d.span.clone()))
    }

    fn function(&self, name: &str) -> Option<ShaderSpan> {
        let d = self.texts.get(self.shader)?.declarations.function(name)?;
        Some(ShaderSpan::new(self.shader, d.span.clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn import_lines_are_found_by_module_name() {
        let text = "// x\n#import common::color\n#import common::tonemapping as tm\n";
        let span = import_span(text, "common::tonemapping");
        assert_eq!(&text[span], "common::tonemapping");
        let span = import_span(text, "common::missing");
        assert_eq!(&text[span], "#import common::color");
    }
}
