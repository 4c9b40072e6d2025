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
    #[cfg_attr(
        not(test),
        expect(dead_code, reason = "only the UI tests wait for the worker")
    )]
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

/// The state after one iteration (iteration 0: the initial pheromone).
#[derive(Debug, Clone, PartialEq)]
pub struct IterSnapshot {
    /// Iterations completed.
    pub iteration: u32,
    /// What the iteration did (`None` for iteration 0).
    pub report: Option<IterationReport>,
    /// τ per node.
    pub pheromone: Vec<f32>,
    /// The iteration's tours.
    pub tours: Vec<Tour>,
    /// Best so far.
    pub best: Option<BestPath>,
}

impl IterSnapshot {
    fn of(colony: &Colony) -> Self {
        Self {
            iteration: colony.iteration(),
            report: colony.reports().last().cloned(),
            pheromone: colony.pheromone().into_iter().map(|v| v as f32).collect(),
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
            history: vec![Arc::new(IterSnapshot::of(&colony))],
            playing: false,
            finished: colony.is_finished(),
            last_change: ParamChange::Unchanged,
        }));
        let (tx, rx) = mpsc::channel();
        let worker = Worker {
            colony,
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
    #[cfg(test)]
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
                    let first = Arc::new(IterSnapshot::of(&self.colony));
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
        let snap = Arc::new(IterSnapshot::of(&self.colony));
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
