//! A bolt cut into chains: runs of segments that continue one another, each swept as
//! one tube.
//!
//! A tube's segment must be longer than its width: where a segment is shorter than
//! its radius, the mitres at its two ends cross and the tube folds over itself (a
//! spark's steps are often shorter than its channel is wide, and every step is
//! shorter than the glow shell). So the chain's segments are gathered into spans at
//! least [`SPAN_WIDTHS`] radii long, and each span is one segment of the tube, from
//! its first segment's start to its last segment's end. The dropped corners lie
//! within about a radius of the tube's axis, inside the tube.

use std::ops::Range;

use glam::Vec3;
use lightning::Bolt;

/// How many radii long a tube's segment is at least (two: a segment between two
/// right-angle mitres just does not fold).
pub const SPAN_WIDTHS: f32 = 2.0;

/// One run of segments, each starting where the one before it ends, as a tube's path.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The path: the first span's start, then every span's end.
    pub points: Vec<Vec3>,
    /// Each span's radius: the mean of its segments'.
    pub radii: Vec<f32>,
    /// The bolt's segments in each span, consecutive.
    pub spans: Vec<Range<usize>>,
}

/// The bolt's chains, with `radius` giving a tube's radius from a segment's (the
/// channel's own, or the glow's width). A segment continues the chain of the segment
/// before it when it has no parent and starts where that one ends (the bolt's
/// layout: the main channel first, each branch's segments in order); a segment with a
/// parent starts a branch, which is a new chain. A chain whose ends are (nearly) one
/// point is left out.
pub fn chains(bolt: &Bolt, radius: impl Fn(f32) -> f32) -> Vec<Chain> {
    let mut runs: Vec<Range<usize>> = Vec::new();
    for (i, s) in bolt.segments.iter().enumerate() {
        let continues = i > 0 && s.parent.is_none() && bolt.segments[i - 1].end == s.start;
        match runs.last_mut() {
            Some(run) if continues => run.end = i + 1,
            _ => runs.push(i..i + 1),
        }
    }
    runs.into_iter()
        .filter_map(|run| spans(bolt, run, &radius))
        .collect()
}

/// One run's spans.
fn spans(bolt: &Bolt, run: Range<usize>, radius: &impl Fn(f32) -> f32) -> Option<Chain> {
    let segments = &bolt.segments;
    let mut spans: Vec<Range<usize>> = Vec::new();
    let mut first = run.start;
    for i in run.clone() {
        let from = segments[first].start;
        if from.distance(segments[i].end) >= SPAN_WIDTHS * radius(segments[first].radius) {
            spans.push(first..i + 1);
            first = i + 1;
        }
    }
    if first < run.end {
        match spans.last_mut() {
            Some(last) => last.end = run.end,
            None => {
                let (a, b) = (segments[run.start].start, segments[run.end - 1].end);
                if a.distance(b) <= 1e-4 * radius(segments[run.start].radius) {
                    return None;
                }
                spans.push(run.clone());
            }
        }
    }
    let mut points = vec![segments[run.start].start];
    points.extend(spans.iter().map(|s| segments[s.end - 1].end));
    let radii = spans
        .iter()
        .map(|s| {
            let sum: f32 = segments[s.clone()].iter().map(|g| radius(g.radius)).sum();
            sum / s.len() as f32
        })
        .collect();
    Some(Chain {
        points,
        radii,
        spans,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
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

    #[test]
    fn branches_and_jumps_start_new_chains() {
        let (a, b, c, d) = (Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.0, 0.0), Vec3::Y);
        let bolt = Bolt {
            segments: vec![
                segment(a, b, None),
                segment(b, c, None),
                segment(b, d, Some(0)),
                segment(d, d + Vec3::Y, None),
                // Not where the last one ended: a separate piece.
                segment(c, c + Vec3::Y, None),
                // No length: it joins the span before it.
                segment(c + Vec3::Y, c + Vec3::Y, None),
                // A piece of no length: left out.
                segment(a, a, Some(0)),
            ],
        };
        let got = chains(&bolt, |r| r);
        let spans: Vec<Vec<Range<usize>>> = got.iter().map(|c| c.spans.clone()).collect();
        assert_eq!(spans, vec![vec![0..1, 1..2], vec![2..3, 3..4], vec![4..6]]);
        assert_eq!(got[1].points, vec![b, d, d + Vec3::Y]);
        assert_eq!(got[2].points, vec![c, c + Vec3::Y]);
    }

    #[test]
    fn short_segments_gather_into_spans_of_two_radii() {
        // Twenty steps of 0.01 along a zigzag, radius 0.02: spans of at least 0.04.
        let mut segments = Vec::new();
        let mut p = Vec3::ZERO;
        for i in 0..20 {
            let q = p + Vec3::new(0.01, if i % 2 == 0 { 0.002 } else { -0.002 }, 0.0);
            segments.push(segment(p, q, None));
            p = q;
        }
        let bolt = Bolt { segments };
        let got = chains(&bolt, |r| r);
        assert_eq!(got.len(), 1);
        let chain = &got[0];
        assert_eq!(chain.spans.first().unwrap().start, 0);
        assert_eq!(chain.spans.last().unwrap().end, 20);
        for pair in chain.spans.windows(2) {
            assert_eq!(pair[0].end, pair[1].start);
        }
        for w in chain.points.windows(2) {
            assert!(w[0].distance(w[1]) >= 0.04 - 1e-6);
        }
        assert_eq!(chain.points.last(), Some(&p));
        // A wider tube (the glow's) takes longer spans.
        let wide = chains(&bolt, |r| 3.0 * r);
        assert!(wide[0].spans.len() < chain.spans.len());
    }

    #[test]
    fn every_segment_of_a_generated_bolt_is_in_one_span() {
        for seed in 0..4 {
            let bolt = lightning::branching(&lightning::BranchingParams::default(), seed).unwrap();
            let mut seen = vec![0; bolt.segments.len()];
            for chain in chains(&bolt, |r| r) {
                for span in chain.spans {
                    for i in span {
                        seen[i] += 1;
                    }
                }
            }
            assert!(seen.iter().all(|&n| n == 1), "seed {seed}");
        }
    }
}
