//! A system's dynamic state, taken right after a re-sort by cell (see [`Sim::resorted_now`]):
//! the particles with their clocks and collision counters, every pending event exactly as
//! predicted, the storage order, the cell of each particle, the neighbour lists, the clock,
//! the counters and the generator's position. The event tree and the cell lists are not
//! kept: a re-sort rebuilds both from the pending events and the cells of the particles, and
//! [`Sim::restore`] rebuilds them the same way, so a restored system runs on bit for bit as
//! the one it was taken from. Geometry, streaming, walls and the pair rule come from the
//! run's configuration.

use rand::SeedableRng;
use serde::{Deserialize, Serialize};

use super::{EngineCounters, Particle, Schedule, Sim, NONE};
use crate::engine::cells::CellGrid;
use crate::engine::lists::NeighbourLists;
use crate::engine::queue::EventTree;
use crate::engine::random::EngineRng;
use crate::engine::streaming::Streaming;
use crate::engine::walls::Walls;
use crate::engine::Vect;

/// The position of the engine's ChaCha stream: its seed, stream number and word position.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct RngPosition {
    seed: [u8; 32],
    stream: u64,
    /// The 128-bit word position as (high, low) halves.
    word: (u64, u64),
}

impl RngPosition {
    fn of(rng: &EngineRng) -> Self {
        let w = rng.get_word_pos();
        RngPosition {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word: ((w >> 64) as u64, w as u64),
        }
    }

    fn generator(&self) -> EngineRng {
        let mut rng = EngineRng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos((self.word.0 as u128) << 64 | self.word.1 as u128);
        rng
    }
}

/// Everything of a [`Sim`] that changes while it runs, in storage order.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EngineState<const D: usize> {
    r: Vec<Vect<D>>,
    v: Vec<Vect<D>>,
    clock: Vec<f64>,
    count: Vec<u32>,
    last_partner: Vec<u32>,
    pair_time: Vec<f64>,
    cross_time: Vec<f64>,
    last_coll: Vec<f64>,
    pending_partner: Vec<u32>,
    tag: Vec<u32>,
    /// Cell coordinates, `D` per particle.
    coord: Vec<i32>,
    id: Vec<u32>,
    lists: Option<NeighbourLists<D>>,
    t: f64,
    epoch: f64,
    sorted_at: u64,
    counters: EngineCounters,
    rng: RngPosition,
}

impl<const D: usize, S: Streaming<D>, W: Walls<D>> Sim<D, S, W> {
    /// Whether the particles were re-sorted by cell at the latest [`Sim::sync`] and no event
    /// has happened since: the points at which [`Sim::save`] may be taken.
    pub fn resorted_now(&self) -> bool {
        self.sorted_at == self.counters.collisions && self.t == 0.0
    }

    /// The dynamic state, for [`Sim::restore`]; call it only when [`Sim::resorted_now`].
    pub fn save(&self) -> EngineState<D> {
        let p = |f: fn(&Particle<D>) -> Vect<D>| (0..self.n()).map(|i| f(&self.p[i])).collect();
        let s = |f: fn(&Schedule) -> f64| self.sched.iter().map(f).collect();
        EngineState {
            r: p(|q| q.r),
            v: p(|q| q.v),
            clock: (0..self.n()).map(|i| self.p[i].t).collect(),
            count: (0..self.n()).map(|i| self.p[i].count).collect(),
            last_partner: (0..self.n()).map(|i| self.p[i].partner).collect(),
            pair_time: s(|e| e.pair_time),
            cross_time: s(|e| e.cross_time),
            last_coll: s(|e| e.last_coll),
            pending_partner: self.sched.iter().map(|e| e.partner).collect(),
            tag: self.sched.iter().map(|e| e.tag).collect(),
            coord: self.cells.coord.iter().flatten().copied().collect(),
            id: self.id.clone(),
            lists: self.lists.clone(),
            t: self.t,
            epoch: self.epoch,
            sorted_at: self.sorted_at,
            counters: self.counters.clone(),
            rng: RngPosition::of(&self.rng),
        }
    }

