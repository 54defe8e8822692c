//! Reflection from a validated naga module: bindings from its global variables, and for
//! each entry point the bindings it uses (`ModuleInfo::get_entry_point`) and its stage
//! interface.

use super::*;
use crate::decoration::{ItemName, split_decorated};
use crate::formats::{storage_to_texture, wgsl_storage_name_of};
use naga::proc::Layouter;
use naga::valid::{GlobalUse, ModuleInfo};
use naga::{AddressSpace, ImageClass, ImageDimension, ScalarKind, StorageAccess, TypeInner};

/// Where the shader's files declare things, for the spans in the reflection.
pub trait Locate {
    /// A global variable, by its module (`None`: the shader's own file) and name.
    fn global(&self, item: &ItemName) -> Option<ShaderSpan>;
    /// A function of the shader's own file.
    fn function(&self, name: &str) -> Option<ShaderSpan>;
}

pub fn reflect_module(
    path: &str,
    module: &naga::Module,
    info: &ModuleInfo,
    layouter: &Layouter,
    locate: &dyn Locate,
) -> ShaderReflection {
    let handles: Vec<_> = module.global_variables.iter().map(|(h, _)| h).collect();
    let mut bindings = Vec::new();
    for (index, (_, var)) in module.global_variables.iter().enumerate() {
        let Some(binding) = &var.binding else {
            continue;
        };
        let item = split_decorated(var.name.as_deref().unwrap_or(""));
        bindings.push(BindingInfo {
            group: binding.group,
            binding: binding.binding,
            name: item.name.clone(),
            module: item.module.clone(),
            kind: binding_kind(module, layouter, var.space, var.ty),
            declared_at: locate.global(&item),
            global: index,
        });
    }

    let entry_points = module
        .entry_points
        .iter()
        .enumerate()
        .map(|(i, ep)| {
            let function_info = info.get_entry_point(i);
            let uses = bindings
                .iter()
                .filter_map(|b| {
                    let used = function_info[*handles.get(b.global)?];
                    (!used.is_empty()).then(|| BindingUse {
                        group: b.group,
                        binding: b.binding,
                        name: b.name.clone(),
                        read: used.contains(GlobalUse::READ),
                        write: used.contains(GlobalUse::WRITE),
                        query: used.contains(GlobalUse::QUERY),
                        atomic: used.contains(GlobalUse::ATOMIC),
                        global: b.global,
                    })
                })
                .collect();
            let stage = match ep.stage {
                naga::ShaderStage::Vertex => Stage::Vertex,
                naga::ShaderStage::Fragment => Stage::Fragment,
                naga::ShaderStage::Compute => Stage::Compute,
                _ => Stage::Other,
            };
            let mut inputs = Vec::new();
            for arg in &ep.function.arguments {
                interface_values(module, arg.ty, arg.binding.as_ref(), &mut inputs);
            }
            let mut outputs = Vec::new();
            if let Some(result) = &ep.function.result {
                interface_values(module, result.ty, result.binding.as_ref(), &mut outputs);
            }
            EntryPointInfo {
                name: ep.name.clone(),
                stage,
                workgroup_size: (stage == Stage::Compute && ep.workgroup_size_overrides.is_none())
                    .then_some(ep.workgroup_size),
                uses,
                inputs,
                outputs,
                declared_at: locate.function(&ep.name),
            }
        })
        .collect();

    ShaderReflection {
        path: path.to_string(),
        bindings,
        entry_points,
    }
}

