//! The second half of parsing: a [`Value`] tree becomes a [`GraphFile`], with every
//! unknown field, wrong type and bad name reported (all of them, not only the first).

use crate::desc::*;
use crate::diagnostic::{Diagnostic, Diagnostics, did_you_mean, one_of};
use crate::features::{Condition, SceneFeature};
use crate::formats;
use crate::source::{FileId, Span, Spanned};
use crate::syntax::{Field, Value, ValueKind};

mod budgets;
pub use budgets::MAX_BUDGETS;

/// One graph file as written. A file with `extends` holds only its differences from the base.
#[derive(Clone, Debug)]
pub struct GraphFile {
    pub file: FileId,
    pub span: Span,
    pub name: Option<Spanned<String>>,
    pub extends: Option<Spanned<String>>,
    pub output: Option<Spanned<String>>,
    pub resources: Vec<ResourceDesc>,
    pub passes: Vec<PassDesc>,
    pub broken: Vec<String>,
    pub remove_passes: Vec<Spanned<String>>,
    pub remove_resources: Vec<Spanned<String>>,
    pub overrides: Vec<PassPatch>,
    pub budgets: Vec<BudgetDesc>,
}

/// Changes to one pass of the base graph. Each field given replaces the base's, except
/// `params`, which are merged by name.
#[derive(Clone, Debug)]
pub struct PassPatch {
    pub pass: Spanned<String>,
    pub reads: Option<Vec<AccessDesc>>,
    pub writes: Option<Vec<AccessDesc>>,
    pub params: Vec<ParamDesc>,
    pub when: Option<Option<Spanned<Condition>>>,
    pub shader: Option<Spanned<String>>,
    pub entry: Option<Spanned<String>>,
    pub slots: Option<Vec<(Spanned<String>, Spanned<String>)>>,
    pub side_effect: Option<bool>,
    pub after: Option<Vec<Spanned<String>>>,
}

const GRAPH_FIELDS: &[&str] = &[
    "name",
    "extends",
    "output",
    "resources",
    "passes",
    "remove_passes",
    "remove_resources",
    "overrides",
    "budgets",
];
const TEXTURE_FIELDS: &[&str] = &[
    "format", "size", "mips", "layers", "slices", "samples", "origin",
];
const BUFFER_FIELDS: &[&str] = &["size", "origin"];
const PASS_FIELDS: &[&str] = &[
    "name",
    "kind",
    "shader",
    "entry",
    "reads",
    "writes",
    "params",
    "when",
    "side_effect",
    "after",
    "slots",
    "label",
    "group",
    "dispatch",
];
const PATCH_FIELDS: &[&str] = &[
    "reads",
    "writes",
    "params",
    "when",
    "shader",
    "entry",
    "slots",
    "side_effect",
    "after",
];

pub fn lower_graph(value: &Value, file: FileId, diags: &mut Diagnostics) -> Option<GraphFile> {
    let mut l = Lowerer {
        diags,
        broken: Vec::new(),
    };
    l.graph(value, file)
}

struct Lowerer<'d> {
    diags: &'d mut Diagnostics,
    /// Names of declarations that failed to lower.
    broken: Vec<String>,
}

/// The fields of one struct value, checked against the names it may have.
struct Fields<'v> {
    fields: &'v [Field],
    used: Vec<bool>,
}

impl<'v> Fields<'v> {
    fn take(&mut self, name: &str) -> Option<&'v Value> {
        let i = self.fields.iter().position(|f| f.name.value == name)?;
        self.used[i] = true;
        Some(&self.fields[i].value)
    }
}

