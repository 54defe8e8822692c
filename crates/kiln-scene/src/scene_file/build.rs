//! Scene-file descriptions to a [`Scene`]: defaults applied, names resolved, files loaded.

use super::checked::{Finite, vec2, vec3};
use super::desc::*;
use super::locate;
use crate::camera::{Camera, Projection};
use crate::environment::{DEFAULT_PREFILTER_SAMPLES, Environment, EnvironmentMap, Sky, decode_hdr};
use crate::error::{Position, SceneError, SceneErrorKind};
use crate::gltf_import;
use crate::light::{Light, LightKind, ShadowSettings};
use crate::material::{
    AlphaMode, Filter, Material, Sampler, Specular, TextureSlot, Transmission, UvTransform,
};
use crate::mesh::Mesh;
use crate::procedural::Shape;
use crate::procedural::terrain::TerrainParams;
use crate::progress::LoadProgress;
use crate::scene::{Entity, Scene};
use crate::texture::{ColorSpace, decode_rgba8};
use crate::transform::{Transform, euler_degrees, look_at_rotation, normalized_quat};
use crate::volumes::{CloudLayer, Fog};
use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub fn build(
    desc: SceneDesc,
    text: &str,
    path: &Path,
    progress: &LoadProgress,
) -> Result<Scene, SceneError> {
    progress.expect(files_to_read(&desc));
    let mut b = Builder {
        path,
        base: path.parent().unwrap_or(Path::new(".")),
        text,
        scene: Scene::new(path),
        materials: HashMap::new(),
        default_material: None,
        textures: HashMap::new(),
        shapes: Vec::new(),
        models: gltf_import::ImportedModels::with_progress(progress.clone()),
        progress,
    };
    for (name, m) in &desc.materials {
        let material = b.material(name, m)?;
        b.scene.materials.push(material);
        b.materials
            .insert(name.clone(), b.scene.materials.len() - 1);
    }
    for e in &desc.entities {
        b.entity(e, None)?;
    }
    b.scene.environment = match &desc.environment {
        Some(env) => Some(b.environment(env)?),
        None => None,
    };
    if let Some(Environment::Map(map)) = &b.scene.environment {
        b.scene.files.push(map.path.clone());
    }
    b.scene.clouds = match &desc.clouds {
        Some(c) => Some(b.clouds(c)?),
        None => None,
    };
    b.scene.fog = desc.fog.as_ref().map(fog);
    b.scene.update_world_transforms()?;
    Ok(b.scene)
}

struct Builder<'a> {
    path: &'a Path,
    /// The scene file's folder: relative paths start here.
    base: &'a Path,
    text: &'a str,
    scene: Scene,
    materials: HashMap<String, usize>,
    default_material: Option<usize>,
    textures: HashMap<(PathBuf, ColorSpace), usize>,
    /// Procedural meshes made so far, so equal shapes with equal materials share one mesh.
    shapes: Vec<(Shape, usize, usize)>,
    models: gltf_import::ImportedModels,
    progress: &'a LoadProgress,
}

/// The units of work a scene's own files make, known before any is read: each distinct
/// texture file, each model placement (a model's images add theirs when it is opened) and
/// an environment map.
fn files_to_read(desc: &SceneDesc) -> u64 {
    fn models(e: &EntityDesc) -> u64 {
        u64::from(e.model.is_some()) + e.children.iter().map(models).sum::<u64>()
    }
    let textures: std::collections::BTreeSet<&str> = desc
        .materials
        .values()
        .flat_map(|m| {
            [
                &m.base_color_texture,
                &m.metallic_roughness_texture,
                &m.normal_texture,
                &m.occlusion_texture,
                &m.emissive_texture,
            ]
        })
        .flatten()
        .map(|t| t.path.as_str())
        .collect();
    let environment = matches!(desc.environment, Some(EnvironmentDesc::Hdr { .. }));
    textures.len() as u64 + desc.entities.iter().map(models).sum::<u64>() + u64::from(environment)
}

