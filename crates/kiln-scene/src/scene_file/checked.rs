//! Number types for scene files that check their range while the file is read, so a bad
//! value is reported at its own line and column.

use crate::environment::{MAX_PREFILTER_SAMPLES, PREFILTERED_LEVELS};
use serde::de::{self, Deserialize, Deserializer};

/// Starts the message of every non-finite number error; the loader uses it to classify the
/// error.
pub const NOT_FINITE: &str = "not a finite number";

fn finite_f32<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
    // Read as f64 so that a literal beyond f32's range is caught as infinite below.
    let v = f64::deserialize(d)? as f32;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(de::Error::custom(format!(
            "{NOT_FINITE}: {v} (numbers in scene files must be finite)"
        )))
    }
}

macro_rules! checked_f32 {
    ($(#[$doc:meta])* $name:ident, $ok:expr, $expected:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name(pub f32);

        impl $name {
            pub fn get(self) -> f32 {
                self.0
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let v = finite_f32(d)?;
                let ok: fn(f32) -> bool = $ok;
                if ok(v) {
                    Ok($name(v))
                } else {
                    Err(de::Error::custom(format!(
                        concat!("expected ", $expected, ", found {}"),
                        v
                    )))
                }
            }
        }
    };
}

checked_f32!(
    /// Any finite number.
    Finite,
    |_| true,
    "a finite number"
);
checked_f32!(
    /// Greater than zero.
    Positive,
    |v| v > 0.0,
    "a number greater than 0"
);
checked_f32!(
    /// Zero or more.
    NonNegative,
    |v| v >= 0.0,
    "a number of at least 0"
);
checked_f32!(
    /// From 0 to 1.
    Fraction,
    |v| (0.0..=1.0).contains(&v),
    "a number from 0 to 1"
);

checked_f32!(
    /// An index of refraction: at least 1, or 0 (glTF's reflectance of 1 at normal
    /// incidence).
    IndexOfRefraction,
    |v| v == 0.0 || v >= 1.0,
    "an index of refraction: 0 or a number of at least 1"
);

/// An integer from `MIN` to `MAX`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ranged<const MIN: u32, const MAX: u32>(pub u32);

impl<const MIN: u32, const MAX: u32> Ranged<MIN, MAX> {
    pub fn get(self) -> u32 {
        self.0
    }
}

impl<'de, const MIN: u32, const MAX: u32> Deserialize<'de> for Ranged<MIN, MAX> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = u64::deserialize(d)?;
        if (MIN as u64..=MAX as u64).contains(&v) {
            Ok(Ranged(v as u32))
        } else {
            Err(de::Error::custom(format!(
                "expected an integer from {MIN} to {MAX}, found {v}"
            )))
        }
    }
}

/// An environment map's GGX samples per texel: one count for every prefiltered level
/// (`48`), or one per level, finest first (`(16, 32, 48, 48, 48)`); each from 1 to
/// `MAX_PREFILTER_SAMPLES`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PrefilterSamples(pub [u32; PREFILTERED_LEVELS]);

impl<'de> Deserialize<'de> for PrefilterSamples {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Counts;
        fn count<E: de::Error>(v: u64) -> Result<u32, E> {
            if (1..=u64::from(MAX_PREFILTER_SAMPLES)).contains(&v) {
                Ok(v as u32)
            } else {
                Err(E::custom(format!(
                    "expected a sample count from 1 to {MAX_PREFILTER_SAMPLES}, found {v}"
                )))
            }
        }
        impl<'de> de::Visitor<'de> for Counts {
            type Value = PrefilterSamples;

            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(
                    f,
                    "a sample count from 1 to {MAX_PREFILTER_SAMPLES}, or a tuple of \
                     {PREFILTERED_LEVELS} of them (one per prefiltered level)"
                )
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<PrefilterSamples, E> {
                Ok(PrefilterSamples([count(v)?; PREFILTERED_LEVELS]))
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<PrefilterSamples, E> {
                match u64::try_from(v) {
                    Ok(v) => self.visit_u64(v),
                    Err(_) => Err(E::custom(format!(
                        "expected a sample count from 1 to {MAX_PREFILTER_SAMPLES}, found {v}"
                    ))),
                }
            }

            fn visit_seq<A: de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<PrefilterSamples, A::Error> {
                let mut counts = [0; PREFILTERED_LEVELS];
                for (i, slot) in counts.iter_mut().enumerate() {
                    let v: u64 = seq
                        .next_element()?
                        .ok_or_else(|| de::Error::invalid_length(i, &self))?;
                    *slot = count(v)?;
                }
                if seq.next_element::<de::IgnoredAny>()?.is_some() {
                    return Err(de::Error::invalid_length(PREFILTERED_LEVELS + 1, &self));
                }
                Ok(PrefilterSamples(counts))
            }
        }
        d.deserialize_any(Counts)
    }
}

pub fn vec2(v: [Positive; 2]) -> glam::Vec2 {
    glam::Vec2::new(v[0].0, v[1].0)
}

pub fn vec3<T: Copy + Into<f32>>(v: [T; 3]) -> glam::Vec3 {
    glam::Vec3::new(v[0].into(), v[1].into(), v[2].into())
}

macro_rules! into_f32 {
    ($($t:ident),*) => {$(
        impl From<$t> for f32 {
            fn from(v: $t) -> f32 {
                v.0
            }
        }
    )*};
}
into_f32!(Finite, Positive, NonNegative, Fraction, IndexOfRefraction);
