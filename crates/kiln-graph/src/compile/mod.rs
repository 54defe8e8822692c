//! The compiler: parse → resolve → validate → cull → schedule → lifetimes →
//! usages/transitions → aliasing → plan. Each stage is a module with its own input and
//! output types; this file only runs them in order.

pub mod aliasing;
pub mod budget;
pub mod budget_scenes;
pub mod cull;
pub mod deps;
pub mod dispatch;
pub mod extent;
pub mod heap;
pub mod heap_sweep;
pub mod lifetimes;
pub mod overlap;
pub mod physical;
pub mod resolve;
pub mod scenes;
pub mod schedule;
pub mod texture_rules;
pub mod usage;
pub mod validate;

use crate::desc::{GraphDesc, Origin};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::features::SceneFeatures;
use crate::plan::{Memory, Plan, PlannedPass, PlannedResource, ResourceShape, Stats};
use extent::ResourceSize;
use heap::{HEAP_ALIGNMENT, align_up};
use resolve::{PassIndex, ResourceId};
use schedule::ScheduleStrategy;
use wgpu_types::Limits;

/// Buffers in the arena are aligned like storage-buffer binding offsets.
pub const ARENA_ALIGNMENT: u64 = 256;

#[derive(Clone, Debug, PartialEq)]
pub enum LimitsProfile {
    /// wgpu's `Limits::default()`.
    Default,
    /// wgpu's `Limits::downlevel_defaults()`.
    Downlevel,
    /// One device's own limits, features and format table (`kiln validate --limits adapter`).
    Adapter(std::sync::Arc<crate::device_profile::AdapterProfile>),
}

impl LimitsProfile {
    pub fn limits(&self) -> Limits {
        match self {
            LimitsProfile::Default => Limits::default(),
            LimitsProfile::Downlevel => Limits::downlevel_defaults(),
            LimitsProfile::Adapter(a) => a.limits.clone(),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            LimitsProfile::Default => "default",
            LimitsProfile::Downlevel => "downlevel",
            LimitsProfile::Adapter(_) => "adapter",
        }
    }

    /// The optional device features plans may use: none but on a given adapter.
    pub fn features(&self) -> wgpu_types::Features {
        match self {
            LimitsProfile::Adapter(a) => a.features,
            _ => wgpu_types::Features::empty(),
        }
    }

    /// What `format` supports under this profile: on any device, what wgpu guarantees with
    /// no optional feature, which the `default` and `downlevel` profiles share; on an
    /// adapter, what that device reports.
    pub fn format_features(
        &self,
        format: wgpu_types::TextureFormat,
    ) -> wgpu_types::TextureFormatFeatures {
        match self {
            LimitsProfile::Adapter(a) => a.format_features(format),
            _ => format.guaranteed_format_features(wgpu_types::Features::empty()),
        }
    }
}

#[derive(Clone, Debug)]
pub struct CompileOptions {
    pub width: u32,
    pub height: u32,
    pub features: SceneFeatures,
    pub limits: LimitsProfile,
    pub schedule: ScheduleStrategy,
    /// Resources the caller reads back after the frame (`kiln render --dump`): they live to
    /// the end of the frame, keep their contents and can be copied from.
    pub read_back: Vec<String>,
    /// Textures the executor may capture (`kiln_render::Executor::capture`): copied from
    /// right after the last pass that writes them, so they can be copied from and keep
    /// their contents past that pass, but unlike `read_back` their lifetimes are not
    /// lengthened and their memory is still shared once no pass needs them. An unknown or
    /// unused name is a `capture` warning: the editor may keep asking for a resource an
    /// edit removed.
    pub capture: Vec<String>,
}

impl Default for CompileOptions {
    fn default() -> Self {
        CompileOptions {
            width: 1920,
            height: 1080,
            features: SceneFeatures::all(),
            limits: LimitsProfile::Default,
            schedule: ScheduleStrategy::Declaration,
            read_back: Vec::new(),
            capture: Vec::new(),
        }
    }
}

