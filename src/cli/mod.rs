//! Command-line front end (clap + anyhow): argument definitions and dispatch.

mod check;
mod compare;
mod plan;
#[cfg(feature = "gui")]
mod render;
mod study;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, Result, bail};
use clap::{Args, Parser, Subcommand};
use iaca::{ColonyParams, Scenario};

/// IACA Studio: fixed-wing UAV path planning with an improved ant colony algorithm.
#[derive(Debug, Parser)]
#[command(name = "iaca", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan one path and print a summary (optionally JSON).
    Plan(plan::PlanArgs),
    /// The paper's Monte-Carlo experiment: Table 1 for several algorithms.
    Compare(compare::CompareArgs),
    /// Validate a scenario file and print what it holds.
    Check(check::CheckArgs),
    /// The reproduction study: random layouts, and the report from `iaca sweep` output.
    Study(study::StudyArgs),
    /// Open the desktop app on a scenario file.
    #[cfg(feature = "gui")]
    Open(OpenArgs),
    /// Run a colony and write the 3D view as a PNG (headless GPU rendering).
    #[cfg(feature = "gui")]
    Render(render::RenderArgs),
}

/// Arguments of `iaca open`.
#[cfg(feature = "gui")]
#[derive(Debug, Args)]
struct OpenArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
}

/// The exact search's budget (`optimal`, and the optimum shown by `check`, `plan`
/// and `compare`); past it the optimum is reported as unknown.
#[derive(Debug, Clone, Copy, Args)]
pub struct ExactBudget {
    /// Most states one refinement round of the exact search may expand.
    #[arg(long, default_value_t = iaca::optimal::Budget::default().max_expanded_states,
          value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
    exact_max_states: u64,
    /// Most conflict nodes the exact search may carry in its state (0 to 128).
    #[arg(long, default_value_t = iaca::optimal::Budget::default().max_conflict_nodes as u64,
          value_parser = clap::value_parser!(u64).range(0..=128))]
    exact_max_conflicts: u64,
}

impl ExactBudget {
    /// As the engine's type.
    pub fn budget(&self) -> iaca::optimal::Budget {
        iaca::optimal::Budget {
            max_conflict_nodes: self.exact_max_conflicts as usize,
            max_expanded_states: self.exact_max_states,
        }
    }
}

/// Overrides of every colony parameter; unset flags keep the scenario's values.
///
/// Every flag takes negative numbers (`--xi -0.5`), so that out-of-range values reach
/// [`ColonyParams::validate`] and get its message with the allowed range instead of
/// clap's "unexpected argument".
#[derive(Debug, Clone, Args, Default)]
pub struct ParamOverrides {
    /// Iterations per run (I_max).
    #[arg(long, allow_negative_numbers = true)]
    iterations: Option<u32>,
    /// Ants per iteration (N).
    #[arg(long, allow_negative_numbers = true)]
    ants: Option<u32>,
    /// Local pheromone decay ξ, in (0, 1).
    #[arg(long, allow_hyphen_values = true)]
    xi: Option<f64>,
    /// Pheromone volatility ρ, in (0, 1).
    #[arg(long, allow_hyphen_values = true)]
    rho: Option<f64>,
    /// Pheromone strength Q.
    #[arg(long, allow_hyphen_values = true)]
    q: Option<f64>,
    /// Lower pheromone bound.
    #[arg(long, allow_hyphen_values = true)]
    tau_min: Option<f64>,
    /// Upper pheromone bound.
    #[arg(long, allow_hyphen_values = true)]
    tau_max: Option<f64>,
    /// Distance weight w of eq. (7), in (0, 1).
    #[arg(long, allow_hyphen_values = true)]
    w: Option<f64>,
    /// Pheromone importance α.
    #[arg(long, allow_hyphen_values = true)]
    alpha: Option<f64>,
    /// Heuristic importance β.
    #[arg(long, allow_hyphen_values = true)]
    beta: Option<f64>,
    /// Exploitation threshold q0, in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    q0: Option<f64>,
    /// Initial pheromone of every node but the goal.
    #[arg(long, allow_hyphen_values = true)]
    tau0: Option<f64>,
    /// Initial pheromone of the goal node.
    #[arg(long, allow_hyphen_values = true)]
    tau_goal: Option<f64>,
}

