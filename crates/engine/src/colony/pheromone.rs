//! Node pheromone τ_j with lazy evaporation.
//!
//! Eq. (3) evaporates every node after every iteration, which would make an
//! iteration cost O(grid area). Evaporation followed by the lower clamp
//! composes exactly: after k iterations without a deposit,
//! τ = max(τ_min, (1−ρ)^k · τ). So each node stores its value, its cached
//! power τ^α and the epoch (global update count) at which they were current,
//! and is brought up to date only when an ant reads it or a deposit lands on it.
//! Per-iteration work is then proportional to the tours, not to the grid.
//!
//! A node no ant has touched is all zero bits and stands for τ0 at epoch 0, so the
//! grid's cells are allocated zeroed: a run neither writes the whole grid when it
//! starts nor makes resident the pages of nodes its ants never reach.

/// One node's pheromone state. An ant reads all three at once, so they are kept
/// together: one cache line per candidate instead of three.
#[derive(Debug, Clone, Copy, bytemuck::Zeroable)]
struct Cell {
    /// τ_j as of the epoch `stamp`.
    tau: f64,
    /// τ_j^α as of the same epoch.
    tau_pow: f64,
    /// The epoch (1 + the global update count) at which `tau` and `tau_pow` were
    /// current; 0 for a node never touched, whose values are [`Pheromone`]'s `tau0`
    /// and `tau0_pow` as of epoch 1.
    stamp: u32,
}

/// Bytes of pheromone state per node (for memory estimates).
pub const BYTES_PER_NODE: usize = std::mem::size_of::<Cell>();

/// Pheromone of every node, kept lazily (see the module docs).
#[derive(Debug, Clone)]
pub struct Pheromone {
    cells: Vec<Cell>,
    /// τ and τ^α of a node never touched, as of epoch 1.
    tau0: f64,
    tau0_pow: f64,
    /// The current epoch: 1 + the global updates so far.
    now: u32,
    /// `(1−ρ)^k` for k = 0..now.
    decay: Vec<f64>,
    /// `(1−ρ)^(αk)`.
    decay_pow: Vec<f64>,
    alpha: f64,
    rho: f64,
    tau_min: f64,
    tau_max: f64,
    tau_min_pow: f64,
    /// τ_max^α.
    tau_max_pow: f64,
}

impl Pheromone {
    /// Every node at `tau0`, the goal at `tau_goal`; bounds `[tau_min, tau_max]`.
    pub fn new(
        nodes: usize,
        goal: usize,
        tau0: f64,
        tau_goal: f64,
        bounds: [f64; 2],
        alpha: f64,
        rho: f64,
    ) -> Self {
        // One powf for the whole grid, not one per node; zeroed cells are τ0.
        let mut cells: Vec<Cell> = bytemuck::allocation::zeroed_vec(nodes);
        if let Some(g) = cells.get_mut(goal) {
            *g = Cell {
                tau: tau_goal,
                tau_pow: tau_goal.powf(alpha),
                stamp: 1,
            };
        }
        Self {
            cells,
            tau0,
            tau0_pow: tau0.powf(alpha),
            now: 1,
            decay: vec![1.0],
            decay_pow: vec![1.0],
            alpha,
            rho,
            tau_min: bounds[0],
            tau_max: bounds[1],
            tau_min_pow: bounds[0].powf(alpha),
            tau_max_pow: bounds[1].powf(alpha),
        }
    }

    /// Bring node `j` up to the current epoch.
    #[inline]
    fn refresh(&mut self, j: usize) -> &mut Cell {
        let now = self.now;
        let c = &mut self.cells[j];
        if c.stamp != now {
            if c.stamp == 0 {
                c.tau = self.tau0;
                c.tau_pow = self.tau0_pow;
                c.stamp = 1;
                if now == 1 {
                    return c;
                }
            }
            let k = (now - c.stamp) as usize;
            let t = c.tau * self.decay[k];
            if t <= self.tau_min {
                c.tau = self.tau_min;
                c.tau_pow = self.tau_min_pow;
            } else {
                c.tau = t;
                c.tau_pow *= self.decay_pow[k];
            }
            c.stamp = now;
        }
        c
    }

