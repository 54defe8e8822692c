//! The watertight ray-triangle test of Woop, Benthin and Wald (2013, "Watertight
//! Ray/Triangle Intersection", JCGT 2(1)), in f64. The ray is sheared so that it runs along
//! +Z through the origin; the edge functions are then 2D and evaluated identically for the
//! two triangles that share an edge, so a ray through an edge or a vertex hits at least one
//! of them: no ray slips between the triangles of a plane, at any angle.

use glam::DVec3;

/// A ray's precomputed shear: its dominant axis and the shear constants.
#[derive(Clone, Copy, Debug)]
pub struct ShearedRay {
    pub origin: DVec3,
    kx: usize,
    ky: usize,
    kz: usize,
    sx: f64,
    sy: f64,
    sz: f64,
}

impl ShearedRay {
    /// `direction` need not be unit length; distances come out in its units.
    pub fn new(origin: DVec3, direction: DVec3) -> ShearedRay {
        let abs = direction.abs();
        let kz = if abs.x >= abs.y && abs.x >= abs.z {
            0
        } else if abs.y >= abs.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        // Keep the winding: a negative dominant component mirrors the frame.
        if direction[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        ShearedRay {
            origin,
            kx,
            ky,
            kz,
            sx: direction[kx] / direction[kz],
            sy: direction[ky] / direction[kz],
            sz: 1.0 / direction[kz],
        }
    }

    /// The distance to the triangle (a, b, c), when it is in (t_min, t_max). `Some((t,
    /// front))`: `front` is whether the ray meets the counter-clockwise (front) side.
    pub fn hit(&self, [a, b, c]: [DVec3; 3], t_min: f64, t_max: f64) -> Option<(f64, bool)> {
        let (a, b, c) = (a - self.origin, b - self.origin, c - self.origin);
        let shear = |p: DVec3| {
            (
                p[self.kx] - self.sx * p[self.kz],
                p[self.ky] - self.sy * p[self.kz],
            )
        };
        let (ax, ay) = shear(a);
        let (bx, by) = shear(b);
        let (cx, cy) = shear(c);
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let t_scaled =
            u * (self.sz * a[self.kz]) + v * (self.sz * b[self.kz]) + w * (self.sz * c[self.kz]);
        let t = t_scaled / det;
        if !(t > t_min && t < t_max) {
            return None;
        }
        // The edge functions' sum has the sign of -(normal · direction) for the
        // counter-clockwise normal: positive when the ray meets the front.
        Some((t, det > 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_meets_the_front_and_back_of_a_triangle_at_its_distance() {
        let tri = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let down = ShearedRay::new(DVec3::new(0.2, 0.2, 3.0), DVec3::new(0.0, 0.0, -2.0));
        assert_eq!(down.hit(tri, 0.0, f64::INFINITY), Some((1.5, true)));
        let up = ShearedRay::new(DVec3::new(0.2, 0.2, -3.0), DVec3::Z);
        assert_eq!(up.hit(tri, 0.0, f64::INFINITY), Some((3.0, false)));
        assert_eq!(up.hit(tri, 0.0, 2.9), None);
        let beside = ShearedRay::new(DVec3::new(0.8, 0.8, 3.0), DVec3::NEG_Z);
        assert_eq!(beside.hit(tri, 0.0, f64::INFINITY), None);
    }

    #[test]
    fn rays_through_a_shared_edge_or_vertex_hit_at_least_one_triangle() {
        // A fan of six triangles around the origin in the z = 0 plane, and rays from many
        // slanted directions through its center and through points on its spokes.
        let spoke = |k: u32| {
            let a = f64::from(k) * std::f64::consts::TAU / 6.0 + 0.1;
            DVec3::new(a.cos(), a.sin(), 0.0)
        };
        let fan: Vec<[DVec3; 3]> = (0..6)
            .map(|i| [DVec3::ZERO, spoke(i), spoke(i + 1)])
            .collect();
        for s in 0..600u32 {
            let f = f64::from(s);
            let target = match s % 3 {
                0 => DVec3::ZERO,
                _ => spoke(s % 6) * (0.05 + 0.9 * (f * 0.13).sin().abs()),
            };
            let origin = DVec3::new((f * 0.37).sin() * 5.0, (f * 0.91).cos() * 5.0, 0.3 + f);
            let ray = ShearedRay::new(origin, target - origin);
            let hits = fan
                .iter()
                .filter(|t| ray.hit(**t, 0.0, f64::INFINITY).is_some())
                .count();
            assert!(hits >= 1, "ray {s} slipped through the fan");
        }
    }
}
