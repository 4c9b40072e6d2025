//! # IACA engine
//!
//! Fixed-wing UAV path planning over mountain terrain with the improved ant
//! colony algorithm (IACA) of "Improved ant colony algorithm for path planning
//! of fixed wing unmanned aerial vehicle", its baselines and an exact optimum.
//!
//! * [`Scenario`]: the TOML file (km, degrees); [`World`]: the grid, blocked
//!   nodes and feasible legs built from it.
//! * [`Colony`]: one run, stepped one iteration at a time ([`Colony::step`])
//!   and observed ([`Colony::pheromone`], [`Colony::tours`], [`Colony::best`]).
//! * [`optimal`]: the exact shortest feasible path; [`verify`]: an independent
//!   feasibility check; [`stats`]: the Monte-Carlo experiment of Table 1.
//!
//! The crate is headless: no GUI crate is reachable from it.
//!
//! ```
//! use std::sync::Arc;
//! use iaca::{plan, Algorithm, ColonyParams, Scenario, World};
//! let world = Arc::new(World::new(&Scenario::paper()).unwrap());
//! let run = plan(&world, "iaca".parse().unwrap(), &ColonyParams::paper_defaults(), 1, None).unwrap();
//! assert!(run.found());
//! assert_eq!(iaca::verify::check_path(&world, &run.nodes), Ok(()));
//! ```

pub mod algorithm;
pub mod colony;
pub mod dem;
pub mod dem_import;
pub mod error;
pub mod export;
pub mod fly;
pub mod geo;
pub mod keys;
pub mod layout;
pub mod memory;
pub mod optimal;
pub mod output;
pub mod params;
pub mod plan;
pub mod reach;
pub mod scenario;
pub mod stats;
pub mod study;
pub mod sweep;
pub mod terrain;
pub mod tolerance;
pub mod track;
pub mod verify;
pub mod world;

pub use algorithm::{ALGORITHMS, Algorithm, AlgorithmInfo};
pub use colony::{BestPath, Colony, IterationReport, ParamChange, TourView, Variant};
pub use error::{Invalid, KeyPath, Location, ParamError, PlanError, SaveError, ScenarioError};
pub use keys::Key;
pub use params::ColonyParams;
pub use plan::{PlanOutcome, plan, plan_with};
pub use scenario::Scenario;
pub use terrain::Terrain;
pub use world::{BlockReason, Fillet, NodeId, World};
