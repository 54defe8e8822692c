//! Loading graph files and composing variants. A file with `extends: "base.graph.ron"` is
//! its base with the passes and resources it names replaced, removed or patched, so a
//! technique variant is a few lines. Diagnostics keep pointing into the file each piece of
//! text came from.

use crate::contained_read::{self, ReadRefusal};
use crate::desc::{GraphDesc, PassDesc, ResourceDesc};
use crate::diagnostic::{Diagnostic, Diagnostics, did_you_mean};
use crate::lower::{GraphFile, MAX_BUDGETS, PassPatch, lower_graph};
use crate::source::{Sources, Span, Spanned};
use crate::syntax;
use std::path::{Path, PathBuf};

/// Longest chain of `extends` followed.
pub const MAX_EXTENDS_DEPTH: usize = 16;

/// Where graph text comes from: the file system, or memory in tests, the fuzzer and the
/// editor. An in-memory loader implements only [`GraphLoader::read`]; the other methods
/// then keep its reads inside the root by the path's text alone.
pub trait GraphLoader {
    /// The bytes at `path`.
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>>;

    /// What tells two paths to one file apart from paths to two files, for `extends`
    /// cycles: `a/../b.graph.ron` is `b.graph.ron`.
    fn identity(&mut self, path: &Path) -> PathBuf {
        contained_read::fold(path).unwrap_or_else(|| path.to_path_buf())
    }

    /// The root a graph's `extends` stays in when [`LoadOptions::root`] gives none.
    fn default_root(&mut self, graph: &Path) -> PathBuf {
        graph.parent().unwrap_or(Path::new("")).to_path_buf()
    }

    /// The graph named by the caller: a regular file of at most `max_bytes`.
    fn read_named(&mut self, path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadRefusal> {
        let bytes = self.read(path)?;
        if bytes.len() as u64 > max_bytes {
            return Err(ReadRefusal::TooLarge { limit: max_bytes });
        }
        Ok(bytes)
    }

    /// A file a graph names (an `extends` base): inside `root`, a regular file, at most
    /// `max_bytes`.
    fn read_inside(
        &mut self,
        path: &Path,
        root: &Path,
        max_bytes: u64,
    ) -> Result<Vec<u8>, ReadRefusal> {
        if !contained_read::lexically_inside(path, root) {
            return Err(ReadRefusal::OutsideRoot {
                resolved: path.to_path_buf(),
                root: root.to_path_buf(),
            });
        }
        self.read_named(path, max_bytes)
    }
}

/// Graph files on disk, read through [`contained_read`].
pub struct FsLoader;

impl GraphLoader for FsLoader {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        std::fs::read(path)
    }

    fn identity(&mut self, path: &Path) -> PathBuf {
        std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
    }

    fn default_root(&mut self, graph: &Path) -> PathBuf {
        contained_read::project_root(graph)
    }

    fn read_named(&mut self, path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadRefusal> {
        contained_read::read_regular(path, max_bytes)
    }

    fn read_inside(
        &mut self,
        path: &Path,
        root: &Path,
        max_bytes: u64,
    ) -> Result<Vec<u8>, ReadRefusal> {
        contained_read::read_inside(path, root, max_bytes)
    }
}

/// How graph files are read.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// The folder every `extends` must resolve inside; `None` for the loader's default
    /// (for files on disk, the graph's project: see [`contained_read::project_root`]).
    pub root: Option<PathBuf>,
    /// The largest graph file read, the named one and every base.
    pub max_graph_bytes: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            root: None,
            max_graph_bytes: contained_read::DEFAULT_MAX_GRAPH_BYTES,
        }
    }
}

/// Load a graph file and every base it extends into one flat [`GraphDesc`].
/// Returns `None` when errors prevent building it; they are in `diags`.
pub fn load_graph(
    path: &Path,
    loader: &mut dyn GraphLoader,
    sources: &mut Sources,
    diags: &mut Diagnostics,
) -> Option<GraphDesc> {
    load_graph_with(path, loader, &LoadOptions::default(), sources, diags)
}

