//! What makes each colony variant what it is, in one place: [`Variant::rules`] is
//! the only `match` on [`Variant`] that decides how a colony behaves. The colony
//! ([`super::Colony`]) reads these rules once per run and per iteration and never
//! asks which variant it runs; which `[colony]` keys a variant ignores
//! ([`Variant::ignored_key`]) follows from them too.
//!
//! Adding a variant: a `Variant` case, its arm in [`Variant::rules`] and its row in
//! [`crate::algorithm::ALGORITHMS`]; the compiler points at the first, a test at the
//! other (see the tests at the bottom of this file).

use crate::algorithm::Algorithm;
use crate::keys::Key;
use crate::params::ColonyParams;

use super::HeuristicKind;

/// Which colony algorithm runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Variant {
    /// The paper's improved ant colony algorithm.
    Iaca,
    /// The "former IACA": global update from the iteration-best path only.
    FormerIaca,
    /// The conventional ant colony algorithm (Ant System).
    Aca,
    /// The IACA with the `plus_*` improvements (not in the paper).
    IacaPlus,
}

/// Where the pheromone starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// τ0 on every node, the goal included.
    Uniform,
    /// τ0 on every node but the goal, which starts at τ_goal (the paper's "big value").
    GoalWeighted,
}

/// Which tours deposit pheromone in the global update, and how much.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Deposit {
    /// Eq. (3)–(6): every successful ant's Δτ plus the iteration-best's Δτ* again,
    /// weighted by ρ.
    AllAntsAndBest,
    /// Eq. (3) with Δτ* only: the iteration-best tour, weighted by ρ.
    BestOnly,
    /// Ant System: every successful ant's Δτ, unweighted.
    AllAnts,
}

impl Deposit {
    /// Whether every successful ant deposits.
    pub fn all_ants(self) -> bool {
        matches!(self, Self::AllAntsAndBest | Self::AllAnts)
    }

    /// Whether the iteration-best tour deposits (again, after the ants).
    pub fn iteration_best(self) -> bool {
        matches!(self, Self::AllAntsAndBest | Self::BestOnly)
    }

    /// The weight of the deposits in the global update (ρ, or 1 for the Ant System).
    pub fn weight(self, p: &ColonyParams) -> f64 {
        match self {
            Self::AllAntsAndBest | Self::BestOnly => p.rho,
            Self::AllAnts => 1.0,
        }
    }
}

/// How the pheromone is bounded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bounds {
    /// No bounds: τ in [0, ∞).
    Unbounded,
    /// Clamped to [τ_min, τ_max].
    Fixed,
    /// MAX–MIN (Stützle & Hoos 2000), switched by `plus_p_best` (0: off, then as
    /// [`Bounds::Fixed`]): once there is a best-so-far path it deposits too, and the
    /// bounds are derived from its length.
    MaxMin,
}

impl Bounds {
    /// The bounds a run starts with (and keeps, but for [`Bounds::MaxMin`] once it has a best path).
    pub fn initial(self, p: &ColonyParams) -> [f64; 2] {
        match self {
            Self::Unbounded => [0.0, f64::INFINITY],
            Self::Fixed | Self::MaxMin => [p.tau_min, p.tau_max],
        }
    }
}

/// Which heuristic η the ants weigh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeuristicRule {
    /// Eq. (7)–(11): safety over the distance factor.
    Safety,
    /// η = 1/d_ij.
    InverseDistance,
    /// The pitch-independent heuristic of [`super::plus::eta`] when
    /// `plus_heuristic_floor` > 0, else eq. (7)–(11).
    PlusWhenFloor,
}

impl HeuristicRule {
    /// The heuristic table these parameters need.
    pub fn kind(self, p: &ColonyParams) -> HeuristicKind {
        match self {
            Self::Safety => HeuristicKind::Safety,
            Self::InverseDistance => HeuristicKind::InverseDistance,
            Self::PlusWhenFloor if p.plus_heuristic_floor > 0.0 => HeuristicKind::Plus,
            Self::PlusWhenFloor => HeuristicKind::Safety,
        }
    }
}

/// How an ant picks its next node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exploitation {
    /// Eq. (12)–(13): with probability q0 the best candidate, else rule (13).
    PseudoRandom,
    /// Rule (13) only: always in proportion to τ^α·η^β (q0 is not read).
    Proportional,
}

impl Exploitation {
    /// The threshold the walk compares its draw with: q0, or −1 for never
    /// (no draw is made then).
    pub fn threshold(self, p: &ColonyParams) -> f64 {
        match self {
            Self::PseudoRandom => p.q0,
            Self::Proportional => -1.0,
        }
    }
}

