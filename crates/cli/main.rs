//! `iaca`: the IACA Studio binary. With no subcommand it opens the desktop app
//! ([`iaca_app`]); `plan`, `compare`, `sweep`, `merge`, `check`, `study`, `render`
//! and `bench-frames` are the command line (clap + anyhow): argument definitions and
//! dispatch are here, one file per subcommand beside this one.

/// `println!` that hands back the write's error instead of panicking: standard output
/// may be a closed pipe (`iaca check … | head -1`) or a full disk. `main` exits
/// quietly on a closed pipe and reports any other error.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}
/// `print!`, as [`outln!`].
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)?
    }};
}

mod bench_frames;
mod check;
mod compare;
mod fly;
mod memory;
mod merge;
mod plan;
mod render;
mod study;
mod sweep;
mod track_figure;

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context as _, Result, bail};
use clap::{Args, Parser, Subcommand};
use iaca::keys::{Key, Section};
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
    /// Run compare's experiment at every point of a grid of parameter values.
    Sweep(sweep::SweepArgs),
    /// Join the JSON results of sweep shards into one.
    Merge(merge::MergeArgs),
    /// Validate a scenario file and print what it holds.
    Check(check::CheckArgs),
    /// Fly the plan while the wind-shear cells drift, replanning in flight.
    Fly(fly::FlyArgs),
    /// The reproduction study: random layouts, and the report from `iaca sweep` output.
    Study(study::StudyArgs),
    /// Open the desktop app on a scenario file.
    Open(OpenArgs),
    /// Run a colony and write the 3D view as a PNG (headless GPU rendering).
    Render(render::RenderArgs),
    /// Render frames of the app headless while the colony plays; report CPU/GPU frame times.
    BenchFrames(bench_frames::BenchArgs),
}