    /// τ_j^α, up to date.
    #[inline]
    pub fn weight(&mut self, j: usize) -> f64 {
        self.refresh(j).tau_pow
    }

    /// τ_j, up to date, without changing anything.
    pub fn value(&self, j: usize) -> f64 {
        let c = &self.cells[j];
        let (tau, k) = self.as_of(c);
        (tau * self.decay[k]).max(self.tau_min)
    }

    /// A cell's stored τ and the iterations since it was current.
    #[inline]
    fn as_of(&self, c: &Cell) -> (f64, usize) {
        if c.stamp == 0 {
            (self.tau0, self.now as usize - 1)
        } else {
            (c.tau, (self.now - c.stamp) as usize)
        }
    }

    /// Every node's τ (O(area); for display and tests).
    pub fn values(&self) -> Vec<f64> {
        (0..self.cells.len()).map(|j| self.value(j)).collect()
    }

    /// Eq. (2): τ_j ← (1−ξ)·τ_j, then clamped to the bounds.
    #[inline]
    pub fn local_update(&mut self, j: usize, keep: f64, keep_pow: f64) {
        let (tau_min, tau_min_pow) = (self.tau_min, self.tau_min_pow);
        let c = self.refresh(j);
        let t = c.tau * keep;
        // Selects, not a branch: whether a node sits at τ_min is a coin toss to the CPU.
        let low = t <= tau_min;
        c.tau_pow = if low {
            tau_min_pow
        } else {
            c.tau_pow * keep_pow
        };
        c.tau = if low { tau_min } else { t };
    }

    /// Eq. (3) for every node at once: τ_j ← clamp((1−ρ)·τ_j + scale·Δ_j).
    /// Nodes outside `touched` (Δ_j = 0) evaporate lazily; `delta` is indexed by node
    /// and read only at `touched` (each listed once).
    pub fn global_update(&mut self, touched: &[u32], delta: &[f64], scale: f64) {
        let (rho, alpha, bounds) = (self.rho, self.alpha, [self.tau_min, self.tau_max]);
        let (tau_min_pow, tau_max_pow) = (self.tau_min_pow, self.tau_max_pow);
        for &j in touched {
            let j = j as usize;
            let c = self.refresh(j);
            let t = ((1.0 - rho) * c.tau + scale * delta[j]).clamp(bounds[0], bounds[1]);
            c.tau = t;
            // A node clamped to a bound (often τ_max on a converged path) needs no powf.
            c.tau_pow = if t == bounds[1] {
                tau_max_pow
            } else if t == bounds[0] {
                tau_min_pow
            } else {
                t.powf(alpha)
            };
        }
        self.now += 1;
        let k = self.now as usize - 1;
        if self.decay.len() <= k {
            self.decay.push((1.0 - self.rho).powi(k as i32));
            self.decay_pow
                .push((1.0 - self.rho).powf(self.alpha * k as f64));
        }
        for &j in touched {
            self.cells[j as usize].stamp = self.now;
        }
    }

    /// Change α, ρ or the bounds: every node is brought up to date first (O(area)).
    pub fn reconfigure(&mut self, alpha: f64, rho: f64, bounds: [f64; 2]) {
        // Every node's τ as [`Pheromone::value`] gives it, before the change.
        let (now, old_min, decay) = (self.now, self.tau_min, std::mem::take(&mut self.decay));
        self.alpha = alpha;
        self.rho = rho;
        self.tau_min = bounds[0];
        self.tau_max = bounds[1];
        self.tau_min_pow = bounds[0].powf(alpha);
        self.tau_max_pow = bounds[1].powf(alpha);
        // Most nodes share a handful of values (untouched ones evaporate alike), so a
        // small cache of v → v^α saves most of the grid's powf; the results are the same.
        let mut memo = [(u64::MAX, 0.0f64); 64];
        let mut pow = |v: f64| {
            let bits = v.to_bits();
            let slot = &mut memo[((bits ^ bits >> 23 ^ bits >> 41) & 63) as usize];
            if slot.0 != bits {
                *slot = (bits, v.powf(alpha));
            }
            slot.1
        };
        let updated =
            |tau: f64, k: usize| (tau * decay[k]).max(old_min).clamp(bounds[0], bounds[1]);
        // Untouched nodes stay untouched: their common value becomes the new τ0.
        self.tau0 = updated(self.tau0, now as usize - 1);
        self.tau0_pow = pow(self.tau0);
        for c in &mut self.cells {
            if c.stamp == 0 {
                continue;
            }
            let v = updated(c.tau, (now - c.stamp) as usize);
            c.tau = v;
            c.tau_pow = pow(v);
            c.stamp = 1;
        }
        self.now = 1;
        self.decay = vec![1.0];
        self.decay_pow = vec![1.0];
    }

