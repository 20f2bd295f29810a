//! The editor behind storm's modes, with no GPU: the clouds being edited, the
//! selected cloud and ball, the depth of the placement plane, the splines
//! (`super::splines`), and one undo history for both. Every cloud edit re-meshes only
//! the chunks it touches (`clouds::Mesher`); undo restores the clouds, or the splines,
//! as they were before the edit, whichever mode made it.
//!
//! Quick edits (a ball placed, resized or deleted) change the editor in place. Long
//! ones (loading, a growth round, the threshold, undo, which re-meshes) take the
//! editor by value with a `Progress` and give back the edited one: storm runs them
//! on a copy, off the frame thread (`super::job`), so that a stopped or failed one
//! leaves the clouds as they were.

use clouds::{
    Changes, Cloud, CloudError, GrowthParams, MAX_BALLS, Mesher, Metaball, Progress, grow,
};
use glam::Vec3;

use super::splines::Splines;
use crate::logic::random::SplitMix64;

/// Edits that can be undone, oldest first dropped past this.
pub const UNDO_DEPTH: usize = 64;
/// How much + and - (or a wheel notch) scale the selected ball.
pub const RESIZE_STEP: f32 = 1.1;
/// How much PageUp and PageDown move the placement plane.
pub const DEPTH_STEP: f32 = 1.15;
/// A placed ball's radius, as a share of the cloud's mean ball radius.
const PLACED_RADIUS: f32 = 0.6;

/// The ball that is selected: its cloud and index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Selection {
    pub cloud: usize,
    pub ball: usize,
}

/// What one edit changed, as it was before: some clouds, or the splines.
#[derive(Clone)]
struct Step {
    clouds: Vec<(usize, Cloud)>,
    splines: Option<Splines>,
}

#[derive(Clone)]
pub struct Editor {
    meshers: Vec<Mesher>,
    selected_cloud: usize,
    selected_ball: Option<usize>,
    /// The placement plane's distance from the eye along the view direction; `None`
    /// puts it through the selected cloud's centre.
    depth: Option<f32>,
    splines: Splines,
    /// Each edit's clouds or splines as they were before it.
    undo: Vec<Step>,
    /// Growth rounds and random additions so far (each seeds the next).
    edits: u64,
    seed: u64,
}

impl Editor {
    pub fn new(clouds: &[Cloud], seed: u64) -> Result<Self, CloudError> {
        Self::with_progress(clouds, Splines::default(), seed, &Progress::new())
    }

    /// The editor of `clouds` and `splines`, counting the meshing in `progress`.
    pub fn with_progress(
        clouds: &[Cloud],
        splines: Splines,
        seed: u64,
        progress: &Progress,
    ) -> Result<Self, CloudError> {
        Ok(Self {
            meshers: clouds
                .iter()
                .map(|c| Mesher::with_progress(c, progress))
                .collect::<Result<_, _>>()?,
            selected_cloud: 0,
            selected_ball: None,
            depth: None,
            splines,
            undo: Vec::new(),
            edits: 0,
            seed,
        })
    }

    pub fn meshers(&self) -> &[Mesher] {
        &self.meshers
    }

    /// Each cloud's chunks re-meshed since the last call (all of a cloud that was
    /// undone, loaded or is new).
    pub fn take_changes(&mut self) -> Vec<Changes> {
        self.meshers.iter_mut().map(Mesher::take_changes).collect()
    }

    pub fn clouds(&self) -> impl Iterator<Item = &Cloud> {
        self.meshers.iter().map(Mesher::cloud)
    }

    pub fn splines(&self) -> &Splines {
        &self.splines
    }

    /// The splines, for changes that are not edits (selection, the placement plane).
    pub fn splines_mut(&mut self) -> &mut Splines {
        &mut self.splines
    }

    /// Runs `edit` on the splines as one undo step; a refused edit changes nothing
    /// and leaves no step.
    pub fn edit_splines<T>(
        &mut self,
        edit: impl FnOnce(&mut Splines) -> anyhow::Result<T>,
    ) -> anyhow::Result<T> {
        let mut edited = self.splines.clone();
        let done = edit(&mut edited)?;
        let before = std::mem::replace(&mut self.splines, edited);
        self.push_undo(Step {
            clouds: Vec::new(),
            splines: Some(before),
        });
        Ok(done)
    }

