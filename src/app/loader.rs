//! Background jobs that keep slow work off the UI thread: the exact optimum of each
//! world generation runs on a named thread ("optimum") and comes back on a channel;
//! the app drops answers for a world that has since changed.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
#[cfg(test)]
use std::time::{Duration, Instant};

use iaca::{NodeId, World, optimal};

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
