//! Edits of the scene document, made on its text like the graph's: an entity's transform
//! or light rewrites only those values. Entities of the scene that a glTF model brought in
//! are not in the scene file, so they cannot be edited here.

use kiln_graph::source::FileId;
use kiln_graph::syntax::literal::float_literal;
use kiln_graph::syntax::parse;
use kiln_graph::syntax::{self as rewrite, Step};
use kiln_graph::syntax::{Value, ValueKind};
use kiln_scene::Scene;

fn name_of(value: &Value) -> Option<&str> {
    match value.field("name").map(|n| &n.kind) {
        Some(ValueKind::Str(s)) => Some(s),
        _ => None,
    }
}

/// For each entity of `scene`, the path of its `Entity(...)` in the scene text, or `None`
/// for entities a model brought in. The loader adds a file entity, then what its model
/// imports, then its children, so a file entity is the first scene entity after the last
/// one matched with its name and its parent.
pub fn entity_paths(text: &str, scene: &Scene) -> Vec<Option<Vec<Step>>> {
    let mut paths = vec![None; scene.entities.len()];
    let Ok(root) = parse(text, FileId(0)) else {
        return paths;
    };
    let mut cursor = 0;
    walk(
        root.field("entities").map_or(&[][..], Value::list_items),
        vec![Step::Field("entities".into())],
        None,
        scene,
        &mut cursor,
        &mut paths,
    );
    paths
}

fn walk(
    entities: &[Value],
    at: Vec<Step>,
    parent: Option<usize>,
    scene: &Scene,
    cursor: &mut usize,
    paths: &mut [Option<Vec<Step>>],
) {
    for (i, e) in entities.iter().enumerate() {
        let Some(name) = name_of(e) else { continue };
        let Some(found) = (*cursor..scene.entities.len())
            .find(|&s| scene.entities[s].name == name && scene.entities[s].parent == parent)
        else {
            continue;
        };
        *cursor = found + 1;
        let mut path = at.clone();
        path.push(Step::Index(i));
        paths[found] = Some(path.clone());
        let mut children = path;
        children.push(Step::Field("children".into()));
        walk(
            e.field("children").map_or(&[][..], Value::list_items),
            children,
            Some(found),
            scene,
            cursor,
            paths,
        );
    }
}

/// The shortest text that reads back as this `f32` (0.2, not 0.20000000298023224): scene
/// values are `f32`s, and the file should say what the user typed.
fn f32_literal(x: f32) -> Result<String, String> {
    let shortest: f64 = x
        .to_string()
        .parse()
        .map_err(|_| format!("{x} is not a number"))?;
    float_literal(shortest).ok_or_else(|| format!("{x} is not finite"))
}

fn vector_text(v: &[f32]) -> Result<String, String> {
    let items: Result<Vec<String>, String> = v.iter().map(|&x| f32_literal(x)).collect();
    Ok(format!("({})", items?.join(", ")))
}

/// Write one field of an entity (`translation`, `scale`) as a vector.
pub fn set_entity_vector(
    text: &str,
    entity: &[Step],
    name: &str,
    value: &[f32],
) -> Result<String, String> {
    let mut path = entity.to_vec();
    path.push(Step::Field(name.into()));
    rewrite::set(text, &path, &vector_text(value)?).map_err(|e| e.to_string())
}

/// Write an entity's rotation as yaw, pitch and roll in degrees; a `look_at` it had gives
/// way, since an entity has one or the other.
pub fn set_entity_rotation(
    text: &str,
    entity: &[Step],
    yaw_pitch_roll: [f32; 3],
) -> Result<String, String> {
    let [yaw, pitch, roll] =
        yaw_pitch_roll.map(|d| float_literal(d as f64).unwrap_or_else(|| "0.0".into()));
    let mut text = text.to_string();
    let mut look_at = entity.to_vec();
    look_at.push(Step::Field("look_at".into()));
    if let Ok(without) = rewrite::remove(&text, &look_at) {
        text = without;
    }
    let mut path = entity.to_vec();
    path.push(Step::Field("rotation".into()));
    rewrite::set(
        &text,
        &path,
        &format!("Euler(yaw: {yaw}, pitch: {pitch}, roll: {roll})"),
    )
    .map_err(|e| e.to_string())
}