    /// Records `before`, the splines as they were, as the next undo step: a drag's
    /// moves, made through `splines_mut`, are one step.
    pub fn record_splines(&mut self, before: Splines) {
        self.push_undo(Step {
            clouds: Vec::new(),
            splines: Some(before),
        });
    }

    /// The seed of the storm (random balls and new splines derive theirs from it).
    pub fn seed(&self) -> u64 {
        self.seed
    }

    pub fn selected_cloud(&self) -> usize {
        self.selected_cloud
    }

    pub fn selection(&self) -> Option<Selection> {
        self.selected_ball.map(|ball| Selection {
            cloud: self.selected_cloud,
            ball,
        })
    }

    /// Edits that undo can take back.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// Selects the next cloud (wrapping), with no ball selected.
    pub fn next_cloud(&mut self) {
        self.selected_cloud = (self.selected_cloud + 1) % self.meshers.len().max(1);
        self.selected_ball = None;
    }

    /// Selects the ball nearest the eye that the ray hits, in any cloud; none when it
    /// hits nothing. Returns the selection.
    pub fn pick(&mut self, origin: Vec3, direction: Vec3) -> Option<Selection> {
        let mut best: Option<(f32, Selection)> = None;
        for (c, mesher) in self.meshers.iter().enumerate() {
            for (b, ball) in mesher.cloud().balls.iter().enumerate() {
                let Some(t) = ray_sphere(origin, direction, ball.center, ball.radius) else {
                    continue;
                };
                if best.is_none_or(|(nearest, _)| t < nearest) {
                    best = Some((t, Selection { cloud: c, ball: b }));
                }
            }
        }
        self.selected_ball = best.map(|(_, s)| s.ball);
        if let Some((_, s)) = best {
            self.selected_cloud = s.cloud;
        }
        best.map(|(_, s)| s)
    }

    /// The placement plane's distance from `eye` along `forward`.
    pub fn placement_depth(&self, eye: Vec3, forward: Vec3) -> f32 {
        self.depth.unwrap_or_else(|| {
            let centre = self
                .meshers
                .get(self.selected_cloud)
                .map_or(Vec3::ZERO, |m| {
                    let (lo, hi) = m.cloud().bounds();
                    (lo + hi) * 0.5
                });
            (centre - eye).dot(forward).max(0.1)
        })
    }

    /// Moves the placement plane away from the eye (`steps` > 0) or towards it, no
    /// nearer than 0.1 and no farther than the selected cloud's far side plus its
    /// size again: a ball placed past that would stretch the cloud's grid until its
    /// own balls fall below the grid's cells and it vanishes.
    pub fn move_depth(&mut self, eye: Vec3, forward: Vec3, steps: i32) {
        let depth = self.placement_depth(eye, forward) * DEPTH_STEP.powi(steps);
        let (lo, hi) = self
            .meshers
            .get(self.selected_cloud)
            .map_or((Vec3::splat(-0.5), Vec3::splat(0.5)), |m| {
                m.cloud().bounds()
            });
        let reach = ((lo + hi) * 0.5 - eye).dot(forward) + (hi - lo).length();
        self.depth = Some(depth.clamp(0.1, reach.max(0.1)));
    }

    /// Adds a ball to the selected cloud where the ray from the eye meets the
    /// placement plane (facing the camera), and selects it.
    pub fn place(
        &mut self,
        origin: Vec3,
        direction: Vec3,
        forward: Vec3,
    ) -> Result<Selection, CloudError> {
        let depth = self.placement_depth(origin, forward);
        let along = direction.dot(forward).max(1e-3);
        let center = origin + direction * (depth / along);
        let c = self.selected_cloud;
        let cloud = self.cloud(c)?;
        let mean =
            cloud.balls.iter().map(|b| b.radius).sum::<f32>() / cloud.balls.len().max(1) as f32;
        let radius = if cloud.balls.is_empty() {
            1.0
        } else {
            mean * PLACED_RADIUS
        };
        self.step(&[c], |e| e.meshers[c].add(&[Metaball { center, radius }]))?;
        let ball = self.meshers[c].cloud().balls.len() - 1;
        self.selected_ball = Some(ball);
        Ok(Selection { cloud: c, ball })
    }