    /// Continue from `state`, taken from a system built from the same configuration whose
    /// cells were last re-shaped towards `cell_target` (`None`: never re-shaped). The cell
    /// lists and the event tree are rebuilt as a re-sort builds them. A state that does not
    /// fit this system (another particle count, cells off the grid, indices out of range) is
    /// refused, naming what is wrong, and the system is left as it was.
    pub fn restore(
        &mut self,
        state: EngineState<D>,
        cell_target: Option<Vect<D>>,
    ) -> Result<(), String> {
        let n = self.n();
        let lens = [
            ("positions", state.r.len()),
            ("velocities", state.v.len()),
            ("clocks", state.clock.len()),
            ("collision counts", state.count.len()),
            ("last partners", state.last_partner.len()),
            ("pair times", state.pair_time.len()),
            ("crossing times", state.cross_time.len()),
            ("last collisions", state.last_coll.len()),
            ("pending partners", state.pending_partner.len()),
            ("tags", state.tag.len()),
            ("particle ids", state.id.len()),
        ];
        if let Some((what, len)) = lens.iter().find(|(_, len)| *len != n) {
            return Err(format!("{len} {what} for a system of {n} particles"));
        }
        if state.coord.len() != n * D {
            return Err(format!(
                "{} cell coordinates for {n} particles in {D} dimensions",
                state.coord.len()
            ));
        }
        let index_ok = |k: &u32| *k == NONE || (*k as usize) < n;
        if !state
            .last_partner
            .iter()
            .chain(&state.pending_partner)
            .all(index_ok)
        {
            return Err("a partner index beyond the particle count".into());
        }
        let mut seen = vec![false; n];
        for &k in &state.id {
            match seen.get_mut(k as usize) {
                Some(s) if !*s => *s = true,
                _ => return Err("particle ids that are not a permutation".into()),
            }
        }
        if state.lists.is_some() != self.lists.is_some() {
            return Err("neighbour lists where the system has none, or none where it has".into());
        }
        // The grid is replaced only once the state is known to fit, and otherwise cleared and
        // refilled in place, so that its tables keep their allocations (the run reports its
        // heap bytes).
        let reshaped: Option<CellGrid<D>> = cell_target.map(|t| self.cells.reshaped(t, n));
        let dims = reshaped.as_ref().unwrap_or(&self.cells).dims;
        let coords: Vec<[i32; D]> = state
            .coord
            .chunks_exact(D)
            .map(|c| std::array::from_fn(|a| c[a]))
            .collect();
        if let Some(c) = coords
            .iter()
            .find(|c| (0..D).any(|a| c[a] < 0 || c[a] as usize >= dims[a]))
        {
            return Err(format!("cell {c:?} outside the grid of {dims:?} cells"));
        }
        if let Some(grid) = reshaped {
            self.cells = grid;
        }
        self.cells.clear();
        for i in (0..n).rev() {
            self.cells.insert(i, coords[i]);
        }
        self.p = (0..n)
            .map(|i| Particle {
                r: state.r[i],
                t: state.clock[i],
                v: state.v[i],
                count: state.count[i],
                partner: state.last_partner[i],
            })
            .collect();
        self.sched = (0..n)
            .map(|i| Schedule {
                pair_time: state.pair_time[i],
                cross_time: state.cross_time[i],
                last_coll: state.last_coll[i],
                partner: state.pending_partner[i],
                tag: state.tag[i],
            })
            .collect();
        // Allocations as tight as the re-sort leaves them.
        self.id = state.id;
        self.id.shrink_to_fit();
        self.lists = state.lists.map(NeighbourLists::compacted);
        self.t = state.t;
        self.epoch = state.epoch;
        self.sorted_at = state.sorted_at;
        self.counters = state.counters;
        self.rng = state.rng.generator();
        let events: Vec<(f64, u32)> = self.sched.iter().map(Schedule::next).collect();
        self.tree = EventTree::from_events(&events);
        Ok(())
    }
}
