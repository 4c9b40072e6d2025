//! The flyable track: what a fixed-wing aircraft flies for a planner's grid path.
//!
//! A grid path turns by up to the turn limit exactly at its nodes and sets the altitude
//! at each node (the paper's direct height setting). No fixed-wing flies that. The track
//! built here is one it can fly:
//!
//! - **Horizontal.** Straight legs joined at every turn by a circular arc of the minimum
//!   turn radius R = v² / (g · tan φ) ([`crate::scenario::Aircraft::min_turn_radius_km`]), tangent to
//!   both legs (an inside fillet): at a node where the heading changes by Δψ the arc's
//!   tangent points lie t = R · tan(|Δψ|/2) before and after the node. Where the tangent
//!   points of two turns would overlap on a leg (t₁ + t₂ > L), the track cannot be flown
//!   at this radius: the problem names the leg and the numbers, and the track is drawn
//!   with that turn tightened to fit (its arc then has a radius below R, which
//!   [`check_track`](crate::verify::check_track) reports too).
//! - **Vertical.** The lowest altitude profile over dense samples of the horizontal
//!   track (at most [`TrackOptions::max_step_km`] apart) that stays at least the
//!   clearance above the terrain at every point, climbs and dives within the limits,
//!   starts at or above the start's altitude and ends at or above the goal's: a
//!   forward pass (one cannot
//!   drop faster than the dive limit) and a backward pass (one must be high enough to
//!   climb to what comes next), the classic envelope. The start's and the goal's
//!   altitudes are floors too: where the terrain just ahead rises faster than the climb
//!   limit, the track sets out higher than the start's altitude and the aircraft climbs
//!   over the start first ([`Track::start_climb_km`], the mission's takeoff), and
//!   where it cannot come down to the goal's altitude within the dive limit it arrives
//!   higher and comes down over the goal ([`Track::goal_descent_km`]). Between two samples the profile
//!   is a straight line, and the terrain can rise above the samples: on each interval
//!   the terrain is bounded by a tent, `T(d) ≤ min(T_a + L·d, T_b + L·(Δ − d))`, with
//!   `L` an upper bound of eq. (1)'s gradient over a disc that holds the interval
//!   (each peak's gradient `2h·r·e^(−r²) / min(σ)` maximised over the disc's range of
//!   the normalised radius `r`), and the line must clear the tent
//!   everywhere: each sample's floor is raised by the larger deficit of its two
//!   intervals (the deficit of the line between the unraised floors under the tent),
//!   so the line between any two altitudes at or above the raised floors clears it. So
//!   no point of the track, between samples included, dips below terrain + clearance;
//!   the paper's grid path can (a ridge between two nodes).
//! - **Time.** At the airspeed along the 3D track (no wind).
//!
//! The track is flyable only if no [`TrackProblem`] arose; the independent checks of
//! [`crate::verify::check_track`] (wind-shear cylinders, the ceiling and the range,
//! continuously; the turn radius; the climb and dive angles; the clearance at the
//! samples and between them) are what `flyable` is then confirmed against by the
//! callers that report it ([`Track::check`]).

use std::f64::consts::PI;
use std::fmt;

use crate::scenario::Scenario;
use crate::terrain::{TERRAIN_TOL_KM, Terrain};
use crate::tolerance::LENGTH_TOL_KM;
use crate::world::{NodeId, World};

/// How densely a track is sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackOptions {
    /// The longest horizontal distance between two samples, km (25 m by default).
    pub max_step_km: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            max_step_km: DEFAULT_STEP_KM,
        }
    }
}

/// The default sample spacing, km.
pub const DEFAULT_STEP_KM: f64 = 0.025;

