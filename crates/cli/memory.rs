//! The memory a command will need ([`iaca::memory`]), checked against what the
//! machine lets it have before any world is built or run starts: the thread count
//! is lowered (saying so) when all of them do not fit, and the command is refused
//! with a clear message when not even one does, instead of aborting half-way.

use anyhow::{Result, bail};
use iaca::memory::{MemoryEstimate, fmt_bytes};

/// Besides its run, each worker thread's stack and small allocations, bytes.
pub const PER_THREAD_BYTES: u64 = 8 << 20;

/// Under an address-space limit (`ulimit -v`) each thread also reserves its
/// allocator arena (64 MiB on 64-bit glibc), bytes.
pub const PER_THREAD_ADDRESS_BYTES: u64 = PER_THREAD_BYTES + (64 << 20);

/// The memory option of `check`, `plan`, `compare` and `sweep`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct MemoryArgs {
    /// Memory the command may use, MB (default: what the machine has free: its
    /// available memory, the control group's limit and `ulimit -v`, the smallest).
    /// More threads than fit are lowered; a job that does not fit on one thread is
    /// refused before it starts.
    #[arg(long, value_name = "MB")]
    pub max_memory_mb: Option<f64>,
}

/// How much memory may be used, and what says so.
#[derive(Debug, Clone)]
pub struct Limit {
    /// Bytes.
    pub bytes: u64,
    /// What the limit is, for messages.
    pub what: &'static str,
    /// Whether it limits address space rather than resident memory.
    pub address_space: bool,
}

impl MemoryArgs {
    /// The limit: the option's, else the machine's tightest (`None` when the machine
    /// reports none).
    pub fn limit(&self) -> Result<Option<Limit>> {
        if let Some(mb) = self.max_memory_mb {
            if !(mb.is_finite() && mb > 0.0) {
                bail!("--max-memory-mb {mb}: must be a positive number of megabytes");
            }
            return Ok(Some(Limit {
                bytes: (mb * 1e6) as u64,
                what: "--max-memory-mb",
                address_space: false,
            }));
        }
        Ok(machine_limit())
    }

    /// [`fit_threads`] for a job on one world (`check`, `plan`, `compare`): `algorithms`
    /// run one after another on `scenario` (its colony parameters as they will run).
    pub fn fit_one_world(
        &self,
        scenario: &iaca::Scenario,
        algorithms: &[iaca::Algorithm],
        wanted: usize,
    ) -> Result<usize> {
        fit_threads(
            &iaca::memory::compare_estimate(scenario, algorithms),
            wanted,
            self.limit()?.as_ref(),
            &job_name(scenario, algorithms),
        )
    }
}

/// "4000 × 4000 nodes with iaca-plus, optimal", for the memory messages.
pub fn job_name(scenario: &iaca::Scenario, algorithms: &[iaca::Algorithm]) -> String {
    let [nx, ny] = scenario.space.grid;
    let names: Vec<&str> = algorithms.iter().map(|a| a.name()).collect();
    format!("{nx} × {ny} nodes with {}", names.join(", "))
}

/// The tightest of the machine's available memory, the control group's free memory
/// and the address-space limit less what the process already maps.
fn machine_limit() -> Option<Limit> {
    let mut best: Option<Limit> = None;
    let mut consider = |bytes: u64, what: &'static str, address_space: bool| {
        if bytes > 0 && best.as_ref().is_none_or(|b| bytes < b.bytes) {
            best = Some(Limit {
                bytes,
                what,
                address_space,
            });
        }
    };
    let mut sys = sysinfo::System::new().ok();
    if let Some(sys) = sys.as_mut() {
        sys.refresh_memory();
        consider(sys.available_memory(), "the available memory", false);
        if let Some(c) = sys.cgroup_limits() {
            consider(c.free_memory, "the control group's memory limit", false);
        }
    }
    if let Ok((soft, _)) = rlimit::getrlimit(rlimit::Resource::AS)
        && soft != rlimit::INFINITY
    {
        let mapped = sys
            .as_mut()
            .and_then(|sys| {
                let pid = sysinfo::get_current_pid().ok()?;
                sys.refresh_processes(sysinfo::ProcessesToUpdate::Some(&[pid]), false);
                Some(sys.process(pid)?.virtual_memory())
            })
            .unwrap_or(0);
        consider(
            soft.saturating_sub(mapped).max(1),
            "the address-space limit (ulimit -v)",
            true,
        );
    }
    best
}

/// Bytes each worker thread costs besides its run, under `limit`.
fn per_thread_bytes(limit: &Limit) -> u64 {
    if limit.address_space {
        PER_THREAD_ADDRESS_BYTES
    } else {
        PER_THREAD_BYTES
    }
}

/// Whether `estimate` fits on `threads` threads (always without a limit).
pub fn fits(estimate: &MemoryEstimate, threads: usize, limit: Option<&Limit>) -> bool {
    limit.is_none_or(|l| estimate.peak_bytes(threads, per_thread_bytes(l)) <= l.bytes)
}

/// The thread count to run `estimate` with: `wanted`, or fewer when they do not all
/// fit in the limit (a note on stderr says so); an error when not even one fits.
/// `what` names the job for the messages ("4000 × 4000 nodes, iaca-plus").
pub fn fit_threads(
    estimate: &MemoryEstimate,
    wanted: usize,
    limit: Option<&Limit>,
    what: &str,
) -> Result<usize> {
    let Some(limit) = limit else {
        return Ok(wanted);
    };
    let per_thread = per_thread_bytes(limit);
    let fit = estimate.threads_within(wanted, per_thread, limit.bytes);
    let needs = |t: usize| {
        format!(
            "about {} ({} shared, {} per run in progress)",
            fmt_bytes(estimate.peak_bytes(t, per_thread)),
            fmt_bytes(estimate.shared_bytes),
            fmt_bytes(estimate.per_run_bytes.max(estimate.alone_bytes)),
        )
    };
    if fit == 0 {
        bail!(
            "{what} needs {} on one thread, more than the {} that {} allows: \
             use a coarser grid ([space] grid) or fewer peaks, or free memory \
             (--max-memory-mb sets the limit)",
            needs(1),
            fmt_bytes(limit.bytes),
            limit.what,
        );
    }
    if fit < wanted {
        eprintln!(
            "note: {what} needs {} on {wanted} threads, more than the {} that {} allows: \
             running on {fit} thread(s) instead (the results are the same)",
            needs(wanted),
            fmt_bytes(limit.bytes),
            limit.what,
        );
    }
    Ok(fit)
}

/// The thread count `--threads` asks for (all cores by default).
pub fn wanted_threads(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}
