//! The event loop. Each particle carries its own clock `t` and a `Schedule`: one pending
//! pair-or-wall event and its next cell crossing; the tree orders particles by the earlier of
//! the two. A pair event stores the partner's collision counter at prediction time, so an event
//! made stale by the partner's later collision is recognised when it surfaces and re-predicted,
//! never searched for and deleted. Dense periodic boxes can trade the cell crossings for
//! neighbour-list rebuilds ([`Sim::with_neighbour_lists`]).

use super::cells::{CellGrid, Entries, Rotation, INDEX_MASK};
use super::lists::NeighbourLists;
use super::pair::PairRule;
use super::queue::EventTree;
use super::random::EngineRng;
use super::records::Records;
use super::roots::{exit_circle_time, pair_contact_time};
use super::streaming::{Free, Streaming};
use super::walls::{NoWalls, Walls};
use super::{prefetch, vec_bytes, Vect};

mod saved;

pub use saved::EngineState;

const NONE: u32 = u32::MAX;
const NO_WALL: u8 = u8::MAX;

/// A pair that collided last with each other and is still within this distance of contact
/// (r^2 - d^2) is receding in the image it collided through, whatever round-off says of the
/// sign of r.v, and is skipped. Farther apart it is predicted like any pair: it may meet
/// again through another periodic image.
const REPEAT_CONTACT: f64 = 1e-9;

/// Candidates gathered from the cell lists before they are tested (a 3D neighbourhood holds
/// about 10 at the occupancies the scenes choose).
const GATHER: usize = 32;
/// Centres gathered at a list rebuild before they are tested (about 100 in the 3^3 cells,
/// 1.6 wide, of a box at nu = 0.49).
const REBUILD_GATHER: usize = 128;

/// Particles are re-stored in cell order after this many collisions per particle: they
/// drift about a diameter per collision, and locality decays slowly (re-sorting every 0.25
/// to 4 collisions per particle measured within 2 % of each other at N = 108000).
const RESORT_CPP: u64 = 4;

/// Collisions whose interval since the particle's previous collision is below this count as
/// signs of inelastic collapse when the TC-rule is off.
pub const COLLAPSE_INTERVAL: f64 = 1e-12;

#[derive(Clone, Copy, Debug)]
struct Pending {
    time: f64,
    partner: u32,
    partner_count: u32,
    wall: u8,
}

#[derive(Clone, Copy, Debug)]
struct Crossing {
    time: f64,
    axis: u8,
    up: bool,
}

impl Crossing {
    const NEVER: Crossing = Crossing {
        time: f64::INFINITY,
        axis: 0,
        up: true,
    };
}

/// What an event of one particle reads and writes besides its [`Particle`] record: its
/// pending pair or wall event, its next cell crossing and the time of its last collision,
/// kept in one record: one cache line instead of three arrays (+2-3 % collisions/s in every
/// benchmark system; each event lands on a particle whose state is out of the cache).
/// Packed into 32 bytes, aligned, so that no record straddles two lines (48 bytes before:
/// +2-5 % in the boxes, the channel and the quadrant, box2d 0.996e6 -> 1.025e6): `tag`
/// holds the partner's collision count modulo 2^29 (a pair event) or the wall (a wall
/// event) in its low bits, the crossing's axis and direction in the top three.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
struct Schedule {
    pair_time: f64,
    cross_time: f64,
    last_coll: f64,
    partner: u32,
    tag: u32,
}

/// The bits of [`Schedule::tag`] that hold a collision count or a wall.
const COUNT_MASK: u32 = (1 << 29) - 1;
const AXIS_SHIFT: u32 = 29;
const UP_BIT: u32 = 1 << 31;

impl Schedule {
    const IDLE: Schedule = Schedule {
        pair_time: f64::INFINITY,
        cross_time: f64::INFINITY,
        last_coll: f64::NEG_INFINITY,
        partner: NONE,
        tag: NO_WALL as u32 | UP_BIT,
    };

    /// The particle's next event for the tree: the earlier of its pair-or-wall event and its
    /// crossing, with the pair partner as the hint (NONE for a crossing or a wall).
    #[inline(always)]
    fn next(&self) -> (f64, u32) {
        if self.cross_time <= self.pair_time {
            (self.cross_time, NONE)
        } else {
            (self.pair_time, self.partner)
        }
    }

    /// The pending pair or wall event (its partner count modulo 2^29).
    #[inline(always)]
    fn pair(&self) -> Pending {
        let low = self.tag & COUNT_MASK;
        Pending {
            time: self.pair_time,
            partner: self.partner,
            partner_count: low,
            wall: if self.partner == NONE {
                low as u8
            } else {
                NO_WALL
            },
        }
    }

    #[inline(always)]
    fn set_pair(&mut self, p: Pending) {
        let low = if p.partner == NONE {
            p.wall as u32
        } else {
            p.partner_count & COUNT_MASK
        };
        self.pair_time = p.time;
        self.partner = p.partner;
        self.tag = (self.tag & !COUNT_MASK) | low;
    }

    #[inline(always)]
    fn cross(&self) -> Crossing {
        Crossing {
            time: self.cross_time,
            axis: ((self.tag >> AXIS_SHIFT) & 3) as u8,
            up: self.tag & UP_BIT != 0,
        }
    }