/// A piece of the horizontal track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Piece {
    /// A straight leg.
    Line {
        /// Where it starts, km.
        from_km: [f64; 2],
        /// Where it ends, km.
        to_km: [f64; 2],
    },
    /// A circular arc.
    Arc {
        /// Its centre, km.
        center_km: [f64; 2],
        /// Its radius, km.
        radius_km: f64,
        /// The angle of its first point seen from the centre, rad (counter-clockwise
        /// from east).
        start_rad: f64,
        /// Its signed sweep, rad: positive counter-clockwise (a left turn).
        sweep_rad: f64,
        /// The path's node (0-based) whose turn it flies.
        node: usize,
    },
}

impl Piece {
    /// Its horizontal length, km.
    pub fn length_km(&self) -> f64 {
        match *self {
            Self::Line { from_km, to_km } => (to_km[0] - from_km[0]).hypot(to_km[1] - from_km[1]),
            Self::Arc {
                radius_km,
                sweep_rad,
                ..
            } => radius_km * sweep_rad.abs(),
        }
    }

    /// The point `s_km` along it (0 ≤ s ≤ length).
    pub fn point_km(&self, s_km: f64) -> [f64; 2] {
        match *self {
            Self::Line { from_km, to_km } => {
                let len = self.length_km();
                let f = if len > 0.0 { s_km / len } else { 0.0 };
                [
                    from_km[0] + (to_km[0] - from_km[0]) * f,
                    from_km[1] + (to_km[1] - from_km[1]) * f,
                ]
            }
            Self::Arc {
                center_km,
                radius_km,
                start_rad,
                sweep_rad,
                ..
            } => {
                let a = start_rad + sweep_rad.signum() * s_km / radius_km;
                [
                    center_km[0] + radius_km * a.cos(),
                    center_km[1] + radius_km * a.sin(),
                ]
            }
        }
    }

    /// The direction of travel `s_km` along it, rad (counter-clockwise from east).
    pub fn direction_rad(&self, s_km: f64) -> f64 {
        match *self {
            Self::Line { from_km, to_km } => (to_km[1] - from_km[1]).atan2(to_km[0] - from_km[0]),
            Self::Arc {
                radius_km,
                start_rad,
                sweep_rad,
                ..
            } => {
                let a = start_rad + sweep_rad.signum() * s_km / radius_km;
                a + sweep_rad.signum() * 0.5 * PI
            }
        }
    }
}

/// One sample of the track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSample {
    /// Flight time from the start, s.
    pub t_s: f64,
    /// Horizontal distance along the track from the start, km.
    pub s_km: f64,
    /// East, km.
    pub x_km: f64,
    /// North, km.
    pub y_km: f64,
    /// Flight altitude, km (the scenario's frame, as the nodes' altitudes).
    pub z_km: f64,
    /// Compass heading, degrees clockwise from north in [0, 360).
    pub heading_deg: f64,
    /// Bank angle of a coordinated turn at the airspeed, degrees: positive banking
    /// right (a right turn), 0 on a straight leg.
    pub bank_deg: f64,
    /// Climb angle from this sample to the next (the last sample: from the one before),
    /// degrees, positive up.
    pub climb_deg: f64,
    /// Terrain altitude under the sample, km.
    pub terrain_km: f64,
    /// The piece (index into [`Track::pieces`]) from this sample to the next.
    pub piece: usize,
}

/// Why a track cannot be flown.
#[derive(Debug, Clone, PartialEq)]
pub enum TrackProblem {
    /// Two turns' fillets overlap on a leg: the leg is too short for both at the
    /// minimum turn radius.
    FilletsOverlap {
        /// The leg (from 1: leg `k` flies from node `k − 1` to node `k`).
        leg: usize,
        /// Its length, km.
        leg_km: f64,
        /// What the two fillets need of it, km (t₁ + t₂).
        needed_km: f64,
        /// The minimum turn radius, km.
        radius_km: f64,
    },
    /// The path has fewer than two distinct points.
    TooShort,
}

