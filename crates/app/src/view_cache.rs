//! What the views draw from, built by the app (never by a view): the renderer's
//! overlays and their key and generation, the top view's texture, and where each view
//! was last drawn (for the camera presets, picking and tests).

use std::sync::Arc;

use iaca::{NodeId, World};

use super::document::Document;
use super::rival::Extras;
use super::run::RunState;
use super::state::{AppState, Layers};
use super::topview::{self, TopTransform};
use super::worker::IterSnapshot;
use iaca_render::{self as render, Overlays};

/// What the overlays were built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverlayKey {
    run_id: u64,
    iteration: usize,
    layers: Layers,
    world_generation: u64,
    /// The side-by-side rival's run and iteration, the ghost's id, the colours.
    extras: super::rival::ExtrasKey,
}

/// The views' cache: rebuilt when what it shows changed.
pub struct ViewCache {
    /// The 3D view's overlays (heatmap, tours, best, optimum, ants).
    pub(super) overlays: Arc<Overlays>,
    /// Increases whenever `overlays` is rebuilt (the renderer re-uploads then).
    pub(super) overlays_generation: u64,
    /// What `overlays` shows (`None`: rebuild).
    pub(super) overlays_key: Option<OverlayKey>,
    /// The top view's terrain and pheromone picture, and the overlays' key it was made for.
    pub(super) top_texture: Option<(Option<OverlayKey>, TopPicture)>,
    /// Where the top view was last drawn (for picking and tests).
    pub top_tf: Option<TopTransform>,
    /// Where the 3D view was last drawn.
    pub(super) view3d_rect: Option<egui::Rect>,
    /// Where the tour-length plot was last drawn (tests).
    pub(super) lengths_plot_rect: Option<egui::Rect>,
    /// The tour-length plot's transform from values to the screen (tests hover its points).
    pub(super) lengths_plot_transform: Option<egui_plot::PlotTransform>,
    /// The 3D view's default camera for the pane it was fitted to (a memo: fitting
    /// projects the map's corners for several distances, and the pane keeps its size
    /// for most frames). Interior mutability, since views read the app by `&`.
    pub(super) default_camera: std::cell::Cell<Option<(CameraKey, iaca_render::OrbitCamera)>>,
    /// The second pane's overlays and top texture while side by side is on: the rival
    /// colony's heatmap, tours, ants and best path.
    pub(super) rival: PaneOverlays,
    /// Per pane ([`Pane::index`]), the flyable track of its shown best path and the run,
    /// iteration and world it is shown for (built again only when the best path or the
    /// world changed, never per frame).
    tracks: [Option<(TrackKey, Option<Arc<ShownTrack>>)>; 2],
    /// The main pane's overlays show a flight over drifting cells ([`Self::set_flight`]),
    /// not the colony.
    flight_shown: bool,
}

/// What a pane's track was built from: the run, the iteration, the world's generation.
type TrackKey = (u64, u32, u64);

/// The same path in the same world (everything else is built from them).
impl PartialEq for ShownTrack {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.world, &other.world) && self.nodes == other.nodes
    }
}

/// The most points of a track's profile in the altitude plot.
pub const PLOT_PROFILE_POINTS: usize = 400;

/// The flyable track of a shown best path ([`iaca::track::build`]), whether it can be
/// flown, and what the views draw of it.
#[derive(Debug, Clone)]
pub struct ShownTrack {
    /// The track.
    pub track: iaca::track::Track,
    /// `Ok`: it can be flown; else why not ([`iaca::track::Track::check`]).
    pub verdict: Result<(), String>,
    /// Its samples decimated for drawing ([`render::track_polyline`]), km.
    pub polyline: Vec<[f32; 3]>,
    /// Its profile for the altitude plot, `[s_km, z_km, terrain_km]`: at most
    /// [`PLOT_PROFILE_POINTS`] samples, evenly spaced, the last one kept (the plot is a
    /// few hundred pixels wide; more points only cost tessellation every frame).
    pub profile: Vec<[f64; 3]>,
    /// The path it was built for.
    pub nodes: Vec<NodeId>,
    /// The world it was built in.
    pub world: Arc<World>,
}

