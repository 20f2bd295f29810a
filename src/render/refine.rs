//! Which pixels an expensive full-screen pass computes this frame (the volumetric
//! clouds' march): all of them (`Refinement::Full`, headless frames), or, in a window,
//! a sixteenth while the view or the scene changes, at half the steps, written over
//! 4 x 4 blocks (a preview at a quarter of the resolution), then a sixteenth at full
//! quality each still frame, in a Bayer order so that each one spreads over the
//! image, until the image is whole after sixteen (`Refinement::Progressive`; Nubis
//! updates a sixteenth of its pixels a frame).

/// The side of a preview's block.
pub const BLOCK: u32 = 4;

/// The offsets in a block, in the order they are refined: a 4 x 4 Bayer matrix's,
/// shifted so that the preview's pixel is near the block's centre.
const ORDER: [(u32, u32); 16] = {
    const BAYER: [[u32; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];
    let mut order = [(0, 0); 16];
    let mut y = 0;
    while y < 4 {
        let mut x = 0;
        while x < 4 {
            order[BAYER[y][x] as usize] = ((x as u32 + 1) % 4, (y as u32 + 1) % 4);
            x += 1;
        }
        y += 1;
    }
    order
};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refinement {
    Full,
    Progressive,
}

/// One dispatch's pixels: blocks of `block` pixels a side, the one at `offset` in
/// each marched; `fill` writes it over its block (a preview, at half the steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pattern {
    pub block: u32,
    pub offset: (u32, u32),
    pub fill: bool,
}

impl Pattern {
    /// The pass's name for the frame-time report.
    pub fn label(&self) -> &'static str {
        match (self.block, self.fill) {
            (1, _) => "volume",
            (_, true) => "volume preview",
            _ => "volume refine",
        }
    }
}

/// What the pass has drawn of the current view and scene.
#[derive(Debug)]
pub struct Refiner<K> {
    mode: Refinement,
    /// What the image shows (the uniforms that make it), and how many sixteenths of
    /// it are exact.
    shown: Option<K>,
    done: usize,
}

impl<K: PartialEq> Refiner<K> {
    pub fn new(mode: Refinement) -> Self {
        Self {
            mode,
            shown: None,
            done: 0,
        }
    }

    /// Forgets the image (new inputs, a new size, lost contents).
    pub fn reset(&mut self) {
        self.shown = None;
    }

    /// The pixels to march for a frame made by `key`, if any are left.
    pub fn next(&mut self, key: K) -> Option<Pattern> {
        let full = Pattern {
            block: 1,
            offset: (0, 0),
            fill: false,
        };
        if self.mode == Refinement::Full {
            self.shown = Some(key);
            return Some(full);
        }
        if self.shown.as_ref() != Some(&key) {
            self.shown = Some(key);
            self.done = 0;
            return Some(Pattern {
                block: BLOCK,
                offset: ORDER[0],
                fill: true,
            });
        }
        let offset = *ORDER.get(self.done)?;
        self.done += 1;
        Some(Pattern {
            block: BLOCK,
            offset,
            fill: false,
        })
    }

    /// Whether the image shows its inputs at full quality.
    pub fn finished(&self) -> bool {
        self.shown.is_some() && (self.mode == Refinement::Full || self.done >= ORDER.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_still_view_is_refined_in_sixteen_frames_each_pixel_once() {
        let mut r = Refiner::new(Refinement::Progressive);
        let first = r.next(1).unwrap();
        assert!(first.fill && first.block == BLOCK);
        assert!(!r.finished(), "a preview is not the image");
        let mut seen = Vec::new();
        while let Some(p) = r.next(1) {
            assert!(!p.fill);
            seen.push(p.offset);
        }
        assert!(r.finished());
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), 16, "every offset of the block");
        assert_eq!(r.next(1), None, "nothing left to march");
    }

    #[test]
    fn a_change_starts_again_with_a_preview() {
        let mut r = Refiner::new(Refinement::Progressive);
        r.next(1);
        r.next(1);
        assert!(r.next(2).unwrap().fill, "a new view");
        assert!(!r.finished());
        r.reset();
        assert!(r.next(2).unwrap().fill, "contents lost");
    }

    #[test]
    fn full_refinement_marches_every_pixel_every_frame() {
        let mut r = Refiner::new(Refinement::Full);
        for _ in 0..3 {
            assert_eq!(r.next(7).unwrap().label(), "volume");
        }
        assert!(r.finished());
    }

    #[test]
    fn successive_offsets_spread_over_the_block() {
        // The first four refined offsets are one in each 2 x 2 quarter of the block.
        let mut quarters: Vec<(u32, u32)> =
            ORDER[..4].iter().map(|&(x, y)| (x / 2, y / 2)).collect();
        quarters.sort();
        quarters.dedup();
        assert_eq!(quarters.len(), 4);
    }
}