impl Builder<'_> {
    fn error(&self, position: Option<Position>, kind: SceneErrorKind) -> SceneError {
        SceneError::at(self.path, position, kind)
    }

    /// An error about an entity, pointing at its name.
    fn entity_error(&self, entity: &str, message: String) -> SceneError {
        self.error(
            locate::string_value(self.text, "name", entity),
            SceneErrorKind::Invalid(format!("entity `{entity}`: {message}")),
        )
    }

    fn entity(&mut self, d: &EntityDesc, parent: Option<usize>) -> Result<(), SceneError> {
        let local = self.transform(d)?;
        let index = self
            .scene
            .add_entity(Entity::new(d.name.clone(), local), parent);
        if let Some(shape) = &d.mesh {
            let material = match &d.material {
                Some(name) => self.material_index(name)?,
                None => self.default_material(),
            };
            let mesh = self.mesh(&d.name, shape_from(shape), material)?;
            self.scene.entities[index].mesh = Some(mesh);
        } else if let Some(name) = &d.material {
            return Err(self.error(
                locate::string_value(self.text, "material", name),
                SceneErrorKind::Invalid(format!(
                    "entity `{}` names a material but has no `mesh` to use it",
                    d.name
                )),
            ));
        }
        if let Some(light) = &d.light {
            let light = self.light(&d.name, light, index)?;
            self.scene.lights.push(light);
            self.scene.entities[index].light = Some(self.scene.lights.len() - 1);
        }
        if let Some(camera) = &d.camera {
            let projection = projection(camera);
            projection
                .check()
                .map_err(|m| self.entity_error(&d.name, format!("camera: {m}")))?;
            self.scene.cameras.push(Camera {
                name: d.name.clone(),
                entity: index,
                projection,
                world_from_view: Mat4::IDENTITY,
            });
            self.scene.entities[index].camera = Some(self.scene.cameras.len() - 1);
        }
        if let Some(model) = &d.model {
            let position = locate::string_value(self.text, "model", model);
            let path = self.existing_file(model, "model", position)?;
            self.progress.begin(format!("reading {model}"));
            gltf_import::import_into(&mut self.scene, &path, Some(index), &mut self.models)
                .map_err(|e| e.referenced_from(self.path, position))?;
            self.progress.finish_one();
        }
        for child in &d.children {
            self.entity(child, Some(index))?;
        }
        Ok(())
    }

    fn transform(&self, d: &EntityDesc) -> Result<Mat4, SceneError> {
        let translation = d.translation.map_or(Vec3::ZERO, vec3);
        let rotation = match (&d.rotation, &d.look_at) {
            (Some(_), Some(_)) => {
                return Err(self.entity_error(
                    &d.name,
                    "give `rotation` or `look_at`, not both".to_string(),
                ));
            }
            (Some(RotationDesc::Quat(x, y, z, w)), None) => {
                normalized_quat(Quat::from_xyzw(x.get(), y.get(), z.get(), w.get())).ok_or_else(
                    || self.entity_error(&d.name, "the rotation quaternion has zero length".into()),
                )?
            }
            (Some(RotationDesc::Euler { yaw, pitch, roll }), None) => {
                let deg = |v: &Option<Finite>| v.map_or(0.0, Finite::get);
                euler_degrees(deg(yaw), deg(pitch), deg(roll))
            }
            (None, Some(target)) => look_at_rotation(translation, vec3(*target), Vec3::Y)
                .ok_or_else(|| {
                    self.entity_error(&d.name, "`look_at` is the entity's own position".into())
                })?,
            (None, None) => Quat::IDENTITY,
        };
        Ok(Transform {
            translation,
            rotation,
            scale: d.scale.map_or(Vec3::ONE, vec3),
        }
        .matrix())
    }

    fn material_index(&self, name: &str) -> Result<usize, SceneError> {
        self.materials.get(name).copied().ok_or_else(|| {
            let hint = kiln_graph::diagnostic::did_you_mean(
                name,
                self.materials.keys().map(String::as_str),
            )
            .map(|h| format!("; {h}"))
            .unwrap_or_default();
            self.error(
                locate::string_value(self.text, "material", name),
                SceneErrorKind::Invalid(format!("unknown material `{name}`{hint}")),
            )
        })
    }

    fn default_material(&mut self) -> usize {
        *self.default_material.get_or_insert_with(|| {
            self.scene.materials.push(Material::scene_default());
            self.scene.materials.len() - 1
        })
    }

    fn mesh(&mut self, entity: &str, shape: Shape, material: usize) -> Result<usize, SceneError> {
        if let Some((_, _, mesh)) = self
            .shapes
            .iter()
            .find(|(s, m, _)| *s == shape && *m == material)
        {
            return Ok(*mesh);
        }
        let what = format!("the {} of entity `{entity}`", shape.kind_name());
        let primitive = shape
            .vertex_data()
            .into_primitive(material, &what)
            .map_err(|kind| self.error(locate::string_value(self.text, "name", entity), kind))?;
        self.scene.meshes.push(Mesh {
            name: format!("{} ({entity})", shape.kind_name()),
            primitives: vec![primitive],
        });
        let index = self.scene.meshes.len() - 1;
        self.shapes.push((shape, material, index));
        Ok(index)
    }

    fn light(&self, entity: &str, d: &LightDesc, index: usize) -> Result<Light, SceneError> {
        let color = |c: &Option<[super::checked::NonNegative; 3]>| c.map_or(Vec3::ONE, vec3);
        let (kind, color, intensity) = match d {
            LightDesc::Directional {
                color: c,
                illuminance,
                shadows,
            } => (
                LightKind::Directional {
                    shadows: shadows.as_ref().map(shadow_settings),
                },
                color(c),
                illuminance.map_or(100_000.0, |v| v.get()),
            ),
            LightDesc::Point {
                color: c,
                intensity,
                range,
            } => (
                LightKind::Point {
                    range: range.map(|r| r.get()),
                },
                color(c),
                intensity.map_or(100.0, |v| v.get()),
            ),
            LightDesc::Spot {
                color: c,
                intensity,
                range,
                inner_cone_degrees,
                outer_cone_degrees,
            } => {
                let inner = inner_cone_degrees.map_or(0.0, |v| v.get());
                let outer = outer_cone_degrees.map_or(45.0, |v| v.get());
                if inner >= outer || outer > 90.0 {
                    return Err(self.entity_error(
                        entity,
                        format!(
                            "spot light cones need inner < outer <= 90 degrees, not inner {inner} and outer {outer}"
                        ),
                    ));
                }
                (
                    LightKind::Spot {
                        range: range.map(|r| r.get()),
                        inner_cone: inner.to_radians(),
                        outer_cone: outer.to_radians(),
                    },
                    color(c),
                    intensity.map_or(100.0, |v| v.get()),
                )
            }
        };
        Ok(Light {
            name: entity.to_string(),
            entity: index,
            kind,
            color,
            intensity,
            position: Vec3::ZERO,
            direction: Vec3::NEG_Z,
        })
    }

    fn material(&mut self, name: &str, d: &MaterialDesc) -> Result<Material, SceneError> {
        let mut slot =
            |t: &Option<TextureDesc>, cs: ColorSpace| -> Result<Option<TextureSlot>, SceneError> {
                t.as_ref().map(|t| self.texture(t, cs)).transpose()
            };
        let base_color_texture = slot(&d.base_color_texture, ColorSpace::Srgb)?;
        let metallic_roughness_texture = slot(&d.metallic_roughness_texture, ColorSpace::Linear)?;
        let normal_texture = slot(&d.normal_texture, ColorSpace::Linear)?;
        let occlusion_texture = slot(&d.occlusion_texture, ColorSpace::Linear)?;
        let emissive_texture = slot(&d.emissive_texture, ColorSpace::Srgb)?;
        let defaults = Material::scene_default();
        Ok(Material {
            name: name.to_string(),
            base_color_factor: d.base_color.map_or(defaults.base_color_factor, |c| {
                Vec4::from_array(c.map(|v| v.get()))
            }),
            base_color_texture,
            metallic_factor: d.metallic.map_or(defaults.metallic_factor, |v| v.get()),
            roughness_factor: d.roughness.map_or(defaults.roughness_factor, |v| v.get()),
            metallic_roughness_texture,
            normal_texture,
            normal_scale: d.normal_scale.map_or(1.0, |v| v.get()),
            occlusion_texture,
            occlusion_strength: d.occlusion_strength.map_or(1.0, |v| v.get()),
            emissive_factor: d.emissive.map_or(Vec3::ZERO, vec3),
            emissive_strength: 1.0,
            emissive_texture,
            alpha_mode: match d.alpha_mode {
                None | Some(AlphaModeDesc::Opaque) => AlphaMode::Opaque,
                Some(AlphaModeDesc::Mask { cutoff }) => AlphaMode::Mask {
                    cutoff: cutoff.map_or(0.5, |v| v.get()),
                },
                Some(AlphaModeDesc::Blend) => AlphaMode::Blend,
            },
            double_sided: d.double_sided.unwrap_or(false),
            unlit: false,
            specular: Specular {
                ior: d.ior.map_or(defaults.specular.ior, |v| v.get()),
                factor: d.specular.map_or(defaults.specular.factor, |v| v.get()),
                color_factor: d
                    .specular_color
                    .map_or(defaults.specular.color_factor, vec3),
                ..defaults.specular
            },
            transmission: Transmission {
                factor: d
                    .transmission
                    .map_or(defaults.transmission.factor, |v| v.get()),
                ..defaults.transmission
            },
        })
    }

    fn texture(
        &mut self,
        d: &TextureDesc,
        color_space: ColorSpace,
    ) -> Result<TextureSlot, SceneError> {
        let position = locate::string_value(self.text, "path", &d.path);
        let path = self.base.join(&d.path);
        let texture = match self.textures.get(&(path.clone(), color_space)) {
            Some(&t) => t,
            None => {
                self.progress.begin(format!("decoding {}", d.path));
                let bytes = self.read(&d.path, "texture", position)?;
                let texture = decode_rgba8(&bytes, &d.path, color_space).map_err(|message| {
                    self.error(
                        position,
                        SceneErrorKind::BadImage {
                            image: format!("`{}`", path.display()),
                            message,
                        },
                    )
                })?;
                // A file read in both color spaces is one file and one unit of the count.
                if !self.textures.keys().any(|(p, _)| *p == path) {
                    self.scene.files.push(path.clone());
                    self.progress.finish_one();
                }
                self.scene.textures.push(texture);
                let index = self.scene.textures.len() - 1;
                self.textures.insert((path, color_space), index);
                index
            }
        };
        let sampler = d.sampler.as_ref().map_or_else(Sampler::default, sampler);
        Ok(TextureSlot {
            texture,
            uv_set: d.uv_set.map_or(0, |u| u.get()),
            transform: UvTransform::IDENTITY,
            sampler,
        })
    }

    fn environment(&self, d: &EnvironmentDesc) -> Result<Environment, SceneError> {
        Ok(match d {
            EnvironmentDesc::Sky {
                turbidity,
                ground_albedo,
                intensity,
            } => {
                let sky = Sky::default();
                Environment::Sky(Sky {
                    turbidity: turbidity.map_or(sky.turbidity, |v| v.get()),
                    ground_albedo: ground_albedo.map_or(sky.ground_albedo, vec3),
                    intensity: intensity.map_or(sky.intensity, |v| v.get()),
                })
            }
            EnvironmentDesc::Hdr {
                path,
                intensity,
                rotation_degrees,
                prefilter_samples,
            } => {
                let position = locate::string_value(self.text, "path", path);
                self.progress.begin(format!("decoding {path}"));
                let bytes = self.read(path, "environment map", position)?;
                let full = self.base.join(path);
                let (width, height, rgb) = decode_hdr(&bytes).map_err(|message| {
                    self.error(
                        position,
                        SceneErrorKind::BadImage {
                            image: format!("`{}`", full.display()),
                            message,
                        },
                    )
                })?;
                self.progress.finish_one();
                Environment::Map(EnvironmentMap {
                    path: full,
                    width,
                    height,
                    rgb,
                    intensity: intensity.map_or(1.0, |v| v.get()),
                    rotation: rotation_degrees.map_or(0.0, |v| v.get()).to_radians(),
                    prefilter_samples: prefilter_samples
                        .as_ref()
                        .map_or(DEFAULT_PREFILTER_SAMPLES, |s| s.0),
                })
            }
        })
    }

    fn clouds(&self, d: &CloudsDesc) -> Result<CloudLayer, SceneError> {
        let c = CloudLayer {
            bottom: d.bottom.map_or(1500.0, |v| v.get()),
            top: d.top.map_or(4000.0, |v| v.get()),
            coverage: d.coverage.map_or(0.5, |v| v.get()),
            density: d.density.map_or(0.02, |v| v.get()),
            shape_scale: d.shape_scale.map_or(1.0 / 4000.0, |v| v.get()),
            detail_scale: d.detail_scale.map_or(1.0 / 500.0, |v| v.get()),
        };
        if c.top <= c.bottom {
            return Err(self.error(
                locate::key(self.text, "clouds"),
                SceneErrorKind::Invalid(format!(
                    "the cloud layer's top ({}) must be above its bottom ({})",
                    c.top, c.bottom
                )),
            ));
        }
        Ok(c)
    }

    /// The path of a file the scene refers to, which must exist.
    fn existing_file(
        &self,
        relative: &str,
        what: &str,
        position: Option<Position>,
    ) -> Result<PathBuf, SceneError> {
        let path = self.base.join(relative);
        match std::fs::metadata(&path) {
            Ok(m) if m.is_file() => Ok(path),
            Ok(_) => Err(self.error(
                position,
                SceneErrorKind::MissingFile {
                    what: what.to_string(),
                    path,
                    error: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file"),
                },
            )),
            Err(error) => Err(self.error(
                position,
                SceneErrorKind::MissingFile {
                    what: what.to_string(),
                    path,
                    error,
                },
            )),
        }
    }

    fn read(
        &self,
        relative: &str,
        what: &str,
        position: Option<Position>,
    ) -> Result<Vec<u8>, SceneError> {
        let path = self.existing_file(relative, what, position)?;
        std::fs::read(&path).map_err(|error| {
            self.error(
                position,
                SceneErrorKind::MissingFile {
                    what: what.to_string(),
                    path,
                    error,
                },
            )
        })
    }
}