fn binding_kind(
    module: &naga::Module,
    layouter: &Layouter,
    space: AddressSpace,
    ty: naga::Handle<naga::Type>,
) -> BindingKind {
    let size = layouter[ty].size;
    match (space, &module.types[ty].inner) {
        (AddressSpace::Uniform, _) => BindingKind::UniformBuffer { min_size: size },
        (AddressSpace::Storage { access }, _) => BindingKind::StorageBuffer {
            access: if access.contains(StorageAccess::STORE) {
                BufferAccess::ReadWrite
            } else {
                BufferAccess::Read
            },
            min_size: size,
        },
        (
            AddressSpace::Handle,
            TypeInner::Image {
                dim,
                arrayed,
                class,
            },
        ) => {
            let dimension = match (dim, arrayed) {
                (ImageDimension::D1, _) => TextureDimension::D1,
                (ImageDimension::D2, false) => TextureDimension::D2,
                (ImageDimension::D2, true) => TextureDimension::D2Array,
                (ImageDimension::D3, _) => TextureDimension::D3,
                (ImageDimension::Cube, false) => TextureDimension::Cube,
                (ImageDimension::Cube, true) => TextureDimension::CubeArray,
            };
            match *class {
                ImageClass::Sampled { kind, multi } => BindingKind::SampledTexture {
                    sample_type: match kind {
                        ScalarKind::Uint => SampleType::Uint,
                        ScalarKind::Sint => SampleType::Sint,
                        _ => SampleType::Float,
                    },
                    dimension,
                    multisampled: multi,
                },
                ImageClass::Depth { multi } => BindingKind::SampledTexture {
                    sample_type: SampleType::Depth,
                    dimension,
                    multisampled: multi,
                },
                ImageClass::Storage { format, access } => BindingKind::StorageTexture {
                    format: kiln_graph::formats::format_name(storage_to_texture(format))
                        .to_string(),
                    wgsl_format: wgsl_storage_name_of(format).to_string(),
                    access: match (
                        access.contains(StorageAccess::LOAD),
                        access.contains(StorageAccess::STORE),
                    ) {
                        (true, true) => StorageTextureAccess::ReadWrite,
                        (false, true) => StorageTextureAccess::Write,
                        _ => StorageTextureAccess::Read,
                    },
                    dimension,
                },
                ImageClass::External => BindingKind::Unsupported {
                    description: "an external texture".into(),
                },
            }
        }
        (AddressSpace::Handle, TypeInner::Sampler { comparison }) => BindingKind::Sampler {
            comparison: *comparison,
        },
        (_, TypeInner::BindingArray { .. }) => BindingKind::Unsupported {
            description: "a binding array".into(),
        },
        (_, TypeInner::AccelerationStructure { .. }) => BindingKind::Unsupported {
            description: "an acceleration structure".into(),
        },
        _ => BindingKind::Unsupported {
            description: "a resource generic passes cannot bind".into(),
        },
    }
}

/// The values an argument or result carries: itself when it has a binding, else the bound
/// members of its struct.
fn interface_values(
    module: &naga::Module,
    ty: naga::Handle<naga::Type>,
    binding: Option<&naga::Binding>,
    out: &mut Vec<InterfaceValue>,
) {
    match binding {
        Some(binding) => out.push(interface_value(module, ty, binding)),
        None => {
            if let TypeInner::Struct { members, .. } = &module.types[ty].inner {
                for m in members {
                    if let Some(b) = &m.binding {
                        out.push(interface_value(module, m.ty, b));
                    }
                }
            }
        }
    }
}

fn interface_value(
    module: &naga::Module,
    ty: naga::Handle<naga::Type>,
    binding: &naga::Binding,
) -> InterfaceValue {
    match binding {
        naga::Binding::BuiltIn(b) => InterfaceValue::BuiltIn {
            name: builtin_name(*b),
        },
        naga::Binding::Location { location, .. } => {
            let (scalar, components) = match &module.types[ty].inner {
                TypeInner::Scalar(s) => (s.kind, 1),
                TypeInner::Vector { size, scalar } => (scalar.kind, *size as u32),
                _ => (ScalarKind::Float, 0),
            };
            InterfaceValue::Location {
                location: *location,
                scalar: match scalar {
                    ScalarKind::Uint => ScalarType::Uint,
                    ScalarKind::Sint => ScalarType::Sint,
                    ScalarKind::Bool => ScalarType::Bool,
                    _ => ScalarType::Float,
                },
                components,
            }
        }
    }
}

/// The WGSL spelling of a built-in value.
fn builtin_name(b: naga::BuiltIn) -> String {
    use naga::BuiltIn as B;
    let name = match b {
        B::Position { .. } => "position",
        B::FrontFacing => "front_facing",
        B::SampleIndex => "sample_index",
        B::SampleMask => "sample_mask",
        B::FragDepth => "frag_depth",
        B::VertexIndex => "vertex_index",
        B::InstanceIndex => "instance_index",
        B::PrimitiveIndex => "primitive_index",
        B::GlobalInvocationId => "global_invocation_id",
        B::LocalInvocationId => "local_invocation_id",
        B::LocalInvocationIndex => "local_invocation_index",
        B::WorkGroupId => "workgroup_id",
        B::NumWorkGroups => "num_workgroups",
        B::ClipDistances => "clip_distances",
        other => return format!("{other:?}").to_lowercase(),
    };
    name.to_string()
}
