//! The grown pattern as a bolt: the main channel from the start to the cell that
//! reached the target, then the branches, each a chain of cells.

use std::collections::VecDeque;

use glam::Vec3;

use crate::{Bolt, Segment};

/// The pattern's cells as a tree: each cell's point (jittered within its cell) and
/// the cell it grew from (`None` for the start's cells).
pub struct Tree {
    pub points: Vec<Vec3>,
    pub parent: Vec<Option<usize>>,
}

/// How the tree becomes segments.
pub struct Shaping {
    /// The main channel's radius; a branch's is this times the cube root of the share
    /// of the pattern it carries (its cell and its descendants), at least a tenth.
    pub radius: f32,
    /// Branches of fewer cells than this are left out, with what grows from them.
    pub min_branch_cells: usize,
}

impl Tree {
    fn children(&self) -> Vec<Vec<usize>> {
        let mut children = vec![Vec::new(); self.points.len()];
        for (i, p) in self.parent.iter().enumerate() {
            if let Some(p) = *p {
                children[p].push(i);
            }
        }
        children
    }

    /// Each cell's count of itself and its descendants, and the longest chain of
    /// cells below it (children always come after their parent).
    fn sizes(&self, children: &[Vec<usize>]) -> (Vec<usize>, Vec<usize>) {
        let n = self.points.len();
        let (mut size, mut height) = (vec![1; n], vec![1; n]);
        for i in (0..n).rev() {
            for &c in &children[i] {
                size[i] += size[c];
                height[i] = height[i].max(height[c] + 1);
            }
        }
        (size, height)
    }

    /// The bolt: the main channel from the root of `tip` to `tip` and on to `end`,
    /// then breadth first every branch that grew from a drawn cell, each following its
    /// longest line of descent.
    pub fn bolt(&self, tip: usize, end: Vec3, shaping: &Shaping) -> Bolt {
        let children = self.children();
        let (size, height) = self.sizes(&children);
        let mut main = vec![tip];
        while let Some(p) = self.parent[*main.last().expect("not empty")] {
            main.push(p);
        }
        main.reverse();
        let total = size[main[0]] as f32;
        let mut segments: Vec<Segment> = Vec::new();
        // The segment that ends at each drawn cell.
        let mut ending: Vec<Option<usize>> = vec![None; self.points.len()];
        let mut drawn = vec![false; self.points.len()];
        for pair in main.windows(2) {
            segments.push(Segment {
                start: self.points[pair[0]],
                end: self.points[pair[1]],
                depth: 0,
                radius: shaping.radius,
                parent: None,
            });
            ending[pair[1]] = Some(segments.len() - 1);
        }
        for &c in &main {
            drawn[c] = true;
        }
        if self.points[tip] != end || segments.is_empty() {
            segments.push(Segment {
                start: self.points[tip],
                end,
                depth: 0,
                radius: shaping.radius,
                parent: None,
            });
        }
        // (cell a branch grows from, its first cell, depth)
        let mut queue: VecDeque<(usize, usize, u32)> = VecDeque::new();
        let branch_from = |queue: &mut VecDeque<(usize, usize, u32)>,
                           cell: usize,
                           next: Option<usize>,
                           depth: u32| {
            for &c in &children[cell] {
                if Some(c) != next {
                    queue.push_back((cell, c, depth));
                }
            }
        };
        for (k, &cell) in main.iter().enumerate() {
            branch_from(&mut queue, cell, main.get(k + 1).copied(), 1);
        }
        while let Some((from, first, depth)) = queue.pop_front() {
            if height[first] < shaping.min_branch_cells {
                continue;
            }
            let mut chain = vec![from, first];
            loop {
                let last = *chain.last().expect("not empty");
                match children[last]
                    .iter()
                    .max_by_key(|&&c| (height[c], std::cmp::Reverse(c)))
                {
                    Some(&c) => chain.push(c),
                    None => break,
                }
            }
            let grew_from = ending[from].or(Some(0));
            for (k, pair) in chain.windows(2).enumerate() {
                let share = size[pair[1]] as f32 / total;
                segments.push(Segment {
                    start: self.points[pair[0]],
                    end: self.points[pair[1]],
                    depth,
                    radius: shaping.radius * share.cbrt().max(0.1),
                    parent: if k == 0 { grew_from } else { None },
                });
                ending[pair[1]] = Some(segments.len() - 1);
                drawn[pair[1]] = true;
            }
            for (k, &cell) in chain.iter().enumerate().skip(1) {
                branch_from(&mut queue, cell, chain.get(k + 1).copied(), depth + 1);
            }
        }
        Bolt { segments }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 0 - 1 - 2 - 3 (tip), with 1 - 4 - 5 - 6 and a stub 2 - 7.
    fn tree() -> Tree {
        let points = (0..8).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect();
        let parent = vec![
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(1),
            Some(4),
            Some(5),
            Some(2),
        ];
        Tree { points, parent }
    }

    #[test]
    fn the_main_channel_comes_first_then_long_enough_branches() {
        let shaping = Shaping {
            radius: 0.1,
            min_branch_cells: 2,
        };
        let bolt = tree().bolt(3, Vec3::new(9.0, 0.0, 0.0), &shaping);
        let main: Vec<_> = bolt.main_channel().to_vec();
        assert_eq!(
            main.len(),
            4,
            "three cell steps and the step onto the target"
        );
        assert_eq!(main[0].start, Vec3::ZERO);
        assert_eq!(main.last().unwrap().end, Vec3::new(9.0, 0.0, 0.0));
        let branch: Vec<_> = bolt.segments[4..].to_vec();
        assert_eq!(branch.len(), 3, "1-4-5-6; the stub 2-7 is pruned");
        assert_eq!(branch[0].parent, Some(0));
        assert_eq!(branch[0].start, Vec3::new(1.0, 0.0, 0.0));
        assert!(branch.iter().all(|s| s.depth == 1 && s.radius < 0.1));
        assert!(
            branch[0].radius > branch[2].radius,
            "current falls along a branch"
        );
    }
}