/// Everything that makes a colony variant what it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rules {
    /// The initial pheromone.
    pub start: Start,
    /// Eq. (2)'s local update after every step of an ant (reads ξ).
    pub local_update: bool,
    /// Who deposits in the global update.
    pub deposit: Deposit,
    /// How τ is bounded.
    pub bounds: Bounds,
    /// The heuristic η.
    pub heuristic: HeuristicRule,
    /// The transition rule.
    pub exploitation: Exploitation,
    /// A stuck ant steps back out of its dead end (switched by `plus_backtrack`; 0: off).
    pub backtracking: bool,
    /// Local search on each iteration's best tour (switched by `plus_local_search_legs`
    /// and `plus_shortcut_legs`).
    pub local_search: bool,
}

impl Variant {
    /// Every variant, in the order of [`crate::algorithm::ALGORITHMS`].
    pub const ALL: [Self; crate::algorithm::VARIANT_COUNT] = crate::algorithm::variants();

    /// The rules of this variant (see the module docs of [`super`]).
    pub const fn rules(self) -> Rules {
        match self {
            Self::Iaca => Rules {
                start: Start::GoalWeighted,
                local_update: true,
                deposit: Deposit::AllAntsAndBest,
                bounds: Bounds::Fixed,
                heuristic: HeuristicRule::Safety,
                exploitation: Exploitation::PseudoRandom,
                backtracking: false,
                local_search: false,
            },
            Self::FormerIaca => Rules {
                deposit: Deposit::BestOnly,
                ..Self::Iaca.rules()
            },
            Self::Aca => Rules {
                start: Start::Uniform,
                local_update: false,
                deposit: Deposit::AllAnts,
                bounds: Bounds::Unbounded,
                heuristic: HeuristicRule::InverseDistance,
                exploitation: Exploitation::Proportional,
                backtracking: false,
                local_search: false,
            },
            Self::IacaPlus => Rules {
                bounds: Bounds::MaxMin,
                heuristic: HeuristicRule::PlusWhenFloor,
                backtracking: true,
                local_search: true,
                ..Self::Iaca.rules()
            },
        }
    }

    /// The command-line name (`former-iaca`).
    pub fn name(self) -> &'static str {
        Algorithm::Colony(self).name()
    }

    /// The label of menus (`IACA (paper)`).
    pub fn label(self) -> &'static str {
        Algorithm::Colony(self).label()
    }

    /// The label of legends and status lines (`IACA`).
    pub fn short_label(self) -> &'static str {
        Algorithm::Colony(self).short_label()
    }

    /// Why this variant ignores the colony key `key`, if it does (from its [`Rules`]).
    ///
    /// ```
    /// use iaca::{Key, Variant};
    /// assert!(Variant::Aca.ignored_key(Key::Q0).unwrap().contains("ACA ignores q0"));
    /// assert_eq!(Variant::Iaca.ignored_key(Key::Q0), None);
    /// assert!(Variant::Iaca.ignored_key(Key::PlusBacktrack).is_some());
    /// assert_eq!(Variant::IacaPlus.ignored_key(Key::PlusBacktrack), None);
    /// ```
    pub fn ignored_key(self, key: Key) -> Option<&'static str> {
        let r = self.rules();
        let texts = Algorithm::Colony(self).info().ignored;
        let (ignored, why) = match key {
            Key::Q0 => (r.exploitation == Exploitation::Proportional, texts.q0),
            Key::Xi => (!r.local_update, texts.xi),
            Key::TauMin | Key::TauMax => (r.bounds == Bounds::Unbounded, texts.bounds),
            Key::TauGoal => (r.start == Start::Uniform, texts.tau_goal),
            Key::W => (r.heuristic == HeuristicRule::InverseDistance, texts.w),
            Key::PlusBacktrack => (!r.backtracking, texts.plus),
            Key::PlusPBest => (r.bounds != Bounds::MaxMin, texts.plus),
            Key::PlusHeuristicFloor | Key::PlusSafetyKm => {
                (r.heuristic != HeuristicRule::PlusWhenFloor, texts.plus)
            }
            Key::PlusLocalSearchLegs | Key::PlusShortcutLegs => (!r.local_search, texts.plus),
            // Read by every variant (the world's keys are not the colony's).
            Key::Iterations
            | Key::Ants
            | Key::Rho
            | Key::Q
            | Key::Alpha
            | Key::Beta
            | Key::Tau0
            | Key::ClearanceKm
            | Key::MaxTurnDeg
            | Key::MaxClimbDeg
            | Key::MaxDiveDeg
            | Key::MaxRangeKm
            | Key::AirspeedMS
            | Key::MaxBankDeg
            | Key::PlanForTrack
            | Key::BaseAltitudeKm
            | Key::CeilingKm => (false, ""),
        };
        ignored.then_some(why)
    }
}