    #[inline(always)]
    fn set_cross(&mut self, c: Crossing) {
        self.cross_time = c.time;
        self.tag =
            (self.tag & COUNT_MASK) | (c.axis as u32) << AXIS_SHIFT | if c.up { UP_BIT } else { 0 };
    }
}

/// Per-run engine counters.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct EngineCounters {
    pub collisions: u64,
    pub wall_collisions: u64,
    pub cell_crossings: u64,
    /// Neighbour-list rebuilds (list mode; it has no cell crossings).
    pub list_rebuilds: u64,
    /// Every popped event, stale ones included.
    pub events: u64,
    pub stale: u64,
    pub tc_activations: u64,
    /// Smallest interval between two successive collisions (pair or wall) of one particle,
    /// seen at a pair collision.
    pub min_interval: f64,
    /// Pair collisions with an interval below [`COLLAPSE_INTERVAL`].
    pub tiny_intervals: u64,
}

/// Why `run_until` returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The next event lies after the requested time.
    Time,
    /// The collision budget is used up.
    Collisions,
    /// No particle will ever have another event.
    Idle,
    /// Collisions piled up at vanishing intervals (TC-rule off): inelastic collapse.
    Collapse,
}

/// Per-event hooks for observables; the default methods do nothing and compile away.
pub trait Observer<const D: usize> {
    /// A pair collision at absolute time `t`: particles `i`, `j` at `ri`, `rj` (rj - ri is the
    /// minimum image `rij`), `dv` the velocity change of `i` (j got -dv), `e` the restitution
    /// applied (e_n, or 1 where the TC-rule acted), `interval` the shorter of the two
    /// particles' times since their previous collisions.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn pair(
        &mut self,
        _t: f64,
        _i: usize,
        _j: usize,
        _ri: &Vect<D>,
        _rij: &Vect<D>,
        _dv: &Vect<D>,
        _e: f64,
        _interval: f64,
    ) {
    }
    /// A wall collision at absolute time `t`, the centre at contact `r` (where the wall rule
    /// left it), the velocity `before` and `after`.
    #[inline(always)]
    fn wall(
        &mut self,
        _t: f64,
        _i: usize,
        _wall: u8,
        _r: &Vect<D>,
        _before: &Vect<D>,
        _after: &Vect<D>,
    ) {
    }
}

impl<const D: usize> Observer<D> for () {}

/// One particle's hot state (64 bytes in 3D, 48 in 2D; aligning to cache lines measured no
/// faster in 3D and 3 % slower in 2D):
/// position and velocity at the particle's own clock `t`, its collision counter (stale-event
/// detection) and its last pair partner (a pair that has just collided with each other and is
/// still in contact is receding, see `REPEAT_CONTACT`).
#[derive(Clone, Copy, Debug)]
pub struct Particle<const D: usize> {
    pub r: Vect<D>,
    pub t: f64,
    pub v: Vect<D>,
    count: u32,
    partner: u32,
}

#[cfg(test)]
impl<const D: usize> Particle<D> {
    /// A particle at `r` with zero velocity, clock and collision count.
    pub fn at_rest(r: Vect<D>) -> Self {
        Particle {
            r,
            t: 0.0,
            v: Vect::<D>::zeros(),
            count: 0,
            partner: NONE,
        }
    }
}

/// An event-driven system of equal hard spheres (d = 1, m = 1) in `D` dimensions.
pub struct Sim<const D: usize, S: Streaming<D>, W: Walls<D>> {
    /// Particle states, valid at each particle's own time (call [`Sim::sync`] to bring all
    /// to the current time).
    pub p: Records<D>,
    sched: Vec<Schedule>,
    /// The cells of the particles' positions, or in list mode of their list centres.
    pub cells: CellGrid<D>,
    /// List mode: each particle's neighbour list; its crossing is then the exit from its
    /// shell.
    lists: Option<NeighbourLists<D>>,
    tree: EventTree,
    pub stream: S,
    pub walls: W,
    pub rule: PairRule,
    pub rng: EngineRng,
    /// Current time, measured from `epoch` (the clock is rebased at every sync).
    t: f64,
    epoch: f64,
    pub counters: EngineCounters,
    /// External (caller's) index of each stored particle: storage is re-sorted by cell so
    /// that neighbours sit close in memory, observers and snapshots see stable indices.
    id: Vec<u32>,
    /// Pair-collision count at the last re-sort.
    sorted_at: u64,
}

/// Z-order (Morton) key of cell coordinates: cells close in every direction get close keys,
/// so particles stored in this order keep a neighbourhood in few cache lines. Bit `b` of axis
/// `a` goes to bit `b D + a` (21 bits per axis).
fn morton<const D: usize>(c: &[i32; D]) -> u64 {
    c.iter()
        .enumerate()
        .map(|(a, &x)| spread::<D>(x as u64 & 0x1f_ffff) << a)
        .fold(0, |k, s| k | s)
}

