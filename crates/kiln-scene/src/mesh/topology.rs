//! Triangle strips and fans become triangle lists: wgpu has no fan topology, and one list
//! per primitive keeps every consumer simple.

/// How the indices of a primitive form triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topology {
    TriangleList,
    TriangleStrip,
    TriangleFan,
}

/// Triangle-list indices for `indices` read as `topology`. The winding follows the glTF
/// specification (section 3.7.2.1), so front faces stay front faces. A list is kept as given
/// (its trailing indices that make no whole triangle are dropped). From strips and fans,
/// triangles that repeat a vertex are dropped: strips use them to stitch runs together.
pub fn to_triangle_list(topology: Topology, indices: &[u32]) -> Vec<u32> {
    let corners = indices.len().saturating_sub(2);
    match topology {
        Topology::TriangleList => indices[..indices.len() / 3 * 3].to_vec(),
        Topology::TriangleStrip => proper_triangles((0..corners).map(|i| {
            // Odd triangles swap their last two vertices to keep the winding.
            let (b, c) = if i % 2 == 0 {
                (i + 1, i + 2)
            } else {
                (i + 2, i + 1)
            };
            [indices[i], indices[b], indices[c]]
        })),
        Topology::TriangleFan => {
            proper_triangles((0..corners).map(|i| [indices[i + 1], indices[i + 2], indices[0]]))
        }
    }
}

fn proper_triangles(triangles: impl Iterator<Item = [u32; 3]>) -> Vec<u32> {
    triangles
        .filter(|[a, b, c]| a != b && b != c && a != c)
        .flatten()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    /// Signed area of a 2D triangle: positive when counter-clockwise.
    fn winding(p: &[Vec2], t: &[u32]) -> f32 {
        let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
        (b - a).perp_dot(c - a)
    }

    #[test]
    fn strip_keeps_counter_clockwise_winding() {
        // A zig-zag strip along +x: 0 below, 1 above, 2 below...
        let p: Vec<Vec2> = (0..6)
            .map(|i| Vec2::new(i as f32 * 0.5, if i % 2 == 0 { 0.0 } else { 1.0 }))
            .collect();
        let list = to_triangle_list(Topology::TriangleStrip, &[0, 1, 2, 3, 4, 5]);
        assert_eq!(list, [0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4]);
        for t in list.chunks(3) {
            assert!(winding(&p, t) < 0.0 || winding(&p, t) > 0.0);
        }
        let first = winding(&p, &list[0..3]).signum();
        assert!(list.chunks(3).all(|t| winding(&p, t).signum() == first));
    }

    #[test]
    fn fan_shares_the_first_vertex() {
        let list = to_triangle_list(Topology::TriangleFan, &[0, 1, 2, 3, 4]);
        assert_eq!(list, [1, 2, 0, 2, 3, 0, 3, 4, 0]);
    }

    #[test]
    fn degenerate_stitches_and_short_inputs_drop() {
        // Two strips joined by repeating 3 and 4.
        let list = to_triangle_list(Topology::TriangleStrip, &[0, 1, 2, 3, 3, 4, 4, 5, 6, 7]);
        assert!(
            list.chunks(3)
                .all(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        );
        assert_eq!(list.len() / 3, 4);
        assert!(to_triangle_list(Topology::TriangleStrip, &[0, 1]).is_empty());
        assert!(to_triangle_list(Topology::TriangleFan, &[]).is_empty());
        assert_eq!(
            to_triangle_list(Topology::TriangleList, &[0, 1, 2, 3]),
            [0, 1, 2]
        );
    }
}