impl ParamOverrides {
    /// The scenario's parameters with these overrides applied and validated.
    fn apply(&self, base: &ColonyParams) -> Result<ColonyParams> {
        let mut p = base.clone();
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(v) = self.$f { p.$f = v; } )* };
        }
        set!(
            iterations, ants, xi, rho, q, tau_min, tau_max, w, alpha, beta, q0, tau0, tau_goal
        );
        if let Err(e) = p.validate() {
            let key = e.0.key.to_string();
            let flag = key.trim_start_matches("colony.").replace('_', "-");
            bail!(
                "--{flag} {}: {} (after applying the command-line overrides)",
                e.0.value,
                e.0.reason
            );
        }
        Ok(p)
    }
}

/// Parse the command line and run it.
///
/// A bad command line exits with status 1 like every other bad input (clap's own
/// default is 2); `--help` and `--version` exit with 0.
pub fn run() -> Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            e.print()?;
            return Ok(ExitCode::FAILURE);
        }
    };
    match cli.command {
        Some(Command::Plan(a)) => plan::run(&a),
        Some(Command::Compare(a)) => compare::run(&a),
        Some(Command::Check(a)) => check::run(&a),
        Some(Command::Study(a)) => study::run(&a),
        #[cfg(feature = "gui")]
        Some(Command::Render(a)) => render::run(&a),
        #[cfg(feature = "gui")]
        Some(Command::Open(a)) => {
            let scenario = load_scenario(&a.scenario)?;
            crate::app::run(scenario, Some(a.scenario))?;
            Ok(ExitCode::SUCCESS)
        }
        #[cfg(feature = "gui")]
        None => {
            crate::app::run(Scenario::paper(), None)?;
            Ok(ExitCode::SUCCESS)
        }
        #[cfg(not(feature = "gui"))]
        None => {
            use clap::CommandFactory as _;
            Cli::command().print_help()?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Load a scenario file; errors carry file, line and column. A JSON file (a plan
/// given where a scenario belongs) is named as such.
pub fn load_scenario(path: &Path) -> Result<Scenario> {
    match Scenario::load(path) {
        Ok(s) => Ok(s),
        Err(e @ iaca::ScenarioError::Syntax { .. })
            if std::fs::read(path).is_ok_and(|b| b.trim_ascii_start().starts_with(b"{")) =>
        {
            bail!(
                "{e}\n{} looks like JSON, not a TOML scenario; to validate a plan, run \
                 `iaca check SCENARIO.toml --plan {}`",
                path.display(),
                path.display()
            )
        }
        Err(e) => Err(e.into()),
    }
}

/// Read a text file named on the command line (a plan) under the scenario files'
/// rules: a regular file of at most 16 MiB, refused at once otherwise (a FIFO would
/// block, `/dev/zero` never ends).
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    use iaca::ScenarioError as E;
    let name = path.display();
    let bytes = iaca::scenario::read_limited(path).map_err(|e| match e {
        E::NotAFile { kind, .. } => {
            anyhow::anyhow!("{name}: cannot read the {what}: it is {kind}, not a regular file")
        }
        E::TooLarge { size, .. } => anyhow::anyhow!(
            "{name}: cannot read the {what}: it is larger than the 16 MiB limit ({size} bytes)"
        ),
        E::Io { error, .. } => anyhow::anyhow!("{name}: cannot read the {what}: {error}"),
        other => other.into(),
    })?;
    String::from_utf8(bytes).map_err(|_| anyhow::anyhow!("{name}: the {what} is not UTF-8 text"))
}

/// Write `text` to `path`, or to stdout when `path` is `-`.
pub fn write_output(path: &PathBuf, text: &str) -> Result<()> {
    if path.as_os_str() == "-" {
        use std::io::Write as _;
        let mut out = std::io::stdout().lock();
        out.write_all(text.as_bytes())?;
        out.write_all(b"\n")?;
        Ok(())
    } else {
        std::fs::write(path, format!("{text}\n"))
            .with_context(|| format!("writing {}", path.display()))
    }
}