/// Compile a parsed graph. Returns `None` when `diags` holds errors, from this or from an
/// earlier stage (a declaration dropped while parsing must not yield a plan without it).
pub fn compile(
    desc: &GraphDesc,
    options: &CompileOptions,
    diags: &mut Diagnostics,
) -> Option<Plan> {
    compile_timed(desc, options, diags, &mut StageTimes::default())
}

/// Wall time spent in each stage of one compile, in stage order.
#[derive(Clone, Debug, Default)]
pub struct StageTimes(pub Vec<(&'static str, std::time::Duration)>);

impl StageTimes {
    fn run<T>(&mut self, stage: &'static str, f: impl FnOnce() -> T) -> T {
        let start = std::time::Instant::now();
        let out = f();
        self.0.push((stage, start.elapsed()));
        out
    }
}

/// [`compile`], recording how long each stage took.
pub fn compile_timed(
    desc: &GraphDesc,
    options: &CompileOptions,
    diags: &mut Diagnostics,
    times: &mut StageTimes,
) -> Option<Plan> {
    let mut front = front(desc, options, diags, times)?;
    let culled = cull_for_scene(&front, options.features, diags, times)?;
    // This compile makes one plan: its parameters move into it instead of being copied.
    let params = std::mem::take(&mut front.params);
    back(&front, params, options, &culled, diags, times)
}

/// What the stages before culling find. None of it depends on the scene's features, so
/// [`validate_for_all_scenes`] computes it once for every scene.
pub(crate) struct Front<'d> {
    g: resolve::ResolvedGraph<'d>,
    sizes: Vec<ResourceSize>,
    params: Vec<Vec<(String, validate::ParamValue)>>,
    /// Each pass's `dispatch:`, by declaration index.
    dispatches: Vec<Option<crate::plan::PlannedDispatch>>,
    dg: deps::DepGraph,
}

/// Resolve, sizes, validate and dependencies; `None` when any of them (or parsing) found
/// an error.
pub(crate) fn front<'d>(
    desc: &'d GraphDesc,
    options: &CompileOptions,
    diags: &mut Diagnostics,
    times: &mut StageTimes,
) -> Option<Front<'d>> {
    let limits = options.limits.limits();
    let g = times.run("resolve", || resolve::resolve(desc, diags));
    let sizes = times.run("sizes", || {
        extent::resolve_sizes(&g, options.width, options.height, &limits, diags)
    });
    // `deps` needs neither the sizes nor what validate finds: on large graphs validate
    // and dispatch run beside it. `deps` stays on this thread, where the largest graphs
    // spend most of their time (millions of edges) and its allocations were measured to
    // be faster; each side's diagnostics join in the order the stages are listed.
    let ((dg, deps_diags, deps_times), (params, dispatches, checks_diags, checks_times)) =
        overlap::overlap(
            g.pass_count(),
            || {
                let mut deps_diags = Diagnostics::default();
                let mut deps_times = StageTimes::default();
                let dg = deps_times.run("dependencies", || deps::build(&g, &mut deps_diags));
                (dg, deps_diags, deps_times)
            },
            || {
                let mut checks_diags = Diagnostics::default();
                let mut checks_times = StageTimes::default();
                let params = checks_times.run("validate", || {
                    validate::validate(&g, &sizes, &limits, &options.limits, &mut checks_diags)
                });
                let dispatches = checks_times.run("dispatch", || {
                    dispatch::resolve(&g, &sizes, &limits, &mut checks_diags)
                });
                (params, dispatches, checks_diags, checks_times)
            },
        );
    diags.extend(checks_diags);
    diags.extend(deps_diags);
    times.0.extend(checks_times.0);
    times.0.extend(deps_times.0);
    if diags.has_errors() {
        return None;
    }
    let sizes: Vec<ResourceSize> = sizes
        .into_iter()
        .map(|s| s.expect("sizes are valid when there are no errors"))
        .collect();
    Some(Front {
        g,
        sizes,
        params,
        dispatches,
        dg,
    })
}

