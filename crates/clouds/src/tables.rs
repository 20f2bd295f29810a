//! The marching-cubes table, built rather than typed: for each of the 256 corner
//! cases, marching squares on each face gives segments between the face's crossed
//! edges (a face with its two inside corners diagonal separates them, the same
//! choice the neighbouring cube makes for the shared face, so the surface has no
//! holes), the segments close into loops, and each loop is oriented so its normal
//! points from the inside corners to the outside ones, then cut into a fan of
//! triangles.

use std::sync::OnceLock;

use glam::Vec3;

/// Corner c of the unit cube sits at (c & 1, c >> 1 & 1, c >> 2 & 1).
pub fn corner(c: usize) -> Vec3 {
    Vec3::new((c & 1) as f32, (c >> 1 & 1) as f32, (c >> 2 & 1) as f32)
}

/// The 12 edges as (lower corner, upper corner); the corners differ in one axis.
pub const EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// The axis (0 x, 1 y, 2 z) an edge runs along.
pub fn edge_axis(edge: usize) -> usize {
    edge / 4
}

const FACES: [[usize; 4]; 6] = [
    [0, 2, 6, 4],
    [1, 3, 7, 5],
    [0, 1, 5, 4],
    [2, 3, 7, 6],
    [0, 1, 3, 2],
    [4, 5, 7, 6],
];

fn edge_between(a: usize, b: usize) -> usize {
    EDGES
        .iter()
        .position(|&(p, q)| (p, q) == (a.min(b), a.max(b)))
        .expect("face corners are joined by an edge")
}

fn triangles(case: usize) -> Vec<[u8; 3]> {
    let inside = |c: usize| case >> c & 1 == 1;
    let mut segments: Vec<(usize, usize)> = Vec::new();
    for face in FACES {
        let edge = |k: usize| edge_between(face[k], face[(k + 1) % 4]);
        let crossed: Vec<usize> = (0..4)
            .filter(|&k| inside(face[k]) != inside(face[(k + 1) % 4]))
            .collect();
        match crossed.len() {
            2 => segments.push((edge(crossed[0]), edge(crossed[1]))),
            4 => {
                for k in (0..4).filter(|&k| inside(face[k])) {
                    segments.push((edge((k + 3) % 4), edge(k)));
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    while let Some((start, mut next)) = segments.pop() {
        let mut lp = vec![start];
        while next != start {
            lp.push(next);
            let i = segments
                .iter()
                .position(|&(a, b)| a == next || b == next)
                .expect("every crossed edge is in two segments");
            let (a, b) = segments.swap_remove(i);
            next = if a == next { b } else { a };
        }
        let mid = |e: usize| (corner(EDGES[e].0) + corner(EDGES[e].1)) * 0.5;
        let mut normal = Vec3::ZERO;
        let mut outward = Vec3::ZERO;
        for (i, &e) in lp.iter().enumerate() {
            normal += mid(e).cross(mid(lp[(i + 1) % lp.len()]));
            let (a, b) = EDGES[e];
            outward += if inside(a) {
                corner(b) - corner(a)
            } else {
                corner(a) - corner(b)
            };
        }
        if normal.dot(outward) < 0.0 {
            lp.reverse();
        }
        for i in 1..lp.len() - 1 {
            out.push([lp[0] as u8, lp[i] as u8, lp[i + 1] as u8]);
        }
    }
    out
}

/// The triangles (as edge triples) of every case; case bit c is set when corner c is
/// inside (field at or above the threshold).
pub fn table() -> &'static [Vec<[u8; 3]>] {
    static TABLE: OnceLock<Vec<Vec<[u8; 3]>>> = OnceLock::new();
    TABLE.get_or_init(|| (0..256).map(triangles).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_has_the_classic_shape() {
        let t = table();
        assert!(t[0].is_empty() && t[255].is_empty());
        assert_eq!(t[1].len(), 1, "one corner: one triangle");
        assert_eq!(t[3].len(), 2, "one edge: a quad");
        assert_eq!(t[0b1000_0001].len(), 2, "opposite corners: two triangles");
        assert!(t.iter().all(|tris| tris.len() <= 12));
        // A case and its complement cut the same edges.
        for case in 0..256 {
            let edges = |c: usize| {
                let mut e: Vec<u8> = t[c].iter().flatten().copied().collect();
                e.sort();
                e.dedup();
                e
            };
            assert_eq!(edges(case), edges(255 - case), "case {case}");
        }
    }

    #[test]
    fn one_inside_corner_faces_away_from_it() {
        let [a, b, c] = table()[1][0].map(|e| {
            let (p, q) = EDGES[e as usize];
            (corner(p) + corner(q)) * 0.5
        });
        let normal = (b - a).cross(c - a);
        assert!(normal.dot(Vec3::ONE) > 0.0, "away from corner 0");
    }
}