impl fmt::Display for TrackProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::FilletsOverlap {
                leg,
                leg_km,
                needed_km,
                radius_km,
            } => write!(
                f,
                "the turns at both ends of leg {leg} need {:.0} m of it for their fillets at the \
                 minimum turn radius {:.0} m, but the leg is {:.0} m long",
                needed_km * 1000.0,
                radius_km * 1000.0,
                leg_km * 1000.0
            ),
            Self::TooShort => write!(f, "the path has fewer than two distinct points"),
        }
    }
}

/// The flyable track of a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The horizontal track, in order.
    pub pieces: Vec<Piece>,
    /// Its samples, from the start to the goal.
    pub samples: Vec<TrackSample>,
    /// The minimum turn radius it was built for, km.
    pub min_turn_radius_km: f64,
    /// Its horizontal length, km.
    pub horizontal_km: f64,
    /// Its 3D length, km.
    pub length_km: f64,
    /// The flight time at the airspeed along the track, s (the climb over the start
    /// and the descent over the goal not included).
    pub duration_s: f64,
    /// The start's altitude (the path's first node), km.
    pub start_altitude_km: f64,
    /// The goal's altitude (the path's last node), km.
    pub goal_altitude_km: f64,
    /// How much higher than the start's altitude the track sets out, km: where the
    /// terrain ahead rises faster than the climb limit, the aircraft climbs over the
    /// start first (the mission's takeoff climbs to the track's first altitude).
    pub start_climb_km: f64,
    /// How much higher than the goal's altitude the track arrives, km (the aircraft
    /// comes down over the goal: the mission's loiter or landing).
    pub goal_descent_km: f64,
    /// Why it cannot be flown (empty: it can).
    pub problems: Vec<TrackProblem>,
}

impl Track {
    /// The aircraft at flight time `t_s` (clamped to the flight): interpolated linearly
    /// between the two samples around it (time, distance, position, terrain), the
    /// heading turning the short way between theirs; bank, climb and piece are the
    /// earlier sample's. `None`: no samples.
    pub fn sample_at(&self, t_s: f64) -> Option<TrackSample> {
        let samples = &self.samples;
        let first = samples.first()?;
        let k = samples.partition_point(|s| s.t_s <= t_s);
        let (a, b) = match k {
            0 => (first, first),
            k if k >= samples.len() => {
                let last = samples.last()?;
                (last, last)
            }
            k => (&samples[k - 1], &samples[k]),
        };
        let span = b.t_s - a.t_s;
        let f = if span > 0.0 {
            ((t_s - a.t_s) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let lerp = |p: f64, q: f64| p + (q - p) * f;
        let turn_deg = (b.heading_deg - a.heading_deg + 540.0).rem_euclid(360.0) - 180.0;
        Some(TrackSample {
            t_s: lerp(a.t_s, b.t_s),
            s_km: lerp(a.s_km, b.s_km),
            x_km: lerp(a.x_km, b.x_km),
            y_km: lerp(a.y_km, b.y_km),
            z_km: lerp(a.z_km, b.z_km),
            heading_deg: (a.heading_deg + turn_deg * f).rem_euclid(360.0),
            terrain_km: lerp(a.terrain_km, b.terrain_km),
            ..*a
        })
    }

    /// Whether it can be flown: no problem arose in building it and it passes
    /// [`crate::verify::check_track`] on `scenario`.
    pub fn check(&self, scenario: &Scenario) -> Result<(), String> {
        if let Some(p) = self.problems.first() {
            return Err(p.to_string());
        }
        crate::verify::check_track(scenario, self).map_err(|v| v.to_string())
    }
}

/// A path's track with its verdict, checked once: what every report of it reads
/// (`iaca plan`'s summary, `--track`, `--json`, the missions).
#[derive(Debug, Clone, PartialEq)]
pub struct Flown {
    /// The track.
    pub track: Track,
    /// `Ok`: it can be flown; else why not ([`Track::check`]).
    pub verdict: Result<(), String>,
}

impl Flown {
    /// The track of the path `nodes` in `world` with the default options, checked
    /// against the world's scenario (`None`: fewer than two nodes, no track).
    pub fn of(world: &World, nodes: &[NodeId]) -> Option<Self> {
        (nodes.len() >= 2).then(|| {
            let track = build(world, nodes, &TrackOptions::default());
            let verdict = track.check(world.scenario());
            Self { track, verdict }
        })
    }
}

/// Heading change from direction `a` to direction `b`, in (−π, π].
fn turn_rad(a: [f64; 2], b: [f64; 2]) -> f64 {
    let cross = a[0] * b[1] - a[1] * b[0];
    let dot = a[0] * b[0] + a[1] * b[1];
    cross.atan2(dot)
}

/// The unit vector from `p` to `q`, and the distance.
fn unit(p: [f64; 2], q: [f64; 2]) -> ([f64; 2], f64) {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let len = dx.hypot(dy);
    ([dx / len, dy / len], len)
}

/// The corners of a path: its points without repeats and without points where it goes
/// straight on, with the index of each in the path.
fn corners(points: &[[f64; 2]]) -> Vec<(usize, [f64; 2])> {
    let mut out: Vec<(usize, [f64; 2])> = Vec::with_capacity(points.len());
    for (i, &p) in points.iter().enumerate() {
        if out
            .last()
            .is_some_and(|&(_, q)| (p[0] - q[0]).hypot(p[1] - q[1]) <= LENGTH_TOL_KM)
        {
            continue;
        }
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2].1, out[out.len() - 1].1);
            let (u, _) = unit(a, b);
            let (v, _) = unit(b, p);
            if turn_rad(u, v).abs() <= 1e-12 {
                out.pop();
            }
        }
        out.push((i, p));
    }
    out
}