impl ShownTrack {
    /// The track of `snap`'s best path in `world` (`None`: no best path): the one the
    /// colony's worker built with the snapshot, unless the snapshot is of another world
    /// (the scenario was just edited), then built here.
    pub fn of_snapshot(world: &Arc<World>, snap: &IterSnapshot) -> Option<Arc<Self>> {
        let built = snap
            .track
            .as_ref()
            .filter(|t| Arc::ptr_eq(&t.world, world))
            .cloned();
        built.or_else(|| {
            snap.best
                .as_ref()
                .map(|b| Arc::new(Self::build(world, &b.nodes)))
        })
    }

    /// The track of `nodes` in `world`, checked against the world's scenario.
    pub fn build(world: &Arc<World>, nodes: &[NodeId]) -> Self {
        let track = iaca::track::build(world, nodes, &iaca::track::TrackOptions::default());
        let verdict = track.check(world.scenario());
        let polyline = render::track_polyline(&track);
        let n = track.samples.len();
        let step = n.saturating_sub(1).div_ceil(PLOT_PROFILE_POINTS - 1).max(1);
        let mut profile: Vec<[f64; 3]> = track
            .samples
            .iter()
            .step_by(step)
            .map(|s| [s.s_km, s.z_km, s.terrain_km])
            .collect();
        if let Some(last) = track.samples.last()
            && n > 1
            && !(n - 1).is_multiple_of(step)
        {
            profile.push([last.s_km, last.z_km, last.terrain_km]);
        }
        Self {
            track,
            verdict,
            polyline,
            profile,
            nodes: nodes.to_vec(),
            world: world.clone(),
        }
    }

    /// Whether it can be flown.
    pub fn flyable(&self) -> bool {
        self.verdict.is_ok()
    }
}

/// A pane's overlays beside the main one's: what the rival's pane draws.
#[derive(Default)]
pub struct PaneOverlays {
    /// Heatmap, tours, ants and the best path (as `rival_best`, in the rival's colour).
    pub(super) overlays: Arc<Overlays>,
    /// Increases whenever `overlays` is rebuilt.
    pub(super) generation: u64,
    /// What `overlays` shows.
    pub(super) key: Option<OverlayKey>,
    /// The pane's top view picture and the key it was made for.
    pub(super) top_texture: Option<(Option<OverlayKey>, TopPicture)>,
}

/// Which of the two panes side by side (the main colony's, or the rival's).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Pane {
    /// The colony of the controls (the only pane unless side by side is on).
    Main,
    /// The side-by-side rival.
    Rival,
}

impl Pane {
    /// The renderer's pane number.
    pub fn index(self) -> u32 {
        match self {
            Self::Main => 0,
            Self::Rival => 1,
        }
    }
}

/// What the 3D view's default camera depends on: the world, the pane, the exaggeration
/// and where the legend sits (its rows change with side by side and the ghost).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CameraKey {
    pub generation: u64,
    pub pane: egui::Rect,
    pub legend: egui::Rect,
    pub exaggeration: f32,
}

impl Default for ViewCache {
    fn default() -> Self {
        Self {
            overlays: Arc::new(Overlays::default()),
            overlays_generation: 0,
            overlays_key: None,
            top_texture: None,
            top_tf: None,
            view3d_rect: None,
            lengths_plot_rect: None,
            lengths_plot_transform: None,
            default_camera: std::cell::Cell::new(None),
            rival: PaneOverlays::default(),
            tracks: [None, None],
            flight_shown: false,
        }
    }
}

impl ViewCache {
    /// What the views draw over the terrain, as last built.
    pub fn overlays(&self) -> &Arc<Overlays> {
        &self.overlays
    }

    /// What a pane's views draw over the terrain, as last built, and its generation.
    pub fn pane_overlays(&self, pane: Pane) -> (&Arc<Overlays>, u64) {
        match pane {
            Pane::Main => (&self.overlays, self.overlays_generation),
            Pane::Rival => (&self.rival.overlays, self.rival.generation),
        }
    }

    /// Put the flying aircraft's glyph into the main pane's overlays (`None`: none);
    /// the overlays are copied only when they are shared and the glyph moved.
    pub fn set_aircraft(&mut self, aircraft: Option<iaca_render::AircraftMarker>) {
        if self.overlays.aircraft != aircraft {
            Arc::make_mut(&mut self.overlays).aircraft = aircraft;
            self.overlays_generation += 1;
        }
    }

