//! What the canvas draws, derived from the graph's desc and plan without egui: nodes with
//! their pins, wires between the pass that writes a resource and the passes that read it,
//! culled passes with their reasons, diagnostics per node, and an automatic layout from
//! the dependency layers for passes without a saved position.

use crate::compiled::CompiledGraph;
use crate::layout_file::NodeLayout;
use kiln_graph::desc::{Access, GraphDesc};
use std::collections::BTreeMap;

#[derive(Clone, Debug, PartialEq)]
pub struct Pin {
    pub resource: String,
    pub access: Access,
    /// Byte range of the access in the graph text (`"name": Access`), for diagnostics.
    span: (u32, u32),
    /// A diagnostic is about this access.
    pub error: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub pass: String,
    pub kind: String,
    pub shader: Option<String>,
    pub inputs: Vec<Pin>,
    pub outputs: Vec<Pin>,
    /// Why the compiler culled it, for this scene.
    pub culled: Option<String>,
    /// Errors and warnings whose span is inside this pass, as `line:col: message`.
    pub diagnostics: Vec<(bool, String)>,
    /// The dependency layer: 0 for passes that read nothing written in the frame.
    pub layer: usize,
    /// Byte range of the pass in the graph text, for diagnostics.
    span: (u32, u32),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Wire {
    /// Node and output pin index of the writer.
    pub from: (usize, usize),
    /// Node and input pin index of the reader.
    pub to: (usize, usize),
    pub resource: String,
    /// A diagnostic is about the reader's or the writer's access.
    pub error: bool,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct GraphView {
    pub nodes: Vec<Node>,
    pub wires: Vec<Wire>,
    /// Reads with no earlier writer in the frame, other than imported resources: (node,
    /// input pin).
    pub dangling: Vec<(usize, usize)>,
}

pub const NODE_WIDTH: f32 = 190.0;
const LAYER_SPACING: f32 = 260.0;
const ROW_SPACING: f32 = 40.0;

impl GraphView {
    pub fn of(desc: &GraphDesc, compiled: &CompiledGraph) -> GraphView {
        let imported: Vec<&str> = desc
            .resources
            .iter()
            .filter(|r| r.origin.value != kiln_graph::desc::Origin::Transient)
            .map(|r| &*r.name.value)
            .collect();
        let culled: BTreeMap<&str, &str> = compiled
            .plan
            .as_ref()
            .map(|p| {
                p.culled
                    .iter()
                    .map(|c| (&*c.pass, c.reason.as_str()))
                    .collect()
            })
            .unwrap_or_default();
        let mut nodes: Vec<Node> = desc
            .passes
            .iter()
            .map(|p| {
                let pins = |list: &[kiln_graph::desc::AccessDesc]| {
                    list.iter()
                        .map(|a| Pin {
                            resource: a.resource.value.clone(),
                            access: a.access.value,
                            span: (
                                a.resource.span.start,
                                a.access.span.end.max(a.resource.span.end),
                            ),
                            error: false,
                        })
                        .collect()
                };
                Node {
                    pass: p.name.value.to_string(),
                    kind: p.kind.value.clone(),
                    shader: p.shader.as_ref().map(|s| s.value.clone()),
                    inputs: pins(&p.reads),
                    outputs: pins(&p.writes),
                    culled: culled.get(&*p.name.value).map(|r| r.to_string()),
                    diagnostics: Vec::new(),
                    layer: 0,
                    span: (p.span.start, p.span.end),
                }
            })
            .collect();
        for d in &compiled.diagnostics {
            let Some(span) = d.span else { continue };
            if span.file != desc.file {
                continue;
            }
            let inside = |r: (u32, u32)| r.0 <= span.start && span.end <= r.1;
            for pin in nodes
                .iter_mut()
                .flat_map(|n| n.inputs.iter_mut().chain(n.outputs.iter_mut()))
                .filter(|p| inside(p.span))
            {
                pin.error |= d.is_error();
            }
            if let Some(node) = nodes
                .iter_mut()
                .find(|n| n.span.0 <= span.start && span.end <= n.span.1)
            {
                let file = compiled.sources.get(span.file);
                let (line, col) = file.line_col(span.start);
                node.diagnostics
                    .push((d.is_error(), format!("{line}:{col}: {}", d.message)));
            }
        }
        let mut wires = Vec::new();
        let mut dangling = Vec::new();
        for to in 0..nodes.len() {
            for (pin, input) in nodes[to].inputs.iter().enumerate() {
                let writer = (0..to).rev().find_map(|from| {
                    nodes[from]
                        .outputs
                        .iter()
                        .position(|o| o.resource == input.resource)
                        .map(|out| (from, out))
                });
                match writer {
                    Some(from) => wires.push(Wire {
                        from,
                        to: (to, pin),
                        resource: input.resource.clone(),
                        error: input.error || nodes[from.0].outputs[from.1].error,
                    }),
                    None if !imported.contains(&input.resource.as_str()) => {
                        dangling.push((to, pin))
                    }
                    None => {}
                }
            }
        }
        for w in &wires {
            let layer = nodes[w.from.0].layer + 1;
            let node = &mut nodes[w.to.0];
            node.layer = node.layer.max(layer);
        }
        GraphView {
            nodes,
            wires,
            dangling,
        }
    }

    /// Every node's position: the saved one, or one from its dependency layer (columns)
    /// and its order in the layer (rows).
    pub fn positions(&self, layout: &NodeLayout) -> Vec<[f32; 2]> {
        let mut next_y: BTreeMap<usize, f32> = BTreeMap::new();
        self.nodes
            .iter()
            .map(|n| {
                let y = next_y.entry(n.layer).or_insert(0.0);
                let auto = [n.layer as f32 * LAYER_SPACING, *y];
                *y += node_height(n) + ROW_SPACING;
                layout.nodes.get(&n.pass).copied().unwrap_or(auto)
            })
            .collect()
    }

    /// A layout with every node placed automatically, ignoring saved positions.
    pub fn auto_layout(&self) -> NodeLayout {
        let positions = self.positions(&NodeLayout::default());
        NodeLayout {
            nodes: self
                .nodes
                .iter()
                .zip(positions)
                .map(|(n, p)| (n.pass.clone(), p))
                .collect(),
        }
    }
}

pub const HEADER_HEIGHT: f32 = 24.0;
pub const PIN_SPACING: f32 = 18.0;

pub fn node_height(n: &Node) -> f32 {
    HEADER_HEIGHT + PIN_SPACING * n.inputs.len().max(n.outputs.len()).max(1) as f32 + 8.0
}

/// Wire colours by access: what a wire does to its resource, at a glance.
pub fn access_rgb(access: Access) -> [u8; 3] {
    match access {
        Access::Sampled(_) => [90, 160, 255],
        Access::StorageRead | Access::StorageWrite | Access::StorageReadWrite => [255, 160, 60],
        Access::Color(_) | Access::Resolve => [110, 220, 110],
        Access::Depth(_) | Access::DepthReadOnly => [190, 120, 255],
        Access::CopySrc | Access::CopyDst => [170, 170, 170],
        Access::Uniform | Access::Vertex | Access::Index | Access::Indirect => [240, 220, 90],
    }
}