/// The low 21 bits of `x` moved to every `D`-th bit.
fn spread<const D: usize>(mut x: u64) -> u64 {
    match D {
        2 => {
            x = (x | x << 16) & 0x0000_ffff_0000_ffff;
            x = (x | x << 8) & 0x00ff_00ff_00ff_00ff;
            x = (x | x << 4) & 0x0f0f_0f0f_0f0f_0f0f;
            x = (x | x << 2) & 0x3333_3333_3333_3333;
            (x | x << 1) & 0x5555_5555_5555_5555
        }
        3 => {
            x = (x | x << 32) & 0x001f_0000_0000_ffff;
            x = (x | x << 16) & 0x001f_0000_ff00_00ff;
            x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
            x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
            (x | x << 2) & 0x1249_2492_4924_9249
        }
        _ => (0..21).fold(0, |k, b| k | ((x >> b) & 1) << (b * D)),
    }
}

impl<const D: usize, S: Streaming<D>, W: Walls<D>> Sim<D, S, W> {
    /// Assemble a system from positions (non-overlapping, inside the walls) and velocities.
    pub fn new(
        r: Vec<Vect<D>>,
        v: Vec<Vect<D>>,
        mut cells: CellGrid<D>,
        stream: S,
        walls: W,
        rule: PairRule,
        rng: EngineRng,
    ) -> Self {
        let n = r.len();
        assert_eq!(n, v.len(), "one velocity per position");
        assert!(
            n <= INDEX_MASK as usize,
            "at most 2^30 particles (tagged indices)"
        );
        for (i, ri) in r.iter().enumerate() {
            let c = cells.locate(ri);
            cells.insert(i, c);
        }
        let mut sim = Sim {
            p: r.into_iter()
                .zip(v)
                .map(|(r, v)| Particle {
                    r,
                    t: 0.0,
                    v,
                    count: 0,
                    partner: NONE,
                })
                .collect(),
            sched: vec![Schedule::IDLE; n],
            cells,
            lists: None,
            tree: EventTree::new(n),
            stream,
            walls,
            rule,
            rng,
            t: 0.0,
            epoch: 0.0,
            id: (0..n as u32).collect(),
            sorted_at: 0,
            counters: EngineCounters {
                min_interval: f64::INFINITY,
                ..Default::default()
            },
        };
        for i in 0..n {
            sim.predict(i);
        }
        sim.sort_by_cell();
        sim
    }

    pub fn n(&self) -> usize {
        self.p.len()
    }

    /// Absolute simulated time.
    pub fn time(&self) -> f64 {
        self.epoch + self.t
    }

    #[inline(always)]
    fn drift(&mut self, i: usize) {
        let p = &mut self.p[i];
        let dt = self.t - p.t;
        if dt != 0.0 {
            self.stream.drift(&mut p.r, &mut p.v, dt);
            p.t = self.t;
        }
    }

    /// Process events up to absolute time `t_stop` (exclusive of later events) or until the
    /// total pair-collision count reaches `max_collisions`.
    pub fn run_until<O: Observer<D>>(
        &mut self,
        t_stop: f64,
        max_collisions: u64,
        obs: &mut O,
    ) -> Stop {
        let t_stop = t_stop - self.epoch;
        let watch_collapse = self.rule.tc == 0.0 && self.rule.e_n < 1.0;
        loop {
            let (te, i) = self.tree.min();
            self.prefetch_event(i, self.tree.min_hint());
            // The likely next event's state arrives while this one runs (+3-5 % in the
            // N = 1e5 boxes, no change in the cache-resident channel and annulus). The deeper
            // guess gains 1-2 % in cell mode and loses 1.5 % in list mode (nu = 0.49).
            let (k, hint) = self.tree.runner_up(self.lists.is_none());
            if (k as usize) < self.n() {
                self.prefetch_event(k as usize, hint);
            }
            if te > t_stop {
                return if te == f64::INFINITY {
                    Stop::Idle
                } else {
                    Stop::Time
                };
            }
            if self.counters.collisions >= max_collisions {
                return Stop::Collisions;
            }
            self.t = te;
            self.counters.events += 1;
            let (p, c) = (self.sched[i].pair(), self.sched[i].cross());
            if c.time <= p.time {
                if self.lists.is_some() {
                    self.rebuild_list(i);
                } else {
                    self.cross_cell(i, c.axis as usize, c.up);
                }
            } else if p.partner != NONE {
                let j = p.partner as usize;
                // Counts modulo 2^29: a stale event would pass only if its partner had
                // collided a multiple of 5.4e8 times since the prediction.
                if self.p[j].count & COUNT_MASK != p.partner_count {
                    self.counters.stale += 1;
                    self.drift(i);
                    self.predict(i);
                } else {
                    self.collide_pair(i, j, obs);
                    if watch_collapse && self.counters.tiny_intervals > 100 + self.n() as u64 {
                        return Stop::Collapse;
                    }
                }
            } else {
                self.collide_wall(i, p.wall, obs);
            }
        }
    }