/// [`load_graph`] with a root and size limit of the caller's choosing.
pub fn load_graph_with(
    path: &Path,
    loader: &mut dyn GraphLoader,
    options: &LoadOptions,
    sources: &mut Sources,
    diags: &mut Diagnostics,
) -> Option<GraphDesc> {
    let bytes = match loader.read_named(path, options.max_graph_bytes) {
        Ok(b) => b,
        Err(e) => {
            diags.push(Diagnostic::global(
                "io",
                format!("cannot read `{}`: {e}", path.display()),
            ));
            return None;
        }
    };
    let root = match &options.root {
        Some(r) => r.clone(),
        None => loader.default_root(path),
    };
    let reads = Reads {
        root: &root,
        max_bytes: options.max_graph_bytes,
    };
    load_from_bytes(path, bytes, loader, &reads, sources, diags, &mut Vec::new())
}

/// Parse graph text that is already in memory (the editor's buffer, a test string). Its
/// `extends` resolve inside the folder `name` is in.
pub fn parse_graph_text(
    name: &str,
    text: &str,
    sources: &mut Sources,
    diags: &mut Diagnostics,
) -> Option<GraphDesc> {
    let root = FsLoader.default_root(Path::new(name));
    let reads = Reads {
        root: &root,
        max_bytes: contained_read::DEFAULT_MAX_GRAPH_BYTES,
    };
    load_from_bytes(
        Path::new(name),
        text.as_bytes().to_vec(),
        &mut FsLoader,
        &reads,
        sources,
        diags,
        &mut Vec::new(),
    )
}

/// Where the bases of one load may be read from, and how much of each.
struct Reads<'a> {
    root: &'a Path,
    max_bytes: u64,
}

fn load_from_bytes(
    path: &Path,
    bytes: Vec<u8>,
    loader: &mut dyn GraphLoader,
    reads: &Reads,
    sources: &mut Sources,
    diags: &mut Diagnostics,
    chain: &mut Vec<PathBuf>,
) -> Option<GraphDesc> {
    let display = path.display().to_string();
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let file = sources.add(display, lossy);
            diags.push(
                Diagnostic::error(
                    "not-utf8",
                    Span::new(file, at, at + 1),
                    "the file is not valid UTF-8 text",
                )
                .with_hint("graph files are UTF-8 RON text; is this a binary file?"),
            );
            return None;
        }
    };
    let file = sources.add(display, text);
    let value = match syntax::parse(&sources.get(file).text, file) {
        Ok(v) => v,
        Err(d) => {
            diags.push(d);
            return None;
        }
    };
    let graph = lower_graph(&value, file, diags)?;
    let Some(extends) = graph.extends.clone() else {
        return flat(graph);
    };
    if chain.len() >= MAX_EXTENDS_DEPTH {
        diags.push(Diagnostic::error(
            "extends-depth",
            extends.span,
            format!("more than {MAX_EXTENDS_DEPTH} levels of `extends`"),
        ));
        return None;
    }
    let base_path = path.parent().unwrap_or(Path::new("")).join(&extends.value);
    let key = loader.identity(&base_path);
    let own_key = loader.identity(path);
    if chain.contains(&key) || key == own_key {
        diags.push(
            Diagnostic::error(
                "extends-cycle",
                extends.span,
                format!("`{}` extends itself through this chain", extends.value),
            )
            .with_hint("remove one `extends` so the chain ends in a graph without one"),
        );
        return None;
    }
    let bytes = match loader.read_inside(&base_path, reads.root, reads.max_bytes) {
        Ok(b) => b,
        Err(refusal) => {
            diags.push(refused_base(&extends, &base_path, &refusal));
            return None;
        }
    };
    chain.push(own_key);
    let base = load_from_bytes(&base_path, bytes, loader, reads, sources, diags, chain);
    chain.pop();
    apply_variant(base?, graph, diags)
}

/// The error for a base graph that was not read, at the `extends` that names it.
fn refused_base(extends: &Spanned<String>, base_path: &Path, refusal: &ReadRefusal) -> Diagnostic {
    let message = format!(
        "cannot read base graph `{}`: {refusal}",
        base_path.display()
    );
    match refusal.code() {
        Some(code) => {
            let d = Diagnostic::error(code, extends.span, message);
            match refusal.hint() {
                Some(h) => d.with_hint(h),
                None => d,
            }
        }
        None => Diagnostic::error("extends-missing", extends.span, message)
            .with_hint("`extends` is a path relative to this file"),
    }
}

fn flat(g: GraphFile) -> Option<GraphDesc> {
    let name = g.name?;
    Some(GraphDesc {
        file: g.file,
        head: name.span,
        name,
        output: g.output?,
        resources: g.resources,
        passes: g.passes,
        budgets: g.budgets,
        broken: g.broken,
    })
}

