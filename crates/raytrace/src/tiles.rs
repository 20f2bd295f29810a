//! Screen tiles and the segments that can touch each: a segment's reach (a capsule
//! around it) is boxed in camera space, each corner projected, and the segment is
//! listed in every tile the box covers. A capsule that comes within the camera's
//! plane is listed everywhere; one wholly behind the camera nowhere. The same lists
//! can be made for cells shorter than a tile (`bin_cells`), a band of a tile's rows.

use glam::Vec3;

use crate::camera::Basis;
use crate::segments::TraceSegment;

/// The side of a tile in pixels (the shader's workgroup is TILE x TILE).
pub const TILE: u32 = 16;

/// For each tile, row by row, the indices of the segments that may touch it, in
/// segment order: tile k's are `indices[offsets[k]..offsets[k + 1]]`. From
/// `bin_cells`, the same for cells TILE pixels wide and `cell_height` tall, which
/// `tiles_x` and `tiles_y` then count.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TileLists {
    pub tiles_x: u32,
    pub tiles_y: u32,
    /// TILE, or a cell's height.
    pub cell_height: u32,
    pub offsets: Vec<u32>,
    pub indices: Vec<u32>,
}

impl TileLists {
    pub fn tile(&self, tx: u32, ty: u32) -> &[u32] {
        let k = (ty * self.tiles_x + tx) as usize;
        &self.indices[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }

    /// Pixel-segment pairs visited, counting every pixel of every tile (or cell).
    pub fn pairs(&self) -> u64 {
        self.indices.len() as u64 * u64::from(TILE * self.cell_height)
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
        let (x, y) = (x0 * TILE, y0 * self.cell_height);
        let right = ((x1 + 1) * TILE).min(width);
        let bottom = ((y1 + 1) * self.cell_height).min(height);
        Some((x, y, right - x, bottom - y))
    }
}

/// The range `(x0, y0, x1, y1)` inclusive of the cells (`cells` of them across and
/// down, TILE x `cell_height` pixels) that segment `s` may touch, or `None`.
pub(crate) fn tile_range(
    s: &TraceSegment,
    eye: Vec3,
    basis: &Basis,
    width: u32,
    height: u32,
    tiles: (u32, u32),
    cell_height: u32,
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
    let cell = |v: f32, size: u32, max: u32| ((v.max(0.0) / size as f32) as u32).min(max - 1);
    Some((
        cell(i0, TILE, tiles.0),
        cell(j0, cell_height, tiles.1),
        cell(i1, TILE, tiles.0),
        cell(j1, cell_height, tiles.1),
    ))
}

/// The cells across and down of a `width` x `height` image, TILE pixels wide and
/// `cell_height` tall, as many down as whole tiles cover the image.
fn cell_grid(width: u32, height: u32, cell_height: u32) -> (u32, u32) {
    (
        width.div_ceil(TILE),
        height.div_ceil(TILE) * (TILE / cell_height),
    )
}

/// How many entries `bin_cells` would list (a segment once in each cell it may
/// touch), counted without listing them or allocating: a render checks this against
/// its memory before it bins.
pub fn count_entries(
    segments: &[TraceSegment],
    eye: Vec3,
    basis: &Basis,
    width: u32,
    height: u32,
    cell_height: u32,
) -> u64 {
    let tiles = cell_grid(width, height, cell_height);
    segments
        .iter()
        .filter_map(|s| tile_range(s, eye, basis, width, height, tiles, cell_height))
        .map(|(x0, y0, x1, y1)| u64::from(x1 - x0 + 1) * u64::from(y1 - y0 + 1))
        .sum()
}

/// The lists of row `ty` of the tiles only (`tile(tx, 0)` is tile (tx, ty)): what a
/// render that cannot hold every tile's lists at once bins one row at a time.
pub fn bin_tile_row(
    segments: &[TraceSegment],
    eye: Vec3,
    basis: &Basis,
    width: u32,
    height: u32,
    ty: u32,
) -> TileLists {
    let tiles = cell_grid(width, height, TILE);
    let mut lists = vec![Vec::new(); tiles.0 as usize];
    for (index, s) in segments.iter().enumerate() {
        if let Some((x0, y0, x1, y1)) = tile_range(s, eye, basis, width, height, tiles, TILE)
            && (y0..=y1).contains(&ty)
        {
            for list in &mut lists[x0 as usize..=x1 as usize] {
                list.push(index as u32);
            }
        }
    }
    let mut offsets = vec![0u32];
    for list in &lists {
        offsets.push(offsets.last().copied().unwrap_or(0) + list.len() as u32);
    }
    TileLists {
        tiles_x: tiles.0,
        tiles_y: 1,
        cell_height: TILE,
        offsets,
        indices: lists.concat(),
    }
}

/// Bins `segments` into the tiles of a `width` x `height` image seen from `eye`.
pub fn bin(
    segments: &[TraceSegment],
    eye: Vec3,
    basis: &Basis,
    width: u32,
    height: u32,
) -> TileLists {
    bin_cells(segments, eye, basis, width, height, TILE)
}

/// Bins `segments` into cells TILE pixels wide and `cell_height` tall (a divisor of
/// TILE), the rows of each tile cut into bands: as many cells down as whole tiles
/// cover the image, so that every tile has all its bands. A cell's list holds the
/// segments of its tile's that reach its band, in the same order.
pub fn bin_cells(
    segments: &[TraceSegment],
    eye: Vec3,
    basis: &Basis,
    width: u32,
    height: u32,
    cell_height: u32,
) -> TileLists {
    assert!(
        cell_height > 0 && TILE.is_multiple_of(cell_height),
        "a cell's height divides the tile's"
    );
    let tiles = cell_grid(width, height, cell_height);
    let count = (tiles.0 * tiles.1) as usize;
    let ranges: Vec<_> = segments
        .iter()
        .map(|s| tile_range(s, eye, basis, width, height, tiles, cell_height))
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
        cell_height,
        offsets: counts,
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    #[test]
    fn bands_of_a_tile_hold_its_segments_that_reach_them_in_order() {
        let camera = Camera {
            eye: Vec3::new(0.0, 1.0, 6.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fovy_deg: 45.0,
        };
        let basis = camera.basis().unwrap();
        // Level segments at a few heights, a slanted one and one across the view.
        let mut segments: Vec<TraceSegment> = (0..6)
            .map(|k| {
                let y = 0.4 + 0.23 * k as f32;
                TraceSegment::new(Vec3::new(-0.5, y, 0.0), Vec3::new(0.4, y, 0.0), 0.01)
            })
            .collect();
        segments.push(TraceSegment::new(
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
            0.02,
        ));
        let (width, height) = (100, 70);
        let tiles = bin(&segments, camera.eye, &basis, width, height);
        let bands = bin_cells(&segments, camera.eye, &basis, width, height, 2);
        assert_eq!(
            (bands.tiles_x, bands.tiles_y),
            (tiles.tiles_x, tiles.tiles_y * 8)
        );
        for ty in 0..tiles.tiles_y {
            for tx in 0..tiles.tiles_x {
                let whole = tiles.tile(tx, ty);
                let mut union = Vec::new();
                for band in 0..8 {
                    let list = bands.tile(tx, ty * 8 + band);
                    assert!(list.is_sorted(), "in segment order");
                    assert!(list.iter().all(|k| whole.contains(k)), "within the tile's");
                    union.extend_from_slice(list);
                }
                union.sort_unstable();
                union.dedup();
                assert_eq!(union, whole, "tile ({tx}, {ty})");
            }
        }
        assert!(
            bands.pairs() * 3 < tiles.pairs() * 2,
            "level segments reach few bands: {} against {}",
            bands.pairs(),
            tiles.pairs()
        );
    }

    /// 3 x 2 tiles over a 40 x 20 image (the last column and row are partial).
    fn lists(counts: [u32; 6]) -> TileLists {
        let mut offsets = vec![0];
        for c in counts {
            offsets.push(offsets.last().unwrap() + c);
        }
        TileLists {
            tiles_x: 3,
            tiles_y: 2,
            cell_height: TILE,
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

    #[test]
    fn entries_are_counted_as_binned_and_a_row_binned_alone_is_that_row() {
        let camera = Camera {
            eye: Vec3::new(0.0, 1.0, 6.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fovy_deg: 45.0,
        };
        let basis = camera.basis().unwrap();
        let segments: Vec<TraceSegment> = (0..20)
            .map(|k| {
                let x = k as f32 * 0.2 - 2.0;
                TraceSegment::new(Vec3::new(x, 0.0, 0.0), Vec3::new(-x, 2.0, 0.5), 0.03)
            })
            .collect();
        let (w, h) = (150, 90);
        for cell_height in [TILE, 2] {
            let lists = bin_cells(&segments, camera.eye, &basis, w, h, cell_height);
            let counted = count_entries(&segments, camera.eye, &basis, w, h, cell_height);
            assert_eq!(counted, lists.indices.len() as u64);
        }
        let all = bin(&segments, camera.eye, &basis, w, h);
        for ty in 0..all.tiles_y {
            let row = bin_tile_row(&segments, camera.eye, &basis, w, h, ty);
            for tx in 0..all.tiles_x {
                assert_eq!(row.tile(tx, 0), all.tile(tx, ty), "tile {tx},{ty}");
            }
        }
    }
}