    fn cross_cell(&mut self, i: usize, axis: usize, up: bool) {
        self.counters.cell_crossings += 1;
        self.drift(i);
        if self.cells.is_seam(i, axis, up) {
            // Quadrant seam: re-enter through the other seam, turned by 90 degrees; the
            // whole neighbourhood changes, so predict afresh.
            let rot = self.cells.cross_seam(i, axis);
            let p = &mut self.p[i];
            p.r = rot.apply(p.r);
            p.v = rot.apply(p.v);
            self.predict(i);
            return;
        }
        let shift = self.cells.step(i, axis, up);
        self.p[i].r[axis] += shift;
        let cross = self.next_crossing(i);
        self.sched[i].set_cross(cross);
        let mut best = self.sched[i].pair();
        self.scan_entries(
            i,
            self.cells.slab(&self.cells.coord[i], axis, up),
            &mut best,
        );
        self.sched[i].set_pair(best);
        self.schedule(i);
    }

    /// List mode: particle `i` has reached the edge of its shell. Its list is rebuilt about
    /// its present position (brought into the box): it leaves the lists of its old
    /// neighbours and joins those of the particles whose centres lie within 1 + s of it,
    /// found in the 3^D cells of centres about it. Its motion is unchanged, so no other
    /// particle's event is touched.
    fn rebuild_list(&mut self, i: usize) {
        self.counters.list_rebuilds += 1;
        self.drift(i);
        let Some(lists) = self.lists.as_mut() else {
            return;
        };
        self.cells.wrap_position(&mut self.p[i].r);
        let ri = self.p[i].r;
        let c = self.cells.locate(&ri);
        let interior = self.cells.is_interior(&c);
        lists.begin_relink(i);
        lists.set_interior(i, interior);
        lists.centre[i] = ri;
        self.cells.relocate(i, c);
        // List mode has no quadrant seams, so the entries carry no rotation tag.
        let centres = lists.centre.as_ptr();
        let entries = self.cells.neighbours(&c);
        self.cells.prefetch_heads(entries.clone());
        self.cells.prefetch_links(entries.clone());
        self.cells.for_each_chunk::<REBUILD_GATHER>(
            entries,
            i as u32,
            |j| prefetch(centres.wrapping_add(j as usize)),
            |chunk| lists.link(i, chunk, &self.cells, !interior),
        );
        lists.finish_relink(i);
        self.predict(i);
    }

    fn collide_pair<O: Observer<D>>(&mut self, i: usize, j: usize, obs: &mut O) {
        self.drift(i);
        self.drift(j);
        let t = self.t;
        let rot = self.image_of(i, j);
        let rij = self.cells.min_image(rot.apply(self.p[j].r) - self.p[i].r);
        let interval = (t - self.sched[i].last_coll).min(t - self.sched[j].last_coll);
        if interval < self.counters.min_interval {
            self.counters.min_interval = interval;
        }
        if interval < COLLAPSE_INTERVAL {
            self.counters.tiny_intervals += 1;
        }
        let mut e = self.rule.e_n;
        if e < 1.0 && interval < self.rule.tc {
            e = 1.0;
            self.counters.tc_activations += 1;
        }
        let mut vj = rot.apply(self.p[j].v);
        let dv = PairRule::collide(e, &rij, &mut self.p[i].v, &mut vj);
        self.p[j].v = rot.inverse().apply(vj);
        self.counters.collisions += 1;
        self.p[i].count = self.p[i].count.wrapping_add(1);
        self.p[j].count = self.p[j].count.wrapping_add(1);
        self.sched[i].last_coll = t;
        self.sched[j].last_coll = t;
        self.p[i].partner = j as u32;
        self.p[j].partner = i as u32;
        obs.pair(
            self.epoch + t,
            self.id[i] as usize,
            self.id[j] as usize,
            &self.p[i].r,
            &rij,
            &dv,
            e,
            interval,
        );
        self.prefetch_neighbourhood(j);
        self.predict(i);
        self.predict(j);
    }

    fn collide_wall<O: Observer<D>>(&mut self, i: usize, wall: u8, obs: &mut O) {
        self.drift(i);
        let before = self.p[i].v;
        let p = &mut self.p[i];
        self.walls.collide(wall, &mut p.r, &mut p.v, &mut self.rng);
        self.counters.wall_collisions += 1;
        self.p[i].count = self.p[i].count.wrapping_add(1);
        self.p[i].partner = NONE;
        self.sched[i].last_coll = self.t;
        obs.wall(
            self.epoch + self.t,
            self.id[i] as usize,
            wall,
            &self.p[i].r,
            &before,
            &self.p[i].v,
        );
        self.predict(i);
    }

    /// The rotation under which `j` is seen from `i` at contact: the identity except across
    /// a quadrant seam, where it is the image closest to `i`.
    #[inline(always)]
    fn image_of(&self, i: usize, j: usize) -> Rotation {
        if !self.cells.quadrant {
            return Rotation::Identity;
        }
        let (ri, rj) = (self.p[i].r, self.p[j].r);
        let dist = |rot: Rotation| self.cells.min_image(rot.apply(rj) - ri).norm_squared();
        Rotation::ALL
            .into_iter()
            .min_by(|&a, &b| dist(a).total_cmp(&dist(b)))
            .unwrap_or(Rotation::Identity)
    }