    /// Show a flight over drifting cells in the main pane (its overlays at this frame's
    /// moment), or, with `None`, the colony again (rebuilt on the next refresh).
    pub fn set_flight(&mut self, overlays: Option<Overlays>) {
        match overlays {
            Some(o) => {
                if *self.overlays != o {
                    self.overlays = Arc::new(o);
                    self.overlays_generation += 1;
                }
                if !self.flight_shown {
                    // The top view's picture drops the colony's heatmap.
                    self.top_texture = None;
                }
                self.flight_shown = true;
            }
            None if self.flight_shown => {
                self.flight_shown = false;
                self.overlays_key = None;
                self.top_texture = None;
            }
            None => {}
        }
    }

    /// Whether the main pane shows a flight over drifting cells.
    pub fn flight_shown(&self) -> bool {
        self.flight_shown
    }

    /// A pane's top view picture, as last made.
    pub fn top_texture(&self, pane: Pane) -> Option<&TopPicture> {
        match pane {
            Pane::Main => self.top_texture.as_ref(),
            Pane::Rival => self.rival.top_texture.as_ref(),
        }
        .map(|(_, t)| t)
    }

    /// Where the 3D view was last drawn.
    pub fn view3d_rect(&self) -> Option<egui::Rect> {
        self.view3d_rect
    }

    /// Where the tour-length plot was last drawn.
    pub fn lengths_plot_rect(&self) -> Option<egui::Rect> {
        self.lengths_plot_rect
    }

    /// The tour-length plot's last transform (plot values to screen).
    pub fn lengths_plot_transform(&self) -> Option<egui_plot::PlotTransform> {
        self.lengths_plot_transform
    }

    /// The flyable track of a pane's shown best path, as last built (`None`: no best
    /// path is shown).
    pub fn track(&self, pane: Pane) -> Option<&Arc<ShownTrack>> {
        self.tracks[pane.index() as usize]
            .as_ref()
            .and_then(|(_, t)| t.as_ref())
    }

    /// Build a pane's track when what it shows changed: `shown` is the pane's run id and
    /// snapshot (`None`: nothing is shown, the track is dropped).
    pub fn refresh_track(
        &mut self,
        doc: &Document,
        pane: Pane,
        shown: Option<(u64, &IterSnapshot)>,
    ) {
        let slot = &mut self.tracks[pane.index() as usize];
        let Some((run_id, snap)) = shown else {
            *slot = None;
            return;
        };
        let key = (run_id, snap.iteration, doc.generation);
        if slot.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        // The best path changes a few times a run: an iteration that kept it keeps its
        // track (in the same world).
        let kept = slot.take().and_then(|((_, _, generation), t)| {
            t.filter(|t| {
                generation == doc.generation
                    && snap.best.as_ref().is_some_and(|b| b.nodes == t.nodes)
            })
        });
        let track = kept.or_else(|| ShownTrack::of_snapshot(&doc.world, snap));
        *slot = Some((key, track));
    }

    /// Forget what was built (the world or its optimum changed).
    pub fn invalidate(&mut self) {
        self.tracks = [None, None];
        self.overlays_key = None;
        self.top_texture = None;
        self.rival.key = None;
        self.rival.top_texture = None;
    }

    /// Rebuild the rival pane's overlays (side by side) from the rival's `snap`, its
    /// ants `fraction` of the way along their tours as the main pane's are (so both panes
    /// move together); `None` clears them.
    pub fn refresh_rival_overlays(
        &mut self,
        doc: &Document,
        shown: Option<(u64, &Arc<IterSnapshot>)>,
        state: &AppState,
        fraction: f32,
        rgb: Option<[u8; 3]>,
    ) {
        let Some((run_id, snap)) = shown else {
            if self.rival.key.is_some() {
                self.rival = PaneOverlays::default();
            }
            return;
        };
        let l = state.layers;
        let key = OverlayKey {
            run_id,
            iteration: snap.iteration as usize,
            layers: l,
            world_generation: doc.generation,
            extras: (None, None, rgb.map(|c| [c, c])),
        };
        let Some(mut overlays) = rebuilt_overlays(
            doc,
            snap,
            l,
            key,
            self.rival.key,
            &self.rival.overlays,
            fraction,
        ) else {
            return;
        };
        self.refresh_track(doc, Pane::Rival, Some((run_id, snap)));
        set_track(&mut overlays, self.track(Pane::Rival), l);
        // The rival's best path keeps the rival's colour, as in the plots.
        overlays.rival_best = overlays.best.take();
        overlays.rival_rgb = rgb;
        self.rival.overlays = Arc::new(overlays);
        self.rival.generation += 1;
        self.rival.key = Some(key);
    }

