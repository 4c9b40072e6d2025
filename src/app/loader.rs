//! Background jobs that keep slow work off the UI thread: the exact optimum of each
//! world generation runs on a named thread ("optimum") and comes back on a channel;
//! the app drops answers for a world that has since changed. Opening a scenario builds
//! its world on another ("loader") while the current document stays on screen.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::time::{Duration, Instant};

use iaca::{NodeId, Scenario, World, optimal};

/// The exact optimum of the document's world, as far as it is known.
#[derive(Debug, Clone, PartialEq)]
pub enum OptimumState {
    /// The exact search is running on its thread.
    Computing,
    /// The shortest feasible path.
    Found {
        /// Its nodes.
        nodes: Vec<NodeId>,
        /// Its length, km.
        km: f64,
    },
    /// The search proved that no feasible path exists.
    NoPath,
    /// The search's budget ran out.
    Unknown,
}

impl OptimumState {
    /// The state an engine answer stands for.
    pub fn of(answer: &optimal::Answer) -> Self {
        match answer {
            optimal::Answer::Found(o) => Self::Found {
                nodes: o.nodes.clone(),
                km: o.length_km,
            },
            optimal::Answer::NoPath => Self::NoPath,
            optimal::Answer::Unknown { .. } => Self::Unknown,
        }
    }
}

/// Runs the exact search for each world generation on its own thread.
pub struct OptimumJobs {
    tx: Sender<(u64, OptimumState)>,
    rx: Receiver<(u64, OptimumState)>,
    /// Woken when an answer arrives.
    ctx: Option<egui::Context>,
    /// The generation last asked for.
    pub asked: Option<u64>,
}

impl OptimumJobs {
    /// Jobs that wake `ctx` when an answer arrives.
    pub fn new(ctx: Option<egui::Context>) -> Self {
        let (tx, rx) = channel();
        Self {
            tx,
            rx,
            ctx,
            asked: None,
        }
    }

    /// Start the exact search for `world`, generation `generation`.
    pub fn start(&mut self, generation: u64, world: Arc<World>) {
        self.asked = Some(generation);
        let tx = self.tx.clone();
        let ctx = self.ctx.clone();
        let spawned = std::thread::Builder::new()
            .name("optimum".into())
            .spawn(move || {
                let state = OptimumState::of(&optimal::shortest_path(&world));
                // The app may be gone (closed window): nothing to tell then.
                let _ = tx.send((generation, state));
                if let Some(ctx) = ctx {
                    ctx.request_repaint();
                }
            });
        if let Err(e) = spawned {
            eprintln!("cannot start the optimum thread: {e}");
            // The closure (and the world) is gone with the failed spawn: tell the app.
            let _ = self.tx.send((generation, OptimumState::Unknown));
        }
    }

    /// The answer for `generation` if it has arrived; answers for other generations are dropped.
    pub fn poll(&self, generation: u64) -> Option<OptimumState> {
        let mut found = None;
        loop {
            match self.rx.try_recv() {
                Ok((g, s)) if g == generation => found = Some(s),
                Ok(_) => {}
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => return found,
            }
        }
    }

    /// Wait (at most `limit`) for the answer for `generation` (tests).
    #[cfg(test)]
    pub fn wait(&self, generation: u64, limit: Duration) -> Option<OptimumState> {
        let end = Instant::now() + limit;
        loop {
            let left = end.checked_duration_since(Instant::now())?;
            match self.rx.recv_timeout(left) {
                Ok((g, s)) if g == generation => return Some(s),
                Ok(_) => {}
                Err(_) => return None,
            }
        }
    }
}

/// A scenario opened on the "loader" thread: read (and validated) there, its world built there.
pub struct Loaded {
    /// Where it came from.
    pub path: Option<PathBuf>,
    /// The scenario, the text it was read from and its world, or why it could not be opened.
    pub result: Result<(Scenario, Option<String>, World), String>,
}

/// Reads a scenario on the loader thread: the scenario and its text, or the error to show.
pub type Read = Box<dyn FnOnce() -> Result<(Scenario, Option<String>), String> + Send>;

/// Reads the scenario being opened and builds its world on a thread of its own
/// ("loader"); only the latest load counts.
pub struct LoadJobs {
    tx: Sender<(u64, Box<Loaded>)>,
    rx: Receiver<(u64, Box<Loaded>)>,
    ctx: Option<egui::Context>,
    next: u64,
    /// The load under way: its number and what is being opened.
    pending: Option<(u64, String)>,
}

impl LoadJobs {
    /// Jobs that wake `ctx` when a world is built.
    pub fn new(ctx: Option<egui::Context>) -> Self {
        let (tx, rx) = channel();
        Self {
            tx,
            rx,
            ctx,
            next: 0,
            pending: None,
        }
    }

    /// What is being opened, while a load is under way.
    pub fn pending(&self) -> Option<&str> {
        self.pending.as_ref().map(|(_, what)| what.as_str())
    }

    /// Read a scenario with `read` and build its world on the loader thread; `what`
    /// names it on the status line. Replaces any load under way.
    pub fn start(&mut self, what: String, path: Option<PathBuf>, read: Read) {
        self.next += 1;
        let seq = self.next;
        self.pending = Some((seq, what));
        let tx = self.tx.clone();
        let ctx = self.ctx.clone();
        let job = move || {
            let result = read().and_then(|(scenario, text)| match World::new(&scenario) {
                Ok(world) => Ok((scenario, text, world)),
                Err(e) => Err(e.to_string()),
            });
            let _ = tx.send((seq, Box::new(Loaded { path, result })));
            if let Some(ctx) = ctx {
                ctx.request_repaint();
            }
        };
        if let Err(e) = std::thread::Builder::new().name("loader".into()).spawn(job) {
            let _ = self.tx.send((
                seq,
                Box::new(Loaded {
                    path: None,
                    result: Err(format!("cannot start the loader thread: {e}")),
                }),
            ));
        }
    }
    /// The latest load once its world is built (waiting at most `wait`, tests);
    /// loads that were replaced are dropped.
    pub fn poll(&mut self, wait: Option<Duration>) -> Option<Box<Loaded>> {
        let (seq, _) = self.pending.as_ref()?;
        let seq = *seq;
        let end = wait.map(|w| Instant::now() + w);
        loop {
            let got = match end {
                Some(end) => {
                    let left = end.saturating_duration_since(Instant::now());
                    self.rx.recv_timeout(left).ok()
                }
                None => self.rx.try_recv().ok(),
            };
            match got {
                Some((s, loaded)) if s == seq => {
                    self.pending = None;
                    return Some(loaded);
                }
                Some(_) => {}
                None => return None,
            }
        }
    }
}