/// Why a colony variant ignores a key, one text per reason, each naming the variant
/// (built by [`crate::algorithm`]'s table from the variant's label).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IgnoredTexts {
    /// q0, under [`Exploitation::Proportional`].
    pub q0: &'static str,
    /// ξ, without the local update.
    pub xi: &'static str,
    /// τ_min and τ_max, under [`Bounds::Unbounded`].
    pub bounds: &'static str,
    /// τ_goal, under [`Start::Uniform`].
    pub tau_goal: &'static str,
    /// w, under [`HeuristicRule::InverseDistance`].
    pub w: &'static str,
    /// A `plus_*` switch the variant does not have.
    pub plus: &'static str,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rules as the module docs of [`super`] and the README describe each variant.
    #[test]
    fn each_variant_has_the_documented_rules() {
        #[rustfmt::skip]
        let expected = [
            // variant, start, local update, deposit, bounds, heuristic, q0 rule, backtracking, local search
            (Variant::FormerIaca, Start::GoalWeighted, true, Deposit::BestOnly, Bounds::Fixed, HeuristicRule::Safety, Exploitation::PseudoRandom, false, false),
            (Variant::Iaca, Start::GoalWeighted, true, Deposit::AllAntsAndBest, Bounds::Fixed, HeuristicRule::Safety, Exploitation::PseudoRandom, false, false),
            (Variant::Aca, Start::Uniform, false, Deposit::AllAnts, Bounds::Unbounded, HeuristicRule::InverseDistance, Exploitation::Proportional, false, false),
            (Variant::IacaPlus, Start::GoalWeighted, true, Deposit::AllAntsAndBest, Bounds::MaxMin, HeuristicRule::PlusWhenFloor, Exploitation::PseudoRandom, true, true),
        ];
        assert_eq!(
            expected.map(|e| e.0),
            Variant::ALL,
            "one expectation per variant of the table, in its order"
        );
        for (
            v,
            start,
            local_update,
            deposit,
            bounds,
            heuristic,
            exploitation,
            backtracking,
            local_search,
        ) in expected
        {
            let want = Rules {
                start,
                local_update,
                deposit,
                bounds,
                heuristic,
                exploitation,
                backtracking,
                local_search,
            };
            assert_eq!(v.rules(), want, "{v:?}");
        }
    }

    /// The deposit policies' parts: who deposits and with which weight.
    #[test]
    fn deposit_policies_name_their_parts() {
        let p = ColonyParams::paper_defaults();
        let parts = |d: Deposit| (d.all_ants(), d.iteration_best(), d.weight(&p));
        assert_eq!(parts(Deposit::AllAntsAndBest), (true, true, p.rho));
        assert_eq!(parts(Deposit::BestOnly), (false, true, p.rho));
        assert_eq!(parts(Deposit::AllAnts), (true, false, 1.0));
    }

    /// Which keys each variant ignores, and that each reason names the variant.
    #[test]
    fn ignored_keys_follow_from_the_rules() {
        let ignored = |v: Variant| -> Vec<Key> {
            Key::ALL
                .iter()
                .copied()
                .filter(|&k| v.ignored_key(k).is_some())
                .collect()
        };
        let plus: Vec<Key> = Key::ALL
            .iter()
            .copied()
            .filter(|k| k.is_plus_only())
            .collect();
        assert_eq!(ignored(Variant::Iaca), plus);
        assert_eq!(ignored(Variant::FormerIaca), plus);
        assert_eq!(ignored(Variant::IacaPlus), Vec::<Key>::new());
        let mut aca = vec![
            Key::Xi,
            Key::TauMin,
            Key::TauMax,
            Key::W,
            Key::Q0,
            Key::TauGoal,
        ];
        aca.extend(&plus);
        assert_eq!(ignored(Variant::Aca), aca);
        for v in Variant::ALL {
            for k in ignored(v) {
                let why = v.ignored_key(k).expect("ignored");
                assert!(why.contains(v.label()), "{v:?} {k:?}: {why}");
            }
        }
        assert_eq!(
            Variant::Aca.ignored_key(Key::Q0),
            Some(
                "Conventional ACA ignores q0: every ant draws its next node in proportion to τ^α·η^β"
            )
        );
        assert_eq!(
            Variant::Aca.ignored_key(Key::Xi),
            Some("Conventional ACA ignores ξ: it has no local pheromone update")
        );
    }
}
