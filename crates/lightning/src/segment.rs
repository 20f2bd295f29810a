use glam::Vec3;

/// One straight piece of a bolt.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Segment {
    pub start: Vec3,
    pub end: Vec3,
    /// 0 on the main channel, 1 on its branches, and so on.
    pub depth: u32,
    /// Half the width of the channel here (the renderer's w).
    pub radius: f32,
    /// The segment this one's branch grew from (`None` on the main channel and for a
    /// branch's later segments, which continue the segment before them).
    pub parent: Option<usize>,
}

impl Segment {
    pub fn length(&self) -> f32 {
        (self.end - self.start).length()
    }
}

/// A bolt: its main channel first, in order from its start, then its branches, each
/// branch's segments in order and contiguous.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bolt {
    pub segments: Vec<Segment>,
}

impl Bolt {
    /// The main channel (depth 0), in order.
    pub fn main_channel(&self) -> &[Segment] {
        let n = self.segments.iter().take_while(|s| s.depth == 0).count();
        &self.segments[..n]
    }

    /// How many branches grew off other segments.
    pub fn branch_count(&self) -> usize {
        self.segments.iter().filter(|s| s.parent.is_some()).count()
    }

    pub fn max_depth(&self) -> u32 {
        self.segments.iter().map(|s| s.depth).max().unwrap_or(0)
    }

    /// Wavefront OBJ: one `v` per segment end and one `l` per segment.
    pub fn to_obj(&self) -> String {
        let mut out = Vec::new();
        self.write_obj(&mut out).expect("writing to memory");
        String::from_utf8(out).expect("OBJ is ASCII")
    }

    /// `to_obj`, streamed into `w` (a bolt of millions of segments is never one
    /// string in memory).
    pub fn write_obj(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        writeln!(w, "# frankenlab lightning bolt")?;
        for s in &self.segments {
            writeln!(
                w,
                "v {} {} {}\nv {} {} {}",
                s.start.x, s.start.y, s.start.z, s.end.x, s.end.y, s.end.z
            )?;
        }
        for i in 0..self.segments.len() {
            writeln!(w, "l {} {}", 2 * i + 1, 2 * i + 2)?;
        }
        Ok(())
    }
}

/// Collects segments and enforces the budget as they arrive.
pub(crate) struct Builder {
    pub segments: Vec<Segment>,
    budget: usize,
}

impl Builder {
    pub fn new(budget: usize) -> Self {
        Self {
            segments: Vec::new(),
            budget,
        }
    }

    /// Adds a segment; past the budget, or with a coordinate that is not finite (the
    /// parameter checks keep that from happening; this is the last guard), an error.
    pub fn push(&mut self, segment: Segment) -> crate::Result<usize> {
        if self.segments.len() >= self.budget {
            return Err(crate::LightningError::BudgetExceeded {
                budget: self.budget,
            });
        }
        if !(segment.start.is_finite() && segment.end.is_finite() && segment.radius.is_finite()) {
            return Err(crate::LightningError::NonFiniteGeometry);
        }
        self.segments.push(segment);
        Ok(self.segments.len() - 1)
    }

    pub fn finish(self) -> Bolt {
        Bolt {
            segments: self.segments,
        }
    }
}