    /// Rebuild the renderer's overlays when what they show changed (or the ants moved),
    /// with the side-by-side rival's best path and the ghost from `extras`; not while a
    /// flight over drifting cells is shown.
    pub fn refresh_overlays(
        &mut self,
        doc: &Document,
        run: &mut RunState,
        state: &AppState,
        extras: &Extras,
    ) {
        run.advance_animation();
        if self.flight_shown {
            // A flight over drifting cells stands in for the colony's overlays (rebuilt
            // once it ends: `set_flight`).
            return;
        }
        let Some(snap) = run.shown_snapshot().cloned() else {
            return;
        };
        let l = state.layers;
        let key = OverlayKey {
            run_id: run.run_id,
            iteration: snap.iteration as usize,
            layers: l,
            world_generation: doc.generation,
            extras: extras.key(),
        };
        let fraction = run.animation_fraction(speed_of(state));
        let Some(mut overlays) = rebuilt_overlays(
            doc,
            &snap,
            l,
            key,
            self.overlays_key,
            &self.overlays,
            fraction,
        ) else {
            return;
        };
        self.refresh_track(doc, Pane::Main, Some((run.run_id, &snap)));
        set_track(&mut overlays, self.track(Pane::Main), l);
        overlays.rival_best = extras
            .rival
            .as_ref()
            .and_then(|(_, s)| s.best.as_ref())
            .map(|b| render::path_polyline(&doc.world, &b.nodes));
        overlays.best_rgb = extras.colors.map(|c| c[0]);
        overlays.rival_rgb = extras.colors.map(|c| c[1]);
        overlays.ghost = extras
            .ghost
            .as_ref()
            .filter(|_| l.ghost)
            .map(|(_, nodes)| render::path_polyline(&doc.world, nodes));
        self.overlays = Arc::new(overlays);
        self.overlays_generation += 1;
        self.overlays_key = Some(key);
    }

    /// Remake the top view's texture when the overlays' key moved on.
    pub fn refresh_top_texture(
        &mut self,
        ctx: &egui::Context,
        doc: &Document,
        run: &RunState,
        layers: Layers,
        gpu: bool,
    ) {
        let key = self.overlays_key;
        if self.top_texture.as_ref().is_none_or(|(k, _)| *k != key) {
            // A flight over drifting cells is not the colony's: no heatmap under it.
            let layers = Layers {
                heatmap: layers.heatmap && !self.flight_shown,
                ..layers
            };
            let image = topview::node_image(&doc.world, run.shown_snapshot(), layers);
            self.top_texture = Some((key, TopPicture::new(ctx, "top-view", image, gpu)));
        }
    }

    /// Remake the rival pane's top view picture from `snap` when its overlays moved on.
    pub fn refresh_rival_top_texture(
        &mut self,
        ctx: &egui::Context,
        doc: &Document,
        snap: Option<&Arc<IterSnapshot>>,
        layers: Layers,
        gpu: bool,
    ) {
        let key = self.rival.key;
        if self
            .rival
            .top_texture
            .as_ref()
            .is_none_or(|(k, _)| *k != key)
        {
            let image = topview::node_image(&doc.world, snap, layers);
            let picture = TopPicture::new(ctx, "top-view rival", image, gpu);
            self.rival.top_texture = Some((key, picture));
        }
    }
}

/// The top view's node picture (one texel a node), as the renderer's
/// [`picture`](iaca_render::picture) pipeline draws it with wgpu, or as an egui texture
/// without.
pub struct TopPicture {
    /// The picture.
    pub image: Arc<egui::ColorImage>,
    /// Different for every picture made (the renderer uploads a picture only once).
    pub generation: u64,
    /// The picture as an egui texture, made only without wgpu.
    pub texture: Option<egui::TextureHandle>,
}

