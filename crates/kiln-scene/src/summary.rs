//! What a scene holds, in numbers: for `kiln scene` and for tests.

use crate::aabb::Aabb;
use crate::environment::Environment;
use crate::light::LightKind;
use crate::scene::Scene;
use serde::Serialize;
use std::fmt::Write;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LightCounts {
    pub directional: usize,
    pub point: usize,
    pub spot: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CameraCounts {
    pub perspective: usize,
    pub orthographic: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BoundsSummary {
    pub min: [f32; 3],
    pub max: [f32; 3],
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneSummary {
    pub file: String,
    pub entities: usize,
    /// Distinct meshes; an entity drawing a mesh is an instance of it.
    pub meshes: usize,
    pub primitives: usize,
    pub mesh_instances: usize,
    /// Over distinct meshes, not instances.
    pub vertices: usize,
    pub triangles: usize,
    pub materials: usize,
    pub textures: usize,
    /// Decoded texture bytes (RGBA8).
    pub texture_bytes: usize,
    pub lights: LightCounts,
    pub cameras: CameraCounts,
    /// "sky", "map WIDTHxHEIGHT" or "none".
    pub environment: String,
    pub clouds: bool,
    pub fog: bool,
    /// World-space box around every mesh instance; `None` when nothing is drawn.
    pub bounds: Option<BoundsSummary>,
    /// Command-line names: `local_lights`, `sun`...
    pub features: Vec<String>,
    pub warnings: Vec<String>,
}

impl SceneSummary {
    pub fn of(scene: &Scene) -> SceneSummary {
        let primitives = || scene.meshes.iter().flat_map(|m| &m.primitives);
        let count_lights =
            |f: fn(&LightKind) -> bool| scene.lights.iter().filter(|l| f(&l.kind)).count();
        let perspective = scene
            .cameras
            .iter()
            .filter(|c| c.projection.kind_name() == "perspective")
            .count();
        SceneSummary {
            file: scene.source.display().to_string(),
            entities: scene.entities.len(),
            meshes: scene.meshes.len(),
            primitives: primitives().count(),
            mesh_instances: scene.mesh_instances(),
            vertices: primitives().map(|p| p.vertex_count()).sum(),
            triangles: primitives().map(|p| p.triangle_count()).sum(),
            materials: scene.materials.len(),
            textures: scene.textures.len(),
            texture_bytes: scene.textures.iter().map(|t| t.rgba8.len()).sum(),
            lights: LightCounts {
                directional: count_lights(|k| matches!(k, LightKind::Directional { .. })),
                point: count_lights(|k| matches!(k, LightKind::Point { .. })),
                spot: count_lights(|k| matches!(k, LightKind::Spot { .. })),
            },
            cameras: CameraCounts {
                perspective,
                orthographic: scene.cameras.len() - perspective,
            },
            environment: match &scene.environment {
                None => "none".to_string(),
                Some(Environment::Sky(_)) => "sky".to_string(),
                Some(Environment::Map(m)) => format!("map {}x{}", m.width, m.height),
            },
            clouds: scene.clouds.is_some(),
            fog: scene.fog.is_some(),
            bounds: scene.world_bounds().map(|Aabb { min, max }| BoundsSummary {
                min: min.to_array(),
                max: max.to_array(),
            }),
            features: scene.features().iter().map(|f| f.cli_name()).collect(),
            warnings: scene.warnings.iter().map(|w| w.to_string()).collect(),
        }
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary is plain data")
    }

    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = self.write_text(&mut s);
        s
    }

    fn write_text(&self, s: &mut String) -> std::fmt::Result {
        let l = &self.lights;
        let c = &self.cameras;
        writeln!(s, "scene `{}`", self.file)?;
        writeln!(s, "  entities     {}", self.entities)?;
        writeln!(
            s,
            "  meshes       {} ({} primitives, {} instances)",
            self.meshes, self.primitives, self.mesh_instances
        )?;
        writeln!(s, "  vertices     {}", self.vertices)?;
        writeln!(s, "  triangles    {}", self.triangles)?;
        writeln!(s, "  materials    {}", self.materials)?;
        writeln!(
            s,
            "  textures     {} ({} decoded)",
            self.textures,
            byte_size(self.texture_bytes)
        )?;
        writeln!(
            s,
            "  lights       {} ({} directional, {} point, {} spot)",
            l.directional + l.point + l.spot,
            l.directional,
            l.point,
            l.spot
        )?;
        writeln!(
            s,
            "  cameras      {} ({} perspective, {} orthographic)",
            c.perspective + c.orthographic,
            c.perspective,
            c.orthographic
        )?;
        writeln!(s, "  environment  {}", self.environment)?;
        let volumes: Vec<&str> = [("clouds", self.clouds), ("fog", self.fog)]
            .into_iter()
            .filter_map(|(n, on)| on.then_some(n))
            .collect();
        writeln!(
            s,
            "  volumes      {}",
            if volumes.is_empty() {
                "none".to_string()
            } else {
                volumes.join(", ")
            }
        )?;
        match &self.bounds {
            Some(b) => {
                let [lo, hi] = [b.min, b.max].map(|v| v.map(coordinate).join(", "));
                writeln!(s, "  bounds       ({lo}) .. ({hi})")?
            }
            None => writeln!(s, "  bounds       none (nothing is drawn)")?,
        }
        writeln!(
            s,
            "  features     {}",
            if self.features.is_empty() {
                "none".to_string()
            } else {
                self.features.join(", ")
            }
        )?;
        writeln!(s, "  warnings     {}", self.warnings.len())?;
        for w in &self.warnings {
            writeln!(s, "    warning: {w}")?;
        }
        Ok(())
    }
}

fn byte_size(bytes: usize) -> String {
    const KIB: f64 = 1024.0;
    let b = bytes as f64;
    if b < KIB * KIB {
        format!("{:.1} KiB", b / KIB)
    } else {
        format!("{:.1} MiB", b / (KIB * KIB))
    }
}

/// Three decimals, without the "-0.000" that tiny negative values would print.
fn coordinate(x: f32) -> String {
    let text = format!("{x:.3}");
    if text == "-0.000" {
        "0.000".to_string()
    } else {
        text
    }
}
