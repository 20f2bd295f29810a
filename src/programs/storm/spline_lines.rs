//! What the spline mode draws over the scene, as lines: a grid on the ground plane
//! that strikes end on (hidden by the clouds as any object), and the handles, drawn
//! over everything so that a spline inside a cloud can still be edited: each spline's
//! curve (the selected one brighter), its control polygon, a cross at every control
//! point and a larger one, with a ring, at the selected point.

use glam::Vec3;
use mesh::LineVertex;

use super::splines::Splines;
use super::strike::GROUND_Y;

const CURVE: Vec3 = Vec3::new(0.3, 0.95, 1.0);
const CURVE_DIM: Vec3 = Vec3::new(0.15, 0.45, 0.5);
const POLYGON: Vec3 = Vec3::new(0.95, 0.8, 0.3);
const POLYGON_DIM: Vec3 = Vec3::new(0.45, 0.4, 0.2);
const SELECTED: Vec3 = Vec3::new(1.0, 0.35, 0.2);
const GROUND: Vec3 = Vec3::new(0.25, 0.32, 0.28);
/// The ground grid's half width and cell, about the clouds' centre.
const GRID_REACH: f32 = 20.0;
const GRID_CELL: f32 = 2.0;
/// A control point's cross, half its arm.
const CROSS: f32 = 0.08;

fn push(lines: &mut Vec<LineVertex>, a: Vec3, b: Vec3, color: Vec3) {
    for p in [a, b] {
        lines.push(LineVertex {
            position: p.to_array(),
            color: color.to_array(),
        });
    }
}

fn polyline(lines: &mut Vec<LineVertex>, points: &[Vec3], color: Vec3) {
    for w in points.windows(2) {
        push(lines, w[0], w[1], color);
    }
}

fn cross(lines: &mut Vec<LineVertex>, at: Vec3, arm: f32, color: Vec3) {
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        push(lines, at - axis * arm, at + axis * arm, color);
    }
}

/// The ground grid about `centre`.
pub fn ground(centre: Vec3) -> Vec<LineVertex> {
    let mut lines = Vec::new();
    let steps = (2.0 * GRID_REACH / GRID_CELL) as i32;
    let (cx, cz) = (
        (centre.x / GRID_CELL).round() * GRID_CELL,
        (centre.z / GRID_CELL).round() * GRID_CELL,
    );
    for k in 0..=steps {
        let t = -GRID_REACH + k as f32 * GRID_CELL;
        let y = GROUND_Y;
        push(
            &mut lines,
            Vec3::new(cx + t, y, cz - GRID_REACH),
            Vec3::new(cx + t, y, cz + GRID_REACH),
            GROUND,
        );
        push(
            &mut lines,
            Vec3::new(cx - GRID_REACH, y, cz + t),
            Vec3::new(cx + GRID_REACH, y, cz + t),
            GROUND,
        );
    }
    lines
}

/// The handles of `splines`: curves, control polygons and points.
pub fn handles(splines: &Splines) -> Vec<LineVertex> {
    let mut lines = Vec::new();
    let selected = splines.selected_index();
    for (k, spline) in splines.iter().enumerate() {
        let on = Some(k) == selected;
        let d = spline.document();
        if let Ok(curve) = d.curve() {
            polyline(&mut lines, &curve, if on { CURVE } else { CURVE_DIM });
        }
        let polygon = if on { POLYGON } else { POLYGON_DIM };
        polyline(&mut lines, &d.control, polygon);
        for &p in &d.control {
            cross(&mut lines, p, CROSS, polygon);
        }
    }
    if let Some(at) = splines.point_position() {
        cross(&mut lines, at, 2.5 * CROSS, SELECTED);
        const SEGMENTS: usize = 24;
        let r = 2.5 * CROSS;
        for (a, b) in [(Vec3::X, Vec3::Y), (Vec3::Y, Vec3::Z), (Vec3::Z, Vec3::X)] {
            let ring: Vec<Vec3> = (0..=SEGMENTS)
                .map(|i| {
                    let t = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
                    at + (a * t.cos() + b * t.sin()) * r
                })
                .collect();
            polyline(&mut lines, &ring, SELECTED);
        }
    }
    lines
}