    fn next_crossing(&self, i: usize) -> Crossing {
        let mut best = Crossing {
            time: f64::INFINITY,
            axis: 0,
            up: true,
        };
        if let Some(lists) = &self.lists {
            // Free flight in list mode: the exit from the sphere of radius s / 2 about the
            // centre.
            let d = self.p[i].r - lists.centre[i];
            let v = self.p[i].v;
            let h = 0.5 * lists.shell;
            best.time =
                self.t + exit_circle_time(d.dot(&v), v.norm_squared(), d.norm_squared() - h * h);
            return best;
        }
        for a in 0..D {
            let (lo, hi) = self.cells.faces(i, a);
            let (dt, up) = self
                .stream
                .slab_exit(a, self.p[i].r[a], self.p[i].v[a], lo, hi);
            if dt < best.time - self.t && !self.cells.is_outer_face(i, a, up) {
                best = Crossing {
                    time: self.t + dt,
                    axis: a as u8,
                    up,
                };
            }
        }
        best
    }

    /// Fold the collisions of `i` with the particles of every entry into `best`: the
    /// translates of an interior cell's neighbours need no minimum image, table rows may.
    #[inline(always)]
    fn scan_entries(&self, i: usize, entries: Entries<'_>, best: &mut Pending) {
        if matches!(entries, Entries::Offsets { .. }) {
            self.scan::<false>(i, entries, best);
        } else {
            self.scan::<true>(i, entries, best);
        }
    }

    /// Test the particles of `entries` other than `i`. In 3D they are first gathered, in
    /// chunks of [`GATHER`], with their cache lines prefetched, so that their loads overlap
    /// instead of following the chain of the cell lists: a 3D neighbourhood at N = 1e5 lies
    /// outside the cache (+15 % collisions/s in the N = 108000 benchmark boxes); the gather
    /// takes each cell's first two particles without branching on the list's end (+6-10 %
    /// in the 3D cell-mode systems, [`CellGrid::for_each_chunk`]). In 2D the lists are
    /// walked as they are tested: gathering measured 5-10 % slower in the channel and the
    /// annulus and no faster in the box, with or without the branch-free gather; the record
    /// of each cell's first particle is prefetched before the walk instead (+5-8 % in the
    /// N = 1e5 box, channel and annulus within noise).
    #[inline(always)]
    fn scan<const BOUNDARY: bool>(&self, i: usize, entries: Entries<'_>, best: &mut Pending) {
        if D == 2 {
            self.cells
                .touch_firsts(entries.clone(), |j| self.p.prefetch(j as usize));
            let other = |c: &u32| (c & INDEX_MASK) as usize != i;
            let others = self.cells.particles(entries).filter(other);
            self.test_candidates::<BOUNDARY>(i, others, best);
            return;
        }
        self.cells.prefetch_heads(entries.clone());
        self.cells.for_each_chunk::<GATHER>(
            entries,
            i as u32,
            |j| self.p.prefetch(j as usize),
            |chunk| self.test_candidates::<BOUNDARY>(i, chunk.iter().copied(), best),
        );
    }

    /// Earliest collision of `i` (at the current time) with the gathered candidates, folded
    /// into `best`. `BOUNDARY`: a candidate may lie across a wrap or a seam (not in the
    /// plain translate of a neighbour of an interior cell), so its rotation tag is applied
    /// and the minimum image taken.
    #[inline(always)]
    fn test_candidates<const BOUNDARY: bool>(
        &self,
        i: usize,
        cand: impl Iterator<Item = u32>,
        best: &mut Pending,
    ) {
        let t = self.t;
        let pi = self.p[i];
        for c in cand {
            let j = c & INDEX_MASK;
            let pj = &self.p[j as usize];
            let mut rj = pj.r;
            let mut vj = pj.v;
            // Drifting by dt = 0 changes nothing; testing for it would be a branch.
            self.stream.drift(&mut rj, &mut vj, t - pj.t);
            if BOUNDARY {
                let rot = Rotation::of_tagged(c);
                if rot != Rotation::Identity {
                    rj = rot.apply(rj);
                    vj = rot.apply(vj);
                }
            }
            let d = if BOUNDARY {
                self.cells.min_image(rj - pi.r)
            } else {
                rj - pi.r
            };
            let dv = vj - pi.v;
            let b = d.dot(&dv);
            let r2 = d.norm_squared();
            let c = r2 - 1.0;
            let (approaching, tc) = pair_contact_time(b, dv.norm_squared(), c);
            let just_parted = (c < REPEAT_CONTACT) & (pi.partner == j) & (pj.partner == i as u32);
            let meets = approaching & !just_parted & ((c > 0.0) | self.rule.admits(r2));
            if meets && t + tc < best.time {
                *best = Pending {
                    time: t + tc,
                    partner: j,
                    partner_count: pj.count,
                    wall: NO_WALL,
                };
            }
        }
    }