/// Culling for one scene, and the one error it can cause: nothing left writes the output.
/// The stages after it report nothing a scene could change (read-back names aside).
pub(crate) fn cull_for_scene(
    front: &Front,
    features: SceneFeatures,
    diags: &mut Diagnostics,
    times: &mut StageTimes,
) -> Option<cull::CullResult> {
    let (g, dg) = (&front.g, &front.dg);
    let topo = dg.topo.as_ref().expect("no cycle when there are no errors");
    let culled = times.run("cull", || cull::cull(g, dg, topo, features));
    let output = g.output?;
    if !dg
        .users
        .of(output)
        .writers()
        .any(|w| culled.alive[w.index()])
    {
        diags.push(no_output(front));
        return None;
    }
    Some(culled)
}

/// [`cull_for_scene`]'s error alone, for `validate`'s check of every scene: whether the
/// output is still written is all a scene can change, and it is known before culling
/// looks for what the output needs.
pub(crate) fn check_output_for_scene(
    front: &Front,
    features: SceneFeatures,
    diags: &mut Diagnostics,
) {
    let (g, dg) = (&front.g, &front.dg);
    let topo = dg.topo.as_ref().expect("no cycle when there are no errors");
    if g.output.is_some() && !cull::output_survives(g, dg, topo, features) {
        diags.push(no_output(front));
    }
}

fn no_output(front: &Front) -> Diagnostic {
    let (g, dg) = (&front.g, &front.dg);
    let desc = g.desc;
    let d = Diagnostic::error(
        "no-output",
        desc.output.span,
        format!("nothing writes the output `{}`", desc.output.value),
    );
    let has_writer = g
        .output
        .is_some_and(|out| dg.users.of(out).writers().next().is_some());
    if has_writer {
        d.with_hint("every pass that writes it was culled for this scene; see the culled passes")
    } else {
        d.with_hint("add a pass that writes it, e.g. a `tonemap` fullscreen pass")
    }
}

