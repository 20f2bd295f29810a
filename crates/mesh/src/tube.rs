//! A closed tube swept along a polyline, each segment a cylinder of its own radius.
//!
//! Consecutive segments meet in their mitre plane (the plane that bisects the turn),
//! where both cylinders cut the same ellipse: the rings there are shared, so the
//! surface has no gap or crack at a turn and its shading is smooth across it. The
//! ring around each segment is carried to the next by the rotation between their
//! directions (parallel transport), so the tube does not twist.
//!
//! - Where the radius changes by at most [`STEP_RATIO`], the shared ring takes the
//!   mean of the two radii, a taper: a radius that shrinks linearly along the path
//!   (the paper's branches) keeps every segment's middle cross-section at its radius.
//!   A larger change is a flat annulus in the mitre plane between two rings.
//! - A turn sharper than [`MAX_MITRE_TURN_DEG`] would stretch the mitre ellipse
//!   without bound: the tube is closed there and a new one starts, with a ball of the
//!   larger radius over the joint.
//!   The two discs there share their centre, and the second tube turns by half a
//!   side so that no other vertex of theirs meets.
//! - Both ends are closed by flat discs.

use std::f32::consts::TAU;
use std::ops::Range;

use glam::{Quat, Vec3};

use crate::error::{at_least, positive};
use crate::{Mesh, MeshError, Vertex};

/// The sharpest turn joined by a mitre, in degrees (the ellipse is then at most
/// sqrt(2) times the radius across).
pub const MAX_MITRE_TURN_DEG: f32 = 90.0;
/// The largest ratio of two neighbouring radii that is joined by a taper.
pub const STEP_RATIO: f32 = 1.5;
/// The most sides a tube may have.
pub const MAX_SIDES: u32 = 256;

/// A tube and which of its triangles belong to which segment.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tube {
    pub mesh: Mesh,
    /// Segment i's triangles (`mesh.triangle(t)` for t in `pieces[i]`): its side, the
    /// caps of its ends that close the tube, and the annulus or ball at its start.
    pub pieces: Vec<Range<usize>>,
}

/// The tube along `points` (at least two), with `radii[i]` the radius of the segment
/// from `points[i]` to `points[i + 1]` and `sides` (3 to [`MAX_SIDES`]) vertices
/// around. Errors: too few points or sides, a radius that is not positive, a segment
/// of zero length, or a number that is not finite.
pub fn tube(points: &[Vec3], radii: &[f32], sides: u32) -> Result<Tube, MeshError> {
    at_least("points", 2, points.len().try_into().unwrap_or(u32::MAX))?;
    at_least("sides", 3, sides)?;
    if sides > MAX_SIDES {
        return Err(MeshError::TooMany {
            name: "sides",
            max: MAX_SIDES,
            value: sides,
        });
    }
    if radii.len() + 1 != points.len() {
        return Err(MeshError::PathShape {
            points: points.len(),
            radii: radii.len(),
        });
    }
    for &r in radii {
        positive("radius", r)?;
    }
    let mut directions = Vec::with_capacity(radii.len());
    for (segment, pair) in points.windows(2).enumerate() {
        let d = pair[1] - pair[0];
        let length = d.length();
        if !(length.is_finite() && length > 0.0 && pair[0].is_finite()) {
            return Err(MeshError::SegmentLength { segment });
        }
        directions.push(d / length);
    }
    let mut sweep = Sweep {
        tube: Tube::default(),
        sides,
    };
    let mut u = directions[0].any_orthonormal_vector();
    let mut rings = sweep.start(points[0], directions[0], u, radii[0]);
    for i in 0..radii.len() {
        let start = sweep.tube.pieces.last().map_or(0, |p| p.end);
        let d = directions[i];
        if i > 0 {
            let previous = directions[i - 1];
            u = transport(u, previous, d);
            rings = if previous.dot(d) < MAX_MITRE_TURN_DEG.to_radians().cos() {
                sweep.close(rings, points[i], previous);
                sweep.ball(points[i], previous, radii[i - 1].max(radii[i]));
                // Half a side's turn, so that no vertex of the new tube's first ring
                // lies on the last ring of the one that ends here.
                u = Quat::from_axis_angle(d, 0.5 * TAU / sides as f32) * u;
                sweep.start(points[i], d, u, radii[i])
            } else {
                rings
            };
        }
        let end = match directions.get(i + 1) {
            Some(&next) if d.dot(next) >= MAX_MITRE_TURN_DEG.to_radians().cos() => {
                let after = Frame {
                    d: next,
                    u: transport(u, d, next),
                };
                sweep.joint(points[i + 1], Frame { d, u }, after, radii[i], radii[i + 1])
            }
            _ => {
                let ring = sweep.ring(points[i + 1], d, u, d, radii[i], |e| e);
                Rings {
                    incoming: ring,
                    outgoing: ring,
                }
            }
        };
        sweep.side(rings.outgoing, end.incoming);
        rings = end;
        if i + 1 == radii.len() {
            sweep.close(rings, points[i + 1], d);
        }
        let done = sweep.tube.mesh.indices.len() / 3;
        sweep.tube.pieces.push(start..done);
    }
    Ok(sweep.tube)
}