/// Write a field of an entity's light (`intensity`, `illuminance`, `range`: a number).
pub fn set_light_number(
    text: &str,
    entity: &[Step],
    name: &str,
    value: f32,
) -> Result<String, String> {
    let mut path = entity.to_vec();
    path.extend([Step::Field("light".into()), Step::Field(name.into())]);
    let v = f32_literal(value)?;
    rewrite::set(text, &path, &v).map_err(|e| e.to_string())
}

/// Write a light's colour.
pub fn set_light_color(text: &str, entity: &[Step], color: [f32; 3]) -> Result<String, String> {
    let mut path = entity.to_vec();
    path.extend([Step::Field("light".into()), Step::Field("color".into())]);
    rewrite::set(text, &path, &vector_text(&color)?).map_err(|e| e.to_string())
}

/// Rename an entity.
pub fn rename_entity(text: &str, entity: &[Step], name: &str) -> Result<String, String> {
    let mut path = entity.to_vec();
    path.push(Step::Field("name".into()));
    rewrite::set(
        text,
        &path,
        &kiln_graph::syntax::literal::string_literal(name),
    )
    .map_err(|e| e.to_string())
}

pub fn delete_entity(text: &str, entity: &[Step]) -> Result<String, String> {
    rewrite::remove(text, entity).map_err(|e| e.to_string())
}

/// Add an entity at the end of the scene's top-level `entities`.
pub fn add_entity(text: &str, entity_text: &str) -> Result<String, String> {
    let root = parse(text, FileId(0)).map_err(|d| d.message)?;
    let count = root
        .field("entities")
        .map_or(&[][..], Value::list_items)
        .len();
    rewrite::insert(text, &[Step::Field("entities".into())], count, entity_text)
        .map_err(|e| e.to_string())
}

/// Move an entity, with its children, into another entity's `children` (or to the top
/// level with `None`), as the last child. Its text moves as written; its transform stays
/// relative to its parent, so it follows the new one.
pub fn reparent_entity(
    text: &str,
    entity: &[Step],
    parent: Option<&[Step]>,
) -> Result<String, String> {
    if parent.is_some_and(|p| p.starts_with(entity)) {
        return Err("an entity cannot move under itself or its descendants".into());
    }
    let root = parse(text, FileId(0)).map_err(|d| d.message)?;
    let value = kiln_graph::syntax::path::walk(&root, entity).map_err(|e| e.to_string())?;
    let start = value.span.start as usize;
    let written = text
        .get(start..value.span.end as usize)
        .ok_or("the entity's span is outside the text")?;
    // Its lines lose the indentation of the line it starts on; the insert gives them
    // the indentation of their new place.
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let indent: String = text[line_start..start]
        .chars()
        .take_while(|c| c.is_whitespace())
        .collect();
    let entity_text = written
        .split('\n')
        .map(|l| l.strip_prefix(indent.as_str()).unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n");
    let without = rewrite::remove(text, entity).map_err(|e| e.to_string())?;
    // Removing the entity moves later entries of its list up by one.
    let list = &entity[..entity.len() - 1];
    let Some(Step::Index(removed)) = entity.last() else {
        return Err("an entity's path ends in its index".into());
    };
    let parent: Option<Vec<Step>> = parent.map(|p| {
        let mut p = p.to_vec();
        if p.len() > list.len()
            && p.starts_with(list)
            && let Step::Index(i) = &mut p[list.len()]
            && *i > *removed
        {
            *i -= 1;
        }
        p
    });
    let reparsed = parse(&without, FileId(0)).map_err(|d| d.message)?;
    match parent {
        None => {
            let count = reparsed
                .field("entities")
                .map_or(0, |e| e.list_items().len());
            rewrite::insert(
                &without,
                &[Step::Field("entities".into())],
                count,
                &entity_text,
            )
            .map_err(|e| e.to_string())
        }
        Some(p) => {
            let target =
                kiln_graph::syntax::path::walk(&reparsed, &p).map_err(|e| e.to_string())?;
            let mut children = p.clone();
            children.push(Step::Field("children".into()));
            match target.field("children") {
                Some(list) => {
                    rewrite::insert(&without, &children, list.list_items().len(), &entity_text)
                        .map_err(|e| e.to_string())
                }
                None => {
                    let with_list =
                        rewrite::set(&without, &children, "[\n]").map_err(|e| e.to_string())?;
                    rewrite::insert(&with_list, &children, 0, &entity_text)
                        .map_err(|e| e.to_string())
                }
            }
        }
    }
}