/// Schedule, lifetimes, usages, aliasing and the plan, which takes `params` (the
/// front's, or a copy where one front makes several plans).
fn back(
    front: &Front,
    params: Vec<Vec<(String, validate::ParamValue)>>,
    options: &CompileOptions,
    culled: &cull::CullResult,
    diags: &mut Diagnostics,
    times: &mut StageTimes,
) -> Option<Plan> {
    let (g, dg, sizes) = (&front.g, &front.dg, &front.sizes);
    let aligned: Vec<u64> = (0..g.resource_count())
        .map(|r| {
            if g.origins[r] == Origin::Transient {
                align_up(sizes[r].bytes(), HEAP_ALIGNMENT)
            } else {
                0
            }
        })
        .collect();
    let read_back = read_back_resources(g, options, diags);
    let captured = captured_resources(g, options, diags);
    let plan_lifetimes = |order: &[PassIndex]| {
        let mut l = lifetimes::lifetimes(g, order, &culled.dropped);
        keep_to_the_end(&read_back, order.len(), &mut l);
        l
    };
    let plan_peak = |order: &[PassIndex]| {
        let l = plan_lifetimes(order);
        heap::lower_bound(&aliasing::transient_items(g, &aligned, &l))
    };
    let scheduled = times.run("schedule", || {
        schedule::schedule(g, dg, culled, options.schedule, &aligned, &plan_peak)
    });
    let order = scheduled.order;
    let lifetimes = times.run("lifetimes", || plan_lifetimes(&order));
    // Heap placement needs only the lifetimes: on large graphs it runs beside the usages
    // and physical reuse, which need the usages.
    let (reused, (heap, heap_times)) = overlap::overlap(
        g.pass_count(),
        || {
            let mut usage = times.run("usages", || {
                usage::derive(g, &order, &culled.dropped, &lifetimes)
            });
            let read_back: Vec<ResourceId> = read_back
                .into_iter()
                .filter(|&r| {
                    let used = lifetimes[r.index()].is_some();
                    if !used {
                        diags.push(Diagnostic::global(
                            "read-back",
                            format!(
                                "cannot read back `{}`: no pass kept for this scene uses it",
                                g.resource_name(r)
                            ),
                        ));
                    }
                    used
                })
                .collect();
            allow_copies(g, &read_back, &mut usage);
            let captured: Vec<ResourceId> = captured
                .into_iter()
                .filter(|&r| {
                    let used = lifetimes[r.index()].is_some();
                    if !used {
                        diags.push(capture_warning(format!(
                            "cannot capture `{}`: no pass kept for this scene uses it",
                            g.resource_name(r)
                        )));
                    }
                    used
                })
                .collect();
            allow_copies(g, &captured, &mut usage);
            if diags.has_errors() {
                return None;
            }
            for (r, size) in sizes.iter().enumerate() {
                if let ResourceSize::Texture(t) = size
                    && (t.mips > 1 || t.depth_or_layers > 1)
                {
                    usage.transient_attachment[r] = false;
                }
            }
            let used: Vec<ResourceId> = (0..g.resource_count())
                .map(|r| ResourceId(r as u32))
                .filter(|r| lifetimes[r.index()].is_some())
                .collect();
            let aliased = times.run("aliasing", || {
                aliasing::alias(g, sizes, &lifetimes, &usage, &used)
            });
            Some((usage, used, aliased))
        },
        || {
            let mut heap_times = StageTimes::default();
            let heap = heap_times.run("heap placement", || {
                aliasing::place_in_heap(g, &aligned, &lifetimes)
            });
            (heap, heap_times)
        },
    );
    times.0.extend(heap_times.0);
    let (usage, used, aliased) = reused?;
    let edge_count = dg.edges.len();
    let edges = planned_edges(g, dg);
    Some(times.run("plan", || {
        assemble(
            g,
            options,
            sizes,
            &aligned,
            params,
            culled,
            &order,
            scheduled.choice,
            &lifetimes,
            usage,
            edge_count,
            edges,
            &front.dispatches,
            used,
            aliased,
            heap,
        )
    }))
}