/// The base graph with a variant's differences applied.
fn apply_variant(mut base: GraphDesc, v: GraphFile, diags: &mut Diagnostics) -> Option<GraphDesc> {
    let before = diags.error_count();
    base.file = v.file;
    base.broken.extend(v.broken);
    if let Some(head) = v.name.as_ref().or(v.extends.as_ref()) {
        base.head = head.span;
    }
    // A variant's budget for a size replaces the base's for that size; the base's other
    // budgets stay.
    let first_budget = v.budgets.first().map(|b| b.span);
    for b in v.budgets {
        replace_or_push(&mut base.budgets, b, |x| x.size.value);
    }
    if let Some(span) = first_budget
        && base.budgets.len() > MAX_BUDGETS
    {
        diags.push(Diagnostic::error(
            "bad-budget",
            span,
            format!(
                "with its bases' budgets the graph has {}; a graph may have at most {MAX_BUDGETS}",
                base.budgets.len()
            ),
        ));
    }
    if let Some(name) = v.name {
        base.name = name;
    }
    if let Some(output) = v.output {
        base.output = output;
    }
    for r in &v.remove_resources {
        match base
            .resources
            .iter()
            .position(|x| *x.name.value == *r.value)
        {
            Some(i) => {
                base.resources.remove(i);
            }
            None => diags.push(unknown_in_base(
                "resource",
                r,
                base.resources.iter().map(|x| x.name.value.as_ref()),
            )),
        }
    }
    for p in &v.remove_passes {
        match base.passes.iter().position(|x| *x.name.value == *p.value) {
            Some(i) => {
                base.passes.remove(i);
            }
            None => diags.push(unknown_in_base(
                "pass",
                p,
                base.passes.iter().map(|x| x.name.value.as_ref()),
            )),
        }
    }
    for r in v.resources {
        replace_or_push(&mut base.resources, r, |x: &ResourceDesc| {
            x.name.value.to_string()
        });
    }
    for p in v.passes {
        replace_or_push(&mut base.passes, p, |x: &PassDesc| x.name.value.to_string());
    }
    for patch in v.overrides {
        match base
            .passes
            .iter_mut()
            .find(|x| *x.name.value == *patch.pass.value)
        {
            Some(pass) => apply_patch(pass, patch),
            None => {
                let names: Vec<String> = base
                    .passes
                    .iter()
                    .map(|x| x.name.value.to_string())
                    .collect();
                diags.push(unknown_in_base(
                    "pass",
                    &patch.pass,
                    names.iter().map(String::as_str),
                ));
            }
        }
    }
    (diags.error_count() == before).then_some(base)
}

fn replace_or_push<T, K: PartialEq>(items: &mut Vec<T>, item: T, name: impl Fn(&T) -> K) {
    let key = name(&item);
    match items.iter_mut().find(|x| name(x) == key) {
        Some(slot) => *slot = item,
        None => items.push(item),
    }
}

fn apply_patch(pass: &mut PassDesc, patch: PassPatch) {
    if let Some(r) = patch.reads {
        pass.reads = r;
    }
    if let Some(w) = patch.writes {
        pass.writes = w;
    }
    for p in patch.params {
        replace_or_push(&mut pass.params, p, |x| x.name.value.clone());
    }
    if let Some(w) = patch.when {
        pass.when = w;
    }
    if let Some(s) = patch.shader {
        pass.shader = Some(s);
    }
    if let Some(e) = patch.entry {
        pass.entry = Some(e);
    }
    if let Some(s) = patch.slots {
        pass.slots = s;
    }
    if let Some(s) = patch.side_effect {
        pass.side_effect = s;
    }
    if let Some(a) = patch.after {
        pass.after = a;
    }
}

fn unknown_in_base<'a>(
    what: &str,
    name: &Spanned<String>,
    names: impl Iterator<Item = &'a str>,
) -> Diagnostic {
    let names: Vec<&str> = names.collect();
    let d = Diagnostic::error(
        "unknown-name",
        name.span,
        format!("the base graph has no {what} `{}`", name.value),
    );
    match did_you_mean(&name.value, names.iter().copied()) {
        Some(h) => d.with_hint(h),
        None => d.with_hint(format!(
            "the base graph's {what}s are: {}",
            names.join(", ")
        )),
    }
}