/// The horizontal track through `points` with fillets of radius `radius_km`, and the
/// legs too short for their fillets (those turns are tightened to fit).
pub fn horizontal(points: &[[f64; 2]], radius_km: f64) -> (Vec<Piece>, Vec<TrackProblem>) {
    let c = corners(points);
    let mut problems = Vec::new();
    if c.len() < 2 {
        return (Vec::new(), vec![TrackProblem::TooShort]);
    }
    let n = c.len();
    let legs: Vec<([f64; 2], f64)> = c.windows(2).map(|w| unit(w[0].1, w[1].1)).collect();
    // Turn and tangent length at each interior corner.
    let mut turn = vec![0.0; n];
    let mut t = vec![0.0; n];
    for i in 1..n - 1 {
        turn[i] = turn_rad(legs[i - 1].0, legs[i].0);
        t[i] = radius_km * (0.5 * turn[i].abs()).tan();
    }
    // A leg too short for the fillets at its ends: those turns shrink to fit it.
    let mut scale = vec![1.0f64; n];
    for (k, &(_, len)) in legs.iter().enumerate() {
        let needed = t[k] + t[k + 1];
        if needed > len + LENGTH_TOL_KM {
            problems.push(TrackProblem::FilletsOverlap {
                leg: c[k + 1].0,
                leg_km: len,
                needed_km: needed,
                radius_km,
            });
            let f = len / needed;
            scale[k] = scale[k].min(f);
            scale[k + 1] = scale[k + 1].min(f);
        }
    }
    let mut pieces = Vec::with_capacity(2 * n);
    let mut at = c[0].1;
    for i in 1..n {
        let p = c[i].1;
        if i == n - 1 {
            if (p[0] - at[0]).hypot(p[1] - at[1]) > 0.0 {
                pieces.push(Piece::Line {
                    from_km: at,
                    to_km: p,
                });
            }
            break;
        }
        let (din, dout) = (legs[i - 1].0, legs[i].0);
        let ti = t[i] * scale[i];
        let r = radius_km * scale[i];
        let tin = [p[0] - din[0] * ti, p[1] - din[1] * ti];
        let tout = [p[0] + dout[0] * ti, p[1] + dout[1] * ti];
        if (tin[0] - at[0]).hypot(tin[1] - at[1]) > 0.0 {
            pieces.push(Piece::Line {
                from_km: at,
                to_km: tin,
            });
        }
        // The centre lies on the inside of the turn, R from the tangent point.
        let side = turn[i].signum();
        let normal = [-din[1] * side, din[0] * side];
        let center = [tin[0] + normal[0] * r, tin[1] + normal[1] * r];
        pieces.push(Piece::Arc {
            center_km: center,
            radius_km: r,
            start_rad: (tin[1] - center[1]).atan2(tin[0] - center[0]),
            sweep_rad: turn[i],
            node: c[i].0,
        });
        at = tout;
    }
    (pieces, problems)
}