    /// Scales the selected ball's radius by `factor`; false when none is selected.
    pub fn resize_selected(&mut self, factor: f32) -> Result<bool, CloudError> {
        let Some(Selection { cloud, ball }) = self.selection() else {
            return Ok(false);
        };
        let old = self.cloud(cloud)?.balls[ball];
        let resized = Metaball {
            radius: old.radius * factor,
            ..old
        };
        self.step(&[cloud], |e| e.meshers[cloud].replace(ball, resized))?;
        Ok(true)
    }

    /// Deletes the selected ball; false when none is selected.
    pub fn delete_selected(&mut self) -> Result<bool, CloudError> {
        let Some(Selection { cloud, ball }) = self.selection() else {
            return Ok(false);
        };
        if self.cloud(cloud)?.balls.len() == 1 {
            return Err(CloudError::Invalid(
                "a cloud keeps at least one ball".into(),
            ));
        }
        self.step(&[cloud], |e| e.meshers[cloud].remove(ball))?;
        self.selected_ball = None;
        Ok(true)
    }

    /// The editor after a growth round on every cloud (one undo step). A round that
    /// would take a cloud past `MAX_BALLS` is refused before anything is added,
    /// saying how many balls it would add.
    pub fn grown(mut self, params: GrowthParams, progress: &Progress) -> Result<Self, CloudError> {
        self.edits += 1;
        let round = self.edits;
        let mut added = Vec::with_capacity(self.meshers.len());
        for (k, mesher) in self.meshers.iter().enumerate() {
            let balls = grow(mesher.cloud(), &mesher.mesh(), params, round, progress)?;
            let had = mesher.cloud().balls.len();
            if had + balls.len() > MAX_BALLS {
                return Err(CloudError::Invalid(format!(
                    "the growth round would add {} balls to cloud {k}'s {had}; a cloud may \
                     have at most {MAX_BALLS}",
                    balls.len()
                )));
            }
            added.push(balls);
        }
        self.record(self.all());
        self.meshers = std::mem::take(&mut self.meshers)
            .into_iter()
            .zip(added)
            .map(|(mesher, balls)| mesher.with_added(&balls, progress))
            .collect::<Result<_, _>>()?;
        Ok(self)
    }

