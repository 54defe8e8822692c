//! The scene features that decide which passes of a graph run (`when:` conditions).

use crate::environment::Environment;
use crate::light::LightKind;
use crate::scene::Scene;
use kiln_graph::{SceneFeature, SceneFeatures};

impl Scene {
    /// What the scene needs of a render graph:
    /// - `LocalLights`: a point or spot light;
    /// - `Sun`: a directional light; `SunShadows`: one with shadows enabled;
    /// - `Clouds`, `Fog`: the volumes are present;
    /// - `Transparency`: a drawn primitive has a blended or transmissive material;
    /// - `EnvironmentMap`: the environment is an HDR map (not the analytic sky);
    /// - `Skinning`: a drawn mesh is skinned or has morph targets, so it is posed before it
    ///   is drawn.
    pub fn features(&self) -> SceneFeatures {
        let mut f = SceneFeatures::none();
        for light in &self.lights {
            match light.kind {
                LightKind::Point { .. } | LightKind::Spot { .. } => {
                    f.insert(SceneFeature::LocalLights)
                }
                LightKind::Directional { shadows } => {
                    f.insert(SceneFeature::Sun);
                    if shadows.is_some() {
                        f.insert(SceneFeature::SunShadows);
                    }
                }
            }
        }
        if self.clouds.is_some() {
            f.insert(SceneFeature::Clouds);
        }
        if self.fog.is_some() {
            f.insert(SceneFeature::Fog);
        }
        if self.used_materials().any(|m| m.drawn_blended()) {
            f.insert(SceneFeature::Transparency);
        }
        if matches!(self.environment, Some(Environment::Map(_))) {
            f.insert(SceneFeature::EnvironmentMap);
        }
        if (0..self.entities.len()).any(|e| self.is_deformed(e)) {
            f.insert(SceneFeature::Skinning);
        }
        f
    }
}