/// Eq. (1)'s altitude at `p_km` (every peak's term, none cut off, so never below
/// [`crate::terrain::Terrain::altitude_km`]) and an upper bound of its gradient magnitude over the disc
/// of radius `radius_km` about `p_km`, from one exponential per peak: with `r` the
/// normalised distance, each peak's gradient is at most `(|h| / min σ)·2ρ·e^(−ρ²)` for
/// ρ in `[r − δ, r + δ]`, δ = radius / min σ, and `e^(−(r − δ)²) ≤ e^(−r²)·e^(2rδ)`,
/// `e^x ≤ 1 + x + x²` for x ≤ 1.
///
/// With a DEM, the altitude starts from [`Terrain::ground_km`] instead of z0 and the
/// bound adds the DEM's slope bound over the grid ([`Terrain::dem_slope_bound`]).
pub fn terrain_and_gradient_bound(terrain: &Terrain, p_km: [f64; 2], radius_km: f64) -> (f64, f64) {
    let phi_peak = std::f64::consts::SQRT_2 * (-0.5f64).exp();
    let r_peak = std::f64::consts::FRAC_1_SQRT_2;
    let mut z = terrain.ground_km(p_km[0], p_km[1]);
    let mut bound = terrain.dem_slope_bound();
    for pk in &terrain.peaks {
        let u = (p_km[0] - pk.center_km[0]) / pk.spread_km[0];
        let v = (p_km[1] - pk.center_km[1]) / pk.spread_km[1];
        let q = u * u + v * v;
        let e = (-q).exp();
        z += pk.height_km * e;
        let s = pk.spread_km[0].min(pk.spread_km[1]);
        if s <= 0.0 || pk.height_km == 0.0 {
            continue;
        }
        let r = q.sqrt();
        let d = radius_km / s;
        let (lo, hi) = ((r - d).max(0.0), r + d);
        let m = if lo <= r_peak && r_peak <= hi {
            phi_peak
        } else if hi < r_peak {
            // φ rises here: at most φ(hi) ≤ 2·hi·e^(−r²)·e^(2rd) (hi > r); bound the
            // factor as below.
            let x = 2.0 * r * d;
            let grow = if x <= 1.0 { 1.0 + x + x * x } else { x.exp() };
            2.0 * hi * e * grow
        } else {
            // φ falls here: at most φ(lo) = 2·lo·e^(−lo²) ≤ 2·lo·e^(−r²)·e^(2rd).
            let x = 2.0 * r * d;
            let grow = if x <= 1.0 { 1.0 + x + x * x } else { x.exp() };
            (2.0 * lo * e * grow).min(phi_peak)
        };
        bound += pk.height_km.abs() * m / s;
    }
    (z, bound)
}

/// The largest amount by which terrain + `clearance_km` rises above the straight
/// profile from `z_a` to `z_b` over an interval of horizontal length `len_km` whose end
/// terrain altitudes are `t_a`, `t_b` and whose terrain gradient is at most `l` (0:
/// the line clears the tent everywhere).
fn tent_deficit(z_a: f64, z_b: f64, t_a: f64, t_b: f64, l: f64, len_km: f64, c: f64) -> f64 {
    if l <= 0.0 || len_km <= 0.0 {
        return 0.0;
    }
    let d = ((t_b - t_a + l * len_km) / (2.0 * l)).clamp(0.0, len_km);
    let tent = (t_a + l * d).min(t_b + l * (len_km - d));
    let z = z_a + (z_b - z_a) * d / len_km;
    (c + tent - z).max(0.0)
}