impl Lowerer<'_> {
    fn err(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    fn expected(&mut self, what: &str, v: &Value) {
        self.err(Diagnostic::error(
            "type",
            v.span,
            format!("expected {what}, found {}", v.describe()),
        ));
    }

    /// Open `Name(field: ...)` (or `(field: ...)`), checking the name and the field names.
    fn open_struct<'v>(
        &mut self,
        v: &'v Value,
        type_name: &str,
        allowed: &[&str],
    ) -> Option<Fields<'v>> {
        let (name, fields): (_, &'v [Field]) = match &v.kind {
            ValueKind::Struct { name, fields } => (name.as_ref(), fields),
            ValueKind::Tuple { name, items } if items.is_empty() => (name.as_ref(), &[]),
            _ => {
                self.expected(&format!("`{type_name}(...)`"), v);
                return None;
            }
        };
        if let Some(n) = name
            && n.value != type_name
        {
            self.err(Diagnostic::error(
                "type",
                n.span,
                format!("expected `{type_name}(...)`, found `{}(...)`", n.value),
            ));
            return None;
        }
        let mut seen: Vec<&str> = Vec::new();
        for f in fields {
            if !allowed.contains(&f.name.value.as_ref()) {
                let mut d = Diagnostic::error(
                    "unknown-field",
                    f.name.span,
                    format!("unknown field `{}` in `{type_name}`", f.name.value),
                );
                let valid = format!("valid fields: {}", allowed.join(", "));
                d = match did_you_mean(&f.name.value, allowed.iter().copied()) {
                    Some(h) => d.with_hint(format!("{h} ({valid})")),
                    None => d.with_hint(valid),
                };
                self.err(d);
            } else if seen.contains(&f.name.value.as_ref()) {
                self.err(Diagnostic::error(
                    "duplicate",
                    f.name.span,
                    format!("field `{}` is given twice", f.name.value),
                ));
            }
            seen.push(&f.name.value);
        }
        Some(Fields {
            fields,
            used: vec![false; fields.len()],
        })
    }

    fn string(&mut self, v: &Value) -> Option<Spanned<String>> {
        match &v.kind {
            ValueKind::Str(s) => Some(Spanned::new(s.clone(), v.span)),
            _ => {
                self.expected("a string", v);
                None
            }
        }
    }

    fn bool(&mut self, v: &Value) -> Option<bool> {
        match v.kind {
            ValueKind::Bool(b) => Some(b),
            _ => {
                self.expected("`true` or `false`", v);
                None
            }
        }
    }

    fn uint(&mut self, v: &Value, what: &str) -> Option<u64> {
        match v.kind {
            ValueKind::Int(i) if i >= 0 => Some(i as u64),
            ValueKind::Int(_) => {
                self.err(Diagnostic::error(
                    "range",
                    v.span,
                    format!("{what} cannot be negative"),
                ));
                None
            }
            _ => {
                self.expected(&format!("an integer ({what})"), v);
                None
            }
        }
    }

    fn u32(&mut self, v: &Value, what: &str) -> Option<u32> {
        let n = self.uint(v, what)?;
        match u32::try_from(n) {
            Ok(n) => Some(n),
            Err(_) => {
                self.err(Diagnostic::error(
                    "range",
                    v.span,
                    format!("{what} {n} does not fit in 32 bits"),
                ));
                None
            }
        }
    }

    fn number(&mut self, v: &Value) -> Option<f64> {
        match v.as_f64() {
            Some(f) if f.is_finite() => Some(f),
            Some(_) => {
                self.err(Diagnostic::error(
                    "range",
                    v.span,
                    "expected a finite number",
                ));
                None
            }
            None => {
                self.expected("a number", v);
                None
            }
        }
    }

    fn string_list(&mut self, v: &Value) -> Vec<Spanned<String>> {
        match &v.kind {
            ValueKind::List(items) => items.iter().filter_map(|i| self.string(i)).collect(),
            _ => {
                self.expected("a list of names `[\"a\", \"b\"]`", v);
                Vec::new()
            }
        }
    }

    /// The entries of a `{"name": value}` map, with string keys and no duplicates.
    fn map_entries<'v>(&mut self, v: &'v Value, what: &str) -> Vec<(Spanned<String>, &'v Value)> {
        let ValueKind::Map(entries) = &v.kind else {
            self.expected(&format!("a map of {what} `{{\"name\": ...}}`"), v);
            return Vec::new();
        };
        let mut out: Vec<(Spanned<String>, &Value)> = Vec::new();
        let mut index: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        for (k, val) in entries {
            let Some(key) = self.string(k) else { continue };
            if let Some(&first) = index.get(&key.value) {
                let d = Diagnostic::error(
                    "duplicate",
                    key.span,
                    format!("`{}` is listed twice in {what}", key.value),
                )
                .with_label(out[first].0.span, "first listed here");
                self.err(d);
                continue;
            }
            index.insert(key.value.clone(), out.len());
            out.push((key, val));
        }
        out
    }

    /// `Name`, `Name(args)` or `Name(fields)`: the variant name and its payload.
    fn variant<'v>(
        &mut self,
        v: &'v Value,
        what: &str,
        choices: &[&str],
    ) -> Option<(Spanned<String>, &'v Value)> {
        let name = match &v.kind {
            ValueKind::Ident(n) => Spanned::new(n.clone(), v.span),
            ValueKind::Tuple { name: Some(n), .. } | ValueKind::Struct { name: Some(n), .. } => {
                n.clone()
            }
            _ => {
                self.err(
                    Diagnostic::error(
                        "type",
                        v.span,
                        format!("expected {what}, found {}", v.describe()),
                    )
                    .with_hint(format!("one of {}", one_of(choices))),
                );
                return None;
            }
        };
        if !choices.contains(&name.value.as_str()) {
            let mut d = Diagnostic::error(
                "unknown-variant",
                name.span,
                format!("unknown {what} `{}`", name.value),
            );
            let valid = format!("expected one of {}", one_of(choices));
            d = match did_you_mean(&name.value, choices.iter().copied()) {
                Some(h) => d.with_hint(format!("{h} ({valid})")),
                None => d.with_hint(valid),
            };
            self.err(d);
            return None;
        }
        Some((name, v))
    }

    /// The positional arguments of `Name(a, b)`, exactly `n` of them.
    fn args<'v>(&mut self, v: &'v Value, n: usize, usage: &str) -> Option<&'v [Value]> {
        match &v.kind {
            ValueKind::Tuple { items, .. } if items.len() == n => Some(items),
            _ => {
                self.err(Diagnostic::error(
                    "type",
                    v.span,
                    format!("expected `{usage}`"),
                ));
                None
            }
        }
    }

    fn graph(&mut self, v: &Value, file: FileId) -> Option<GraphFile> {
        let mut f = self.open_struct(v, "Graph", GRAPH_FIELDS)?;
        let name = f.take("name").and_then(|v| self.string(v));
        let extends = f.take("extends").and_then(|v| self.string(v));
        let output = f.take("output").and_then(|v| self.string(v));
        let resources = f
            .take("resources")
            .map(|v| self.resources(v))
            .unwrap_or_default();
        let passes = match f.take("passes") {
            Some(Value {
                kind: ValueKind::List(items),
                ..
            }) => items
                .iter()
                .filter_map(|p| {
                    let pass = self.pass(p);
                    if pass.is_none()
                        && let Some(name) = declared_name(p)
                    {
                        self.broken.push(name);
                    }
                    pass
                })
                .collect(),
            Some(other) => {
                self.expected("a list of passes `[Pass(...), ...]`", other);
                Vec::new()
            }
            None => Vec::new(),
        };
        let remove_passes = f
            .take("remove_passes")
            .map(|v| self.string_list(v))
            .unwrap_or_default();
        let remove_resources = f
            .take("remove_resources")
            .map(|v| self.string_list(v))
            .unwrap_or_default();
        let overrides = f
            .take("overrides")
            .map(|v| self.overrides(v))
            .unwrap_or_default();
        let budgets = f
            .take("budgets")
            .map(|v| self.budgets(v))
            .unwrap_or_default();
        // An `extends` that is there but wrong has its own error; the fields a base would
        // give are no further problem.
        let extends_written = f.fields.iter().any(|x| x.name.value == "extends");
        if !extends_written {
            for field in ["remove_passes", "remove_resources", "overrides"] {
                if let Some(f) = f.fields.iter().find(|x| x.name.value == field) {
                    self.err(
                        Diagnostic::error("needs-extends", f.name.span, format!("`{field}` changes a base graph, but this graph has no `extends`"))
                            .with_hint("add `extends: \"base.graph.ron\"`, or edit the passes and resources directly"),
                    );
                }
            }
        }
        if !extends_written {
            for (field, present) in [("name", name.is_some()), ("output", output.is_some())] {
                if !present && !f.fields.iter().any(|x| x.name.value == field) {
                    self.err(
                        Diagnostic::error(
                            "missing-field",
                            v.span,
                            format!("`Graph` needs a `{field}` field"),
                        )
                        .with_hint(format!("add `{field}: \"...\"`")),
                    );
                }
            }
        }
        let _ = f.used;
        let broken = std::mem::take(&mut self.broken);
        Some(GraphFile {
            file,
            span: v.span,
            name,
            extends,
            output,
            resources,
            passes,
            broken,
            remove_passes,
            remove_resources,
            overrides,
            budgets,
        })
    }

    fn resources(&mut self, v: &Value) -> Vec<ResourceDesc> {
        let entries = self.map_entries(v, "resources");
        entries
            .into_iter()
            .filter_map(|(name, val)| {
                let before = self.diags.error_count();
                let r = self.resource(name.clone(), val);
                if r.is_none() || self.diags.error_count() > before {
                    self.broken.push(name.value);
                }
                r
            })
            .collect()
    }

    fn origin(&mut self, f: &mut Fields) -> Spanned<Origin> {
        let Some(v) = f.take("origin") else {
            return Spanned::new(Origin::Transient, Span::new(FileId(0), 0, 0));
        };
        let origin = match self.variant(v, "origin", &["Transient", "Imported", "History"]) {
            Some((n, _)) => match n.value.as_str() {
                "Imported" => Origin::Imported,
                "History" => Origin::History,
                _ => Origin::Transient,
            },
            None => Origin::Transient,
        };
        Spanned::new(origin, v.span)
    }

    fn resource(&mut self, name: Spanned<String>, v: &Value) -> Option<ResourceDesc> {
        let name = Spanned::new(crate::plan::Name::from(name.value), name.span);
        let (kind, _) = self.variant(v, "resource", &["Texture", "Buffer"])?;
        if kind.value == "Texture" {
            let mut f = self.open_struct(v, "Texture", TEXTURE_FIELDS)?;
            let Some(format_v) = f.take("format") else {
                self.err(
                    Diagnostic::error(
                        "missing-field",
                        v.span,
                        format!("texture `{}` needs a `format`", name.value),
                    )
                    .with_hint("for example `format: Rgba16Float`"),
                );
                return None;
            };
            let format = self.format(format_v);
            let size = match f.take("size") {
                Some(s) => self.size(s),
                None => Some(Spanned::new(SizeSpec::Output, v.span)),
            };
            let mips = match f.take("mips") {
                Some(m) => self.mips(m),
                None => Some(Spanned::new(Mips::Count(1), v.span)),
            };
            let layers = f
                .take("layers")
                .map(|l| self.u32(l, "layer count").map(|n| Spanned::new(n, l.span)));
            let slices = f
                .take("slices")
                .map(|l| self.u32(l, "slice count").map(|n| Spanned::new(n, l.span)));
            let samples = f
                .take("samples")
                .map(|l| self.u32(l, "sample count").map(|n| Spanned::new(n, l.span)));
            let origin = self.origin(&mut f);
            let layers = layers.unwrap_or(Some(Spanned::new(1, v.span)))?;
            let samples = samples.unwrap_or(Some(Spanned::new(1, v.span)))?;
            let slices = match slices {
                Some(s) => Some(s?),
                None => None,
            };
            let texture = TextureDesc {
                format: format?,
                size: size?,
                mips: mips?,
                layers,
                slices,
                samples,
            };
            Some(ResourceDesc {
                name,
                kind: ResourceKind::Texture(texture),
                origin: fix_origin_span(origin, v.span),
                span: v.span,
            })
        } else {
            let mut f = self.open_struct(v, "Buffer", BUFFER_FIELDS)?;
            let Some(size_v) = f.take("size") else {
                self.err(
                    Diagnostic::error(
                        "missing-field",
                        v.span,
                        format!("buffer `{}` needs a `size`", name.value),
                    )
                    .with_hint(
                        "`Bytes(n)`, `PerPixel(n)` or `PerTile(tile: 16, bytes_per_tile: n)`",
                    ),
                );
                return None;
            };
            let size = self.buffer_size(size_v);
            let origin = self.origin(&mut f);
            Some(ResourceDesc {
                name,
                kind: ResourceKind::Buffer(BufferDesc { size: size? }),
                origin: fix_origin_span(origin, v.span),
                span: v.span,
            })
        }
    }

    fn format(&mut self, v: &Value) -> Option<Spanned<wgpu_types::TextureFormat>> {
        let ValueKind::Ident(name) = &v.kind else {
            self.expected("a texture format such as `Rgba16Float`", v);
            return None;
        };
        match formats::parse_format(name) {
            Some(f) => Some(Spanned::new(f, v.span)),
            None => {
                let names = formats::format_names();
                let mut d = Diagnostic::error(
                    "unknown-format",
                    v.span,
                    format!("unknown texture format `{name}`"),
                );
                d = d.with_hint(match did_you_mean(name, names.iter().copied()) {
                    Some(h) => format!("{h} (formats are named as in wgpu-types `TextureFormat`)"),
                    None => {
                        "formats are named as in wgpu-types `TextureFormat`, e.g. `Rgba16Float`"
                            .into()
                    }
                });
                self.err(d);
                None
            }
        }
    }

    fn size(&mut self, v: &Value) -> Option<Spanned<SizeSpec>> {
        let (n, v) = self.variant(v, "texture size", &["Output", "Scaled", "Fixed", "SameAs"])?;
        let spec = match n.value.as_str() {
            "Output" => {
                if !matches!(v.kind, ValueKind::Ident(_)) {
                    self.expected("`Output`", v);
                    return None;
                }
                SizeSpec::Output
            }
            "Scaled" => {
                let a = self.args(v, 1, "Scaled(factor)")?;
                SizeSpec::Scaled(self.number(&a[0])?)
            }
            "Fixed" => {
                let a = self.args(v, 2, "Fixed(width, height)")?;
                let (w, h) = (self.u32(&a[0], "width"), self.u32(&a[1], "height"));
                SizeSpec::Fixed(w?, h?)
            }
            _ => {
                let items = match &v.kind {
                    ValueKind::Tuple { items, .. } if (1..=2).contains(&items.len()) => items,
                    _ => {
                        self.err(Diagnostic::error(
                            "type",
                            v.span,
                            "expected `SameAs(\"name\")` or `SameAs(\"name\", scale)`",
                        ));
                        return None;
                    }
                };
                let name = self.string(&items[0]);
                let scale = match items.get(1) {
                    Some(s) => self.number(s),
                    None => Some(1.0),
                };
                SizeSpec::SameAs {
                    name: name?,
                    scale: scale?,
                }
            }
        };
        Some(Spanned::new(spec, v.span))
    }

    fn mips(&mut self, v: &Value) -> Option<Spanned<Mips>> {
        match &v.kind {
            ValueKind::Ident(n) if n == "Full" => Some(Spanned::new(Mips::Full, v.span)),
            ValueKind::Int(_) => Some(Spanned::new(Mips::Count(self.u32(v, "mip count")?), v.span)),
            _ => {
                self.expected("a mip count or `Full`", v);
                None
            }
        }
    }

    fn buffer_size(&mut self, v: &Value) -> Option<Spanned<BufferSize>> {
        let (n, v) = self.variant(v, "buffer size", &["Bytes", "PerPixel", "PerTile"])?;
        let size = match n.value.as_str() {
            "Bytes" => {
                let a = self.args(v, 1, "Bytes(n)")?;
                BufferSize::Bytes(self.uint(&a[0], "byte size")?)
            }
            "PerPixel" => {
                let a = self.args(v, 1, "PerPixel(bytes)")?;
                BufferSize::PerPixel(self.uint(&a[0], "bytes per pixel")?)
            }
            _ => {
                let mut f = self.open_struct(v, "PerTile", &["tile", "bytes_per_tile"])?;
                let tile = f.take("tile").and_then(|t| self.u32(t, "tile size"));
                let bytes = f
                    .take("bytes_per_tile")
                    .and_then(|b| self.uint(b, "bytes per tile"));
                match (tile, bytes) {
                    (Some(tile), Some(bytes_per_tile)) => BufferSize::PerTile {
                        tile,
                        bytes_per_tile,
                    },
                    _ => {
                        self.err(Diagnostic::error(
                            "missing-field",
                            v.span,
                            "expected `PerTile(tile: 16, bytes_per_tile: n)`",
                        ));
                        return None;
                    }
                }
            }
        };
        Some(Spanned::new(size, v.span))
    }

    fn pass(&mut self, v: &Value) -> Option<PassDesc> {
        let mut f = self.open_struct(v, "Pass", PASS_FIELDS)?;
        let name = f.take("name").and_then(|n| self.string(n));
        let kind = f.take("kind").and_then(|k| self.string(k));
        let (Some(name), Some(kind)) = (name, kind) else {
            self.err(
                Diagnostic::error(
                    "missing-field",
                    v.span,
                    "a pass needs a `name` and a `kind`",
                )
                .with_hint("for example `Pass(name: \"tonemap\", kind: \"fullscreen\", ...)`"),
            );
            return None;
        };
        let shader = f.take("shader").and_then(|s| self.string(s));
        let entry = f.take("entry").and_then(|s| self.string(s));
        let reads = f
            .take("reads")
            .map(|r| self.accesses(r, false))
            .unwrap_or_default();
        let writes = f
            .take("writes")
            .map(|w| self.accesses(w, true))
            .unwrap_or_default();
        let params = f.take("params").map(|p| self.params(p)).unwrap_or_default();
        // `Always` is the same as no condition; variants use it to lift a base's condition.
        let when = f.take("when").and_then(|c| match &c.kind {
            ValueKind::Ident(n) if n == "Always" => None,
            _ => self.condition(c).map(|cond| Spanned::new(cond, c.span)),
        });
        let side_effect = f
            .take("side_effect")
            .and_then(|s| self.bool(s))
            .unwrap_or(false);
        let after = f
            .take("after")
            .map(|a| self.string_list(a))
            .unwrap_or_default();
        let slots = f.take("slots").map(|s| self.slots(s)).unwrap_or_default();
        let label = f
            .take("label")
            .and_then(|s| self.string(s))
            .map(|s| s.value);
        let group = f
            .take("group")
            .and_then(|s| self.string(s))
            .map(|s| s.value);
        let dispatch = f.take("dispatch").and_then(|d| self.dispatch(d));
        let name = Spanned::new(crate::plan::Name::from(name.value), name.span);
        Some(PassDesc {
            name,
            kind,
            shader,
            entry,
            reads,
            writes,
            params,
            when,
            side_effect,
            after,
            slots,
            label,
            group,
            dispatch,
            span: v.span,
        })
    }

    /// `PerTexel("name")`, `PerTile("name", 16)` or `Fixed(x)`, `Fixed(x, y)`, `Fixed(x, y, z)`.
    fn dispatch(&mut self, v: &Value) -> Option<Spanned<DispatchDesc>> {
        let (n, v) = self.variant(v, "a dispatch", &["PerTexel", "PerTile", "Fixed"])?;
        let d = match n.value.as_str() {
            "PerTexel" => {
                let a = self.args(v, 1, "PerTexel(\"resource\")")?;
                DispatchDesc::PerTexel(self.string(&a[0])?)
            }
            "PerTile" => {
                let a = self.args(v, 2, "PerTile(\"resource\", tile)")?;
                let (r, t) = (self.string(&a[0]), self.u32(&a[1], "tile size"));
                DispatchDesc::PerTile(r?, t?)
            }
            _ => {
                let items = match &v.kind {
                    ValueKind::Tuple { items, .. } if (1..=3).contains(&items.len()) => items,
                    _ => {
                        self.err(Diagnostic::error(
                            "type",
                            v.span,
                            "expected `Fixed(x)`, `Fixed(x, y)` or `Fixed(x, y, z)`",
                        ));
                        return None;
                    }
                };
                let mut counts = [1u32; 3];
                for (i, item) in items.iter().enumerate() {
                    counts[i] = self.u32(item, "workgroup count")?;
                }
                DispatchDesc::Fixed(counts)
            }
        };
        Some(Spanned::new(d, v.span))
    }

    fn slots(&mut self, v: &Value) -> Vec<(Spanned<String>, Spanned<String>)> {
        let entries = self.map_entries(v, "slots");
        entries
            .into_iter()
            .filter_map(|(k, val)| self.string(val).map(|r| (k, r)))
            .collect()
    }

    fn accesses(&mut self, v: &Value, writes: bool) -> Vec<AccessDesc> {
        let what = if writes { "writes" } else { "reads" };
        let entries = self.map_entries(v, what);
        entries
            .into_iter()
            .filter_map(|(resource, val)| {
                let (access, optional) = self.access(val, writes)?;
                Some(AccessDesc {
                    resource,
                    access,
                    optional,
                })
            })
            .collect()
    }

    fn access(&mut self, v: &Value, in_writes: bool) -> Option<(Spanned<Access>, bool)> {
        const READS: &[&str] = &[
            "Sampled",
            "StorageRead",
            "DepthReadOnly",
            "CopySrc",
            "Uniform",
            "Vertex",
            "Index",
            "Indirect",
            "Optional",
        ];
        const WRITES: &[&str] = &[
            "StorageWrite",
            "StorageReadWrite",
            "Color",
            "Depth",
            "Resolve",
            "CopyDst",
        ];
        let all: Vec<&str> = READS.iter().chain(WRITES).copied().collect();
        let (n, v) = self.variant(v, "access", &all)?;
        let (here, there, other) = if in_writes {
            (WRITES, READS, "reads")
        } else {
            (READS, WRITES, "writes")
        };
        if !here.contains(&n.value.as_str()) && there.contains(&n.value.as_str()) {
            let map = if in_writes { "writes" } else { "reads" };
            self.err(
                Diagnostic::error(
                    "access-direction",
                    n.span,
                    format!("`{}` does not belong in `{map}`", n.value),
                )
                .with_hint(format!(
                    "move it to `{other}`; `{map}` takes {}",
                    one_of(here)
                )),
            );
            return None;
        }
        let access = match n.value.as_str() {
            "Optional" => {
                let inner = &self.args(v, 1, "Optional(access)")?[0];
                if matches!(
                    inner.variant_name().map(|n| n.value.as_str()),
                    Some("Optional")
                ) || matches!(&inner.kind, ValueKind::Ident(n) if n == "Optional")
                {
                    self.err(Diagnostic::error(
                        "type",
                        inner.span,
                        "`Optional` cannot be nested",
                    ));
                    return None;
                }
                let (a, _) = self.access(inner, false)?;
                return Some((Spanned::new(a.value, v.span), true));
            }
            "Sampled" => match &v.kind {
                ValueKind::Ident(_) => Access::Sampled(SampleKind::Auto),
                _ => {
                    let arg = &self.args(v, 1, "Sampled(sample kind)")?[0];
                    let kinds = ["Float", "UnfilterableFloat", "Depth", "Uint", "Sint"];
                    let (k, _) = self.variant(arg, "sample kind", &kinds)?;
                    Access::Sampled(match k.value.as_str() {
                        "Float" => SampleKind::Float,
                        "UnfilterableFloat" => SampleKind::UnfilterableFloat,
                        "Depth" => SampleKind::Depth,
                        "Uint" => SampleKind::Uint,
                        _ => SampleKind::Sint,
                    })
                }
            },
            "Color" | "Depth" => {
                let arg =
                    &self.args(v, 1, &format!("{}(Clear(...) | Load | DontCare)", n.value))?[0];
                let op = self.load_op(arg, n.value == "Color")?;
                if n.value == "Color" {
                    Access::Color(op)
                } else {
                    Access::Depth(op)
                }
            }
            unit => {
                if !matches!(v.kind, ValueKind::Ident(_)) {
                    self.err(Diagnostic::error(
                        "type",
                        v.span,
                        format!("`{unit}` takes no arguments"),
                    ));
                    return None;
                }
                match unit {
                    "StorageRead" => Access::StorageRead,
                    "StorageWrite" => Access::StorageWrite,
                    "StorageReadWrite" => Access::StorageReadWrite,
                    "DepthReadOnly" => Access::DepthReadOnly,
                    "Resolve" => Access::Resolve,
                    "CopySrc" => Access::CopySrc,
                    "CopyDst" => Access::CopyDst,
                    "Uniform" => Access::Uniform,
                    "Vertex" => Access::Vertex,
                    "Index" => Access::Index,
                    _ => Access::Indirect,
                }
            }
        };
        Some((Spanned::new(access, v.span), false))
    }

    fn load_op(&mut self, v: &Value, color: bool) -> Option<LoadOp> {
        let (n, v) = self.variant(v, "load operation", &["Clear", "Load", "DontCare"])?;
        match n.value.as_str() {
            "Load" => Some(LoadOp::Load),
            "DontCare" => Some(LoadOp::DontCare),
            _ => {
                let usage = if color {
                    "Clear((r, g, b, a))"
                } else {
                    "Clear(depth)"
                };
                let arg = &self.args(v, 1, usage)?[0];
                if color {
                    let items = match &arg.kind {
                        ValueKind::Tuple { name: None, items } if items.len() == 4 => items,
                        _ => {
                            self.err(Diagnostic::error(
                                "type",
                                arg.span,
                                "expected a color `(r, g, b, a)`",
                            ));
                            return None;
                        }
                    };
                    let mut c = [0.0; 4];
                    for (slot, item) in c.iter_mut().zip(items) {
                        *slot = self.number(item)?;
                    }
                    Some(LoadOp::Clear(c))
                } else {
                    let d = self.number(arg)?;
                    if !(0.0..=1.0).contains(&d) {
                        self.err(Diagnostic::error(
                            "range",
                            arg.span,
                            format!("depth clear value {d} is outside 0..=1"),
                        ));
                        return None;
                    }
                    Some(LoadOp::Clear([d, 0.0, 0.0, 0.0]))
                }
            }
        }
    }

    fn params(&mut self, v: &Value) -> Vec<ParamDesc> {
        let entries = self.map_entries(v, "params");
        entries
            .into_iter()
            .filter_map(|(name, val)| self.param(val).map(|value| ParamDesc { name, value }))
            .collect()
    }

    fn param(&mut self, v: &Value) -> Option<Spanned<ParamLiteral>> {
        let lit = match &v.kind {
            ValueKind::Bool(b) => ParamLiteral::Bool(*b),
            ValueKind::Int(i) => ParamLiteral::Int(*i),
            ValueKind::Float(f) if f.is_finite() => ParamLiteral::Float(*f),
            ValueKind::Float(_) => {
                self.err(
                    Diagnostic::error(
                        "param-range",
                        v.span,
                        "this number is not finite: it is too large for any float",
                    )
                    .with_hint("f32 parameters lie within ±3.4028235e38"),
                );
                return None;
            }
            ValueKind::Ident(n) => ParamLiteral::Name(n.clone()),
            ValueKind::Str(t) => ParamLiteral::Text(t.clone()),
            ValueKind::Tuple { name: None, items } if (2..=4).contains(&items.len()) => {
                let mut out = Vec::new();
                for i in items {
                    out.push(self.number(i)?);
                }
                ParamLiteral::Vector(out)
            }
            ValueKind::Tuple {
                name: Some(n),
                items,
            } if items.len() == 1 => {
                let ty = match n.value.as_str() {
                    "U32" => ParamType::U32,
                    "I32" => ParamType::I32,
                    "F32" => ParamType::F32,
                    _ => {
                        self.err(
                            Diagnostic::error(
                                "type",
                                n.span,
                                format!("unknown parameter type `{}`", n.value),
                            )
                            .with_hint("typed values are `U32(n)`, `I32(n)` or `F32(x)`"),
                        );
                        return None;
                    }
                };
                ParamLiteral::Typed(ty, self.number(&items[0])?)
            }
            _ => {
                self.err(Diagnostic::error("type", v.span, format!("expected a parameter value, found {}", v.describe()))
                    .with_hint("parameters are numbers, booleans, names, `(x, y[, z[, w]])` vectors or `U32(n)`/`I32(n)`/`F32(x)`"));
                return None;
            }
        };
        Some(Spanned::new(lit, v.span))
    }

    fn condition(&mut self, v: &Value) -> Option<Condition> {
        let (n, v) = self.variant(v, "condition", &["Has", "All", "Any", "Not"])?;
        match n.value.as_str() {
            "Has" => {
                let arg = &self.args(v, 1, "Has(Feature)")?[0];
                let names: Vec<&str> = SceneFeature::ALL.iter().map(|f| f.name()).collect();
                let (f, _) = self.variant(arg, "scene feature", &names)?;
                SceneFeature::from_name(&f.value).map(Condition::Has)
            }
            "Not" => {
                let arg = &self.args(v, 1, "Not(condition)")?[0];
                self.condition(arg).map(|c| Condition::Not(Box::new(c)))
            }
            all_or_any => {
                let arg = &self.args(v, 1, &format!("{all_or_any}([conditions])"))?[0];
                let ValueKind::List(items) = &arg.kind else {
                    self.expected("a list of conditions", arg);
                    return None;
                };
                let cs: Vec<Condition> = items.iter().filter_map(|c| self.condition(c)).collect();
                if cs.len() != items.len() {
                    return None;
                }
                Some(if all_or_any == "All" {
                    Condition::All(cs)
                } else {
                    Condition::Any(cs)
                })
            }
        }
    }

    fn overrides(&mut self, v: &Value) -> Vec<PassPatch> {
        let entries = self.map_entries(v, "overrides");
        entries
            .into_iter()
            .filter_map(|(pass, val)| self.patch(pass, val))
            .collect()
    }

    fn patch(&mut self, pass: Spanned<String>, v: &Value) -> Option<PassPatch> {
        let mut f = self.open_struct(v, "Patch", PATCH_FIELDS)?;
        let reads = f.take("reads").map(|r| self.accesses(r, false));
        let writes = f.take("writes").map(|w| self.accesses(w, true));
        let params = f.take("params").map(|p| self.params(p)).unwrap_or_default();
        let when = f.take("when").map(|c| match &c.kind {
            ValueKind::Ident(n) if n == "Always" => None,
            _ => self.condition(c).map(|cond| Spanned::new(cond, c.span)),
        });
        let shader = f.take("shader").and_then(|s| self.string(s));
        let entry = f.take("entry").and_then(|s| self.string(s));
        let slots = f.take("slots").map(|s| self.slots(s));
        let side_effect = f.take("side_effect").and_then(|s| self.bool(s));
        let after = f.take("after").map(|a| self.string_list(a));
        Some(PassPatch {
            pass,
            reads,
            writes,
            params,
            when,
            shader,
            entry,
            slots,
            side_effect,
            after,
        })
    }
}

fn fix_origin_span(origin: Spanned<Origin>, decl: Span) -> Spanned<Origin> {
    if origin.span.start == 0 && origin.span.end == 0 {
        Spanned::new(origin.value, decl)
    } else {
        origin
    }
}

/// The `name:` of a `Pass(...)` that failed to lower, if it has one.
fn declared_name(v: &Value) -> Option<String> {
    let ValueKind::Struct { fields, .. } = &v.kind else {
        return None;
    };
    fields
        .iter()
        .find(|f| f.name.value == "name")
        .and_then(|f| match &f.value.kind {
            ValueKind::Str(s) => Some(s.clone()),
            _ => None,
        })
}
