//! The plan as deterministic, readable text: what `kiln compile` prints and the snapshot
//! tests compare. Every name from the graph is printed through `escape_name`, so a name
//! with ESC, NUL, BEL or a newline in it cannot act on the terminal or forge a line.

use crate::compile::schedule::ScheduleStrategy;
use crate::compile::usage::{Load, Store};
use crate::desc::{Access, LoadOp, SampleKind};
use crate::plan::{Plan, ResourceShape};
use crate::report::escape_name as shown;
use std::fmt::Write;

pub fn mib(bytes: u64) -> String {
    format!("{:.2} MiB", bytes as f64 / (1024.0 * 1024.0))
}

pub fn access_text(a: Access) -> String {
    let op = |op: LoadOp| match op {
        LoadOp::Clear(c) => format!("Clear({}, {}, {}, {})", c[0], c[1], c[2], c[3]),
        LoadOp::Load => "Load".into(),
        LoadOp::DontCare => "DontCare".into(),
    };
    match a {
        Access::Sampled(SampleKind::Auto) => "Sampled".into(),
        Access::Sampled(k) => format!("Sampled({k:?})"),
        Access::Color(o) => format!("Color({})", op(o)),
        Access::Depth(LoadOp::Clear(c)) => format!("Depth(Clear({}))", c[0]),
        Access::Depth(o) => format!("Depth({})", op(o)),
        other => other.name().into(),
    }
}