/// `u` (perpendicular to `from`) turned by the rotation that takes `from` to `to`,
/// made exactly perpendicular to `to` again.
fn transport(u: Vec3, from: Vec3, to: Vec3) -> Vec3 {
    let turned = Quat::from_rotation_arc(from, to) * u;
    (turned - to * turned.dot(to)).normalize()
}

/// A segment's direction and the unit vector, perpendicular to it, that its rings
/// start from.
#[derive(Clone, Copy, Debug)]
struct Frame {
    d: Vec3,
    u: Vec3,
}

/// The first vertex of a ring of `sides` vertices.
#[derive(Clone, Copy, Debug)]
struct Ring(u32);

/// The ring the last segment ends in, and the one the next starts from (the same
/// ring, except at a step in radius).
#[derive(Clone, Copy, Debug)]
struct Rings {
    incoming: Ring,
    outgoing: Ring,
}

struct Sweep {
    tube: Tube,
    sides: u32,
}

impl Sweep {
    /// The radial unit vectors around axis `d` from `u`.
    fn around(&self, d: Vec3, u: Vec3) -> impl Iterator<Item = Vec3> {
        let v = d.cross(u);
        let sides = self.sides;
        (0..sides).map(move |k| {
            let (s, c) = (TAU * k as f32 / sides as f32).sin_cos();
            u * c + v * s
        })
    }

    /// A ring about `centre`: the cylinder of axis `d`, frame `u` and `radius`, cut by
    /// the plane through `centre` with normal `plane`; `normal` maps each radial
    /// vector to the vertex normal.
    fn ring(
        &mut self,
        centre: Vec3,
        d: Vec3,
        u: Vec3,
        plane: Vec3,
        radius: f32,
        normal: impl Fn(Vec3) -> Vec3,
    ) -> Ring {
        let first = self.tube.mesh.vertices.len() as u32;
        let along = d.dot(plane);
        let ring: Vec<Vertex> = self
            .around(d, u)
            .map(|e| {
                let offset = radius * e;
                let position = centre + offset - d * (offset.dot(plane) / along);
                Vertex::new(position, normal(e))
            })
            .collect();
        self.tube.mesh.vertices.extend(ring);
        Ring(first)
    }

    /// The first ring of a tube, closed by a disc facing back along `d`.
    fn start(&mut self, centre: Vec3, d: Vec3, u: Vec3, radius: f32) -> Rings {
        let ring = self.ring(centre, d, u, d, radius, |e| e);
        self.disc(ring, centre, -d);
        Rings {
            incoming: ring,
            outgoing: ring,
        }
    }

    /// Closes the tube at its last ring with a disc facing along `d`.
    fn close(&mut self, rings: Rings, centre: Vec3, d: Vec3) {
        self.disc(rings.incoming, centre, d);
    }

    /// The rings where a segment (`before`, radius `r_in`) meets the next (`after`,
    /// radius `r_out`) at `centre`, in their mitre plane.
    fn joint(&mut self, centre: Vec3, before: Frame, after: Frame, r_in: f32, r_out: f32) -> Rings {
        let (d, u) = (before.d, before.u);
        let plane = (before.d + after.d).normalize();
        let next: Vec<Vec3> = self.around(after.d, after.u).collect();
        if r_in.max(r_out) <= STEP_RATIO * r_in.min(r_out) {
            let first = self.tube.mesh.vertices.len() as u32;
            let ring = self.ring(centre, d, u, plane, 0.5 * (r_in + r_out), |e| e);
            for (v, n) in self.tube.mesh.vertices[first as usize..]
                .iter_mut()
                .zip(&next)
            {
                v.normal = (Vec3::from(v.normal) + *n).normalize().to_array();
            }
            return Rings {
                incoming: ring,
                outgoing: ring,
            };
        }
        let incoming = self.ring(centre, d, u, plane, r_in, |e| e);
        let first = self.tube.mesh.vertices.len() as u32;
        let outgoing = self.ring(centre, d, u, plane, r_out, |e| e);
        for (v, n) in self.tube.mesh.vertices[first as usize..]
            .iter_mut()
            .zip(&next)
        {
            v.normal = n.to_array();
        }
        let facing = if r_in > r_out { plane } else { -plane };
        let (a, b) = (
            self.flat_copy(incoming, facing),
            self.flat_copy(outgoing, facing),
        );
        let (inner, outer) = if r_in > r_out { (b, a) } else { (a, b) };
        self.band(inner, outer, facing);
        Rings { incoming, outgoing }
    }

