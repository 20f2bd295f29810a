//! The splines behind storm's spline mode, with no GPU: each spline's document and
//! the bolt it generates (regenerated on every edit, so the two always agree), the
//! selected spline and control point, and the placement plane. Points are added on a
//! plane facing the camera, through the selected point, and moved in the view plane or
//! along the view axis: the seed's editor was flat, this one places points in depth.
//!
//! An edit that would leave a spline the model refuses (fewer points than its order,
//! an order or resolution past its limit, a bolt past its budget) is refused and
//! changes nothing.

use std::sync::Arc;

use glam::Vec3;
use lightning::document::BoltDocument;
use lightning::spline_document::{MAX_ORDER, SPLINE_BUDGET, SplineColors};
use lightning::{Bolt, SplineDocument, SplineModel};

/// How far from the cursor's ray a control point may be to be picked, in radians.
pub const PICK_ANGLE: f32 = 0.035;
/// How much PageUp and PageDown move the placement plane.
pub const DEPTH_STEP: f32 = 1.15;
/// The order and resolution of a new spline.
pub const NEW_ORDER: usize = 3;
pub const NEW_RESOLUTION: usize = 64;
/// The most splines and grown strikes a storm has, and the most segments all their
/// bolts have together (a spline's bolt has at most `SPLINE_BUDGET`): a storm file of
/// many small splines can ask for no more than this.
pub const MAX_SPLINES: usize = 256;
pub const MAX_SEGMENTS: usize = 200_000;
/// A new spline's length: it starts as a short vertical stroke, top down.
const NEW_LENGTH: f32 = 2.0;

/// The colours of a bolt whose spline gives none, and of the grown strikes: the
/// raytrace pass's.
pub const DEFAULT_COLORS: SplineColors = SplineColors {
    channel: raytrace::CHANNEL_COLOR,
    glow: raytrace::GLOW_COLOR,
};

/// A spline and the bolt it generates. The bolt is shared between copies (the undo
/// history's), so a step costs the documents, not the bolts: one bolt of up to the
/// budget per spline edited.
#[derive(Clone, Debug, PartialEq)]
pub struct EditedSpline {
    document: SplineDocument,
    bolt: Arc<Bolt>,
}

impl EditedSpline {
    /// The spline and its bolt; the model's refusal when it has none.
    pub fn new(document: SplineDocument) -> anyhow::Result<Self> {
        let bolt = Arc::new(document.bolt()?);
        Ok(Self { document, bolt })
    }

    pub fn document(&self) -> &SplineDocument {
        &self.document
    }

    pub fn bolt(&self) -> &Bolt {
        &self.bolt
    }

    /// The colours its bolt is drawn in.
    pub fn colors(&self) -> SplineColors {
        self.document.colors.unwrap_or(DEFAULT_COLORS)
    }
}

/// A strike grown by DBM (`super::strike::grow`): its bolt's document, kept as it
/// grew (growing it again takes time), and the bolt.
#[derive(Clone, Debug, PartialEq)]
pub struct GrownStrike {
    document: BoltDocument,
    bolt: Arc<Bolt>,
}

impl GrownStrike {
    pub fn new(document: BoltDocument) -> Self {
        let bolt = Arc::new(document.bolt());
        Self { document, bolt }
    }

    pub fn document(&self) -> &BoltDocument {
        &self.document
    }

    pub fn bolt(&self) -> &Bolt {
        &self.bolt
    }
}

/// The selected control point: its spline and index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PointRef {
    pub spline: usize,
    pub point: usize,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Splines {
    items: Vec<EditedSpline>,
    selected: usize,
    point: Option<usize>,
    /// The placement plane's distance from the eye along the view direction; `None`
    /// puts it through the selected point (or the selected spline's last point).
    depth: Option<f32>,
    /// The strikes grown by DBM, which have no spline (drawn in `DEFAULT_COLORS`).
    strikes: Vec<GrownStrike>,
}

impl Splines {
    /// The splines of `documents`, each with its bolt, and the grown `strikes`.
    pub fn new(documents: Vec<SplineDocument>, strikes: Vec<BoltDocument>) -> anyhow::Result<Self> {
        if documents.len() + strikes.len() > MAX_SPLINES {
            anyhow::bail!(
                "{} splines and {} strikes; a storm may have at most {MAX_SPLINES} together",
                documents.len(),
                strikes.len()
            );
        }
        let items = documents
            .into_iter()
            .enumerate()
            .map(|(k, d)| EditedSpline::new(d).map_err(|e| e.context(format!("spline {k}"))))
            .collect::<anyhow::Result<_>>()?;
        let splines = Self {
            items,
            strikes: strikes.into_iter().map(GrownStrike::new).collect(),
            ..Self::default()
        };
        splines.check_segments()?;
        Ok(splines)
    }