    /// Full prediction for `i`, which must be at the current time.
    fn predict(&mut self, i: usize) {
        let (tw, wall) = self.walls.predict(&self.stream, &self.p[i].r, &self.p[i].v);
        let mut best = Pending {
            time: self.t + tw,
            partner: NONE,
            partner_count: 0,
            wall,
        };
        let cross = if let Some(lists) = &self.lists {
            let list = lists.of(i);
            self.prefetch_neighbourhood(i);
            if lists.interior(i) {
                self.test_candidates::<false>(i, list.iter().copied(), &mut best);
            } else {
                self.test_candidates::<true>(i, list.iter().copied(), &mut best);
            }
            // Still inside the (convex) shell at its next event, `i` cannot have left it
            // before: its exit need not be computed, since that event predicts afresh.
            let p = &self.p[i];
            if lists.within_shell(i, &(p.r + p.v * (best.time - self.t))) {
                Crossing::NEVER
            } else {
                self.next_crossing(i)
            }
        } else {
            let cross = self.next_crossing(i);
            self.scan_entries(i, self.cells.neighbours(&self.cells.coord[i]), &mut best);
            cross
        };
        self.sched[i].set_pair(best);
        self.sched[i].set_cross(cross);
        self.schedule(i);
    }

    /// Enter `i`'s next event ([`Schedule::next`]) in the tree.
    #[inline(always)]
    fn schedule(&mut self, i: usize) {
        let (time, hint) = self.sched[i].next();
        self.tree.set(i, time, hint);
    }

    /// Hint the cache to fetch what the event of `i` with partner `j` (NONE: no partner)
    /// will read and write first, all at once instead of one load after another.
    #[inline(always)]
    fn prefetch_event(&self, i: usize, j: u32) {
        self.prefetch_particle(i);
        if j != NONE {
            self.prefetch_particle(j as usize);
        }
    }

    /// Hint the cache to fetch `i`'s schedule, record and tree leaf, and in cell mode its
    /// cell coordinates, in list mode its list and centre instead (the list marks an interior
    /// cell, [`NeighbourLists::interior`]).
    #[inline(always)]
    fn prefetch_particle(&self, i: usize) {
        prefetch(self.sched.as_ptr().wrapping_add(i));
        self.p.prefetch(i);
        self.tree.prefetch_leaf(i);
        if let Some(lists) = &self.lists {
            lists.prefetch(i);
        } else {
            prefetch(self.cells.coord.as_ptr().wrapping_add(i));
        }
    }

    /// List mode: hint the cache to fetch the records of `j`'s listed neighbours, all at
    /// once before `j`'s prediction tests them. At a collision it is issued for the partner
    /// before the first particle's prediction, so they arrive while that one runs (+6 % at
    /// nu = 0.49; prefetching the list heads of `j`'s cells in cell mode measured no
    /// faster).
    #[inline(always)]
    fn prefetch_neighbourhood(&self, j: usize) {
        if let Some(lists) = &self.lists {
            for &k in lists.of(j) {
                self.p.prefetch(k as usize);
            }
        }
    }

    /// Whether predictions use neighbour lists.
    pub fn uses_lists(&self) -> bool {
        self.lists.is_some()
    }

    /// Bring every particle to absolute time `t` (no event may lie before it) and rebase the
    /// clock there, so stored times stay small and keep their precision in long runs.
    pub fn sync(&mut self, t: f64) {
        self.t = t - self.epoch;
        for i in 0..self.n() {
            self.drift(i);
        }
        let dt = self.t;
        for i in 0..self.n() {
            self.p[i].t = 0.0;
            self.sched[i].pair_time -= dt;
            self.sched[i].cross_time -= dt;
            self.sched[i].last_coll -= dt;
        }
        self.tree.shift(dt);
        self.epoch += dt;
        self.t = 0.0;
        if self.counters.collisions >= self.sorted_at + RESORT_CPP * self.n() as u64 {
            self.sort_by_cell();
        }
    }

    /// Re-sort now, due or not (call right after [`Sim::sync`]), so that [`Sim::save`] may be
    /// taken here: the end of a sampling window, where a run keeps its final state. A system
    /// re-sorted at that very sync is left as it is.
    pub fn resort_now(&mut self) {
        if !self.resorted_now() {
            self.sort_by_cell();
        }
    }

    /// Re-store the particles in cell order (all at the current time), remapping partner
    /// indices and rebuilding the cell lists and the tree; pending events stay valid.
    fn sort_by_cell(&mut self) {
        let n = self.n();
        let mut keyed: Vec<(u64, u32)> = (0..n)
            .map(|i| (morton(&self.cells.coord[i]), i as u32))
            .collect();
        keyed.sort_unstable();
        let order: Vec<u32> = keyed.into_iter().map(|(_, i)| i).collect();
        let mut inverse = vec![0u32; n];
        for (new, &old) in order.iter().enumerate() {
            inverse[old as usize] = new as u32;
        }
        let remap = |k: u32| if k == NONE { NONE } else { inverse[k as usize] };
        let coords: Vec<[i32; D]> = order
            .iter()
            .map(|&o| self.cells.coord[o as usize])
            .collect();
        self.p = order.iter().map(|&o| self.p[o as usize]).collect();
        self.sched = order.iter().map(|&o| self.sched[o as usize]).collect();
        if let Some(lists) = &mut self.lists {
            lists.permute(&order, &inverse);
        }
        self.id = order.iter().map(|&o| self.id[o as usize]).collect();
        for i in 0..n {
            self.p[i].partner = remap(self.p[i].partner);
            self.sched[i].partner = remap(self.sched[i].partner);
        }
        self.cells.clear();
        for i in (0..n).rev() {
            self.cells.insert(i, coords[i]);
        }
        let events: Vec<(f64, u32)> = self.sched.iter().map(Schedule::next).collect();
        self.tree = EventTree::from_events(&events);
        self.sorted_at = self.counters.collisions;
    }

