//! Screen tiles and the segments that can touch each: a segment's reach (a capsule
//! around it) is boxed in camera space, each corner projected, and the segment is
//! listed in every tile the box covers. A capsule that comes within the camera's
//! plane is listed everywhere; one wholly behind the camera nowhere.

use glam::Vec3;

use crate::camera::Basis;
use crate::segments::TraceSegment;

/// The side of a tile in pixels (the shader's workgroup is TILE x TILE).
pub const TILE: u32 = 16;

/// For each tile, row by row, the indices of the segments that may touch it, in
/// segment order: tile k's are `indices[offsets[k]..offsets[k + 1]]`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TileLists {
    pub tiles_x: u32,
    pub tiles_y: u32,
    pub offsets: Vec<u32>,
    pub indices: Vec<u32>,
}

impl TileLists {
    pub fn tile(&self, tx: u32, ty: u32) -> &[u32] {
        let k = (ty * self.tiles_x + tx) as usize;
        &self.indices[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }

    /// Pixel-segment pairs visited, counting every pixel of every tile.
    pub fn pairs(&self) -> u64 {
        self.indices.len() as u64 * u64::from(TILE * TILE)
    }

    /// The tiles some segment may touch, in order.
    pub fn active(&self) -> Vec<u32> {
        (0..self.offsets.len().saturating_sub(1) as u32)
            .filter(|&k| self.offsets[k as usize] < self.offsets[k as usize + 1])
            .collect()
    }

    /// The tile span `(x0, y0, x1, y1)`, inclusive, that holds every active tile, or
    /// `None` when none is: outside it nothing of the bolt shows.
    pub fn active_span(&self) -> Option<(u32, u32, u32, u32)> {
        let active = self.active();
        let columns = self.tiles_x.max(1);
        let x0 = active.iter().map(|k| k % columns).min()?;
        let x1 = active.iter().map(|k| k % columns).max()?;
        let (y0, y1) = (active.first()? / columns, active.last()? / columns);
        Some((x0, y0, x1, y1))
    }

    /// Every tile of the active span, row by row (some may have no segment).
    pub fn span_tiles(&self) -> Vec<u32> {
        let Some((x0, y0, x1, y1)) = self.active_span() else {
            return Vec::new();
        };
        (y0..=y1)
            .flat_map(|y| (x0..=x1).map(move |x| y * self.tiles_x + x))
            .collect()
    }

    /// The active span in pixels of a `width` x `height` image: `(x, y, width,
    /// height)`.
    pub fn active_rect(&self, width: u32, height: u32) -> Option<(u32, u32, u32, u32)> {
        let (x0, y0, x1, y1) = self.active_span()?;
        let (x, y) = (x0 * TILE, y0 * TILE);
        let right = ((x1 + 1) * TILE).min(width);
        let bottom = ((y1 + 1) * TILE).min(height);
        Some((x, y, right - x, bottom - y))
    }
}

/// The tile range `(x0, y0, x1, y1)` inclusive that segment `s` may touch, or `None`.
fn tile_range(
    s: &TraceSegment,
    eye: Vec3,
    basis: &Basis,
    width: u32,
    height: u32,
    tiles: (u32, u32),
) -> Option<(u32, u32, u32, u32)> {
    let all = Some((0, 0, tiles.0 - 1, tiles.1 - 1));
    let to_camera = |p: Vec3| {
        let d = p - eye;
        Vec3::new(d.dot(basis.right), d.dot(basis.up), d.dot(basis.forward))
    };
    let (a, b) = (to_camera(s.a), to_camera(s.b));
    let r = s.reach * 1.01 + 1e-4;
    let near = 1e-3;
    if a.z + r < 0.0 && b.z + r < 0.0 {
        return None;
    }
    if a.z - r < near || b.z - r < near {
        return all;
    }
    let aspect = width as f32 / height as f32;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
    );
    for c in [a, b] {
        for dx in [-r, r] {
            for dz in [-r, r] {
                let x = (c.x + dx) / (c.z + dz);
                x0 = x0.min(x);
                x1 = x1.max(x);
            }
        }
        for dy in [-r, r] {
            for dz in [-r, r] {
                let y = (c.y + dy) / (c.z + dz);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    // Image-plane coordinates to pixel columns and rows (j from the top), with a
    // pixel of margin.
    let column = |x: f32| ((x / (aspect * basis.tan_half)) + 1.0) * 0.5 * width as f32 - 0.5;
    let row = |y: f32| (1.0 - y / basis.tan_half) * 0.5 * height as f32 - 0.5;
    let (i0, i1) = (column(x0) - 1.0, column(x1) + 1.0);
    let (j0, j1) = (row(y1) - 1.0, row(y0) + 1.0);
    if i1 < 0.0 || j1 < 0.0 || i0 > width as f32 || j0 > height as f32 {
        return None;
    }
    let tile = |v: f32, max: u32| ((v.max(0.0) / TILE as f32) as u32).min(max - 1);
    Some((
        tile(i0, tiles.0),
        tile(j0, tiles.1),
        tile(i1, tiles.0),
        tile(j1, tiles.1),
    ))
}

/// Bins `segments` into the tiles of a `width` x `height` image seen from `eye`.
pub fn bin(
    segments: &[TraceSegment],
    eye: Vec3,
    basis: &Basis,
    width: u32,
    height: u32,
) -> TileLists {
    let tiles = (width.div_ceil(TILE), height.div_ceil(TILE));
    let count = (tiles.0 * tiles.1) as usize;
    let ranges: Vec<_> = segments
        .iter()
        .map(|s| tile_range(s, eye, basis, width, height, tiles))
        .collect();
    let mut counts = vec![0u32; count + 1];
    for (x0, y0, x1, y1) in ranges.iter().flatten() {
        for ty in *y0..=*y1 {
            for tx in *x0..=*x1 {
                counts[(ty * tiles.0 + tx) as usize + 1] += 1;
            }
        }
    }
    for k in 0..count {
        counts[k + 1] += counts[k];
    }
    let mut fill = counts.clone();
    let mut indices = vec![0u32; counts[count] as usize];
    for (index, range) in ranges.iter().enumerate() {
        if let Some((x0, y0, x1, y1)) = range {
            for ty in *y0..=*y1 {
                for tx in *x0..=*x1 {
                    let k = (ty * tiles.0 + tx) as usize;
                    indices[fill[k] as usize] = index as u32;
                    fill[k] += 1;
                }
            }
        }
    }
    TileLists {
        tiles_x: tiles.0,
        tiles_y: tiles.1,
        offsets: counts,
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 3 x 2 tiles over a 40 x 20 image (the last column and row are partial).
    fn lists(counts: [u32; 6]) -> TileLists {
        let mut offsets = vec![0];
        for c in counts {
            offsets.push(offsets.last().unwrap() + c);
        }
        TileLists {
            tiles_x: 3,
            tiles_y: 2,
            indices: vec![0; *offsets.last().unwrap() as usize],
            offsets,
        }
    }

    #[test]
    fn the_active_rectangle_bounds_the_tiles_with_segments_and_stays_in_the_image() {
        assert_eq!(lists([0; 6]).active_rect(40, 20), None);
        let one = lists([0, 2, 0, 0, 0, 0]);
        assert_eq!(one.active(), vec![1]);
        assert_eq!(one.active_rect(40, 20), Some((16, 0, 16, 16)));
        let corners = lists([1, 0, 0, 0, 0, 3]);
        assert_eq!(corners.active(), vec![0, 5]);
        assert_eq!(corners.active_rect(40, 20), Some((0, 0, 40, 20)));
        assert_eq!(corners.span_tiles(), vec![0, 1, 2, 3, 4, 5]);
        let column = lists([0, 1, 0, 0, 1, 0]);
        assert_eq!(column.span_tiles(), vec![1, 4]);
        assert_eq!(column.active_rect(40, 20), Some((16, 0, 16, 20)));
        assert!(lists([0; 6]).span_tiles().is_empty());
    }
}
