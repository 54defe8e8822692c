//! Edits of the graph document, made on its text: each one rewrites only the spans of
//! what it changes (`kiln_graph::syntax::rewrite`), so comments, order and formatting
//! elsewhere survive a save. A structural edit touches only its pass.

use kiln_graph::desc::{ParamLiteral, ParamType};
use kiln_graph::source::FileId;
use kiln_graph::syntax::ValueKind;
use kiln_graph::syntax::literal::float_literal;
use kiln_graph::syntax::parse;
use kiln_graph::syntax::{self as rewrite, Step};

/// Which list of a pass an access goes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    Reads,
    Writes,
}

impl Direction {
    fn field(self) -> &'static str {
        match self {
            Direction::Reads => "reads",
            Direction::Writes => "writes",
        }
    }
}

/// The index of the pass named `pass` in this file's `passes` list. A pass a base graph
/// declares is not in this file and cannot be edited here.
pub fn pass_index(text: &str, pass: &str) -> Result<usize, String> {
    let root = parse(text, FileId(0)).map_err(|d| d.message)?;
    let Some(passes) = root
        .field("passes")
        .filter(|p| matches!(p.kind, ValueKind::List(_)))
    else {
        return Err("the graph has no `passes` list".into());
    };
    passes
        .list_items()
        .iter()
        .position(|p| {
            p.field("name")
                .is_some_and(|n| matches!(&n.kind, ValueKind::Str(s) if s == pass))
        })
        .ok_or_else(|| {
            format!("pass `{pass}` is not declared in this file (a base graph may declare it)")
        })
}

fn pass_path(text: &str, pass: &str) -> Result<Vec<Step>, String> {
    Ok(vec![
        Step::Field("passes".into()),
        Step::Index(pass_index(text, pass)?),
    ])
}

/// RON text of a parameter value.
pub fn param_text(value: &ParamLiteral) -> Result<String, String> {
    let float = |x: f64| float_literal(x).ok_or_else(|| format!("{x} is not a finite number"));
    Ok(match value {
        ParamLiteral::Bool(b) => b.to_string(),
        ParamLiteral::Int(i) => i.to_string(),
        ParamLiteral::Float(x) => float(*x)?,
        ParamLiteral::Name(n) => n.clone(),
        ParamLiteral::Text(t) => kiln_graph::syntax::literal::string_literal(t),
        ParamLiteral::Vector(items) => {
            let items: Result<Vec<String>, String> = items.iter().map(|&x| float(x)).collect();
            format!("({})", items?.join(", "))
        }
        ParamLiteral::Typed(ty, x) => {
            let name = match ty {
                ParamType::U32 => "U32",
                ParamType::I32 => "I32",
                ParamType::F32 => "F32",
                other => return Err(format!("a {other:?} value is not written typed")),
            };
            let number = if *ty == ParamType::F32 {
                float(*x)?
            } else {
                format!("{}", *x as i64)
            };
            format!("{name}({number})")
        }
    })
}

/// Set (or add) one parameter of a pass.
pub fn set_param(
    text: &str,
    pass: &str,
    param: &str,
    value: &ParamLiteral,
) -> Result<String, String> {
    let value = param_text(value)?;
    let mut path = pass_path(text, pass)?;
    let root = parse(text, FileId(0)).map_err(|d| d.message)?;
    let has_params = matches!(&path[1], Step::Index(i) if root.field("passes")
        .and_then(|p| p.list_items().get(*i))
        .and_then(|p| p.field("params"))
        .is_some());
    if has_params {
        path.push(Step::Field("params".into()));
        path.push(Step::Key(param.into()));
        rewrite::set(text, &path, &value).map_err(|e| e.to_string())
    } else {
        path.push(Step::Field("params".into()));
        let map = format!(
            "{{{}: {value}}}",
            kiln_graph::syntax::literal::string_literal(param)
        );
        rewrite::set(text, &path, &map).map_err(|e| e.to_string())
    }
}

/// Remove one parameter of a pass, so it takes its default.
pub fn reset_param(text: &str, pass: &str, param: &str) -> Result<String, String> {
    let mut path = pass_path(text, pass)?;
    path.push(Step::Field("params".into()));
    path.push(Step::Key(param.into()));
    rewrite::remove(text, &path).map_err(|e| e.to_string())
}