    /// Replace the cell grid by `grid` (same region, other widths) and re-predict every
    /// event. Call right after [`Sim::sync`], when every particle is at the current time.
    /// List mode keeps its grid of centres (cells at least 1 + shell wide; the mode is for
    /// isotropic boxes).
    pub fn regrid(&mut self, mut grid: CellGrid<D>) {
        if self.lists.is_some() {
            return;
        }
        for (i, p) in self.p.iter().enumerate().rev() {
            let c = grid.locate(&p.r);
            grid.insert(i, c);
        }
        self.cells = grid;
        for i in 0..self.n() {
            self.predict(i);
        }
    }

    /// Mean |v_a| per axis over all particles (call after [`Sim::sync`]).
    pub fn mean_abs_velocity(&self) -> Vect<D> {
        self.p.iter().fold(Vect::<D>::zeros(), |s, p| s + p.v.abs()) / self.n() as f64
    }

    /// Copy positions and velocities into `r` and `v`, indexed as the caller placed the
    /// particles (call after [`Sim::sync`]).
    pub fn state_into(&self, r: &mut Vec<Vect<D>>, v: &mut Vec<Vect<D>>) {
        r.clear();
        v.clear();
        r.resize(self.n(), Vect::<D>::zeros());
        v.resize(self.n(), Vect::<D>::zeros());
        for (p, &k) in self.p.iter().zip(&self.id) {
            r[k as usize] = p.r;
            v[k as usize] = p.v;
        }
    }

    /// Total momentum (m = 1).
    pub fn momentum(&self) -> Vect<D> {
        self.p.iter().fold(Vect::<D>::zeros(), |s, p| s + p.v)
    }

    /// Kinetic energy per particle, (2.15).
    pub fn energy_per_particle(&self) -> f64 {
        self.p.iter().map(|p| p.v.norm_squared()).sum::<f64>() / (2.0 * self.n() as f64)
    }

    /// Heap memory the engine holds (particles, events, cells, tree), in bytes: the
    /// deterministic part of a run's footprint, the same on every machine.
    pub fn heap_bytes(&self) -> usize {
        self.p.heap_bytes()
            + vec_bytes(&self.sched)
            + vec_bytes(&self.id)
            + self.cells.heap_bytes()
            + self.lists.as_ref().map_or(0, NeighbourLists::heap_bytes)
            + self.tree.heap_bytes()
    }

    /// Number of pairs closer than d (1 - 1e-9) now (call after [`Sim::sync`]).
    pub fn count_overlaps(&self) -> u64 {
        self.mark_overlaps(None)
    }

    /// As [`Sim::count_overlaps`], and with `marks` set `marks[k] = true` for every particle
    /// of an overlapping pair, `k` its index in the caller's order (as [`Sim::state_into`]);
    /// marks already set stay set, so that a caller can count the distinct particles found
    /// overlapping at any of several checks (Table 3.1's N_o).
    pub fn mark_overlaps(&self, mut marks: Option<&mut [bool]>) -> u64 {
        let limit = (1.0 - 1e-9f64).powi(2);
        let mut n = 0;
        for i in 0..self.n() {
            let entries = self.cells.neighbours(&self.cells.coord[i]);
            for c in self.cells.particles(entries) {
                let j = (c & INDEX_MASK) as usize;
                if j > i {
                    let rot = Rotation::of_tagged(c);
                    let d = self.cells.min_image(rot.apply(self.p[j].r) - self.p[i].r);
                    if d.norm_squared() < limit {
                        n += 1;
                        if let Some(m) = marks.as_deref_mut() {
                            m[self.id[i] as usize] = true;
                            m[self.id[j] as usize] = true;
                        }
                    }
                }
            }
        }
        n
    }
}