pub fn plan_to_text(p: &Plan) -> String {
    let mut s = String::new();
    let features = if p.features.is_empty() {
        "none".to_string()
    } else {
        p.features.join(", ")
    };
    writeln!(s, "plan `{}` at {}x{}", shown(&p.graph), p.width, p.height).ok();
    writeln!(s, "features: {features}").ok();
    writeln!(s, "limits: {}, schedule: {:?}", p.limits, p.schedule).ok();
    if let Some(c) = p.schedule_choice {
        let kept = match c.chosen {
            ScheduleStrategy::Declaration => "declaration order kept",
            ScheduleStrategy::MinMemory => "min-memory order kept",
        };
        writeln!(
            s,
            "schedule choice: {kept} (peak: declaration {}, min-memory {})",
            mib(c.declaration_peak_bytes),
            mib(c.min_memory_peak_bytes)
        )
        .ok();
    }
    writeln!(s).ok();
    writeln!(
        s,
        "passes ({} kept, {} culled)",
        p.passes.len(),
        p.culled.len()
    )
    .ok();
    for (i, pass) in p.passes.iter().enumerate() {
        let shader = pass
            .shader
            .as_ref()
            .map(|x| format!(" {}", shown(x)))
            .unwrap_or_default();
        let entry = pass
            .entry
            .as_ref()
            .map(|x| format!(":{}", shown(x)))
            .unwrap_or_default();
        writeln!(
            s,
            "  {i:>3} {} [{}{shader}{entry}]",
            shown(&pass.name),
            pass.kind
        )
        .ok();
        for t in &pass.transitions {
            let hazard = t
                .hazard
                .map(|h| format!(" {h:?}").to_uppercase())
                .unwrap_or_default();
            writeln!(
                s,
                "        barrier {}: {:?} -> {:?}{hazard}",
                shown(&t.resource),
                t.before,
                t.after
            )
            .ok();
        }
        for a in &pass.accesses {
            let mut ops = String::new();
            if let Some(l) = a.load {
                ops.push_str(match l {
                    Load::Clear => " load=clear",
                    Load::Load => " load=load",
                    Load::DontCare => " load=dont-care",
                });
            }
            if let Some(st) = a.store {
                ops.push_str(match st {
                    Store::Store => " store=store",
                    Store::Discard => " store=discard",
                    Store::ReadOnly => " store=read-only",
                });
            }
            let dir = if a.access.writes() {
                "writes"
            } else {
                "reads "
            };
            writeln!(
                s,
                "        {dir} {} {}{ops}",
                shown(&a.resource),
                access_text(a.access)
            )
            .ok();
        }
        for d in &pass.defaulted {
            writeln!(
                s,
                "        default {} (optional input has no producer)",
                shown(d)
            )
            .ok();
        }
        if !pass.params.is_empty() {
            let params: Vec<String> = pass
                .params
                .iter()
                .map(|(n, v)| format!("{}={}", shown(n), param_text(v)))
                .collect();
            writeln!(s, "        params {}", params.join(" ")).ok();
        }
        match pass.dispatch {
            Some(crate::plan::PlannedDispatch::Invocations([x, y, z])) => {
                writeln!(s, "        dispatch {x}x{y}x{z} invocations").ok();
            }
            Some(crate::plan::PlannedDispatch::Workgroups([x, y, z])) => {
                writeln!(s, "        dispatch {x}x{y}x{z} workgroups").ok();
            }
            None => {}
        }
    }
    if !p.culled.is_empty() {
        writeln!(s).ok();
        writeln!(s, "culled").ok();
        for c in &p.culled {
            writeln!(s, "  {}: {}", shown(&c.pass), shown(&c.reason)).ok();
        }
    }
    writeln!(s).ok();
    writeln!(s, "resources").ok();
    writeln!(
        s,
        "  {:<22} {:<10} {:<34} {:>9} {:>12} {:>6} {:>12}  usages",
        "name", "origin", "shape", "life", "bytes", "slot", "heap offset"
    )
    .ok();
    for r in &p.resources {
        let shape = match &r.desc {
            ResourceShape::Texture {
                format,
                width,
                height,
                depth_or_layers,
                dimension,
                mips,
                samples,
            } => {
                let format = crate::formats::format_name(*format);
                let mut x = format!("{format} {width}x{height}");
                if *dimension == wgpu_types::TextureDimension::D3 {
                    x.push_str(&format!("x{depth_or_layers}"));
                } else if *depth_or_layers > 1 {
                    x.push_str(&format!(" l{depth_or_layers}"));
                }
                if *mips > 1 {
                    x.push_str(&format!(" m{mips}"));
                }
                if *samples > 1 {
                    x.push_str(&format!(" s{samples}"));
                }
                x
            }
            ResourceShape::Buffer { size } => format!("buffer {size} B"),
        };
        let life = format!("{}..{}", r.lifetime.first, r.lifetime.last);
        let slot = match (r.physical_slot, r.arena_offset) {
            (Some(s), _) => format!("t{s}"),
            (None, Some(o)) => format!("a+{o}"),
            _ => "-".into(),
        };
        let offset = r
            .heap_offset
            .map(|o| o.to_string())
            .unwrap_or_else(|| "-".into());
        let mut usages = r.usages.names().join("|");
        if r.transient_attachment {
            usages.push_str(" (transient attachment)");
        }
        writeln!(
            s,
            "  {:<22} {:<10} {:<34} {:>9} {:>12} {:>6} {:>12}  {usages}",
            shown(&r.name),
            format!("{:?}", r.origin),
            shape,
            life,
            r.bytes,
            slot,
            offset
        )
        .ok();
    }
    if !p.unused_resources.is_empty() {
        let unused: Vec<_> = p.unused_resources.iter().map(|n| shown(n)).collect();
        writeln!(s, "  unused: {}", unused.join(", ")).ok();
    }
    writeln!(s).ok();
    let m = p.memory;
    writeln!(s, "memory (transients)").ok();
    let mut figure = |label: &str, bytes: u64, note: String| {
        writeln!(s, "  {label:<26} {bytes:>12}  {}{note}", mib(bytes)).ok();
    };
    figure("naive_bytes", m.naive_bytes, String::new());
    figure("lower_bound_bytes", m.lower_bound_bytes, String::new());
    let ratio = if m.lower_bound_bytes > 0 {
        m.heap_bytes as f64 / m.lower_bound_bytes as f64
    } else {
        1.0
    };
    figure(
        "heap_bytes",
        m.heap_bytes,
        format!("  ({ratio:.3}x lower bound)"),
    );
    let saving = if m.naive_bytes > 0 {
        100.0 * (1.0 - m.physical_bytes as f64 / m.naive_bytes as f64)
    } else {
        0.0
    };
    figure(
        "physical_bytes",
        m.physical_bytes,
        format!(
            "  ({} textures, {saving:.1}% below naive)",
            p.physical_textures.len()
        ),
    );
    figure(
        "transient_attachment_bytes",
        m.transient_attachment_bytes,
        "  (counted above; tile memory alone on a tile-based GPU)".into(),
    );
    figure(
        "tiled_lower_bound_bytes",
        m.tiled_lower_bound_bytes,
        "  (the lower bound without them)".into(),
    );
    figure(
        "persistent_bytes",
        p.stats.persistent_bytes,
        "  (imported and history, never aliased)".into(),
    );
    s
}

fn param_text(v: &crate::compile::validate::ParamValue) -> String {
    use crate::compile::validate::ParamValue::*;
    match v {
        Bool(b) => b.to_string(),
        U32(x) => x.to_string(),
        I32(x) => x.to_string(),
        F32(x) => x.to_string(),
        Vec(v) => format!(
            "({})",
            v.iter()
                .map(|x| x.to_string())
                .collect::<std::vec::Vec<_>>()
                .join(", ")
        ),
        Enum(n) => shown(n).into_owned(),
    }
}