/// Build the flyable track of the path `nodes` in `world`.
pub fn build(world: &World, nodes: &[NodeId], options: &TrackOptions) -> Track {
    let s = world.scenario();
    let points: Vec<[f64; 2]> = nodes.iter().map(|&n| world.node_pos_km(n)).collect();
    let endpoints = nodes
        .first()
        .zip(nodes.last())
        .map(|(&a, &b)| (world.altitude_km(a), world.altitude_km(b)));
    build_over(s, world.terrain(), &points, endpoints, options)
}

/// The track through the horizontal `points` (km) of `scenario`, starting and ending at
/// the altitudes `endpoints_km` (`None`: terrain + clearance there).
pub fn build_through(
    scenario: &Scenario,
    points: &[[f64; 2]],
    endpoints_km: Option<(f64, f64)>,
    options: &TrackOptions,
) -> Track {
    build_over(
        scenario,
        &Terrain::new(scenario),
        points,
        endpoints_km,
        options,
    )
}

/// [`build_through`] over `terrain` (the scenario's, [`Terrain::new`]).
fn build_over(
    scenario: &Scenario,
    terrain: &Terrain,
    points: &[[f64; 2]],
    endpoints_km: Option<(f64, f64)>,
    options: &TrackOptions,
) -> Track {
    let a = &scenario.aircraft;
    let radius = a.min_turn_radius_km();
    let (pieces, problems) = horizontal(points, radius);
    let empty = Track {
        pieces: Vec::new(),
        samples: Vec::new(),
        min_turn_radius_km: radius,
        horizontal_km: 0.0,
        length_km: 0.0,
        duration_s: 0.0,
        start_altitude_km: 0.0,
        goal_altitude_km: 0.0,
        start_climb_km: 0.0,
        goal_descent_km: 0.0,
        problems: vec![TrackProblem::TooShort],
    };
    if pieces.is_empty() {
        return empty;
    }
    // The samples along the pieces: each piece in equal steps of at most max_step_km.
    let step = options.max_step_km.max(1e-6);
    let mut xy: Vec<([f64; 2], f64, usize, f64)> = Vec::new(); // point, s, piece, direction
    let mut s_at = 0.0;
    for (k, piece) in pieces.iter().enumerate() {
        let len = piece.length_km();
        let m = ((len / step).ceil() as usize).max(1);
        let first = usize::from(k > 0);
        for j in first..=m {
            let d = len * j as f64 / m as f64;
            let piece_of_interval = if j == m { k + 1 } else { k };
            xy.push((
                piece.point_km(d),
                s_at + d,
                piece_of_interval.min(pieces.len() - 1),
                piece.direction_rad(d),
            ));
        }
        s_at += len;
    }
    let n = xy.len();
    let c = a.clearance_km;
    // Per sample, eq. (1) with each peak's exponential computed once: the terrain, and
    // the gradient bound of the interval from this sample to the next (the disc of
    // radius Δ about the sample holds the whole interval) from the same exponentials.
    let mut ground = Vec::with_capacity(n);
    let mut lips = Vec::with_capacity(n);
    for (i, (p, ..)) in xy.iter().enumerate() {
        let reach = if i + 1 < n {
            xy[i + 1].1 - xy[i].1
        } else {
            0.0
        };
        let (t, l) = terrain_and_gradient_bound(terrain, *p, reach);
        ground.push(t);
        lips.push(l);
    }
    // The terrain's cut-off drops terms below its tolerance: a jump of at most that much.
    let jump = TERRAIN_TOL_KM * scenario.peaks.len() as f64;
    let (z_start, z_goal) = endpoints_km.unwrap_or((ground[0] + c, ground[n - 1] + c));
    let tan_climb = a.max_climb_deg.to_radians().tan();
    let tan_dive = a.max_dive_deg.to_radians().tan();
    // The floor of each sample: terrain + clearance, the start's and the goal's
    // altitudes at the ends, raised for the terrain between samples: over each interval
    // the straight line between the two floors raised by the interval's tent deficit
    // clears the tent, and so does the line between any altitudes above those floors.
    let mut floor: Vec<f64> = ground.iter().map(|g| g + c + jump).collect();
    floor[0] = floor[0].max(z_start);
    floor[n - 1] = floor[n - 1].max(z_goal);
    let deficits: Vec<f64> = (0..n - 1)
        .map(|i| {
            let len = xy[i + 1].1 - xy[i].1;
            tent_deficit(
                floor[i],
                floor[i + 1],
                ground[i] + jump,
                ground[i + 1] + jump,
                lips[i],
                len,
                c,
            )
        })
        .collect();
    for i in 0..n {
        let before = if i > 0 { deficits[i - 1] } else { 0.0 };
        let after = deficits.get(i).copied().unwrap_or(0.0);
        floor[i] += before.max(after);
    }
    let mut z = floor.clone();
    // Forward: never drop faster than the dive limit.
    for i in 1..n {
        let ds = xy[i].1 - xy[i - 1].1;
        z[i] = floor[i].max(z[i - 1] - tan_dive * ds);
    }
    // Backward: be high enough to climb to what comes next.
    for i in (0..n - 1).rev() {
        let ds = xy[i + 1].1 - xy[i].1;
        z[i] = z[i].max(z[i + 1] - tan_climb * ds);
    }
    // Where the profile must be higher than the start's or the goal's altitude, the
    // aircraft climbs over the start before setting out (the mission's takeoff) and
    // comes down over the goal after arriving.
    let start_climb_km = (z[0] - z_start).max(0.0);
    let goal_descent_km = (z[n - 1] - z_goal).max(0.0);
    // Time, headings, bank and climb angles.
    let v_km_s = a.airspeed_m_s / 1000.0;
    let bank = |piece: &Piece| -> f64 {
        match *piece {
            Piece::Line { .. } => 0.0,
            Piece::Arc {
                radius_km,
                sweep_rad,
                ..
            } => {
                let v = a.airspeed_m_s;
                let phi = (v * v / (crate::scenario::STANDARD_GRAVITY_M_S2 * radius_km * 1000.0))
                    .atan()
                    .to_degrees();
                // A counter-clockwise (left) turn banks left: negative.
                -sweep_rad.signum() * phi
            }
        }
    };
    let mut samples = Vec::with_capacity(n);
    let mut t_s = 0.0;
    let mut length_km = 0.0;
    for i in 0..n {
        if i > 0 {
            let ds = xy[i].1 - xy[i - 1].1;
            let leg = ds.hypot(z[i] - z[i - 1]);
            length_km += leg;
            t_s += leg / v_km_s;
        }
        let (j, k) = if i + 1 < n { (i, i + 1) } else { (i - 1, i) };
        let climb_deg = (z[k] - z[j]).atan2(xy[k].1 - xy[j].1).to_degrees();
        let heading = (90.0 - xy[i].3.to_degrees()).rem_euclid(360.0);
        samples.push(TrackSample {
            t_s,
            s_km: xy[i].1,
            x_km: xy[i].0[0],
            y_km: xy[i].0[1],
            z_km: z[i],
            heading_deg: heading,
            bank_deg: bank(&pieces[xy[i].2]),
            climb_deg,
            terrain_km: ground[i],
            piece: xy[i].2,
        });
    }
    Track {
        start_altitude_km: z_start,
        goal_altitude_km: z_goal,
        start_climb_km,
        goal_descent_km,
        min_turn_radius_km: radius,
        horizontal_km: s_at,
        length_km,
        duration_s: t_s,
        pieces,
        samples,
        problems,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Peak;
    use crate::terrain::Terrain;

    #[test]
    fn a_right_angle_turn_gets_a_fillet_tangent_to_both_legs() {
        let (pieces, problems) = horizontal(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 0.1);
        assert!(problems.is_empty());
        assert_eq!(pieces.len(), 3);
        // t = R·tan(45°) = R: the arc runs from (0.9, 0) to (1, 0.1) about (0.9, 0.1).
        match pieces[1] {
            Piece::Arc {
                center_km,
                radius_km,
                sweep_rad,
                ..
            } => {
                assert!((center_km[0] - 0.9).abs() < 1e-12 && (center_km[1] - 0.1).abs() < 1e-12);
                assert_eq!(radius_km, 0.1);
                assert!((sweep_rad - 0.5 * PI).abs() < 1e-12);
            }
            other => panic!("expected an arc, got {other:?}"),
        }
        let end = pieces[1].point_km(pieces[1].length_km());
        assert!((end[0] - 1.0).abs() < 1e-12 && (end[1] - 0.1).abs() < 1e-12);
        // The fillet saves 2t − R·π/2.
        let total: f64 = pieces.iter().map(Piece::length_km).sum();
        assert!((total - (2.0 - 0.2 + 0.1 * 0.5 * PI)).abs() < 1e-12);
    }

    #[test]
    fn overlapping_fillets_name_the_leg_and_the_numbers() {
        // Two right-angle turns 0.15 km apart need 0.2 km of the leg between them.
        let (_, problems) = horizontal(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.15], [0.0, 0.15]], 0.1);
        assert_eq!(problems.len(), 1);
        match &problems[0] {
            TrackProblem::FilletsOverlap {
                leg,
                leg_km,
                needed_km,
                ..
            } => {
                assert_eq!(*leg, 2);
                assert!((leg_km - 0.15).abs() < 1e-12 && (needed_km - 0.2).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert!(problems[0].to_string().contains("leg 2 need 200 m"));
    }

    #[test]
    fn straight_points_make_one_line() {
        let (pieces, problems) = horizontal(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [2.0, 2.0]], 0.1);
        assert!(problems.is_empty());
        assert_eq!(pieces.len(), 1);
    }

    #[test]
    fn the_gradient_bound_holds_over_its_disc() {
        let peak = Peak {
            center_km: [10.0, 10.0],
            height_km: 3.0,
            spread_km: [4.0, 6.0],
        };
        let peaks = [peak];
        let terrain_grad = |x: f64, y: f64| {
            let (u, v) = ((x - 10.0) / 4.0, (y - 10.0) / 6.0);
            let e = 3.0 * (-(u * u) - v * v).exp();
            (2.0 * e * u / 4.0).hypot(2.0 * e * v / 6.0)
        };
        let mut s = crate::Scenario::paper();
        s.peaks = peaks.to_vec();
        s.space.base_altitude_km = 0.0;
        for c in [
            [10.0, 10.0],
            [12.0, 11.0],
            [20.0, 3.0],
            [13.0, 10.0],
            [10.3, 10.2],
        ] {
            let (z, shared) = terrain_and_gradient_bound(&Terrain::new(&s), c, 0.5);
            let t = Terrain::new(&s).altitude_km(c[0], c[1]);
            assert!((z - t).abs() < 1e-12 && z >= t, "{z} vs {t}");
            for k in 0..64 {
                let a = k as f64 * PI / 32.0;
                for r in [0.0, 0.25, 0.5] {
                    let g = terrain_grad(c[0] + r * a.cos(), c[1] + r * a.sin());
                    assert!(g <= shared + 1e-12, "{g} > {shared} at {c:?}");
                }
            }
        }
    }
}