/// Arguments of `iaca open`.
#[derive(Debug, Args)]
struct OpenArgs {
    /// Scenario file (TOML).
    scenario: std::path::PathBuf,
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

/// Overrides of every colony parameter (`--alpha 2`, `--tau-min 0.5`, …), one flag
/// per colony key of [`Key`]'s table; unset flags keep the scenario's values.
///
/// Every flag takes negative numbers (`--xi -0.5`), so that out-of-range values reach
/// the table's check and get its message with the allowed range instead of
/// clap's "unexpected argument".
#[derive(Debug, Clone, Default)]
pub struct ParamOverrides(Vec<(Key, f64)>);

impl clap::FromArgMatches for ParamOverrides {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let values = Key::in_section(Section::Colony)
            .filter_map(|key| {
                let v = if key.is_integer() {
                    m.get_one::<u32>(key.name()).map(|&n| f64::from(n))
                } else {
                    m.get_one::<f64>(key.name()).copied()
                };
                v.map(|v| (key, v))
            })
            .collect();
        Ok(Self(values))
    }
    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl Args for ParamOverrides {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        Key::in_section(Section::Colony).fold(cmd, |cmd, key| {
            let arg = clap::Arg::new(key.name())
                .long(key.flag())
                .value_name(key.name().to_uppercase())
                .help(key.help())
                .action(clap::ArgAction::Set);
            cmd.arg(if key.is_integer() {
                arg.value_parser(clap::value_parser!(u32))
                    .allow_negative_numbers(true)
            } else {
                arg.value_parser(clap::value_parser!(f64))
                    .allow_hyphen_values(true)
            })
        })
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl ParamOverrides {
    /// A note on stderr when a `--plus-*` flag is given that no algorithm run reads
    /// (by the colony variants' rules, only `iaca-plus` reads them).
    fn note_unused_plus(&self, algorithms: &[iaca::Algorithm]) {
        let unread = |k: iaca::Key| {
            algorithms.iter().all(|a| match a {
                iaca::Algorithm::Colony(v) => v.ignored_key(k).is_some(),
                iaca::Algorithm::Optimal => true,
            })
        };
        let unused: Vec<String> = self
            .0
            .iter()
            .filter(|(k, _)| k.is_plus_only() && unread(*k))
            .map(|(k, _)| format!("--{}", k.flag()))
            .collect();
        if !unused.is_empty() {
            eprintln!(
                "note: {} only affect{} iaca-plus, which this command does not run",
                unused.join(", "),
                if unused.len() == 1 { "s" } else { "" }
            );
        }
    }

    /// The scenario's parameters with these overrides applied and validated.
    fn apply(&self, base: &ColonyParams) -> Result<ColonyParams> {
        let flag_error = |e: &iaca::Invalid| {
            let key = e.key.to_string();
            let flag = key.trim_start_matches("colony.").replace('_', "-");
            anyhow::anyhow!(
                "--{flag} {}: {} (after applying the command-line overrides)",
                e.value,
                e.reason
            )
        };
        let mut p = base.clone();
        for &(key, v) in &self.0 {
            key.set_colony(&mut p, v).map_err(|e| flag_error(&e))?;
        }
        // A rule between two keys blames the one given on the command line.
        p.validate_blaming(&|k| self.0.iter().any(|&(set, _)| set == k))
            .map_err(|e| flag_error(&e.0))?;
        Ok(p)
    }
}

/// Apply `--set KEY=VALUE` settings to `scenario` (each checked against its key's
/// range; the whole scenario is validated when its world is built).
pub fn apply_set(scenario: &mut Scenario, settings: &[String]) -> Result<()> {
    let mut set = Vec::new();
    for s in settings {
        let (key, v) = iaca::sweep::parse_set(s).with_context(|| format!("--set {s}"))?;
        key.set(scenario, v).with_context(|| format!("--set {s}"))?;
        set.push(key);
    }
    if !settings.is_empty() {
        scenario
            .validate_blaming(&|k| set.contains(&k))
            .map_err(|e| anyhow::anyhow!("{e} (after --set)"))?;
    }
    Ok(())
}

/// Refuse two outputs of one command that name the same file (or both standard
/// output, `-`), or an output that names an input: one would silently overwrite the
/// other, their texts would run together, or the scenario would be lost. Each entry
/// pairs a flag (or "the scenario") with its path.
pub fn check_distinct_outputs(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<()> {
    // A path as it will be written: `-`, or its folder resolved plus its name.
    let key = |p: &Path| -> std::path::PathBuf {
        if p.as_os_str() == "-" {
            return p.to_path_buf();
        }
        std::fs::canonicalize(p).unwrap_or_else(|_| {
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
            p.file_name().map_or_else(|| dir.clone(), |f| dir.join(f))
        })
    };
    let shown = |p: &Path| {
        if p.as_os_str() == "-" {
            "standard output (-)".to_string()
        } else {
            p.display().to_string()
        }
    };
    for (i, (flag, out)) in outputs.iter().enumerate() {
        for (other, input) in inputs {
            if key(out) == key(input) {
                bail!(
                    "{flag} {} is {other}: it would be overwritten",
                    out.display()
                );
            }
        }
        for (earlier, prev) in &outputs[..i] {
            if key(out) == key(prev) {
                bail!(
                    "{earlier} and {flag} both write {}: give each output its own file",
                    shown(out)
                );
            }
        }
    }
    Ok(())
}

/// Refuse `--seed` and `--runs` (or `--count`) whose seeds `seed, seed + 1, …` would
/// run past the largest seed instead of wrapping round to 0.
pub fn check_seeds(seed: u64, runs: u64, what: &str) -> Result<()> {
    if runs > 0 && seed.checked_add(runs - 1).is_none() {
        bail!(
            "--seed {seed}: with {runs} {what} the seeds would run past {} (the largest); \
             use a seed of at most {}",
            u64::MAX,
            u64::MAX - (runs - 1)
        );
    }
    Ok(())
}

/// The command line's definition: [`Cli`]'s, where every option that takes a value
/// accepts one that looks like a negative number (`--seed -1`), so that it fails
/// with the option's own message, not clap's "unexpected argument '-1'".
fn command() -> clap::Command {
    fn negatives(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            let takes = matches!(
                a.get_action(),
                clap::ArgAction::Set | clap::ArgAction::Append
            );
            a.allow_negative_numbers(takes)
        })
        .mut_subcommands(negatives)
    }
    use clap::CommandFactory as _;
    negatives(Cli::command())
}

/// Parse the command line and run it.
///
/// A bad command line exits with status 1 like every other bad input (clap's own
/// default is 2); `--help` and `--version` exit with 0.
pub fn run() -> Result<ExitCode> {
    use clap::FromArgMatches as _;
    let parsed = command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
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
        Some(Command::Fly(a)) => fly::run(&a),
        Some(Command::Sweep(a)) => sweep::run(&a),
        Some(Command::Merge(a)) => merge::run(&a),
        Some(Command::Study(a)) => study::run(&a),
        Some(Command::Render(a)) => render::run(&a),
        Some(Command::BenchFrames(a)) => bench_frames::run(&a),
        Some(Command::Open(a)) => {
            let scenario = load_scenario(&a.scenario)?;
            iaca_app::run(scenario, Some(a.scenario))?;
            Ok(ExitCode::SUCCESS)
        }
        None => {
            iaca_app::run(Scenario::paper(), None)?;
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
    let text = String::from_utf8(bytes)
        .map_err(|_| anyhow::anyhow!("{name}: the {what} is not UTF-8 text"))?;
    // A byte-order mark (editors on Windows write one) is not part of the JSON.
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

/// An output opened before the work that fills it: `-` is standard output; a file is
/// an [`iaca::output::AtomicFile`] made at once, so that an output that cannot be
/// written (a read-only folder, a missing one) fails before the first run, and a
/// stop, a kill or a full disk never leaves half a file.
pub enum Output {
    /// Standard output (`-`).
    Stdout,
    /// A file, written on [`Output::write`].
    File(std::path::PathBuf, iaca::output::AtomicFile),
}

impl Output {
    /// Open `path` for writing (nothing changes there until [`Output::write`]).
    pub fn open(path: &std::path::Path) -> Result<Self> {
        if path.as_os_str() == "-" {
            return Ok(Self::Stdout);
        }
        let file = iaca::output::AtomicFile::create(path, iaca::output::Backup::None)
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(Self::File(path.to_path_buf(), file))
    }

    /// Open each of `paths` (see [`Output::open`]).
    pub fn open_all<const N: usize>(
        paths: [Option<&std::path::Path>; N],
    ) -> Result<[Option<Self>; N]> {
        let mut out = [const { None }; N];
        for (slot, path) in out.iter_mut().zip(paths) {
            *slot = path.map(Self::open).transpose()?;
        }
        Ok(out)
    }

    /// Write `text` and a final line feed, and put the file in place.
    pub fn write(self, text: &str) -> Result<()> {
        use std::io::Write as _;
        match self {
            Self::Stdout => {
                let mut out = std::io::stdout().lock();
                out.write_all(text.as_bytes())?;
                out.write_all(b"\n")?;
                Ok(())
            }
            Self::File(path, mut file) => file
                .write_all(text.as_bytes())
                .and_then(|()| file.write_all(b"\n"))
                .and_then(|()| file.commit())
                .with_context(|| format!("writing {}", path.display())),
        }
    }
}

/// A scenario name (or any text from a file) as the terminal should show it: control
/// characters (escape sequences, line feeds, bells) written out as `\u{1b}`, `\n`,
/// so that a name can neither clear the screen nor break a line.
pub fn shown(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// Write `text` to `path` (atomically), or to stdout when `path` is `-`.
pub fn write_output(path: &std::path::Path, text: &str) -> Result<()> {
    Output::open(path)?.write(text)
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        // The reader of standard output went away (`iaca check … | head -1`): stop
        // quietly, with the status of a process ended by SIGPIPE.
        Err(err) if is_broken_pipe(&err) => ExitCode::from(141),
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

#[cfg(test)]
mod tests {
    /// clap's own consistency checks over every subcommand (they run only in debug
    /// builds, when a command is parsed).
    #[test]
    fn the_command_line_definition_is_consistent() {
        super::command().debug_assert();
    }
}
