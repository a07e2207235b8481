//! Bounding boxes and the view frustum, for culling.

use glam::{Mat4, Vec3, Vec4};

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The smallest corner.
    pub min: Vec3,
    /// The largest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The box around the finite points (`None` when there are none).
    pub fn of_points(points: &[Vec3]) -> Option<Aabb> {
        let mut finite = points.iter().copied().filter(|p| p.is_finite());
        let first = finite.next()?;
        Some(finite.fold(Aabb { min: first, max: first }, |b, p| Aabb { min: b.min.min(p), max: b.max.max(p) }))
    }

    /// The smallest box holding both boxes.
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// The centre.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The eight corners.
    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }

    /// The box around this box's corners mapped by `m` (`None` when the result is not finite).
    pub fn transformed(&self, m: Mat4) -> Option<Aabb> {
        let corners = self.corners().map(|c| m.transform_point3(c));
        let b = Aabb::of_points(&corners)?;
        (corners.iter().all(|c| c.is_finite())).then_some(b)
    }

    /// The distance from `p` to the box (0 inside).
    pub fn distance_to(&self, p: Vec3) -> f32 {
        (self.min - p).max(p - self.max).max(Vec3::ZERO).length()
    }
}

/// The six planes of a view frustum, each `(n, d)` with `n·p + d ≥ 0` inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frustum {
    planes: [Vec4; 6],
}

impl Frustum {
    /// The frustum of a world-to-clip matrix with depth in [0, 1] (wgpu's convention), by the
    /// Gribb–Hartmann plane extraction.
    pub fn from_view_projection(m: Mat4) -> Frustum {
        let (r0, r1, r2, r3) = (m.row(0), m.row(1), m.row(2), m.row(3));
        Frustum { planes: [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2] }
    }

    /// False only when the box lies entirely outside one plane (a conservative test: a box
    /// near a frustum corner may be kept though it is outside).
    pub fn intersects(&self, b: &Aabb) -> bool {
        self.planes.iter().all(|p| {
            let n = p.truncate();
            let farthest = Vec3::select(n.cmpge(Vec3::ZERO), b.max, b.min);
            n.dot(farthest) + p.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frustum_keeps_boxes_in_view_and_drops_those_behind_or_beside() {
        let cam = material::Camera::default(); // eye (0, 0, 5) looking at the origin
        let f = Frustum::from_view_projection(cam.view_projection(1.0));
        let unit = |c: Vec3| Aabb { min: c - 0.5, max: c + 0.5 };
        assert!(f.intersects(&unit(Vec3::ZERO)));
        assert!(!f.intersects(&unit(Vec3::new(0.0, 0.0, 10.0))), "behind the eye");
        assert!(!f.intersects(&unit(Vec3::new(20.0, 0.0, 0.0))), "far to the right");
        assert!(!f.intersects(&unit(Vec3::new(0.0, 0.0, -200.0))), "past the far plane");
        assert!(f.intersects(&Aabb { min: Vec3::new(-100.0, -0.1, -0.1), max: Vec3::new(100.0, 0.1, 0.1) }));
    }

    #[test]
    fn distance_to_box() {
        let b = Aabb { min: Vec3::ZERO, max: Vec3::ONE };
        assert_eq!(b.distance_to(Vec3::splat(0.5)), 0.0);
        assert!((b.distance_to(Vec3::new(4.0, 0.5, 0.5)) - 3.0).abs() < 1e-6);
        assert!((b.distance_to(Vec3::new(4.0, 5.0, 0.5)) - 5.0).abs() < 1e-6);
    }
}
