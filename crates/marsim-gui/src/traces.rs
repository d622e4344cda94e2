//! The time-scale graph's data (section 4.1: "fitness values of each agent
//! and a map creation rate"): per-agent energy and fitness for small
//! groups, quantile bands for large ones, thinned so that a long session
//! keeps at most [`MAX_SAMPLES`] points per line.

use marsim_core::World;

/// Most samples kept per line; past it, every other one is dropped.
pub const MAX_SAMPLES: usize = 2048;
/// Largest group whose agents get a line each.
pub const PER_AGENT_MAX: usize = 50;

/// Min, quartiles and max of one quantity over the agents.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spread {
    pub min: f64,
    pub q25: f64,
    pub median: f64,
    pub q75: f64,
    pub max: f64,
}

impl Spread {
    /// The spread of `xs` (nearest-rank quantiles); all zero when empty.
    pub fn of(xs: &[f64]) -> Self {
        if xs.is_empty() {
            return Self::default();
        }
        let mut v = xs.to_vec();
        v.sort_by(f64::total_cmp);
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        Self {
            min: v[0],
            q25: at(0.25),
            median: at(0.5),
            q75: at(0.75),
            max: v[v.len() - 1],
        }
    }
}

/// Sampled history of the group.
#[derive(Clone, Debug)]
pub struct Traces {
    agents: usize,
    stride: u64,
    /// The step of each sample.
    pub steps: Vec<f64>,
    /// Fitness of every agent at each sample (`agents` values a sample),
    /// kept only for groups of at most [`PER_AGENT_MAX`].
    pub fitness: Vec<f64>,
    /// Energy likewise.
    pub energy: Vec<f64>,
    /// Fitness spread at each sample.
    pub fitness_spread: Vec<Spread>,
    /// Map creation rate at each sample.
    pub map_rate: Vec<f64>,
    /// In a large group, the one agent followed since it was selected.
    watch: Option<usize>,
    /// Its (step, energy, fitness) at every step since, thinned likewise.
    pub watched: Vec<[f64; 3]>,
}

impl Traces {
    /// Empty traces for a group of `agents`.
    pub fn new(agents: usize) -> Self {
        Self {
            agents,
            stride: 1,
            steps: Vec::new(),
            fitness: Vec::new(),
            energy: Vec::new(),
            fitness_spread: Vec::new(),
            map_rate: Vec::new(),
            watch: None,
            watched: Vec::new(),
        }
    }

    /// Follows agent `k` from now on (a large group keeps no per-agent
    /// lines, so the inspector's history starts at its selection).
    pub fn watch(&mut self, k: Option<usize>) {
        if self.watch != k {
            self.watch = k;
            self.watched.clear();
        }
    }

    /// Whether each agent has its own line.
    pub fn per_agent(&self) -> bool {
        self.agents <= PER_AGENT_MAX
    }

    /// Takes a sample after a step, if the stride says so.
    pub fn record(&mut self, w: &World) {
        let step = w.step_count();
        if let Some(k) = self.watch.filter(|&k| k < w.agents().len()) {
            let a = w.agents();
            self.watched.push([step as f64, a.energy[k], a.fitness[k]]);
            if self.watched.len() > MAX_SAMPLES {
                drop_every_other(&mut self.watched);
            }
        }
        if step % self.stride != 0 {
            return;
        }
        let a = w.agents();
        self.steps.push(step as f64);
        if self.per_agent() {
            self.fitness.extend_from_slice(&a.fitness);
            self.energy.extend_from_slice(&a.energy);
        }
        self.fitness_spread.push(Spread::of(&a.fitness));
        self.map_rate.push(w.map().rate());
        if self.steps.len() > MAX_SAMPLES {
            self.thin();
        }
    }

    /// Keeps every other sample and doubles the stride.
    fn thin(&mut self) {
        let keep = |i: &usize| i % 2 == 1;
        let n = self.agents;
        let per_agent = self.per_agent();
        let old_steps = std::mem::take(&mut self.steps);
        let (old_f, old_e) = (
            std::mem::take(&mut self.fitness),
            std::mem::take(&mut self.energy),
        );
        for (i, s) in old_steps.iter().enumerate() {
            if keep(&i) {
                self.steps.push(*s);
                if per_agent {
                    self.fitness.extend_from_slice(&old_f[i * n..(i + 1) * n]);
                    self.energy.extend_from_slice(&old_e[i * n..(i + 1) * n]);
                }
            }
        }
        drop_every_other(&mut self.fitness_spread);
        drop_every_other(&mut self.map_rate);
        self.stride *= 2;
    }

    /// Agent `k`'s series of `values` (fitness or energy) as plot points.
    pub fn series(&self, values: &[f64], k: usize) -> Vec<[f64; 2]> {
        if !self.per_agent() || k >= self.agents {
            return Vec::new();
        }
        self.steps
            .iter()
            .enumerate()
            .map(|(i, &s)| [s, values[i * self.agents + k]])
            .collect()
    }
}

/// Keeps the elements at odd positions (1, 3, 5, …), as [`Traces::thin`]
/// keeps its samples, so thinned lines stay aligned.
fn drop_every_other<T>(v: &mut Vec<T>) {
    let mut i = 0;
    v.retain(|_| {
        i += 1;
        i % 2 == 0
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use marsim_core::config::preset;

    #[test]
    fn spread_by_hand() {
        let s = Spread::of(&[5.0, 1.0, 3.0, 2.0, 4.0]);
        assert_eq!(
            (s.min, s.q25, s.median, s.q75, s.max),
            (1.0, 2.0, 3.0, 4.0, 5.0)
        );
        assert_eq!(Spread::of(&[]), Spread::default());
    }

    #[test]
    fn thinning_keeps_lines_aligned_and_bounded() {
        let mut cfg = preset("2").unwrap();
        cfg.agents.count = 3;
        let mut w = World::new(cfg).unwrap();
        let mut t = Traces::new(3);
        let mut fitness_at = Vec::new();
        for _ in 0..5000 {
            w.step();
            fitness_at.push(w.agents().fitness[1]);
            t.record(&w);
        }
        assert!(t.steps.len() <= MAX_SAMPLES && t.steps.len() > MAX_SAMPLES / 2);
        assert_eq!(t.fitness.len(), t.steps.len() * 3);
        assert_eq!(t.map_rate.len(), t.steps.len());
        for [s, f] in t.series(&t.fitness, 1) {
            assert_eq!(f, fitness_at[s as usize - 1], "sample at step {s}");
        }
        assert!(t.steps.windows(2).all(|w| w[0] < w[1]));
    }
}