    pub fn iter(&self) -> impl Iterator<Item = &EditedSpline> {
        self.items.iter()
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn documents(&self) -> Vec<SplineDocument> {
        self.items.iter().map(|s| s.document.clone()).collect()
    }

    /// Every spline's bolt, in order.
    pub fn bolts(&self) -> impl Iterator<Item = &Bolt> {
        self.items.iter().map(|s| s.bolt.as_ref())
    }

    /// The strikes grown by DBM.
    pub fn strikes(&self) -> impl Iterator<Item = &GrownStrike> {
        self.strikes.iter()
    }

    /// Every bolt drawn: the splines', then the grown strikes'.
    pub fn all_bolts(&self) -> impl Iterator<Item = &Bolt> {
        self.colored_bolts().map(|(bolt, _)| bolt)
    }

    /// Every bolt drawn, with the colours it is drawn in.
    pub fn colored_bolts(&self) -> impl Iterator<Item = (&Bolt, SplineColors)> {
        let splines = self.items.iter().map(|s| (s.bolt(), s.colors()));
        splines.chain(self.strikes.iter().map(|s| (s.bolt(), DEFAULT_COLORS)))
    }

    /// Adds a strike grown by DBM.
    pub fn push_strike(&mut self, document: BoltDocument) -> anyhow::Result<()> {
        if self.items.len() + self.strikes.len() >= MAX_SPLINES {
            anyhow::bail!("a storm may have at most {MAX_SPLINES} splines and strikes");
        }
        self.strikes.push(GrownStrike::new(document));
        if let Err(e) = self.check_segments() {
            self.strikes.pop();
            return Err(e);
        }
        Ok(())
    }

    /// The selected spline, if there is any.
    pub fn selected(&self) -> Option<&EditedSpline> {
        self.items.get(self.selected)
    }

    pub fn selected_index(&self) -> Option<usize> {
        (self.selected < self.items.len()).then_some(self.selected)
    }

    /// The selected control point, if any.
    pub fn point(&self) -> Option<PointRef> {
        let p = self.point?;
        let spline = self.selected_index()?;
        (p < self.items[spline].document.control.len()).then_some(PointRef { spline, point: p })
    }

    /// Where the selected control point is.
    pub fn point_position(&self) -> Option<Vec3> {
        let p = self.point()?;
        Some(self.items[p.spline].document.control[p.point])
    }

    /// Selects the next spline (wrapping), with no point selected.
    pub fn next(&mut self) {
        self.selected = (self.selected + 1) % self.items.len().max(1);
        self.point = None;
    }

    /// Selects the control point nearest the cursor's ray (within `PICK_ANGLE`) in
    /// any spline, or none. Returns the selection.
    pub fn pick(&mut self, origin: Vec3, direction: Vec3) -> Option<PointRef> {
        let mut best: Option<(f32, PointRef)> = None;
        for (s, spline) in self.items.iter().enumerate() {
            for (p, &at) in spline.document.control.iter().enumerate() {
                let to = at - origin;
                if to.dot(direction) <= 0.0 {
                    continue;
                }
                let angle = angle(direction, to);
                if angle < PICK_ANGLE && best.is_none_or(|(a, _)| angle < a) {
                    best = Some((
                        angle,
                        PointRef {
                            spline: s,
                            point: p,
                        },
                    ));
                }
            }
        }
        self.point = best.map(|(_, r)| r.point);
        if let Some((_, r)) = best {
            self.selected = r.spline;
        }
        best.map(|(_, r)| r)
    }

    /// The placement plane's distance from `eye` along `forward`: set by PageUp and
    /// PageDown, else through the selected point, else the selected spline's last
    /// point, else `fallback` (the clouds' centre).
    pub fn placement_depth(&self, eye: Vec3, forward: Vec3, fallback: Vec3) -> f32 {
        self.depth.unwrap_or_else(|| {
            let through = self
                .point_position()
                .or_else(|| self.selected()?.document.control.last().copied())
                .unwrap_or(fallback);
            (through - eye).dot(forward).max(0.1)
        })
    }

    /// Moves the placement plane away from the eye (`steps` > 0) or nearer, no nearer
    /// than 0.1 and no farther than `reach`.
    pub fn move_depth(&mut self, eye: Vec3, forward: Vec3, fallback: Vec3, steps: i32, reach: f32) {
        let depth = self.placement_depth(eye, forward, fallback) * DEPTH_STEP.powi(steps);
        self.depth = Some(depth.clamp(0.1, reach.max(0.1)));
    }

    /// Adds a control point where the ray meets the placement plane, after the
    /// selected point (or at the end of the selected spline), and selects it. With no
    /// spline, starts one there (`start`).
    pub fn add_point(
        &mut self,
        origin: Vec3,
        direction: Vec3,
        forward: Vec3,
        fallback: Vec3,
    ) -> anyhow::Result<PointRef> {
        let at = on_plane(
            origin,
            direction,
            forward,
            self.placement_depth(origin, forward, fallback),
        );
        let Some(s) = self.selected_index() else {
            return self.start(at, 0);
        };
        let index = self
            .point()
            .map_or(self.items[s].document.control.len(), |p| p.point + 1);
        self.edit(s, |d| d.control.insert(index, at))?;
        self.point = Some(index);
        Ok(PointRef {
            spline: s,
            point: index,
        })
    }

    /// Starts a new spline at `top`: a vertical stroke of `NEW_ORDER` points going
    /// down from it, with `seed`, and selects its first point.
    pub fn start(&mut self, top: Vec3, seed: u64) -> anyhow::Result<PointRef> {
        let control = (0..NEW_ORDER)
            .map(|k| top - Vec3::Y * (NEW_LENGTH * k as f32 / (NEW_ORDER - 1) as f32))
            .collect();
        self.push(SplineDocument {
            order: NEW_ORDER,
            resolution: NEW_RESOLUTION,
            control,
            seed,
            params: SplineModel::default(),
            colors: None,
        })?;
        self.point = Some(0);
        Ok(PointRef {
            spline: self.selected,
            point: 0,
        })
    }

    /// Adds a spline (a strike's, or a new one) and selects it, with no point selected.
    pub fn push(&mut self, document: SplineDocument) -> anyhow::Result<()> {
        if self.items.len() + self.strikes.len() >= MAX_SPLINES {
            anyhow::bail!("a storm may have at most {MAX_SPLINES} splines and strikes");
        }
        self.items.push(EditedSpline::new(document)?);
        if let Err(e) = self.check_segments() {
            self.items.pop();
            return Err(e);
        }
        self.selected = self.items.len() - 1;
        self.point = None;
        Ok(())
    }

    /// Moves the selected control point to `to`.
    pub fn move_point(&mut self, to: Vec3) -> anyhow::Result<()> {
        let p = self.point().ok_or_else(|| {
            anyhow::anyhow!("no control point is selected (right-click picks one)")
        })?;
        self.edit(p.spline, |d| d.control[p.point] = to)
    }

    /// Removes the selected control point and selects the one before it; refused
    /// when the spline has no more points than its order.
    pub fn delete_point(&mut self) -> anyhow::Result<()> {
        let p = self.point().ok_or_else(|| {
            anyhow::anyhow!("no control point is selected (right-click picks one)")
        })?;
        let d = &self.items[p.spline].document;
        if d.control.len() <= d.order {
            anyhow::bail!(
                "a spline of order {} keeps at least {} control points (lower the order first)",
                d.order,
                d.order
            );
        }
        self.edit(p.spline, |d| {
            d.control.remove(p.point);
        })?;
        self.point = Some(p.point.saturating_sub(1));
        Ok(())
    }

    /// Raises (`step` > 0) or lowers the selected spline's order by one.
    pub fn step_order(&mut self, step: i32) -> anyhow::Result<()> {
        let s = self.require()?;
        let order = self.items[s]
            .document
            .order
            .saturating_add_signed(step as isize);
        self.set_order(order)
    }

    /// Sets the selected spline's order, within 2 and the smaller of `MAX_ORDER` and
    /// its number of points.
    pub fn set_order(&mut self, order: usize) -> anyhow::Result<()> {
        let s = self.require()?;
        let points = self.items[s].document.control.len();
        let top = MAX_ORDER.min(points);
        if !(2..=top).contains(&order) {
            anyhow::bail!(
                "the order stays between 2 and {top} (at most {MAX_ORDER}, and no more than the \
                 spline's {points} control points)"
            );
        }
        self.edit(s, |d| d.order = order)
    }

    /// Doubles (`step` > 0) or halves the selected spline's resolution.
    pub fn step_resolution(&mut self, step: i32) -> anyhow::Result<()> {
        let s = self.require()?;
        let now = self.items[s].document.resolution;
        self.set_resolution(if step > 0 {
            now.saturating_mul(2)
        } else {
            now / 2
        })
    }

    /// Sets the selected spline's resolution, within 2 and the segment budget.
    pub fn set_resolution(&mut self, resolution: usize) -> anyhow::Result<()> {
        let s = self.require()?;
        if !(2..=SPLINE_BUDGET).contains(&resolution) {
            anyhow::bail!("the resolution stays between 2 and {SPLINE_BUDGET}");
        }
        self.edit(s, |d| d.resolution = resolution)
    }

    /// Sets the colours the selected spline's bolt is drawn in.
    pub fn set_colors(&mut self, colors: SplineColors) -> anyhow::Result<()> {
        let s = self.require()?;
        self.edit(s, |d| d.colors = Some(colors))
    }

    /// Sets the selected spline's seed and model parameters.
    pub fn set_model(&mut self, seed: u64, params: SplineModel) -> anyhow::Result<()> {
        let s = self.require()?;
        self.edit(s, |d| {
            d.seed = seed;
            d.params = params;
        })
    }

    fn require(&self) -> anyhow::Result<usize> {
        self.selected_index()
            .ok_or_else(|| anyhow::anyhow!("there is no spline (N starts one, S a strike)"))
    }

    /// Changes spline `s`'s document by `change` and regenerates its bolt; refused,
    /// changing nothing, when the model refuses the result.
    fn edit(&mut self, s: usize, change: impl FnOnce(&mut SplineDocument)) -> anyhow::Result<()> {
        let mut document = self.items[s].document.clone();
        change(&mut document);
        let before = std::mem::replace(&mut self.items[s], EditedSpline::new(document)?);
        if let Err(e) = self.check_segments() {
            self.items[s] = before;
            return Err(e);
        }
        Ok(())
    }

    /// Refuses bolts of more than `MAX_SEGMENTS` segments together.
    fn check_segments(&self) -> anyhow::Result<()> {
        let total: usize = self.all_bolts().map(|b| b.segments.len()).sum();
        if total > MAX_SEGMENTS {
            anyhow::bail!(
                "the bolts would have {total} segments together; a storm's may have at most \
                 {MAX_SEGMENTS} (lower a resolution or lengthen the segments)"
            );
        }
        Ok(())
    }
}

/// The angle between two directions, in radians.
pub fn angle(a: Vec3, b: Vec3) -> f32 {
    a.normalize_or_zero()
        .dot(b.normalize_or_zero())
        .clamp(-1.0, 1.0)
        .acos()
}

/// Where the ray from `origin` along `direction` meets the plane facing `forward` at
/// `depth` from the origin (rays nearly along the plane are taken as just off it).
pub fn on_plane(origin: Vec3, direction: Vec3, forward: Vec3, depth: f32) -> Vec3 {
    origin + direction * (depth / direction.dot(forward).max(1e-3))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A camera at z = 10 looking down -z, and the ray through (x, y) on the plane z = 0.
    fn ray(x: f32, y: f32) -> (Vec3, Vec3) {
        let eye = Vec3::new(0.0, 0.0, 10.0);
        (eye, (Vec3::new(x, y, 0.0) - eye).normalize())
    }

    const FORWARD: Vec3 = Vec3::NEG_Z;

    fn one_spline() -> Splines {
        let mut s = Splines::default();
        s.start(Vec3::new(0.0, 2.0, 0.0), 5).unwrap();
        s
    }

    #[test]
    fn a_new_spline_is_a_vertical_stroke_with_its_bolt() {
        let s = one_spline();
        let d = s.selected().unwrap().document();
        assert_eq!(d.control.len(), NEW_ORDER);
        assert_eq!(d.control[0], Vec3::new(0.0, 2.0, 0.0));
        assert_eq!(*d.control.last().unwrap(), Vec3::ZERO);
        assert_eq!(s.selected().unwrap().bolt(), &d.bolt().unwrap());
    }

    #[test]
    fn clicks_add_points_after_the_selected_one_on_the_plane_through_it() {
        let mut s = one_spline();
        let (eye, dir) = ray(1.0, 1.0);
        let added = s.add_point(eye, dir, FORWARD, Vec3::ZERO).unwrap();
        assert_eq!(
            added,
            PointRef {
                spline: 0,
                point: 1
            }
        );
        let d = s.selected().unwrap().document();
        assert!(
            d.control[1].abs_diff_eq(Vec3::new(1.0, 1.0, 0.0), 1e-5),
            "{}",
            d.control[1]
        );
        assert_eq!(d.control.len(), 4);
        assert_eq!(
            s.selected().unwrap().bolt(),
            &d.bolt().unwrap(),
            "the bolt follows"
        );
        // PageUp pushes the plane away: the next point is deeper.
        s.move_depth(eye, FORWARD, Vec3::ZERO, 2, 100.0);
        s.add_point(eye, ray(0.0, 0.0).1, FORWARD, Vec3::ZERO)
            .unwrap();
        let z = s.point_position().unwrap().z;
        assert!(
            (z - (10.0 - 10.0 * DEPTH_STEP * DEPTH_STEP)).abs() < 1e-3,
            "{z}"
        );
    }

    #[test]
    fn the_nearest_point_under_the_cursor_is_picked_in_any_spline() {
        let mut s = one_spline();
        s.start(Vec3::new(3.0, 2.0, -4.0), 6).unwrap();
        let (eye, _) = ray(0.0, 0.0);
        let towards = |p: Vec3| (p - eye).normalize();
        assert_eq!(
            s.pick(eye, towards(Vec3::new(0.0, 1.0, 0.0))),
            Some(PointRef {
                spline: 0,
                point: 1
            })
        );
        assert_eq!(
            s.pick(eye, towards(Vec3::new(3.0, 2.0, -4.0))),
            Some(PointRef {
                spline: 1,
                point: 0
            })
        );
        assert_eq!(s.pick(eye, towards(Vec3::new(-3.0, 0.0, 0.0))), None);
        assert_eq!(s.point(), None);
    }

    #[test]
    fn moving_a_point_in_depth_makes_the_bolt_leave_the_plane() {
        let mut s = one_spline();
        s.pick(
            ray(0.0, 0.0).0,
            (Vec3::new(0.0, 1.0, 0.0) - ray(0.0, 0.0).0).normalize(),
        );
        s.move_point(Vec3::new(0.0, 1.0, -3.0)).unwrap();
        let bolt = s.selected().unwrap().bolt();
        let deepest = bolt.segments.iter().map(|g| g.end.z).fold(0.0f32, f32::min);
        assert!(deepest < -0.8, "the bolt bends into depth: {deepest}");
    }

    #[test]
    fn deletes_orders_and_resolutions_stop_at_their_limits() {
        let mut s = one_spline();
        assert!(
            s.delete_point()
                .unwrap_err()
                .to_string()
                .contains("keeps at least 3 control points")
        );
        let before = s.clone();
        assert!(
            s.step_order(1)
                .unwrap_err()
                .to_string()
                .contains("between 2 and 3")
        );
        assert_eq!(s, before, "a refused edit changes nothing");
        s.step_order(-1).unwrap();
        assert!(s.step_order(-1).is_err(), "order 2 is the lowest");
        s.delete_point().unwrap();
        assert_eq!(s.selected().unwrap().document().control.len(), 2);
        assert!(s.delete_point().is_err(), "order 2 keeps two points");
        let mut steps = 0;
        while s.step_resolution(1).is_ok() {
            steps += 1;
        }
        assert!(s.selected().unwrap().document().resolution <= SPLINE_BUDGET);
        assert_eq!(steps, 8, "64 doubles to 16384, not past 20000");
        while s.step_resolution(-1).is_ok() {}
        assert_eq!(s.selected().unwrap().document().resolution, 2);
    }

    #[test]
    fn the_storm_holds_a_bounded_number_of_splines_and_segments() {
        let long = |seed| SplineDocument {
            order: 2,
            resolution: 4,
            control: vec![Vec3::ZERO, Vec3::new(0.0, -1000.0, 0.0)],
            seed,
            params: SplineModel {
                branch_prob: 0.0,
                ..SplineModel::default()
            },
            colors: None,
        };
        let mut s = Splines::default();
        let mut pushed = 0;
        while s.push(long(pushed)).is_ok() {
            pushed += 1;
        }
        let total: usize = s.bolts().map(|b| b.segments.len()).sum();
        assert!(
            total <= MAX_SEGMENTS && pushed >= 1,
            "{pushed} bolts, {total} segments"
        );
        let many = vec![long(0); MAX_SPLINES + 1];
        assert!(Splines::new(many, Vec::new()).is_err());
    }

    #[test]
    fn with_no_spline_a_click_starts_one_and_edits_say_why_not() {
        let mut s = Splines::default();
        assert!(
            s.step_order(1)
                .unwrap_err()
                .to_string()
                .contains("N starts one")
        );
        let (eye, dir) = ray(0.5, 0.5);
        s.add_point(eye, dir, FORWARD, Vec3::ZERO).unwrap();
        assert_eq!(s.len(), 1);
        s.next();
        assert_eq!(
            (s.selected_index(), s.point()),
            (Some(0), None),
            "Tab wraps"
        );
    }
}