    /// The side between two rings of the same frame, wound to face outward.
    fn side(&mut self, from: Ring, to: Ring) {
        let n = self.sides;
        for k in 0..n {
            let next = (k + 1) % n;
            let (a, b, c, e) = (from.0 + k, to.0 + k, from.0 + next, to.0 + next);
            self.tube
                .mesh
                .indices
                .extend_from_slice(&[a, c, b, c, e, b]);
        }
    }

    /// A copy of `ring`'s positions with the flat normal `facing`.
    fn flat_copy(&mut self, ring: Ring, facing: Vec3) -> Ring {
        let first = self.tube.mesh.vertices.len() as u32;
        let range = ring.0 as usize..(ring.0 + self.sides) as usize;
        let copy: Vec<Vertex> = self.tube.mesh.vertices[range]
            .iter()
            .map(|v| Vertex::new(Vec3::from(v.position), facing))
            .collect();
        self.tube.mesh.vertices.extend(copy);
        Ring(first)
    }

    /// A flat annulus between two concentric rings in one plane, facing `facing`.
    fn band(&mut self, inner: Ring, outer: Ring, facing: Vec3) {
        let n = self.sides;
        for k in 0..n {
            let next = (k + 1) % n;
            let quad = [inner.0 + k, outer.0 + k, outer.0 + next, inner.0 + next];
            self.facing_triangle([quad[0], quad[1], quad[2]], facing);
            self.facing_triangle([quad[0], quad[2], quad[3]], facing);
        }
    }

    /// A disc over `ring` about `centre`, facing `facing`.
    fn disc(&mut self, ring: Ring, centre: Vec3, facing: Vec3) {
        let rim = self.flat_copy(ring, facing);
        let hub = self.tube.mesh.vertices.len() as u32;
        self.tube.mesh.vertices.push(Vertex::new(centre, facing));
        let n = self.sides;
        for k in 0..n {
            self.facing_triangle([hub, rim.0 + k, rim.0 + (k + 1) % n], facing);
        }
    }

    /// Pushes a triangle, wound counter-clockwise seen from `facing` (the corners of a
    /// flat fan or band turn the same way, so they all keep one winding).
    fn facing_triangle(&mut self, [a, b, c]: [u32; 3], facing: Vec3) {
        let at = |i: u32| Vec3::from(self.tube.mesh.vertices[i as usize].position);
        let face = (at(b) - at(a)).cross(at(c) - at(a));
        let corners = if face.dot(facing) >= 0.0 {
            [a, b, c]
        } else {
            [a, c, b]
        };
        self.tube.mesh.indices.extend_from_slice(&corners);
    }

