//! The growth animation (the paper's section 7): bolts grow from their starts, and a
//! segment appears once its bolt has grown to the segment's far end.

use lightning::Bolt;

/// Each segment's arrival: the path length from the bolt's start, through the
/// segment's parents, to its far end. A segment with no parent continues the one
/// before it (the first starts the bolt); a parent that is not an earlier segment
/// counts as none.
pub fn arrival(bolt: &Bolt) -> Vec<f32> {
    let mut arrived: Vec<f32> = Vec::with_capacity(bolt.segments.len());
    for (i, s) in bolt.segments.iter().enumerate() {
        let before = match s.parent {
            Some(parent) if parent < i => arrived[parent],
            _ => i.checked_sub(1).map_or(0.0, |previous| arrived[previous]),
        };
        arrived.push(before + s.length());
    }
    arrived
}

/// Bolts growing together over `frames` frames: frame f shows the segments whose
/// arrival is at most (f + 1) / frames of the longest arrival of them all, so the
/// last frame shows every segment.
pub struct Growth<'a> {
    bolts: &'a [Bolt],
    arrivals: Vec<Vec<f32>>,
    longest: f32,
    frames: u32,
}

impl<'a> Growth<'a> {
    /// `frames` is at least 1.
    pub fn new(bolts: &'a [Bolt], frames: u32) -> Self {
        let arrivals: Vec<Vec<f32>> = bolts.iter().map(arrival).collect();
        let longest = arrivals.iter().flatten().fold(0.0f32, |a, &b| a.max(b));
        Self {
            bolts,
            arrivals,
            longest,
            frames: frames.max(1),
        }
    }

    /// The bolts as frame `frame` shows them, each segment's `parent` renumbered to
    /// its place in the grown bolt (a segment's parents and the segments it continues
    /// arrive no later than it does, so they are always there).
    pub fn frame(&self, frame: u32) -> Vec<Bolt> {
        self.at((frame + 1).min(self.frames) as f32 / self.frames as f32)
    }

    /// The bolts grown to `share` (0 to 1) of the longest arrival.
    pub fn at(&self, share: f32) -> Vec<Bolt> {
        let reached = self.longest * share.clamp(0.0, 1.0);
        self.bolts
            .iter()
            .zip(&self.arrivals)
            .map(|(bolt, arrived)| {
                let mut place = vec![None; bolt.segments.len()];
                let mut segments = Vec::new();
                for (i, s) in bolt.segments.iter().enumerate() {
                    if arrived[i] <= reached * 1.0001 {
                        place[i] = Some(segments.len());
                        let parent = s.parent.and_then(|p| place.get(p).copied().flatten());
                        segments.push(lightning::Segment { parent, ..*s });
                    }
                }
                Bolt { segments }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use lightning::Segment;

    fn segment(start: Vec3, end: Vec3, parent: Option<usize>) -> Segment {
        Segment {
            start,
            end,
            depth: u32::from(parent.is_some()),
            radius: 0.02,
            parent,
        }
    }

    /// A main channel of three unit segments down from y = 3, and a branch of two
    /// off its first segment's far end.
    fn forked() -> Bolt {
        let y = |h: f32| Vec3::new(0.0, h, 0.0);
        let side = |x: f32, h: f32| Vec3::new(x, h, 0.0);
        Bolt {
            segments: vec![
                segment(y(3.0), y(2.0), None),
                segment(y(2.0), y(1.0), None),
                segment(y(1.0), y(0.0), None),
                segment(y(2.0), side(1.0, 2.0), Some(0)),
                segment(side(1.0, 2.0), side(1.0, 0.0), None),
            ],
        }
    }

    #[test]
    fn arrival_follows_parents_and_the_segments_continued() {
        assert_eq!(arrival(&forked()), vec![1.0, 2.0, 3.0, 2.0, 4.0]);
    }

    #[test]
    fn a_parent_that_is_not_an_earlier_segment_counts_as_none() {
        let mut bolt = forked();
        bolt.segments[3].parent = Some(99);
        bolt.segments[1].parent = Some(1);
        assert_eq!(arrival(&bolt), vec![1.0, 2.0, 3.0, 4.0, 6.0]);
    }

    #[test]
    fn frames_grow_from_the_start_and_the_last_shows_every_segment() {
        let bolts = [forked()];
        let growth = Growth::new(&bolts, 4);
        let counts: Vec<usize> = (0..4).map(|f| growth.frame(f)[0].segments.len()).collect();
        assert_eq!(counts, vec![1, 3, 4, 5]);
        assert_eq!(growth.frame(3)[0].segments, bolts[0].segments);
        let second = &growth.frame(1)[0].segments;
        assert_eq!(second[0], bolts[0].segments[0], "the start comes first");
        assert_eq!(
            second[2], bolts[0].segments[3],
            "the branch at its parent's arrival"
        );
    }

    #[test]
    fn a_grown_bolts_parents_point_into_it() {
        let mut bolt = forked();
        // A second branch, off the main channel's last segment, listed last.
        let bottom = Vec3::ZERO;
        bolt.segments
            .push(segment(bottom, Vec3::new(-0.5, 0.0, 0.0), Some(2)));
        let bolts = [bolt];
        let growth = Growth::new(&bolts, 8);
        for f in 0..8 {
            let grown = &growth.frame(f)[0];
            for (i, s) in grown.segments.iter().enumerate() {
                if let Some(p) = s.parent {
                    assert!(p < i, "frame {f}: segment {i}'s parent {p}");
                    assert_eq!(grown.segments[p].end, s.start, "frame {f}: segment {i}");
                }
            }
        }
    }
}