pub fn delete_pass(text: &str, pass: &str) -> Result<String, String> {
    rewrite::remove(text, &pass_path(text, pass)?).map_err(|e| e.to_string())
}

/// What a new pass is made from: a kind, and for generic kinds a shader.
#[derive(Clone, Debug, PartialEq)]
pub struct NewPass {
    pub name: String,
    pub kind: String,
    pub shader: Option<String>,
}

/// Append a pass to the graph's `passes` list.
pub fn add_pass(text: &str, new: &NewPass) -> Result<String, String> {
    let quote = kiln_graph::syntax::literal::string_literal;
    let mut fields = vec![
        format!("name: {}", quote(&new.name)),
        format!("kind: {}", quote(&new.kind)),
    ];
    if let Some(shader) = &new.shader {
        fields.push(format!("shader: {}", quote(shader)));
    }
    let body: String = fields.iter().map(|f| format!("    {f},\n")).collect();
    let pass = format!("Pass(\n{body})");
    let root = parse(text, FileId(0)).map_err(|d| d.message)?;
    let count = match root.field("passes").map(|p| &p.kind) {
        Some(ValueKind::List(l)) => l.len(),
        _ => return Err("the graph has no `passes` list".into()),
    };
    rewrite::insert(text, &[Step::Field("passes".into())], count, &pass).map_err(|e| e.to_string())
}

/// Let `pass` read or write `resource` with `access` (RON text such as `Sampled` or
/// `Color(Clear((0.0, 0.0, 0.0, 1.0)))`).
pub fn connect(
    text: &str,
    pass: &str,
    direction: Direction,
    resource: &str,
    access: &str,
) -> Result<String, String> {
    let mut path = pass_path(text, pass)?;
    let root = parse(text, FileId(0)).map_err(|d| d.message)?;
    let index = pass_index(text, pass)?;
    let list = root.field("passes").and_then(|p| p.list_items().get(index));
    let has_list = list.and_then(|p| p.field(direction.field())).is_some();
    path.push(Step::Field(direction.field().into()));
    if has_list {
        path.push(Step::Key(resource.into()));
        rewrite::set(text, &path, access).map_err(|e| e.to_string())
    } else {
        let quote = kiln_graph::syntax::literal::string_literal;
        rewrite::set(text, &path, &format!("{{{}: {access}}}", quote(resource)))
            .map_err(|e| e.to_string())
    }
}

pub fn disconnect(
    text: &str,
    pass: &str,
    direction: Direction,
    resource: &str,
) -> Result<String, String> {
    let mut path = pass_path(text, pass)?;
    path.push(Step::Field(direction.field().into()));
    path.push(Step::Key(resource.into()));
    rewrite::remove(text, &path).map_err(|e| e.to_string())
}

/// Move a read of `resource` from pass `from` to pass `to`, with its access as written
/// (`Sampled(Depth)`, `Optional(Sampled)`): the wire's end dragged to another pass.
pub fn move_read(text: &str, from: &str, to: &str, resource: &str) -> Result<String, String> {
    let mut path = pass_path(text, from)?;
    path.push(Step::Field(Direction::Reads.field().into()));
    path.push(Step::Key(resource.into()));
    let root = parse(text, FileId(0)).map_err(|d| d.message)?;
    let access = kiln_graph::syntax::path::walk(&root, &path).map_err(|e| e.to_string())?;
    let access = text[access.span.start as usize..access.span.end as usize].to_string();
    let removed = disconnect(text, from, Direction::Reads, resource)?;
    connect(&removed, to, Direction::Reads, resource, &access)
}

/// A pass name not used yet: `base`, `base_2`, `base_3`, ...
pub fn unused_name(taken: &[String], base: &str) -> String {
    if !taken.iter().any(|t| t == base) {
        return base.to_string();
    }
    (2..)
        .map(|i| format!("{base}_{i}"))
        .find(|n| !taken.iter().any(|t| t == n))
        .expect("an unused name exists")
}