    /// Three balls at random places near the selected cloud's balls.
    pub fn add_random(&mut self) -> Result<(), CloudError> {
        self.edits += 1;
        let mut rng = SplitMix64::new(self.seed ^ self.edits.wrapping_mul(0xA24B_AED4_963E_E407));
        let mut unit = || (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
        let c = self.selected_cloud;
        let existing = self.cloud(c)?.balls.clone();
        let mut added = Vec::new();
        for _ in 0..3 {
            let Some(base) =
                existing.get((unit() * existing.len() as f32) as usize % existing.len().max(1))
            else {
                break;
            };
            let offset = Vec3::new(unit() - 0.5, unit() - 0.3, unit() - 0.5) * base.radius * 2.0;
            added.push(Metaball {
                center: base.center + offset,
                radius: base.radius * (0.4 + 0.4 * unit()),
            });
        }
        self.step(&[c], |e| e.meshers[c].add(&added))?;
        Ok(())
    }

    /// The editor with every cloud's threshold scaled by `factor` (one undo step).
    pub fn threshold_scaled(
        mut self,
        factor: f32,
        progress: &Progress,
    ) -> Result<Self, CloudError> {
        self.record(self.all());
        self.meshers = std::mem::take(&mut self.meshers)
            .into_iter()
            .map(|mesher| {
                let threshold = mesher.cloud().threshold() * factor;
                mesher.with_threshold(threshold, progress)
            })
            .collect::<Result<_, _>>()?;
        Ok(self)
    }

    /// The editor with `clouds` and `splines` in place of the current ones (a load),
    /// with no selection and no undo history.
    pub fn replaced(
        self,
        clouds: &[Cloud],
        splines: Splines,
        progress: &Progress,
    ) -> Result<Self, CloudError> {
        Ok(Self {
            edits: self.edits,
            ..Self::with_progress(clouds, splines, self.seed, progress)?
        })
    }

    /// The editor with its last edit taken back, and whether there was one.
    pub fn undone(mut self, progress: &Progress) -> Result<(Self, bool), CloudError> {
        let Some(before) = self.undo.pop() else {
            return Ok((self, false));
        };
        if let Some(splines) = before.splines {
            self.splines = splines;
        }
        for (c, cloud) in before.clouds {
            self.meshers[c] = Mesher::with_progress(&cloud, progress)?;
            self.selected_cloud = c;
        }
        self.selected_ball = None;
        Ok((self, true))
    }

    fn cloud(&self, c: usize) -> Result<&Cloud, CloudError> {
        self.meshers
            .get(c)
            .map(Mesher::cloud)
            .ok_or_else(|| CloudError::Invalid(format!("no cloud {c}")))
    }

    fn all(&self) -> Vec<usize> {
        (0..self.meshers.len()).collect()
    }

    /// Records `clouds` as they are now as the next undo step.
    fn record(&mut self, clouds: Vec<usize>) {
        let before = clouds
            .into_iter()
            .map(|c| (c, self.meshers[c].cloud().clone()))
            .collect();
        self.push_undo(Step {
            clouds: before,
            splines: None,
        });
    }

    fn push_undo(&mut self, before: Step) {
        if self.undo.len() == UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.undo.push(before);
    }

    /// Runs `edit`, which changes `clouds`, as one undo step. An edit that fails
    /// leaves nothing changed (the clouds it had changed are restored) and no step.
    fn step<T>(
        &mut self,
        clouds: &[usize],
        edit: impl FnOnce(&mut Self) -> Result<T, CloudError>,
    ) -> Result<T, CloudError> {
        let before = clouds
            .iter()
            .map(|&c| Ok((c, self.cloud(c)?.clone())))
            .collect::<Result<Vec<_>, CloudError>>()?;
        match edit(self) {
            Ok(done) => {
                self.push_undo(Step {
                    clouds: before,
                    splines: None,
                });
                Ok(done)
            }
            Err(e) => {
                for (c, cloud) in before {
                    if self.meshers[c].cloud() != &cloud {
                        self.meshers[c] = Mesher::new(&cloud)?;
                    }
                }
                Err(e)
            }
        }
    }
}

/// The nearest t >= 0 where the ray meets the sphere, if it does.
fn ray_sphere(origin: Vec3, direction: Vec3, center: Vec3, radius: f32) -> Option<f32> {
    let to_center = center - origin;
    let along = to_center.dot(direction);
    let d2 = to_center.length_squared() - along * along;
    let r2 = radius * radius;
    if d2 > r2 {
        return None;
    }
    let half = (r2 - d2).sqrt();
    let t = if along - half >= 0.0 {
        along - half
    } else {
        along + half
    };
    (t >= 0.0).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clouds::FieldFunction;

    fn cloud_at(x: f32) -> Cloud {
        let mut cloud = Cloud::new(FieldFunction::Wyvill);
        cloud.grid = 24;
        cloud.balls.push(Metaball {
            center: Vec3::new(x, 0.0, 0.0),
            radius: 1.0,
        });
        cloud
    }

    fn editor() -> Editor {
        Editor::new(&[cloud_at(0.0), cloud_at(5.0)], 7).unwrap()
    }

    const GROWTH: GrowthParams = GrowthParams {
        share: 0.2,
        factor: 0.5,
    };

    fn undo(e: Editor) -> Editor {
        e.undone(&Progress::new()).unwrap().0
    }

    #[test]
    fn one_undo_history_takes_back_cloud_and_spline_edits_in_turn() {
        let mut e = editor();
        let (eye, forward) = (Vec3::new(0.0, 0.0, 10.0), Vec3::NEG_Z);
        e.place(eye, forward, forward).unwrap();
        e.edit_splines(|s| s.start(Vec3::new(0.0, 3.0, 0.0), 1))
            .unwrap();
        let before_move = e.splines().clone();
        e.edit_splines(|s| s.move_point(Vec3::new(0.5, 3.0, -1.0)))
            .unwrap();
        assert!(
            e.edit_splines(|s| s.delete_point()).is_err(),
            "a refused spline edit leaves no step"
        );
        assert_eq!(e.undo_len(), 3);
        let e = undo(e);
        assert_eq!(e.splines(), &before_move, "the move is taken back");
        let e = undo(e);
        assert!(e.splines().is_empty(), "then the new spline");
        assert_eq!(
            e.clouds().next().unwrap().balls.len(),
            2,
            "the ball is still there"
        );
        let e = undo(e);
        assert_eq!(
            e.clouds().next().unwrap().balls.len(),
            1,
            "then the placed ball"
        );
    }

    #[test]
    fn a_round_past_the_ball_limit_is_refused_before_it_runs() {
        let mut cloud = cloud_at(0.0);
        let ball = cloud.balls[0];
        cloud.balls = vec![ball; MAX_BALLS - 1];
        let e = Editor::new(&[cloud], 1).unwrap();
        let Err(refusal) = e.grown(GROWTH, &Progress::new()) else {
            panic!("a round past the limit ran");
        };
        let message = refusal.to_string();
        assert!(
            message.contains("would add")
                && message.contains(&format!("cloud 0's {}", MAX_BALLS - 1)),
            "{message}"
        );
    }

    #[test]
    fn stopped_long_edits_give_stopped() {
        let stopped = Progress::new();
        stopped.stop();
        assert!(matches!(
            editor().grown(GROWTH, &stopped),
            Err(CloudError::Stopped)
        ));
        assert!(matches!(
            editor().threshold_scaled(2.0, &stopped),
            Err(CloudError::Stopped)
        ));
    }

    const EYE: Vec3 = Vec3::new(0.0, 0.0, 10.0);
    const FORWARD: Vec3 = Vec3::NEG_Z;

    #[test]
    fn a_click_places_a_ball_on_the_plane_through_the_cloud_and_undo_takes_it_back() {
        let mut e = editor();
        let before = e.meshers()[0].mesh();
        let direction = Vec3::new(0.1, 0.0, -1.0).normalize();
        let s = e.place(EYE, direction, FORWARD).unwrap();
        assert_eq!(s, Selection { cloud: 0, ball: 1 });
        let ball = e.clouds().next().unwrap().balls[1];
        assert!(
            ball.center.z.abs() < 1e-4,
            "on the plane through the cloud's centre"
        );
        assert!((ball.center.x - 1.0).abs() < 1e-3, "where the ray meets it");
        assert!((ball.radius - PLACED_RADIUS).abs() < 1e-6);
        let (e, undone) = e.undone(&Progress::new()).unwrap();
        assert!(undone);
        assert_eq!(e.meshers()[0].mesh(), before);
        assert_eq!(e.selection(), None);
        assert!(
            !e.undone(&Progress::new()).unwrap().1,
            "nothing left to undo"
        );
    }

    #[test]
    fn page_up_moves_the_placement_plane_away() {
        let mut e = editor();
        assert!((e.placement_depth(EYE, FORWARD) - 10.0).abs() < 1e-4);
        e.move_depth(EYE, FORWARD, 1);
        let s = e.place(EYE, FORWARD, FORWARD).unwrap();
        let ball = e.clouds().next().unwrap().balls[s.ball];
        assert!((ball.center.z - (10.0 - 10.0 * DEPTH_STEP)).abs() < 1e-3);
    }

    #[test]
    fn the_placement_plane_stays_within_reach_of_the_cloud() {
        let mut e = editor();
        e.move_depth(EYE, FORWARD, 40);
        let (lo, hi) = e.clouds().next().unwrap().bounds();
        let reach = 10.0 + (hi - lo).length();
        assert!((e.placement_depth(EYE, FORWARD) - reach).abs() < 1e-3);
        e.move_depth(EYE, FORWARD, -200);
        assert!((e.placement_depth(EYE, FORWARD) - 0.1).abs() < 1e-6);
    }

    #[test]
    fn a_right_click_selects_the_nearest_ball_it_hits_in_any_cloud() {
        let mut e = editor();
        let toward_second = (Vec3::new(5.0, 0.0, 0.0) - EYE).normalize();
        assert_eq!(
            e.pick(EYE, toward_second),
            Some(Selection { cloud: 1, ball: 0 })
        );
        assert_eq!(e.selected_cloud(), 1);
        assert_eq!(e.pick(EYE, Vec3::Y), None);
        assert_eq!(e.selection(), None);
        assert_eq!(e.selected_cloud(), 1, "a miss keeps the cloud");
        e.next_cloud();
        assert_eq!(e.selected_cloud(), 0, "Tab wraps");
    }

    #[test]
    fn resizing_and_deleting_act_on_the_selection_only() {
        let mut e = editor();
        assert!(!e.resize_selected(2.0).unwrap(), "nothing selected");
        assert!(!e.delete_selected().unwrap());
        e.place(EYE, FORWARD, FORWARD).unwrap();
        assert!(e.resize_selected(RESIZE_STEP).unwrap());
        let radius = e.clouds().next().unwrap().balls[1].radius;
        assert!((radius - PLACED_RADIUS * RESIZE_STEP).abs() < 1e-5);
        assert!(e.delete_selected().unwrap());
        assert_eq!(e.clouds().next().unwrap().balls.len(), 1);
        e.pick(EYE, FORWARD);
        assert!(e.delete_selected().is_err(), "a cloud keeps one ball");
        assert_eq!(
            e.undo_len(),
            3,
            "place, resize and delete; the refusal is not an edit"
        );
        let e = undo(undo(e));
        let radius = e.clouds().next().unwrap().balls[1].radius;
        assert!(
            (radius - PLACED_RADIUS).abs() < 1e-5,
            "undo goes back one edit at a time"
        );
    }

    #[test]
    fn a_threshold_change_across_clouds_is_one_undo_step() {
        let e = editor();
        let before: Vec<f32> = e.clouds().map(Cloud::threshold).collect();
        let e = e.threshold_scaled(1.5, &Progress::new()).unwrap();
        assert!(e.clouds().zip(&before).all(|(c, b)| c.threshold() > *b));
        let e = undo(e);
        let after: Vec<f32> = e.clouds().map(Cloud::threshold).collect();
        assert_eq!(after, before);
    }

    #[test]
    fn growth_and_random_balls_are_undone_whole() {
        let e = editor();
        let sizes = |e: &Editor| e.clouds().map(|c| c.balls.len()).collect::<Vec<_>>();
        let start = sizes(&e);
        let mut e = e.grown(GROWTH, &Progress::new()).unwrap();
        e.add_random().unwrap();
        assert!(sizes(&e).iter().zip(&start).any(|(a, b)| a > b));
        let e = undo(undo(e));
        assert_eq!(sizes(&e), start);
    }

    #[test]
    fn a_refused_placement_changes_nothing_and_leaves_no_undo_step() {
        let mut e = editor();
        // A ray that is not a direction puts the ball nowhere: the cloud refuses it.
        assert!(e.place(EYE, Vec3::NAN, FORWARD).is_err());
        assert_eq!(e.undo_len(), 0);
        assert_eq!(e.clouds().next().unwrap().balls.len(), 1);
    }

    #[test]
    fn undo_keeps_a_bounded_history() {
        let mut e = editor();
        for _ in 0..UNDO_DEPTH + 5 {
            e = e.threshold_scaled(1.01, &Progress::new()).unwrap();
        }
        assert_eq!(e.undo_len(), UNDO_DEPTH);
    }

    #[test]
    fn rays_meet_spheres_in_front_only() {
        let hit = ray_sphere(Vec3::ZERO, Vec3::X, Vec3::new(5.0, 0.0, 0.0), 1.0);
        assert_eq!(hit, Some(4.0));
        assert_eq!(
            ray_sphere(Vec3::ZERO, Vec3::NEG_X, Vec3::new(5.0, 0.0, 0.0), 1.0),
            None
        );
        assert_eq!(
            ray_sphere(Vec3::ZERO, Vec3::X, Vec3::ZERO, 1.0),
            Some(1.0),
            "from inside"
        );
        assert_eq!(
            ray_sphere(Vec3::ZERO, Vec3::Y, Vec3::new(5.0, 0.0, 0.0), 1.0),
            None
        );
    }
}