#[allow(clippy::too_many_arguments)]
// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
fn assemble(
    g: &resolve::ResolvedGraph,
    options: &CompileOptions,
    sizes: &[ResourceSize],
    aligned: &[u64],
    mut params: Vec<Vec<(String, validate::ParamValue)>>,
    culled: &cull::CullResult,
    order: &[PassIndex],
    schedule_choice: Option<schedule::ScheduleChoice>,
    lifetimes: &[Option<lifetimes::Lifetime>],
    mut usage: usage::UsageResult,
    edge_count: usize,
    edges: Vec<crate::plan::PlannedEdge>,
    dispatches: &[Option<crate::plan::PlannedDispatch>],
    used: Vec<ResourceId>,
    aliased: aliasing::Aliasing,
    heap: aliasing::HeapPlacement,
) -> Plan {
    let aliasing::HeapPlacement {
        offsets: heap_offsets,
        heap_bytes,
        lower_bound_bytes,
        naive_bytes,
    } = heap;
    let aliasing::Aliasing {
        transients,
        textures: tex,
        buffers: bufs,
        slot_of,
        physical_textures,
        arena_offsets,
        buffer_arena_bytes,
        physical_bytes,
    } = aliased;
    let position = |list: &[ResourceId]| {
        let mut at = vec![None; g.resource_count()];
        for (k, r) in list.iter().enumerate() {
            at[r.index()] = Some(k);
        }
        at
    };
    let (transient_at, tex_at, buf_at) = (position(&transients), position(&tex), position(&bufs));
    let build_resources = || -> Vec<PlannedResource> {
        used.iter()
            .map(|&r| {
                let i = r.index();
                let desc = match sizes[i] {
                    ResourceSize::Texture(t) => ResourceShape::Texture {
                        format: t.format,
                        width: t.width,
                        height: t.height,
                        depth_or_layers: t.depth_or_layers,
                        dimension: if t.is_3d {
                            wgpu_types::TextureDimension::D3
                        } else {
                            wgpu_types::TextureDimension::D2
                        },
                        mips: t.mips,
                        samples: t.samples,
                    },
                    ResourceSize::Buffer(b) => ResourceShape::Buffer { size: b },
                };
                PlannedResource {
                    name: g.name_of(r),
                    origin: g.origins[i],
                    desc,
                    usages: usage::Usages(usage.usages[i]),
                    lifetime: lifetimes[i].expect("used"),
                    bytes: sizes[i].bytes(),
                    heap_bytes: aligned[i],
                    transient_attachment: usage.transient_attachment[i],
                    physical_slot: tex_at[i].map(|k| slot_of[k]),
                    arena_offset: buf_at[i].map(|k| arena_offsets[k]),
                    heap_offset: transient_at[i].map(|k| heap_offsets[k]),
                }
            })
            .collect()
    };
    let tiled: Vec<bool> = (0..g.resource_count())
        .map(|r| usage.transient_attachment[r] && g.origins[r] == Origin::Transient)
        .collect();
    let transient_attachment_bytes = used
        .iter()
        .filter(|r| tiled[r.index()])
        .map(|r| aligned[r.index()])
        .sum();
    let tiled_lower_bound_bytes = {
        let outside_tiles: Vec<Option<lifetimes::Lifetime>> = (0..g.resource_count())
            .map(|r| lifetimes[r].filter(|_| !tiled[r]))
            .collect();
        heap::lower_bound(&aliasing::transient_items(g, aligned, &outside_tiles))
    };
    let persistent_bytes = used
        .iter()
        .filter(|r| g.origins[r.index()] != Origin::Transient)
        .map(|r| sizes[r.index()].bytes())
        .sum();

    let build_passes = || -> Vec<PlannedPass> {
        order
            .iter()
            .enumerate()
            .map(|(step, &p)| {
                let d = &g.desc.passes[p.index()];
                PlannedPass {
                    name: g.desc.passes[p.index()].name.value.clone(),
                    declared_index: p.index(),
                    kind: g.passes[p.index()]
                        .kind
                        .expect("kinds are known when there are no errors")
                        .name,
                    shader: d.shader.as_ref().map(|s| s.value.clone()),
                    entry: d.entry.as_ref().map(|s| s.value.clone()),
                    label: d.label.clone(),
                    group: d.group.clone(),
                    side_effect: d.side_effect,
                    params: std::mem::take(&mut params[p.index()]),
                    slots: g.passes[p.index()]
                        .slots
                        .iter()
                        .filter(|(_, r)| !cull::is_dropped(&culled.dropped, p, *r))
                        .map(|(s, r)| (s.clone(), g.name_of(*r)))
                        .collect(),
                    // In the order the pass declares its reads.
                    defaulted: g.passes[p.index()]
                        .accesses
                        .iter()
                        .filter(|a| cull::is_dropped(&culled.dropped, p, a.resource))
                        .map(|a| g.name_of(a.resource))
                        .collect(),
                    accesses: std::mem::take(&mut usage.accesses[step]),
                    transitions: std::mem::take(&mut usage.transitions[step]),
                    dispatch: dispatches[p.index()],
                }
            })
            .collect()
    };
    // The pass and resource lists share nothing they write: on large graphs they are
    // built at once.
    let (passes, resources) = overlap::overlap(order.len(), build_passes, build_resources);
    let unused_resources = (0..g.resource_count())
        .filter(|&r| lifetimes[r].is_none())
        .map(|r| g.desc.resources[r].name.value.clone())
        .collect();
    let stats = Stats {
        declared_passes: g.pass_count(),
        kept_passes: order.len(),
        culled_passes: culled.culled.len(),
        resources: used.len(),
        transients: transients.len(),
        physical_textures: physical_textures.len(),
        transitions: passes.iter().map(|p| p.transitions.len()).sum(),
        dependency_edges: edge_count,
        persistent_bytes,
    };
    Plan {
        graph: g.desc.name.value.clone(),
        width: options.width,
        height: options.height,
        features: options.features.iter().map(|f| f.cli_name()).collect(),
        limits: options.limits.name().to_string(),
        schedule: options.schedule,
        schedule_choice,
        passes,
        culled: culled.culled.clone(),
        resources,
        unused_resources,
        physical_textures,
        buffer_arena_bytes,
        memory: Memory {
            naive_bytes,
            lower_bound_bytes,
            heap_bytes,
            physical_bytes,
            transient_attachment_bytes,
            tiled_lower_bound_bytes,
        },
        stats,
        declared_passes: g.desc.passes.iter().map(|p| p.name.value.clone()).collect(),
        declared_resources: g
            .desc
            .resources
            .iter()
            .map(|r| r.name.value.clone())
            .collect(),
        edges,
        layout: layout(),
    }
}

