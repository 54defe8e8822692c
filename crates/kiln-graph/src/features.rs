//! Scene features and the `when:` conditions over them. A pass whose condition is false for
//! the scene is culled at compile time.

use serde::Serialize;
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum SceneFeature {
    LocalLights,
    Sun,
    SunShadows,
    Clouds,
    Fog,
    Transparency,
    EnvironmentMap,
    /// A drawn mesh is skinned or morphed.
    Skinning,
}

impl SceneFeature {
    pub const ALL: [SceneFeature; 8] = [
        SceneFeature::LocalLights,
        SceneFeature::Sun,
        SceneFeature::SunShadows,
        SceneFeature::Clouds,
        SceneFeature::Fog,
        SceneFeature::Transparency,
        SceneFeature::EnvironmentMap,
        SceneFeature::Skinning,
    ];

    /// The name in graph files.
    pub fn name(self) -> &'static str {
        match self {
            SceneFeature::LocalLights => "LocalLights",
            SceneFeature::Sun => "Sun",
            SceneFeature::SunShadows => "SunShadows",
            SceneFeature::Clouds => "Clouds",
            SceneFeature::Fog => "Fog",
            SceneFeature::Transparency => "Transparency",
            SceneFeature::EnvironmentMap => "EnvironmentMap",
            SceneFeature::Skinning => "Skinning",
        }
    }

    /// The name on the command line: `local_lights`.
    pub fn cli_name(self) -> String {
        let mut out = String::new();
        for (i, c) in self.name().chars().enumerate() {
            if c.is_uppercase() && i > 0 {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        }
        out
    }

    pub fn from_name(name: &str) -> Option<SceneFeature> {
        Self::ALL
            .into_iter()
            .find(|f| f.name() == name || f.cli_name() == name)
    }

    /// Why a pass needing this feature is culled: "scene has no local lights".
    pub fn absent_reason(self) -> &'static str {
        match self {
            SceneFeature::LocalLights => "scene has no local lights",
            SceneFeature::Sun => "scene has no sun",
            SceneFeature::SunShadows => "scene has no sun shadows",
            SceneFeature::Clouds => "scene has no clouds",
            SceneFeature::Fog => "scene has no fog",
            SceneFeature::Transparency => "scene has no transparent materials",
            SceneFeature::EnvironmentMap => "scene has no environment map",
            SceneFeature::Skinning => "scene has no skinned or morphed meshes",
        }
    }
}

/// The set of features a scene has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
pub struct SceneFeatures(u32);

impl SceneFeatures {
    pub fn none() -> Self {
        SceneFeatures(0)
    }

    pub fn all() -> Self {
        SceneFeature::ALL.into_iter().collect()
    }

    pub fn has(self, f: SceneFeature) -> bool {
        self.0 & (1 << f as u32) != 0
    }

    pub fn insert(&mut self, f: SceneFeature) {
        self.0 |= 1 << f as u32;
    }

    pub fn iter(self) -> impl Iterator<Item = SceneFeature> {
        SceneFeature::ALL.into_iter().filter(move |f| self.has(*f))
    }

    /// Parse `local_lights,sun_shadows`, `all` or `none`.
    pub fn parse_list(list: &str) -> Result<SceneFeatures, String> {
        match list.trim() {
            "all" => return Ok(Self::all()),
            "none" | "" => return Ok(Self::none()),
            _ => {}
        }
        let mut set = Self::none();
        for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            match SceneFeature::from_name(item) {
                Some(f) => set.insert(f),
                None => {
                    let names: Vec<String> =
                        SceneFeature::ALL.iter().map(|f| f.cli_name()).collect();
                    let hint =
                        crate::diagnostic::did_you_mean(item, names.iter().map(String::as_str))
                            .map(|h| format!("; {h}"))
                            .unwrap_or_default();
                    return Err(format!(
                        "unknown scene feature `{item}`{hint} (known: {}, or `all`/`none`)",
                        names.join(", ")
                    ));
                }
            }
        }
        Ok(set)
    }
}

impl FromIterator<SceneFeature> for SceneFeatures {
    fn from_iter<I: IntoIterator<Item = SceneFeature>>(iter: I) -> Self {
        let mut s = SceneFeatures::none();
        iter.into_iter().for_each(|f| s.insert(f));
        s
    }
}

impl fmt::Display for SceneFeatures {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<String> = self.iter().map(|x| x.cli_name()).collect();
        if names.is_empty() {
            write!(f, "none")
        } else {
            write!(f, "{}", names.join(", "))
        }
    }
}

/// A `when:` condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Condition {
    Has(SceneFeature),
    All(Vec<Condition>),
    Any(Vec<Condition>),
    Not(Box<Condition>),
}

impl Condition {
    pub fn holds(&self, features: SceneFeatures) -> bool {
        match self {
            Condition::Has(f) => features.has(*f),
            Condition::All(cs) => cs.iter().all(|c| c.holds(features)),
            Condition::Any(cs) => cs.iter().any(|c| c.holds(features)),
            Condition::Not(c) => !c.holds(features),
        }
    }

    /// Why the condition is false, in words, for the culled-pass list.
    pub fn why_false(&self, features: SceneFeatures) -> String {
        match self {
            Condition::Has(f) => f.absent_reason().to_string(),
            Condition::All(cs) => cs
                .iter()
                .find(|c| !c.holds(features))
                .map(|c| c.why_false(features))
                .unwrap_or_default(),
            Condition::Any(_) | Condition::Not(_) => {
                format!("condition `{self}` is false for this scene")
            }
        }
    }
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |f: &mut fmt::Formatter<'_>, cs: &[Condition]| {
            let parts: Vec<String> = cs.iter().map(|c| c.to_string()).collect();
            write!(f, "[{}]", parts.join(", "))
        };
        match self {
            Condition::Has(x) => write!(f, "Has({})", x.name()),
            Condition::All(cs) => {
                write!(f, "All(")?;
                list(f, cs)?;
                write!(f, ")")
            }
            Condition::Any(cs) => {
                write!(f, "Any(")?;
                list(f, cs)?;
                write!(f, ")")
            }
            Condition::Not(c) => write!(f, "Not({c})"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditions_evaluate_and_explain() {
        let f: SceneFeatures = [SceneFeature::Sun].into_iter().collect();
        let c = Condition::All(vec![
            Condition::Has(SceneFeature::Sun),
            Condition::Has(SceneFeature::LocalLights),
        ]);
        assert!(!c.holds(f));
        assert_eq!(c.why_false(f), "scene has no local lights");
        assert!(Condition::Not(Box::new(Condition::Has(SceneFeature::Fog))).holds(f));
        assert!(
            Condition::Any(vec![
                Condition::Has(SceneFeature::Fog),
                Condition::Has(SceneFeature::Sun)
            ])
            .holds(f)
        );
    }

    #[test]
    fn feature_lists_parse() {
        let f = SceneFeatures::parse_list("local_lights, SunShadows").unwrap();
        assert!(
            f.has(SceneFeature::LocalLights)
                && f.has(SceneFeature::SunShadows)
                && !f.has(SceneFeature::Fog)
        );
        assert!(
            SceneFeatures::parse_list("local_light")
                .unwrap_err()
                .contains("did you mean `local_lights`")
        );
        assert_eq!(
            SceneFeatures::parse_list("none").unwrap(),
            SceneFeatures::none()
        );
    }
}
