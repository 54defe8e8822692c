//! The cloud layer's extinction field in f64, as `shaders/common/clouds.wgsl` defines it
//! over the noise of [`super::noise`]: a height gradient inside the layer times the
//! Perlin–Worley shape (carved by Worley fBm), remapped by the coverage, then eroded by the
//! detail noise, times the scene's density.

use super::noise::{erosion_channel, remap, shape_channels};
use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudField {
    /// Altitude of the base and of the tops, metres.
    pub bottom: f64,
    pub top: f64,
    /// 0 to 1; 0 is no clouds at all.
    pub coverage: f64,
    /// Extinction inside a cloud, per metre.
    pub density: f64,
    /// Noise tiles per metre of the shape and of the erosion detail.
    pub shape_scale: f64,
    pub detail_scale: f64,
    /// How much of the shape the detail noise erodes, 0 to 1 (the cloud pass's `erosion`).
    pub erosion: f64,
}

impl CloudField {
    /// The scene's layer with the cloud pass's erosion strength.
    pub fn of_scene(layer: &kiln_scene::volumes::CloudLayer, erosion: f64) -> CloudField {
        CloudField {
            bottom: f64::from(layer.bottom),
            top: f64::from(layer.top),
            coverage: f64::from(layer.coverage),
            density: f64::from(layer.density),
            shape_scale: f64::from(layer.shape_scale),
            detail_scale: f64::from(layer.detail_scale),
            erosion,
        }
    }

    /// 4h(1 − h) at the height fraction h inside the layer: 0 at the base and the tops, 1
    /// half way; 0 outside.
    pub fn height_gradient(&self, y: f64) -> f64 {
        let h = (y - self.bottom) / (self.top - self.bottom);
        if h <= 0.0 || h >= 1.0 {
            return 0.0;
        }
        4.0 * h * (1.0 - h)
    }

    /// Extinction per metre at `p`.
    pub fn extinction(&self, p: DVec3) -> f64 {
        if self.coverage <= 0.0 || self.density <= 0.0 {
            return 0.0;
        }
        let gradient = self.height_gradient(p.y);
        if gradient == 0.0 {
            return 0.0;
        }
        let [perlin_worley, cells] = shape_channels(p * self.shape_scale);
        let shape = remap(perlin_worley, cells - 1.0, 1.0, 0.0, 1.0).clamp(0.0, 1.0) * gradient;
        let base = remap(shape, 1.0 - self.coverage, 1.0, 0.0, 1.0).clamp(0.0, 1.0);
        if base == 0.0 {
            return 0.0;
        }
        let eroded = self.erosion * erosion_channel(p * self.detail_scale);
        self.density * remap(base, eroded, 1.0, 0.0, 1.0).clamp(0.0, 1.0)
    }

    /// The distances along the unit ray from `origin` where it is inside the layer's slab,
    /// from 0 on; `None` when it never is.
    pub fn slab(&self, origin: DVec3, dir: DVec3) -> Option<(f64, f64)> {
        if dir.y.abs() < 1e-12 {
            let inside = origin.y > self.bottom && origin.y < self.top;
            return inside.then_some((0.0, f64::INFINITY));
        }
        let a = (self.bottom - origin.y) / dir.y;
        let b = (self.top - origin.y) / dir.y;
        let (near, far) = (a.min(b).max(0.0), a.max(b));
        (far > near).then_some((near, far))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(coverage: f64) -> CloudField {
        CloudField {
            bottom: 1500.0,
            top: 4000.0,
            coverage,
            density: 0.02,
            shape_scale: 1.0 / 4000.0,
            detail_scale: 1.0 / 500.0,
            erosion: 0.3,
        }
    }

    fn samples() -> impl Iterator<Item = DVec3> {
        (0..3000).map(|k| {
            let k = k as f64;
            DVec3::new(
                (k * 618.034) % 20000.0,
                1500.0 + (k * 0.414_214) % 1.0 * 2500.0,
                (k * 732.051) % 20000.0,
            )
        })
    }

    #[test]
    fn coverage_zero_is_empty_and_more_coverage_is_denser() {
        assert!(samples().all(|p| field(0.0).extinction(p) == 0.0));
        let mean = |c: f64| samples().map(|p| field(c).extinction(p)).sum::<f64>() / 3000.0;
        let (low, mid, full) = (mean(0.2), mean(0.5), mean(1.0));
        assert!(0.0 < low && low < mid && mid < full, "{low} {mid} {full}");
        assert!(samples().all(|p| field(1.0).extinction(p) <= 0.02));
    }

    #[test]
    fn the_slab_is_entered_from_below_inside_and_above() {
        let f = field(0.5);
        let up = DVec3::new(0.0, 0.5, -0.5f64.sqrt() * 1.5f64.sqrt()).normalize();
        let (n, x) = f.slab(DVec3::ZERO, up).unwrap();
        assert!(((DVec3::ZERO + up * n).y - 1500.0).abs() < 1e-9);
        assert!(((DVec3::ZERO + up * x).y - 4000.0).abs() < 1e-9);
        assert_eq!(
            f.slab(DVec3::new(0.0, 2000.0, 0.0), DVec3::X),
            Some((0.0, f64::INFINITY))
        );
        assert_eq!(f.slab(DVec3::new(0.0, 5000.0, 0.0), up), None);
        let (n, _) = f.slab(DVec3::new(0.0, 5000.0, 0.0), -up).unwrap();
        assert!(n > 0.0);
    }
}