/// Every dependency edge, culled passes included (an order through a culled pass still
/// binds the kept ones), with its cause.
fn planned_edges(g: &resolve::ResolvedGraph, dg: &deps::DepGraph) -> Vec<crate::plan::PlannedEdge> {
    use crate::plan::EdgeCause;
    dg.edges
        .iter()
        .map(|e| crate::plan::PlannedEdge {
            from: e.from.0,
            to: e.to.0,
            cause: match e.resource {
                None => EdgeCause::After,
                Some(r) if g.origins[r.index()] == Origin::History => EdgeCause::History,
                Some(_) => EdgeCause::Data,
            },
            resource: e.resource.map(|r| r.0),
            orders: e.orders,
            keeps_alive: e.keeps_alive,
        })
        .collect()
}

fn layout() -> crate::plan::Layout {
    use wgpu_types::TextureFormat as F;
    crate::plan::Layout {
        heap_alignment: HEAP_ALIGNMENT,
        arena_alignment: ARENA_ALIGNMENT,
        depth_stencil_texel_bytes: [
            F::Stencil8,
            F::Depth16Unorm,
            F::Depth24Plus,
            F::Depth24PlusStencil8,
            F::Depth32Float,
            F::Depth32FloatStencil8,
        ]
        .into_iter()
        .map(|f| {
            (
                crate::formats::format_name(f),
                crate::formats::texel_bytes(f),
            )
        })
        .collect(),
    }
}

/// The resources named by `options.read_back`; each unknown name is a `read-back` error.
fn read_back_resources(
    g: &resolve::ResolvedGraph,
    options: &CompileOptions,
    diags: &mut Diagnostics,
) -> Vec<ResourceId> {
    let mut out = Vec::new();
    for name in &options.read_back {
        match g
            .desc
            .resources
            .iter()
            .position(|x| *x.name.value == **name)
        {
            Some(r) => out.push(ResourceId(r as u32)),
            None => {
                let names = g.desc.resources.iter().map(|x| x.name.value.as_ref());
                let hint = crate::diagnostic::did_you_mean(name, names)
                    .map(|h| format!("; {h}"))
                    .unwrap_or_default();
                diags.push(Diagnostic::global(
                    "read-back",
                    format!("cannot read back `{name}`: the graph has no such resource{hint}"),
                ));
            }
        }
    }
    out
}

