//! The engine worker: a named thread that owns the [`Colony`] and steps it on
//! command, so that no iteration ever runs inside a frame.
//!
//! The UI sends [`EngineCommand`]s; the worker appends one [`IterSnapshot`] per
//! iteration to the shared history (the timeline) and asks egui for a repaint
//! at most 30 times a second.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use iaca::{BestPath, Colony, ColonyParams, IterationReport, NodeId, ParamChange, Variant, World};
use iaca_render::HeatScale;

/// Everything that defines a run.
#[derive(Clone)]
pub struct RunSpec {
    /// The problem.
    pub world: Arc<World>,
    /// The algorithm.
    pub variant: Variant,
    /// Colony parameters.
    pub params: ColonyParams,
    /// RNG seed.
    pub seed: u64,
    /// Pheromone to start from instead of τ0 (an edited world of the same grid).
    pub pheromone: Option<Vec<f64>>,
}

/// Commands the UI sends to the worker.
pub enum EngineCommand {
    /// Step at the set speed until finished or paused.
    Play,
    /// Stop stepping.
    Pause,
    /// Run this many iterations now (as fast as possible), then pause.
    Step(u32),
    /// Run every remaining iteration as fast as possible.
    RunToEnd,
    /// Iterations per second while playing (`f32::INFINITY`: as fast as possible).
    SetSpeed(f32),
    /// Start a new run.
    Reset(Box<RunSpec>),
    /// Change parameters from the next iteration on.
    SetParams(Box<ColonyParams>),
    /// Reply once every earlier command has been handled (tests).
    Sync(Sender<()>),
    /// Stop the thread.
    Shutdown,
}

/// One ant's tour, as kept in the timeline.
#[derive(Debug, Clone, PartialEq)]
pub struct Tour {
    /// Nodes from the start.
    pub nodes: Vec<NodeId>,
    /// Whether it reached the goal.
    pub reached: bool,
}

/// τ per node of one snapshot, as `f32`: a keyframe shared with the snapshots around it,
/// plus this snapshot's nodes whose value differs from it. On a large grid most nodes sit
/// at τ_min after a few iterations, so a snapshot costs its tours' neighbourhood, not the
/// grid; a new keyframe is taken when more than a quarter of the nodes differ, so no
/// snapshot holds more than a keyframe's worth (4 bytes a node) of its own.
#[derive(Debug, Clone)]
pub struct PheromoneFrame {
    key: Arc<[f32]>,
    /// `(node, τ)` where τ differs from the keyframe's, by node.
    changes: Vec<(u32, f32)>,
}

impl PheromoneFrame {
    /// A frame for `tau`, against `prev`'s keyframe when it still fits.
    fn new(prev: Option<&Self>, tau: Vec<f32>) -> Self {
        if let Some(prev) = prev
            && prev.key.len() == tau.len()
        {
            let most = tau.len() / 4;
            let mut changes = Vec::new();
            for (j, (t, k)) in tau.iter().zip(prev.key.iter()).enumerate() {
                if t.to_bits() != k.to_bits() {
                    if changes.len() == most {
                        return Self::key(tau);
                    }
                    changes.push((j as u32, *t));
                }
            }
            return Self {
                key: prev.key.clone(),
                changes,
            };
        }
        Self::key(tau)
    }

    fn key(tau: Vec<f32>) -> Self {
        Self {
            key: tau.into(),
            changes: Vec::new(),
        }
    }

    /// τ of one node.
    pub fn get(&self, node: usize) -> Option<f32> {
        match self.changes.binary_search_by_key(&(node as u32), |c| c.0) {
            Ok(k) => Some(self.changes[k].1),
            Err(_) => self.key.get(node).copied(),
        }
    }

    /// τ of every node (borrowed when this snapshot is its own keyframe).
    pub fn values(&self) -> std::borrow::Cow<'_, [f32]> {
        if self.changes.is_empty() {
            return std::borrow::Cow::Borrowed(&self.key);
        }
        let mut v = self.key.to_vec();
        for &(j, t) in &self.changes {
            v[j as usize] = t;
        }
        std::borrow::Cow::Owned(v)
    }

    /// The keyframe (shared; count it once per history).
    pub fn keyframe(&self) -> &Arc<[f32]> {
        &self.key
    }

    /// Bytes this frame holds beyond its keyframe.
    pub fn own_bytes(&self) -> usize {
        self.changes.capacity() * std::mem::size_of::<(u32, f32)>()
    }
}