impl TopPicture {
    fn new(ctx: &egui::Context, name: &str, image: egui::ColorImage, gpu: bool) -> Self {
        static GENERATION: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let texture =
            (!gpu).then(|| ctx.load_texture(name, image.clone(), egui::TextureOptions::NEAREST));
        Self {
            image: Arc::new(image),
            generation: GENERATION.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            texture,
        }
    }
}

/// A pane's overlays of `snap` under the layers `l`, its ants `fraction` along their
/// tours, when they differ from `old`, built for `old_key` (`None`: unchanged, nothing
/// to rebuild): what `key` shows changed, or the ants moved.
fn rebuilt_overlays(
    doc: &Document,
    snap: &IterSnapshot,
    l: Layers,
    key: OverlayKey,
    old_key: Option<OverlayKey>,
    old: &Overlays,
    fraction: f32,
) -> Option<Overlays> {
    let animating = l.animate_ants && l.tours && snap.iteration > 0;
    if old_key == Some(key) && !animating {
        return None;
    }
    let (ants, dead_ants) = if animating {
        ant_positions(&doc.world, snap, fraction)
    } else {
        (Vec::new(), Vec::new())
    };
    if old_key == Some(key) && ants == old.ants && dead_ants == old.dead_ants {
        return None;
    }
    let mut overlays = snapshot_overlays(&doc.world, snap, l, doc.optimum());
    overlays.ants = ants;
    overlays.dead_ants = dead_ants;
    Some(overlays)
}

/// Iterations per second the worker runs at.
pub fn speed_of(state: &AppState) -> f32 {
    if state.max_speed {
        f32::INFINITY
    } else {
        state.speed_ips.max(0.1)
    }
}

/// The overlays of one snapshot under the given layers, without ant markers: the
/// app's 3D view and the GIF recorder draw the same thing.
pub(crate) fn snapshot_overlays(
    world: &World,
    snap: &IterSnapshot,
    l: Layers,
    optimum: Option<&[NodeId]>,
) -> Overlays {
    let tours = |reached: bool| {
        if l.tours {
            snap.tours
                .iter()
                .filter(|t| t.reached == reached && t.nodes.len() >= 2)
                .map(|t| render::path_polyline(world, &t.nodes))
                .collect()
        } else {
            Vec::new()
        }
    };
    Overlays {
        pheromone: l
            .heatmap
            .then(|| snap.heat_scale.intensities(&snap.pheromone.values())),
        tours: tours(true),
        dead_tours: tours(false),
        best: l
            .best
            .then(|| {
                snap.best
                    .as_ref()
                    .map(|b| render::path_polyline(world, &b.nodes))
            })
            .flatten(),
        optimal: l
            .optimum
            .then(|| optimum.map(|n| render::path_polyline(world, n)))
            .flatten(),
        ..Overlays::default()
    }
}

/// The flyable track in `overlays` under the layers `l` (the track layer on and a
/// track built), in the warning colour where it cannot be flown.
fn set_track(overlays: &mut Overlays, track: Option<&Arc<ShownTrack>>, l: Layers) {
    let track = track.filter(|_| l.track);
    overlays.track = track.map(|t| t.polyline.clone());
    overlays.track_warning = track.is_some_and(|t| !t.flyable());
}