/// The textures named by `options.capture`; an unknown name or a buffer is a `capture`
/// warning, and is left out.
fn captured_resources(
    g: &resolve::ResolvedGraph,
    options: &CompileOptions,
    diags: &mut Diagnostics,
) -> Vec<ResourceId> {
    let mut out = Vec::new();
    for name in &options.capture {
        match g
            .desc
            .resources
            .iter()
            .position(|x| *x.name.value == **name)
        {
            Some(r) if g.is_texture(ResourceId(r as u32)) => out.push(ResourceId(r as u32)),
            Some(_) => diags.push(capture_warning(format!(
                "cannot capture `{name}`: it is a buffer, and only textures are captured"
            ))),
            None => diags.push(capture_warning(format!(
                "cannot capture `{name}`: the graph has no such resource"
            ))),
        }
    }
    out
}

fn capture_warning(message: String) -> Diagnostic {
    Diagnostic {
        severity: crate::diagnostic::Severity::Warning,
        ..Diagnostic::global("capture", message)
    }
}

/// Read-back resources live to the end of the frame, so the caller can copy them after the
/// last pass. Part of the lifetimes the schedule is judged on, like every other lifetime.
fn keep_to_the_end(
    read_back: &[ResourceId],
    steps: usize,
    lifetimes: &mut [Option<lifetimes::Lifetime>],
) {
    for r in read_back {
        if let Some(life) = lifetimes[r.index()].as_mut() {
            life.last = steps.saturating_sub(1) as u32;
        }
    }
}

/// Let each read-back or captured resource be copied from, and keep its contents past the
/// passes that write it: its attachments are stored, and it is never a transient
/// attachment (which cannot be copied from).
fn allow_copies(
    g: &resolve::ResolvedGraph,
    read_back: &[ResourceId],
    usage: &mut usage::UsageResult,
) {
    for &r in read_back {
        usage.usages[r.index()] |= usage::COPY_SRC;
        usage.transient_attachment[r.index()] = false;
        let name = g.resource_name(r);
        for access in usage
            .accesses
            .iter_mut()
            .flatten()
            .filter(|a| *a.resource == *name)
        {
            if access.store == Some(usage::Store::Discard) {
                access.store = Some(usage::Store::Store);
            }
        }
    }
}

/// Helpers for the stage tests: a graph parsed from text, ready for any stage.
#[cfg(test)]
pub(crate) mod fixture {
    use crate::desc::GraphDesc;
    use crate::diagnostic::Diagnostics;
    use crate::source::Sources;

    pub fn desc(text: &str) -> GraphDesc {
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let d = crate::compose::parse_graph_text("t.graph.ron", text, &mut sources, &mut diags);
        assert!(!diags.has_errors(), "{:?}", diags.items);
        d.expect("parses")
    }

    /// A graph of compute passes `"name": (reads, writes)` over R32Float textures named in
    /// the lists; the last pass writes the output `out`.
    pub fn chain(passes: &[(&str, &[&str], &[&str])]) -> GraphDesc {
        let mut names: Vec<&str> = passes
            .iter()
            .flat_map(|(_, r, w)| r.iter().chain(w.iter()).copied())
            .collect();
        names.sort();
        names.dedup();
        let resources: String = names
            .iter()
            .filter(|n| **n != "out")
            .map(|n| format!("\"{n}\": Texture(format: R32Float, size: Output),"))
            .collect();
        let body: String = passes
            .iter()
            .map(|(name, reads, writes)| {
                let r: String = reads.iter().map(|x| format!("\"{x}\": Sampled(UnfilterableFloat),")).collect();
                let w: String = writes.iter().map(|x| format!("\"{x}\": StorageWrite,")).collect();
                format!("Pass(name: \"{name}\", kind: \"compute\", shader: \"c.wgsl\", reads: {{{r}}}, writes: {{{w}}}),")
            })
            .collect();
        desc(&format!(
            "Graph(name: \"t\", output: \"out\", resources: {{{resources} \"out\": Texture(format: Rgba8Unorm, size: Output)}}, passes: [{body}])"
        ))
    }
}