fn shape_from(d: &ShapeDesc) -> Shape {
    match d {
        ShapeDesc::Plane { size, subdivisions } => Shape::Plane {
            size: size.map_or(Vec2::ONE, vec2),
            subdivisions: subdivisions.map_or(1, |s| s.get()),
        },
        ShapeDesc::Cube { size } => Shape::Cube {
            size: size.map_or(Vec3::ONE, vec3),
        },
        ShapeDesc::Sphere {
            radius,
            segments,
            rings,
        } => Shape::Sphere {
            radius: radius.map_or(0.5, |r| r.get()),
            segments: segments.map_or(32, |s| s.get()),
            rings: rings.map_or(16, |r| r.get()),
        },
        ShapeDesc::Terrain {
            size,
            resolution,
            height,
            octaves,
            seed,
            frequency,
        } => Shape::Terrain(TerrainParams {
            size: size.map_or(Vec2::splat(100.0), vec2),
            resolution: resolution.map_or(128, |r| r.get()),
            height: height.map_or(10.0, |h| h.get()),
            octaves: octaves.map_or(5, |o| o.get()),
            seed: seed.unwrap_or(0),
            frequency: frequency.map_or(4.0, |f| f.get()),
        }),
    }
}

fn shadow_settings(d: &ShadowsDesc) -> ShadowSettings {
    ShadowSettings {
        cascades: d.cascades.map(|v| v.get()),
        split_lambda: d.split_lambda.map(|v| v.get()),
        normal_bias: d.normal_bias.map(|v| v.get()),
        max_distance: d.max_distance.map(|v| v.get()),
    }
}

