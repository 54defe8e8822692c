//! The canvas layout: each pass's node position, kept in a sidecar file next to the graph
//! (`*.layout.ron`) so that reopening a graph puts every node back where it was, and the
//! graph file stays clean.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Node positions by pass name, in canvas units.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NodeLayout {
    pub nodes: BTreeMap<String, [f32; 2]>,
}

/// Layout files are small; a larger one is not ours.
const MAX_LAYOUT_BYTES: u64 = 1 << 20;

impl NodeLayout {
    /// Read a sidecar file. A missing file is an empty layout; a file that does not parse
    /// is an error the caller logs (and the canvas lays the graph out afresh).
    pub fn read(path: &Path) -> Result<NodeLayout, String> {
        let meta = match std::fs::metadata(path) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(NodeLayout::default()),
            Err(e) => return Err(format!("{}: {e}", path.display())),
        };
        if meta.len() > MAX_LAYOUT_BYTES {
            return Err(format!(
                "{}: {} bytes is more than a layout file holds ({MAX_LAYOUT_BYTES})",
                path.display(),
                meta.len()
            ));
        }
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        NodeLayout::parse(&text).map_err(|e| format!("{}:{e}", path.display()))
    }

    pub fn parse(text: &str) -> Result<NodeLayout, String> {
        let layout: NodeLayout = ron::from_str(text)
            .map_err(|e| format!("{}:{}: {}", e.span.start.line, e.span.start.col, e.code))?;
        if let Some((name, _)) = layout
            .nodes
            .iter()
            .find(|(_, p)| !p.iter().all(|v| v.is_finite()))
        {
            return Err(format!("the position of `{name}` is not finite"));
        }
        Ok(layout)
    }

    pub fn to_text(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(3);
        ron::ser::to_string_pretty(self, config).unwrap_or_default() + "\n"
    }
}