impl PartialEq for PheromoneFrame {
    /// Equal values, whatever the keyframes.
    fn eq(&self, other: &Self) -> bool {
        self.key.len() == other.key.len() && *self.values() == *other.values()
    }
}

/// The state after one iteration (iteration 0: the initial pheromone).
#[derive(Debug, Clone, PartialEq)]
pub struct IterSnapshot {
    /// Iterations completed.
    pub iteration: u32,
    /// What the iteration did (`None` for iteration 0).
    pub report: Option<IterationReport>,
    /// τ per node.
    pub pheromone: PheromoneFrame,
    /// The τ every node but the goal holds, when the field is uniform (a run's start):
    /// the heatmap draws nothing then, and the legend says so.
    pub uniform_tau: Option<f32>,
    /// The heatmap's colour scale of the run (its world, variant and parameters in
    /// force): fixed, so that a colour means the same τ in every iteration.
    pub heat_scale: HeatScale,
    /// The iteration's tours.
    pub tours: Vec<Tour>,
    /// Best so far.
    pub best: Option<BestPath>,
    /// The best path's flyable track in the run's world, built here off the UI thread
    /// (again only when the best path changed; otherwise the previous snapshot's).
    pub track: Option<Arc<crate::ShownTrack>>,
}

impl IterSnapshot {
    /// The colony's state now; `prev` (the snapshot before) lends its keyframe.
    fn of(colony: &Colony, prev: Option<&Self>) -> Self {
        let tau: Vec<f32> = colony.pheromone().into_iter().map(|v| v as f32).collect();
        Self {
            iteration: colony.iteration(),
            report: colony.reports().last().cloned(),
            uniform_tau: iaca_render::heat::uniform_value(&tau),
            pheromone: PheromoneFrame::new(prev.map(|p| &p.pheromone), tau),
            heat_scale: HeatScale::of(colony),
            tours: if colony.iteration() == 0 {
                Vec::new()
            } else {
                colony
                    .tours()
                    .map(|t| Tour {
                        nodes: t.nodes.to_vec(),
                        reached: t.reached,
                    })
                    .collect()
            },
            best: colony.best().cloned(),
            track: colony.best().map(|b| {
                prev.and_then(|p| p.track.as_ref())
                    .filter(|t| t.nodes == b.nodes && Arc::ptr_eq(&t.world, colony.world()))
                    .cloned()
                    .unwrap_or_else(|| Arc::new(crate::ShownTrack::build(colony.world(), &b.nodes)))
            }),
        }
    }
}

/// What the worker publishes.
pub struct Shared {
    /// Increases with every reset.
    pub run_id: u64,
    /// The run's world.
    pub world: Arc<World>,
    /// The run's algorithm.
    pub variant: Variant,
    /// The parameters in force.
    pub params: ColonyParams,
    /// The run's seed.
    pub seed: u64,
    /// One snapshot per iteration, from iteration 0.
    pub history: Vec<Arc<IterSnapshot>>,
    /// Whether the worker is stepping on its own.
    pub playing: bool,
    /// Whether the run has done all its iterations.
    pub finished: bool,
    /// The outcome of the last parameter change.
    pub last_change: ParamChange,
}

/// The UI's handle on the worker; dropping it stops the thread.
pub struct EngineHandle {
    tx: Sender<EngineCommand>,
    shared: Arc<Mutex<Shared>>,
    thread: Option<JoinHandle<()>>,
}

impl EngineHandle {
    /// Start the worker on `spec`; `repaint` is called when there is news.
    pub fn spawn(spec: RunSpec, repaint: Box<dyn Fn() + Send>) -> std::io::Result<Self> {
        let colony = new_colony(&spec);
        let shared = Arc::new(Mutex::new(Shared {
            run_id: 0,
            world: spec.world.clone(),
            variant: spec.variant,
            params: spec.params.clone(),
            seed: spec.seed,
            history: vec![Arc::new(IterSnapshot::of(&colony, None))],
            playing: false,
            finished: colony.is_finished(),
            last_change: ParamChange::Unchanged,
        }));
        let (tx, rx) = mpsc::channel();
        let last = shared
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .history[0]
            .clone();
        let worker = Worker {
            colony,
            last,
            shared: shared.clone(),
            rx,
            repaint,
            speed: 10.0,
            last_repaint: Instant::now(),
        };
        let thread = std::thread::Builder::new()
            .name("colony".into())
            .spawn(move || worker.run())?;
        Ok(Self {
            tx,
            shared,
            thread: Some(thread),
        })
    }