    /// Replace every node's value (used to carry pheromone over to an edited world).
    pub fn set_values(&mut self, values: &[f64]) {
        for (c, v) in self.cells.iter_mut().zip(values) {
            let v = v.clamp(self.tau_min, self.tau_max);
            c.tau = v;
            c.tau_pow = v.powf(self.alpha);
            c.stamp = self.now;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> Pheromone {
        Pheromone::new(4, 3, 1.0, 6.0, [0.4, 6.0], 2.0, 0.3)
    }

    #[test]
    fn eq2_local_update_hand_computed() {
        let mut ph = p();
        ph.local_update(0, 0.7, 0.49);
        assert!((ph.value(0) - 0.7).abs() < 1e-12);
        assert!((ph.weight(0) - 0.49).abs() < 1e-12); // 0.7^2
        ph.local_update(0, 0.7, 0.49); // 0.49 → 0.49
        ph.local_update(0, 0.7, 0.49); // 0.343 → clamped to 0.4
        assert!((ph.value(0) - 0.4).abs() < 1e-12);
        assert!((ph.weight(0) - 0.16).abs() < 1e-12);
    }

    #[test]
    fn eq3_global_update_hand_computed() {
        let mut ph = p();
        // node 1: (1 − 0.3)·1 + 0.3·(60/100 + 60/80) = 0.7 + 0.405 = 1.105
        ph.global_update(&[1], &[0.0, 60.0 / 100.0 + 60.0 / 80.0, 0.0, 0.0], 0.3);
        assert!((ph.value(1) - 1.105).abs() < 1e-12);
        assert!((ph.weight(1) - 1.105f64.powi(2)).abs() < 1e-12);
        // node 0 evaporates only: 0.7
        assert!((ph.value(0) - 0.7).abs() < 1e-12);
        // goal: 6 → 4.2
        assert!((ph.value(3) - 4.2).abs() < 1e-12);
    }

    #[test]
    fn clamp_to_bounds() {
        let mut ph = p();
        ph.global_update(&[1], &[0.0, 100.0, 0.0, 0.0], 1.0);
        assert!((ph.value(1) - 6.0).abs() < 1e-12, "upper bound");
        for _ in 0..10 {
            ph.global_update(&[], &[], 1.0);
        }
        assert!(
            (ph.value(0) - 0.4).abs() < 1e-12,
            "lower bound after many evaporations"
        );
        assert!((ph.weight(0) - 0.16).abs() < 1e-12);
    }

    #[test]
    fn lazy_equals_eager() {
        // Eager reference of eq. (3) with clamp, applied to every node every iteration.
        let mut lazy = Pheromone::new(3, 2, 1.0, 6.0, [0.4, 6.0], 2.5, 0.3);
        let mut eager = [1.0f64, 1.0, 6.0];
        let deposits = [
            [0.0, 0.9, 0.0],
            [0.5, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 2.0, 1.0],
            [0.0, 0.0, 0.0],
        ];
        for d in deposits {
            let touched: Vec<u32> = (0..3u32).filter(|&j| d[j as usize] > 0.0).collect();
            lazy.global_update(&touched, &d, 1.0);
            for (j, add) in d.iter().enumerate() {
                eager[j] = (0.7 * eager[j] + add).clamp(0.4, 6.0);
            }
            for (j, e) in eager.iter().enumerate() {
                assert!(
                    (lazy.value(j) - e).abs() < 1e-12,
                    "{j}: {} vs {e}",
                    lazy.value(j)
                );
                assert!((lazy.weight(j) - e.powf(2.5)).abs() < 1e-9);
            }
        }
    }
}