fn projection(d: &CameraDesc) -> Projection {
    match d {
        CameraDesc::Perspective {
            fov_y_degrees,
            near,
            far,
            aspect_ratio,
            reversed_z,
        } => Projection::Perspective {
            fov_y: fov_y_degrees.map_or(60.0, |v| v.get()).to_radians(),
            aspect_ratio: aspect_ratio.map(|v| v.get()),
            near: near.map_or(0.1, |v| v.get()),
            far: far.map(|v| v.get()),
            reversed_z: reversed_z.unwrap_or(true),
        },
        CameraDesc::Orthographic {
            xmag,
            ymag,
            near,
            far,
            reversed_z,
        } => Projection::Orthographic {
            xmag: xmag.map_or(5.0, |v| v.get()),
            ymag: ymag.map_or(5.0, |v| v.get()),
            near: near.map_or(0.0, |v| v.get()),
            far: far.map_or(1000.0, |v| v.get()),
            reversed_z: reversed_z.unwrap_or(true),
        },
    }
}

fn sampler(d: &SamplerDesc) -> Sampler {
    let s = Sampler::default();
    Sampler {
        wrap_u: d.wrap_u.unwrap_or(s.wrap_u),
        wrap_v: d.wrap_v.unwrap_or(s.wrap_v),
        mag_filter: d.mag_filter.unwrap_or(s.mag_filter),
        min_filter: d.min_filter.unwrap_or(s.min_filter),
        mipmap_filter: match d.mipmaps {
            None => s.mipmap_filter,
            Some(MipmapDesc::Off) => None,
            Some(MipmapDesc::Nearest) => Some(Filter::Nearest),
            Some(MipmapDesc::Linear) => Some(Filter::Linear),
        },
    }
}

fn fog(d: &FogDesc) -> Fog {
    Fog {
        density: d.density.map_or(0.02, |v| v.get()),
        height_falloff: d.height_falloff.map_or(0.05, |v| v.get()),
        base_height: d.base_height.map_or(0.0, |v| v.get()),
        albedo: d.albedo.map_or(Vec3::splat(0.9), vec3),
    }
}
