//! `iaca bench-frames`: its arguments, and the report printed and written. The
//! measurement itself is the app's ([`iaca_app::frame_bench`]).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use iaca_app::frame_bench::{BenchConfig, bench};

/// Arguments of `iaca bench-frames`.
#[derive(Debug, Clone, Args)]
pub struct BenchArgs {
    /// Window size in logical points (= pixels), WIDTHxHEIGHT.
    #[arg(long, default_value = "1500x920", value_parser = parse_size)]
    pub size: [u32; 2],
    /// Frames measured.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub frames: u64,
    /// Frames run first and not measured (fonts, pipelines, first uploads).
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(0..=100_000))]
    pub warmup: u64,
    /// Colony iterations per second while playing (the app's speed slider).
    #[arg(long, default_value_t = 30.0)]
    pub speed: f32,
    /// Run frames back to back instead of pacing them at 60 Hz.
    #[arg(long)]
    pub no_pace: bool,
    /// Measure a paused run: the colony plays during the warm-up, then pauses.
    #[arg(long)]
    pub still: bool,
    /// Also write the report as JSON to this file (`-`: stdout).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s
        .split_once(['x', 'X', '×'])
        .ok_or_else(|| format!("`{s}`: expected WIDTHxHEIGHT, e.g. 1500x920"))?;
    let side = |v: &str| -> Result<u32, String> {
        match v.trim().parse::<u32>() {
            Ok(n) if (16..=8192).contains(&n) => Ok(n),
            _ => Err(format!("`{s}`: each side must be 16 to 8192 pixels")),
        }
    };
    Ok([side(w)?, side(h)?])
}

/// `iaca bench-frames`.
pub fn run(args: &BenchArgs) -> Result<std::process::ExitCode> {
    let report = bench(&BenchConfig {
        size: args.size,
        frames: args.frames,
        warmup: args.warmup,
        speed: args.speed,
        no_pace: args.no_pace,
        still: args.still,
    })?;
    println!("{}", report.text());
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&report)?;
        crate::write_output(path, &json)?;
    }
    Ok(std::process::ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("1500x920"), Ok([1500, 920]));
        assert_eq!(parse_size("64×48"), Ok([64, 48]));
        assert!(parse_size("1500").is_err());
        assert!(parse_size("0x10").is_err());
    }
}