    /// Send a command (ignored if the worker is gone).
    pub fn send(&self, cmd: EngineCommand) {
        let _ = self.tx.send(cmd);
    }

    /// The published state (held briefly by the worker after each iteration).
    pub fn shared(&self) -> MutexGuard<'_, Shared> {
        self.shared.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Block until every command sent so far has been handled (tests).
    pub fn sync(&self) {
        let (tx, rx) = mpsc::channel();
        self.send(EngineCommand::Sync(tx));
        let _ = rx.recv_timeout(Duration::from_secs(30));
    }
}

impl Drop for EngineHandle {
    fn drop(&mut self) {
        self.send(EngineCommand::Shutdown);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn new_colony(spec: &RunSpec) -> Colony {
    let mut colony = Colony::new(
        spec.world.clone(),
        spec.variant,
        spec.params.clone(),
        spec.seed,
    )
    .or_else(|_| {
        Colony::new(
            spec.world.clone(),
            spec.variant,
            ColonyParams::paper_defaults(),
            spec.seed,
        )
    })
    .unwrap_or_else(|_| unreachable!("the paper's parameters are valid"));
    if let Some(p) = &spec.pheromone {
        colony.set_pheromone(p);
    }
    colony
}

struct Worker {
    colony: Colony,
    /// The newest snapshot (the next one takes its keyframe).
    last: Arc<IterSnapshot>,
    shared: Arc<Mutex<Shared>>,
    rx: Receiver<EngineCommand>,
    repaint: Box<dyn Fn() + Send>,
    speed: f32,
    last_repaint: Instant,
}

impl Worker {
    fn lock(&self) -> MutexGuard<'_, Shared> {
        self.shared.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn run(mut self) {
        let mut playing = false;
        // Run to end = play at full speed until finished; commands still get through.
        let mut to_end = false;
        let mut next_step = Instant::now();
        loop {
            let cmd = if playing {
                let wait = next_step.saturating_duration_since(Instant::now());
                match self.rx.recv_timeout(wait) {
                    Ok(c) => Some(c),
                    Err(RecvTimeoutError::Timeout) => None,
                    Err(RecvTimeoutError::Disconnected) => return,
                }
            } else {
                match self.rx.recv() {
                    Ok(c) => Some(c),
                    Err(_) => return,
                }
            };
            match cmd {
                Some(EngineCommand::Play) => {
                    playing = !self.colony.is_finished();
                    to_end = false;
                    next_step = Instant::now();
                }
                Some(EngineCommand::Pause) => {
                    playing = false;
                    to_end = false;
                }
                Some(EngineCommand::Step(n)) => {
                    playing = false;
                    to_end = false;
                    for _ in 0..n {
                        if !self.step() {
                            break;
                        }
                    }
                }
                Some(EngineCommand::RunToEnd) => {
                    playing = !self.colony.is_finished();
                    to_end = true;
                    next_step = Instant::now();
                }
                Some(EngineCommand::SetSpeed(s)) => self.speed = s,
                Some(EngineCommand::Reset(spec)) => {
                    playing = false;
                    to_end = false;
                    self.colony = new_colony(&spec);
                    let first = Arc::new(IterSnapshot::of(&self.colony, None));
                    self.last = first.clone();
                    let mut sh = self.lock();
                    sh.run_id += 1;
                    sh.world = spec.world.clone();
                    sh.variant = spec.variant;
                    sh.params = self.colony.params().clone();
                    sh.seed = spec.seed;
                    sh.history = vec![first];
                    sh.finished = self.colony.is_finished();
                    sh.last_change = ParamChange::Unchanged;
                }
                Some(EngineCommand::SetParams(p)) => {
                    if let Ok(change) = self.colony.set_params(*p) {
                        let mut sh = self.lock();
                        sh.params = self.colony.params().clone();
                        sh.finished = self.colony.is_finished();
                        sh.last_change = change;
                    }
                }
                Some(EngineCommand::Sync(reply)) => {
                    let _ = reply.send(());
                }
                Some(EngineCommand::Shutdown) => return,
                None => {
                    // Time for the next iteration while playing.
                    if !self.step() || self.colony.is_finished() {
                        playing = false;
                        to_end = false;
                    }
                    let period = if !to_end && self.speed.is_finite() && self.speed > 0.0 {
                        Duration::from_secs_f32(1.0 / self.speed)
                    } else {
                        Duration::ZERO
                    };
                    next_step = (next_step + period).max(Instant::now() - period);
                }
            }
            if self.lock().playing != playing {
                self.lock().playing = playing;
            }
            self.maybe_repaint(true);
        }
    }

    /// One iteration; false when the run was already finished.
    fn step(&mut self) -> bool {
        if self.colony.is_finished() {
            return false;
        }
        self.colony.step();
        let snap = Arc::new(IterSnapshot::of(&self.colony, Some(&self.last)));
        self.last = snap.clone();
        {
            let mut sh = self.lock();
            sh.history.push(snap);
            sh.finished = self.colony.is_finished();
        }
        self.maybe_repaint(false);
        true
    }

    fn maybe_repaint(&mut self, force: bool) {
        if force || self.last_repaint.elapsed() >= Duration::from_millis(33) {
            self.last_repaint = Instant::now();
            (self.repaint)();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use iaca::Scenario;

    /// Bytes a history holds: each keyframe once, every frame's changes, the tours.
    fn history_bytes(history: &[Arc<IterSnapshot>]) -> usize {
        let mut keys: Vec<*const f32> = Vec::new();
        let mut bytes = 0;
        for s in history {
            let key = s.pheromone.keyframe();
            if !keys.contains(&key.as_ptr()) {
                keys.push(key.as_ptr());
                bytes += std::mem::size_of_val(&**key);
            }
            bytes += std::mem::size_of::<IterSnapshot>() + s.pheromone.own_bytes();
            bytes += s
                .tours
                .iter()
                .map(|t| std::mem::size_of::<Tour>() + t.nodes.capacity() * 4)
                .sum::<usize>();
            bytes += s.best.as_ref().map_or(0, |b| b.nodes.capacity() * 4);
        }
        bytes
    }

    #[test]
    fn a_1000_squared_history_of_50_iterations_fits_in_500_mb_and_scrubs_exactly() {
        let mut s = Scenario::paper();
        s.space.grid = [1000, 1000];
        let world = Arc::new(World::new(&s).expect("world"));
        let mut colony =
            Colony::new(world, Variant::Iaca, ColonyParams::paper_defaults(), 1).expect("colony");
        let mut history = vec![Arc::new(IterSnapshot::of(&colony, None))];
        let mut full = vec![colony.pheromone()];
        while !colony.is_finished() {
            colony.step();
            let snap = IterSnapshot::of(&colony, history.last().map(|s| &**s));
            history.push(Arc::new(snap));
            full.push(colony.pheromone());
        }
        assert_eq!(history.len(), 51);
        // Scrubbing: every iteration shows exactly its own τ (as f32, as before).
        for (snap, tau) in history.iter().zip(&full) {
            let want: Vec<f32> = tau.iter().map(|&v| v as f32).collect();
            assert_eq!(
                *snap.pheromone.values(),
                *want,
                "iteration {}",
                snap.iteration
            );
            for node in [0, 1234, 500_500, 999_999] {
                assert_eq!(snap.pheromone.get(node), Some(want[node]));
            }
        }
        let bytes = history_bytes(&history);
        let full_bytes = 51 * 1_000_000 * 8;
        eprintln!(
            "50-iteration 1000² history: {:.1} MB (full f64 snapshots: {:.0} MB)",
            bytes as f64 / 1e6,
            full_bytes as f64 / 1e6
        );
        assert!(bytes <= 500_000_000, "{bytes} bytes");
    }

    #[test]
    fn a_frame_that_differs_everywhere_becomes_a_keyframe() {
        let a = PheromoneFrame::new(None, vec![1.0; 100]);
        let b = PheromoneFrame::new(Some(&a), vec![2.0; 100]);
        assert!(!Arc::ptr_eq(a.keyframe(), b.keyframe()));
        assert_eq!(b.own_bytes(), 0);
        let mut few = vec![2.0; 100];
        few[7] = 3.0;
        let c = PheromoneFrame::new(Some(&b), few.clone());
        assert!(Arc::ptr_eq(b.keyframe(), c.keyframe()));
        assert_eq!(*c.values(), *few);
        assert_eq!(c.get(7), Some(3.0));
        assert_eq!(c.get(8), Some(2.0));
        assert_eq!(c.get(100), None);
    }
}