/// Where the ants are `t` (0..=1) into their tours: those on tours that reach the goal,
/// and those that do not.
fn ant_positions(world: &World, snap: &IterSnapshot, t: f32) -> (Vec<[f32; 3]>, Vec<[f32; 3]>) {
    snap.tours
        .iter()
        .filter(|tour| !tour.nodes.is_empty())
        .map(|tour| {
            let f = t * (tour.nodes.len() - 1) as f32;
            let k = (f.floor() as usize).min(tour.nodes.len() - 1);
            let a = render::path_polyline(world, &tour.nodes[k..(k + 2).min(tour.nodes.len())]);
            let s = f - k as f32;
            let at = match a.as_slice() {
                [p, q] => [
                    p[0] + (q[0] - p[0]) * s,
                    p[1] + (q[1] - p[1]) * s,
                    p[2] + (q[2] - p[2]) * s,
                ],
                [p] => *p,
                _ => [0.0; 3],
            };
            (tour.reached, at)
        })
        .fold(
            (Vec::new(), Vec::new()),
            |(mut ok, mut dead), (reached, at)| {
                if reached {
                    ok.push(at)
                } else {
                    dead.push(at)
                }
                (ok, dead)
            },
        )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::worker::RunSpec;
    use iaca::Scenario;

    #[test]
    fn overlays_are_rebuilt_only_when_what_they_show_changed() {
        let doc = Document::new(Scenario::paper(), None, 0).expect("the paper's world");
        let spec = RunSpec {
            world: doc.world.clone(),
            variant: iaca::Variant::Iaca,
            params: doc.scenario.colony.clone(),
            seed: 1,
            pheromone: None,
        };
        let mut run = RunState::spawn(spec, 10.0, Box::new(|| {})).expect("a worker");
        let mut state = AppState::default();
        let mut cache = ViewCache::default();
        cache.refresh_overlays(&doc, &mut run, &state, &Extras::default());
        assert_eq!(cache.overlays_generation, 1);
        cache.refresh_overlays(&doc, &mut run, &state, &Extras::default());
        assert_eq!(
            cache.overlays_generation, 1,
            "same run, iteration, layers, world"
        );
        state.layers.heatmap = false;
        cache.refresh_overlays(&doc, &mut run, &state, &Extras::default());
        assert_eq!(cache.overlays_generation, 2, "a layer changed");
        assert!(cache.overlays.pheromone.is_none());
        cache.invalidate();
        cache.refresh_overlays(&doc, &mut run, &state, &Extras::default());
        assert_eq!(cache.overlays_generation, 3, "invalidated");
    }

    #[test]
    fn the_track_is_built_once_per_best_path_and_world() {
        let doc = Document::new(Scenario::paper(), None, 0).expect("the paper's world");
        let spec = RunSpec {
            world: doc.world.clone(),
            variant: iaca::Variant::Iaca,
            params: doc.scenario.colony.clone(),
            seed: 1,
            pheromone: None,
        };
        let mut run = RunState::spawn(spec, 10.0, Box::new(|| {})).expect("a worker");
        run.step();
        let t0 = std::time::Instant::now();
        while run.iterations_done() < 1 {
            assert!(t0.elapsed().as_secs() < 30, "no iteration");
            run.sync();
        }
        let snap = run.shown_snapshot().cloned().expect("a snapshot");
        let best = snap.best.clone().expect("a best path after one iteration");
        let mut cache = ViewCache::default();
        cache.refresh_track(&doc, Pane::Main, Some((run.run_id, &snap)));
        let first = cache.track(Pane::Main).cloned().expect("a track");
        assert_eq!(
            first.track,
            iaca::track::build(&doc.world, &best.nodes, &Default::default())
        );
        cache.refresh_track(&doc, Pane::Main, Some((run.run_id, &snap)));
        let again = cache.track(Pane::Main).cloned().expect("a track");
        assert!(Arc::ptr_eq(&first, &again), "same key: not built again");
        cache.refresh_track(&doc, Pane::Main, Some((run.run_id + 1, &snap)));
        let same_path = cache.track(Pane::Main).cloned().expect("a track");
        assert!(
            Arc::ptr_eq(&first, &same_path),
            "another run or iteration with the same best path: kept"
        );
        let mut edited = Document::new(Scenario::paper(), None, 0).expect("the paper's world");
        edited.generation = doc.generation + 1;
        cache.refresh_track(&edited, Pane::Main, Some((run.run_id, &snap)));
        let other = cache.track(Pane::Main).cloned().expect("a track");
        assert!(!Arc::ptr_eq(&first, &other), "another world: built again");
        let mut shorter = (*snap).clone();
        shorter.iteration += 1;
        if let Some(b) = shorter.best.as_mut() {
            b.nodes.pop();
        }
        cache.refresh_track(&edited, Pane::Main, Some((run.run_id, &shorter)));
        let changed = cache.track(Pane::Main).cloned().expect("a track");
        assert!(
            !Arc::ptr_eq(&other, &changed),
            "another best path: built again"
        );
        assert_eq!(changed.nodes.len(), best.nodes.len() - 1);
        cache.refresh_track(&doc, Pane::Main, None);
        assert!(cache.track(Pane::Main).is_none(), "nothing shown");
    }
}