    /// A ball over a sharp joint, its poles along `d` (the tube that ends there) and
    /// an odd number of stacks, so that no vertex of it lies on that tube's last ring.
    fn ball(&mut self, centre: Vec3, d: Vec3, radius: f32) {
        let ball = crate::uv_sphere(radius, self.sides, ((self.sides / 2) | 1).max(3))
            .expect("a positive radius and at least three sides make a sphere");
        let turn = Quat::from_rotation_arc(Vec3::Y, d);
        let base = self.tube.mesh.vertices.len() as u32;
        self.tube
            .mesh
            .vertices
            .extend(ball.vertices.iter().map(|v| Vertex {
                position: (turn * Vec3::from(v.position) + centre).to_array(),
                normal: (turn * Vec3::from(v.normal)).to_array(),
            }));
        self.tube
            .mesh
            .indices
            .extend(ball.indices.iter().map(|i| i + base));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::checks::*;

    fn zigzag(turn_deg: f32, n: usize) -> Vec<Vec3> {
        let mut points = vec![Vec3::ZERO];
        let mut d = Vec3::X;
        for i in 0..n {
            let p = *points.last().unwrap() + d;
            points.push(p);
            let axis = if i % 2 == 0 { Vec3::Z } else { Vec3::Y };
            d = Quat::from_axis_angle(axis, turn_deg.to_radians()) * d;
        }
        points
    }

    /// The distance from `p` to the line through `a` along `d`.
    fn off_axis(p: Vec3, a: Vec3, d: Vec3) -> f32 {
        let q = p - a;
        (q - d * q.dot(d)).length()
    }

    #[test]
    fn a_straight_tube_is_a_closed_capped_cylinder() {
        let t = tube(&[Vec3::ZERO, Vec3::X * 2.0], &[0.5], 12).unwrap();
        assert!(t.mesh.is_watertight());
        assert_unit_normals(&t.mesh);
        assert_wound_outward(&t.mesh);
        assert_no_degenerate(&t.mesh);
        assert_eq!(t.pieces, vec![0..t.mesh.triangle_count()]);
        // Two rings and two discs (a rim copy and a hub each).
        assert_eq!(t.mesh.vertices.len(), 12 * 2 + 2 * (12 + 1));
        assert_eq!(t.mesh.triangle_count(), 12 * 2 + 2 * 12);
    }

    #[test]
    fn turning_tubes_stay_closed_and_face_out() {
        for turn in [0.0, 10.0, 45.0, 89.0, 91.0, 135.0, 179.0] {
            let points = zigzag(turn, 6);
            let radii = vec![0.1; 6];
            let t = tube(&points, &radii, 8).unwrap();
            assert!(t.mesh.is_watertight(), "turn {turn}");
            assert_unit_normals(&t.mesh);
            assert_wound_outward(&t.mesh);
            assert_no_degenerate(&t.mesh);
            assert_eq!(t.pieces.len(), 6);
            assert_eq!(t.pieces.last().unwrap().end, t.mesh.triangle_count());
        }
    }

    #[test]
    fn mitred_rings_are_shared_so_a_turn_has_no_crack() {
        let points = zigzag(60.0, 3);
        let t = tube(&points, &[0.1; 3], 8).unwrap();
        // One ring a joint, two end rings, and the two discs: no doubled ring.
        assert_eq!(t.mesh.vertices.len(), 8 * 4 + 2 * 9);
    }

    #[test]
    fn every_side_vertex_lies_on_its_segments_cylinder() {
        let points = zigzag(50.0, 5);
        let radii = [0.2; 5];
        let t = tube(&points, &radii, 16).unwrap();
        for (i, piece) in t.pieces.iter().enumerate() {
            let d = (points[i + 1] - points[i]).normalize();
            for tri in piece.clone() {
                let corners = t.mesh.triangle(tri);
                let normals = (0..3).map(|k| {
                    Vec3::from(t.mesh.vertices[t.mesh.indices[3 * tri + k] as usize].normal)
                });
                for (p, n) in corners.into_iter().zip(normals) {
                    if n.dot(d).abs() < 0.99 {
                        let r = off_axis(p, points[i], d);
                        assert!((r - 0.2).abs() < 1e-4, "segment {i}: {r}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_linear_taper_keeps_each_segments_middle_at_its_radius() {
        let points = zigzag(30.0, 6);
        let radii: Vec<f32> = (0..6).map(|i| 0.2 - 0.02 * i as f32).collect();
        let t = tube(&points, &radii, 32).unwrap();
        assert!(t.mesh.is_watertight());
        assert_wound_outward(&t.mesh);
        // The middle ring of segment 2: half-way between its two rings (ring k > 0
        // follows the first ring and the start disc's 33 vertices).
        let ring = |k: usize| &t.mesh.vertices[65 + 32 * (k - 1)..65 + 32 * k];
        let (a, b) = (ring(2), ring(3));
        let d = (points[3] - points[2]).normalize();
        for k in 0..32 {
            let mid = 0.5 * (Vec3::from(a[k].position) + Vec3::from(b[k].position));
            let r = off_axis(mid, points[2], d);
            assert!((r - radii[2]).abs() < 1e-4, "{r} against {}", radii[2]);
        }
    }

    #[test]
    fn a_step_in_radius_is_an_annulus() {
        let points = [Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.5, 0.0)];
        for radii in [[0.3, 0.1], [0.1, 0.3]] {
            let t = tube(&points, &radii, 10).unwrap();
            assert!(t.mesh.is_watertight(), "{radii:?}");
            assert_wound_outward(&t.mesh);
            assert_no_degenerate(&t.mesh);
        }
    }

    #[test]
    fn bad_paths_are_refused() {
        let two = [Vec3::ZERO, Vec3::X];
        assert!(matches!(
            tube(&two[..1], &[], 8),
            Err(MeshError::TooFew { .. })
        ));
        assert!(matches!(
            tube(&two, &[0.1, 0.1], 8),
            Err(MeshError::PathShape { .. })
        ));
        assert!(matches!(
            tube(&two, &[0.1], 2),
            Err(MeshError::TooFew { .. })
        ));
        assert!(matches!(
            tube(&two, &[0.1], MAX_SIDES + 1),
            Err(MeshError::TooMany { .. })
        ));
        assert!(matches!(
            tube(&two, &[0.0], 8),
            Err(MeshError::NotPositive { .. })
        ));
        assert!(matches!(
            tube(&[Vec3::ZERO, Vec3::ZERO], &[0.1], 8),
            Err(MeshError::SegmentLength { segment: 0 })
        ));
        assert!(matches!(
            tube(&[Vec3::ZERO, Vec3::NAN], &[0.1], 8),
            Err(MeshError::SegmentLength { segment: 0 })
        ));
    }
}