impl<const D: usize> Sim<D, Free, NoWalls> {
    /// Switch a periodic box in free flight to neighbour lists with shell width `shell`
    /// (call before the first event): each particle's centre is its present position, the
    /// cells are rebuilt over the centres at least 1 + shell wide, and every event is
    /// predicted afresh. Only boxes qualify: the shell exit is a straight-line time, and
    /// lists are built through the minimum image. Positions are brought back into the box
    /// at rebuilds only, so between them a position may lie up to s / 2 beyond a periodic
    /// face (an image of the same state; every separation is taken as a minimum image).
    pub fn with_neighbour_lists(mut self, shell: f64) -> Self {
        assert!(shell > 0.0, "a neighbour-list shell is wider than zero");
        assert!(
            self.cells.periodic.iter().all(|&p| p),
            "neighbour lists are for periodic boxes"
        );
        let n = self.n();
        let reach = 1.0 + shell;
        let mut grid = CellGrid::new(self.cells.lo, self.cells.len, [true; D], reach, reach, n);
        let centre: Vec<Vect<D>> = self.p.iter().map(|p| p.r).collect();
        for (i, c) in centre.iter().enumerate().rev() {
            let cell = grid.locate(c);
            grid.insert(i, cell);
        }
        let mut lists = NeighbourLists::new(shell, centre);
        for i in 0..n {
            let later: Vec<u32> = grid
                .particles(grid.neighbours(&grid.coord[i]))
                .map(|c| c & INDEX_MASK)
                .filter(|&j| j as usize > i)
                .collect();
            lists.link(i, &later, &grid, true);
            lists.finish_relink(i);
            lists.set_interior(i, grid.is_interior(&grid.coord[i]));
        }
        self.cells = grid;
        self.lists = Some(lists);
        for i in 0..n {
            self.predict(i);
        }
        self.sort_by_cell();
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The packed schedule is 32 bytes, and each part reads back as written whatever the
    /// other holds: pair and wall events (a count above 2^29 keeps its low bits), crossings
    /// along every axis in both directions.
    #[test]
    fn schedule_packs_and_unpacks() {
        assert_eq!(std::mem::size_of::<Schedule>(), 32);
        let mut s = Schedule::IDLE;
        for (axis, up) in [(0, true), (1, false), (2, true), (2, false)] {
            let cross = Crossing {
                time: 1.5,
                axis,
                up,
            };
            for pair in [
                Pending {
                    time: 2.5,
                    partner: 7,
                    partner_count: (1 << 30) + 12345,
                    wall: NO_WALL,
                },
                Pending {
                    time: 3.5,
                    partner: NONE,
                    partner_count: 0,
                    wall: 3,
                },
            ] {
                s.set_pair(pair);
                s.set_cross(cross);
                let (p, c) = (s.pair(), s.cross());
                assert_eq!((c.time, c.axis, c.up), (1.5, axis, up));
                assert_eq!(
                    (p.time, p.partner, p.wall),
                    (pair.time, pair.partner, pair.wall)
                );
                if pair.partner != NONE {
                    assert_eq!(p.partner_count, pair.partner_count & COUNT_MASK);
                }
                s.set_cross(cross);
                assert_eq!(s.pair().partner, pair.partner);
            }
        }
    }

    /// The magic-number bit spreads put bit b of a coordinate at bit b D, as the plain
    /// bit-by-bit interleave does, for 21-bit coordinates.
    #[test]
    fn morton_spread_matches_bit_loop() {
        let slow = |x: u64, d: u64| (0..21).fold(0u64, |k, b| k | ((x >> b) & 1) << (b * d));
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..1000 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
            let c = (x >> 40) & 0x1f_ffff;
            assert_eq!(spread::<2>(c), slow(c, 2));
            assert_eq!(spread::<3>(c), slow(c, 3));
        }
        assert_eq!(morton(&[1, 0, 0]), 1);
        assert_eq!(morton(&[0, 1, 0]), 2);
        assert_eq!(morton(&[0, 0, 1]), 4);
        assert_eq!(morton(&[3, 0]), 5);
    }

    /// The cell-list overlap count equals the all-pairs minimum-image count, on random
    /// (overlapping) points in periodic boxes of 5 to 8 cells a side, 2D and 3D.
    #[test]
    fn overlap_count_and_marks_match_all_pairs() {
        use super::super::pair::PairRule;
        use super::super::random::rng_from_seed;
        use super::super::streaming::Free;
        use super::super::walls::NoWalls;
        use rand::Rng;
        fn check<const D: usize>(n: usize, side: f64, seed: u64) {
            let mut rng = rng_from_seed(seed);
            let r: Vec<Vect<D>> = (0..n)
                .map(|_| Vect::<D>::from_fn(|_, _| rng.random::<f64>() * side))
                .collect();
            let v: Vec<Vect<D>> = (0..n)
                .map(|_| Vect::<D>::from_fn(|_, _| rng.random::<f64>() - 0.5))
                .collect();
            let len = Vect::<D>::repeat(side);
            let cells = CellGrid::new(Vect::<D>::zeros(), len, [true; D], 1.0, 1.0, n);
            let rule = PairRule {
                e_n: 1.0,
                tc: 0.0,
                dr_tol: None,
            };
            let sim = Sim::new(r.clone(), v, cells, Free, NoWalls, rule, rng);
            let limit = (1.0 - 1e-9f64).powi(2);
            let mut brute = 0;
            let mut overlapped = vec![false; n];
            for i in 0..n {
                for j in i + 1..n {
                    if sim.cells.min_image(r[j] - r[i]).norm_squared() < limit {
                        brute += 1;
                        overlapped[i] = true;
                        overlapped[j] = true;
                    }
                }
            }
            assert!(brute > 0, "the test needs overlaps");
            assert_eq!(sim.count_overlaps(), brute, "D = {D}, side {side}");
            // The distinct particles of those pairs, as Table 3.1 counts them.
            let mut marks = vec![false; n];
            assert_eq!(sim.mark_overlaps(Some(&mut marks)), brute);
            assert_eq!(marks, overlapped, "D = {D}, side {side}");
        }
        for (k, side) in [5.0, 6.5, 8.0].into_iter().enumerate() {
            check::<2>(60, side, k as u64);
            check::<3>(150, side, k as u64);
        }
    }
}
