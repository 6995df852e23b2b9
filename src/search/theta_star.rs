//! Any-angle search on grids, 2D and 3D: Theta* (Nash, Daniel, Koenig & Felner, AAAI 2007,
//! "Theta*: Any-Angle Path Planning on Grids") and Lazy Theta* (Nash, Koenig & Tovey, AAAI
//! 2010, "Lazy Theta*: Any-Angle Path Planning and Path Length Analysis in 3D").
//!
//! Both are A* over the 8- (2D) or 26-connected (3D) cells with A*'s move legality, whose
//! nodes may take their parent's parent as parent when the segment between them is free, so
//! that a path is a polyline through cell centres at any angle. g is the Euclidean length of
//! that polyline and h the Euclidean distance to the goal. Theta* tests the shortcut when it
//! generates a node ("path 2" of its `ComputeCost`); Lazy Theta* assumes it and tests it once,
//! when the node is expanded (`SetVertex`), repairing the parent from the node's closed
//! neighbours if it fails. Segments are tested with the exact `line_of_sight` rule under the
//! same corner rule, read from the bit tables (`CentreSight`: word scans, and in 2D obstacle
//! counts that clear open space in O(1)), or with a radius, on the exact segment clearance while the nodes live on the
//! exact inflation (`search::radius`).
//!
//! Choices where the papers leave room (docs/interpretation.md, "Theta*"):
//! - ties among equal f pop the latest pushed node, the open list's rule (as in A*);
//! - the shortcut is tested only when it would improve the neighbour: a path-2 cost that is no
//!   better than the neighbour's g cannot make path 1 (longer, by the triangle inequality)
//!   better either, so skipping the test changes nothing but the work;
//! - Lazy Theta*'s repair takes, among the node's closed legal neighbours, the one minimising
//!   g + step (the first in move order among equal ones). When the repaired g exceeds the g the
//!   node was popped with, the node goes back onto the open list with its true f instead of
//!   being expanded at once (`reinsert_repaired`): that keeps every expanded node's g at or
//!   below its octile grid distance, so the returned length never exceeds the octile optimum.
//!   The paper expands the repaired node at once; `reinsert_repaired = false` does that.
use super::astar::{OpenEntry, PageSteps, SearchOutcome};
use super::neighborhood::{moves, MoveSet};
use super::open_list::{Keyed, OpenList};
use super::radius::RadiusGrid;
use super::status::SearchStatus;
use super::workspace::{PagedNodes, Workspace, PATH};
use crate::error::Result;
use crate::grid::clearance::SegmentTest;
use crate::grid::line_of_sight::CentreSight;
use crate::grid::OccupancyGrid;
use crate::interrupt::{Interrupt, STRIDE};
use crate::invalid;
use crate::memory;
use std::time::Instant;

/// Options of an any-angle search. `Default` is Theta* without corner cutting, radius 0, with
/// Lazy Theta*'s repaired nodes put back onto the open list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThetaOptions {
    /// Lazy Theta* (line of sight tested at expansion) instead of Theta* (at generation).
    pub lazy: bool,
    pub corner_cutting: bool,
    pub max_expansions: Option<u64>,
    /// Clearance (cells) the polyline keeps from the blocked squares (cubes) and the outside.
    pub radius: f64,
    /// Lazy Theta* only: a node whose repaired g exceeds the g it was popped with goes back
    /// onto the open list instead of being expanded (see the module's notes).
    pub reinsert_repaired: bool,
}

impl Default for ThetaOptions {
    fn default() -> Self {
        Self {
            lazy: false,
            corner_cutting: false,
            max_expansions: None,
            radius: 0.0,
            reinsert_repaired: true,
        }
    }
}

/// Plans an any-angle path from `start` to `goal` (cells, `ndim` of them). The outcome's
/// `path` holds the polyline's vertices (cells, start and goal included; z = 0 in 2D), `cost`
/// its Euclidean length, `expanded` the expanded nodes (Lazy Theta*'s repaired nodes that go
/// back onto the open list count when they are expanded). "No path" is a status; bad input an
/// error naming the argument. `stop` is polled every `interrupt::STRIDE` expansions.
pub fn theta_star(
    grid: &OccupancyGrid,
    start: &[i64],
    goal: &[i64],
    options: &ThetaOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<SearchOutcome> {
    let clock = Instant::now();
    if options.max_expansions == Some(0) {
        return Err(invalid!(
            "max_expansions: must be a positive integer or None, got 0"
        ));
    }
    let rg = RadiusGrid::new(grid, options.radius, options.corner_cutting, stop)?;
    rg.check("start", start)?;
    rg.check("goal", goal)?;
    let planning = rg.planning();
    let s = planning.free_cell("start", start)?;
    let g = planning.free_cell("goal", goal)?;
    let mv = moves(planning, options.corner_cutting);
    let test = SegmentTest::new(options.radius, options.corner_cutting)?;
    let sight = match test {
        SegmentTest::LineOfSight { corner_cutting } => {
            Some(CentreSight::new(grid, corner_cutting)?)
        }
        SegmentTest::Radius(_) => None,
    };
    let query = Query {
        planning,
        grid,
        test,
        sight,
        start: s,
        goal: g,
        moves: &mv,
        lazy: options.lazy,
        reinsert: options.lazy && options.reinsert_repaired,
        budget: options.max_expansions.unwrap_or(u64::MAX),
        stop,
    };
    let (nodes, open) = ws.prepare_linked(planning)?;
    let mut out = run(&query, nodes, open)?;
    out.elapsed_s = clock.elapsed().as_secs_f64();
    Ok(out)
}

/// Everything fixed for one query: the grid the nodes live on (`planning`, the inflation with
/// a radius) and the one segments are tested against (`grid`, the true obstacles).
struct Query<'a> {
    planning: &'a OccupancyGrid,
    grid: &'a OccupancyGrid,
    test: SegmentTest,
    /// The bit-table test between cell centres, standing for `test` when the radius is 0.
    sight: Option<CentreSight<'a>>,
    start: [usize; 3],
    goal: [usize; 3],
    moves: &'a MoveSet,
    lazy: bool,
    reinsert: bool,
    budget: u64,
    stop: &'a Interrupt<'a>,
}

/// Euclidean distance between padded coordinates.
#[inline]
fn distance(a: [u32; 3], b: [u32; 3]) -> f64 {
    let d: [f64; 3] = std::array::from_fn(|k| f64::from(a[k]) - f64::from(b[k]));
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

fn run(
    query: &Query<'_>,
    nodes: &mut PagedNodes,
    open: &mut OpenList<OpenEntry>,
) -> Result<SearchOutcome> {
    let Query {
        planning, moves, ..
    } = *query;
    let pad = planning.pad();
    let to_padded = |p: [usize; 3]| -> [u32; 3] { std::array::from_fn(|k| (p[k] + pad[k]) as u32) };
    let to_cell =
        |q: [u32; 3]| -> [f64; 3] { std::array::from_fn(|k| f64::from(q[k]) - pad[k] as f64) };
    let free = |a: [u32; 3], b: [u32; 3]| match &query.sight {
        Some(sight) => sight.clear(a, b),
        None => query.test.passes(query.grid, to_cell(a), to_cell(b), 0.0),
    };
    let (sq, gq) = (to_padded(query.start), to_padded(query.goal));
    let cells = planning.cells();
    let (mut expanded, mut generated) = (0u64, 1u64);
    let mut status = SearchStatus::NoPath;

    let steps = PageSteps::new(nodes, moves);
    let goal_idx = planning.padded_index(gq);
    let start_slot = nodes.slot(sq)?;
    *nodes.g(start_slot) = 0.0;
    *nodes.link(start_slot) = start_slot as u32;
    let h0 = distance(sq, gq);
    open.reset(h0);
    open.push(OpenEntry::new(h0, planning.padded_index(sq), start_slot))?;
    while let Some(entry) = open.pop()? {
        let (here, slot) = (entry.idx as usize, entry.slot as usize);
        let q = nodes.coords(slot);
        if query.reinsert {
            // A repaired node went back with a larger f: its older entries are stale.
            let g = *nodes.g(slot);
            if !g.is_sign_negative() && entry.key_bits() != (g + distance(q, gq)).to_bits() {
                continue;
            }
        }
        let Some(mut gcur) = nodes.close(slot) else {
            continue;
        };
        if query.lazy {
            // SetVertex: the assumed shortcut from the parent, tested now.
            let p = *nodes.link(slot) as usize;
            if p != slot && !free(nodes.coords(p), q) {
                let (best, best_g) = repair(nodes, &steps, moves, cells, here, q, slot)?;
                *nodes.link(slot) = best as u32;
                if query.reinsert && best_g > gcur {
                    *nodes.g(slot) = best_g;
                    open.push(OpenEntry::new(best_g + distance(q, gq), here, slot))?;
                    continue;
                }
                gcur = best_g;
                // Closed records hold their g negated (the sign bit set).
                *nodes.g(slot) = -best_g;
            }
        }
        expanded += 1;
        if expanded % STRIDE == 0 {
            query.stop.check()?;
        }
        if here == goal_idx {
            status = SearchStatus::Found;
            break;
        }
        if expanded >= query.budget {
            status = SearchStatus::BudgetExhausted;
            break;
        }
        let p = *nodes.link(slot) as usize;
        let pq = nodes.coords(p);
        let gp = nodes.cost(p);
        let mut bits = moves.legal(cells, here);
        let crossing = steps.leaving(q);
        while bits != 0 {
            let dir = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let m = &moves.moves[dir];
            let nq: [u32; 3] = std::array::from_fn(|k| q[k].wrapping_add_signed(m.delta[k]));
            let nslot = steps.slot(nodes, crossing, slot, dir, nq)?;
            let old = *nodes.g(nslot);
            // Path 2 (through the parent) is never longer than path 1 (through this node), so
            // a path 2 that does not improve the neighbour means neither does; closed
            // neighbours hold a negative g and are skipped here too.
            let through_parent = gp + distance(pq, nq);
            if through_parent >= old {
                continue;
            }
            let (ng, parent) = if p == slot || query.lazy || free(pq, nq) {
                (through_parent, p)
            } else {
                (gcur + m.cost, slot)
            };
            if ng >= old {
                continue;
            }
            *nodes.g(nslot) = ng;
            *nodes.link(nslot) = parent as u32;
            open.push(OpenEntry::new(
                ng + distance(nq, gq),
                here.wrapping_add_signed(m.offset),
                nslot,
            ))?;
            generated += 1;
        }
    }

    let memory_bytes = nodes.bytes() + open.capacity_bytes();
    let (path, cost) = if status == SearchStatus::Found {
        let mut slot = nodes.slot(gq)?;
        let cost = nodes.cost(slot);
        let mut path = Vec::new();
        loop {
            let q = nodes.coords(slot);
            memory::push(
                PATH,
                &mut path,
                std::array::from_fn(|k| (q[k] as usize) - pad[k]),
            )?;
            let p = *nodes.link(slot) as usize;
            if p == slot {
                break;
            }
            slot = p;
        }
        path.reverse();
        (path, cost)
    } else {
        (Vec::new(), f64::INFINITY)
    };
    Ok(SearchOutcome {
        status,
        path,
        cost,
        expanded,
        generated,
        elapsed_s: 0.0,
        fallback_used: false,
        memory_bytes,
    })
}

/// Lazy Theta*'s repair of a node whose assumed shortcut failed: among its closed legal
/// neighbours (the moves are symmetric, so these can reach it), the one minimising g + step
/// (the first in move order among equal ones), and that g. The node was generated by a closed
/// neighbour, so one exists.
fn repair(
    nodes: &mut PagedNodes,
    steps: &PageSteps,
    moves: &MoveSet,
    cells: &[u8],
    here: usize,
    q: [u32; 3],
    slot: usize,
) -> Result<(usize, f64)> {
    let (mut best, mut best_g) = (slot, f64::INFINITY);
    let mut bits = moves.legal(cells, here);
    let crossing = steps.leaving(q);
    while bits != 0 {
        let dir = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        let m = &moves.moves[dir];
        let nq: [u32; 3] = std::array::from_fn(|k| q[k].wrapping_add_signed(m.delta[k]));
        let nslot = steps.slot(nodes, crossing, slot, dir, nq)?;
        let g = *nodes.g(nslot);
        if g.is_sign_negative() {
            let through = -g + m.cost;
            if through < best_g {
                (best, best_g) = (nslot, through);
            }
        }
    }
    Ok((best, best_g))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::clearance::path_clearance;
    use crate::grid::line_of_sight;
    use crate::grid::test_grids::{grid2, random_grid};
    use crate::search::{astar, SearchOptions};
    use proptest::prelude::*;

    fn plan(grid: &OccupancyGrid, s: &[i64], g: &[i64], o: ThetaOptions) -> SearchOutcome {
        theta_star(
            grid,
            s,
            g,
            &o,
            &mut Workspace::default(),
            &Interrupt::never(),
        )
        .unwrap()
    }

    fn polyline(path: &[[usize; 3]]) -> Vec<[f64; 3]> {
        path.iter().map(|c| c.map(|v| v as f64)).collect()
    }

    fn length(path: &[[usize; 3]]) -> f64 {
        let pts = polyline(path);
        pts.windows(2)
            .map(|w| {
                (0..3)
                    .map(|k| (w[1][k] - w[0][k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .sum()
    }

    #[test]
    fn a_wall_is_passed_by_two_straight_legs() {
        // A wall at x = 5 with a gap at y = 9; from (1, 1) to (9, 1) the shortest any-angle path
        // bends once near the gap, where 8-connected A* needs many steps.
        let wall: Vec<[usize; 2]> = (0..9).map(|y| [5, y]).collect();
        let g = grid2(11, &wall);
        for lazy in [false, true] {
            let o = ThetaOptions {
                lazy,
                ..Default::default()
            };
            let r = plan(&g, &[1, 1], &[9, 1], o);
            assert_eq!(r.status, SearchStatus::Found);
            assert_eq!(r.path.first(), Some(&[1, 1, 0]));
            assert_eq!(r.path.last(), Some(&[9, 1, 0]));
            let pts = polyline(&r.path);
            assert!(pts.windows(2).all(|w| line_of_sight(&g, w[0], w[1], false)));
            assert!((length(&r.path) - r.cost).abs() < 1e-9);
            let a = astar(
                &g,
                &[1, 1],
                &[9, 1],
                &SearchOptions::default(),
                &mut Workspace::default(),
                &Interrupt::never(),
            )
            .unwrap();
            assert!(r.cost < a.cost - 1.0, "{} vs A* {}", r.cost, a.cost);
            assert!(r.path.len() <= 4, "{:?}", r.path);
        }
    }

    #[test]
    fn start_goal_budget_and_errors() {
        let g = OccupancyGrid::empty(&[10, 10]).unwrap();
        let r = plan(&g, &[3, 3], &[3, 3], ThetaOptions::default());
        assert_eq!(
            (r.status, r.cost, r.path.len()),
            (SearchStatus::Found, 0.0, 1)
        );
        let r = plan(&g, &[0, 0], &[9, 5], ThetaOptions::default());
        assert_eq!(r.path, vec![[0, 0, 0], [9, 5, 0]]);
        let o = ThetaOptions {
            max_expansions: Some(2),
            ..Default::default()
        };
        let walled = grid2(10, &(0..9).map(|y| [5, y]).collect::<Vec<_>>());
        let r = plan(&walled, &[0, 0], &[9, 0], o);
        assert_eq!((r.status, r.expanded), (SearchStatus::BudgetExhausted, 2));
        let mut ws = Workspace::default();
        let never = Interrupt::never();
        let zero = ThetaOptions {
            max_expansions: Some(0),
            ..Default::default()
        };
        let err = |o: &ThetaOptions, s: &[i64], t: &[i64]| {
            theta_star(&walled, s, t, o, &mut Workspace::default(), &never)
                .unwrap_err()
                .to_string()
        };
        assert!(err(&zero, &[0, 0], &[1, 1]).starts_with("max_expansions:"));
        assert!(err(&ThetaOptions::default(), &[5, 0], &[1, 1]).starts_with("start:"));
        assert!(err(&ThetaOptions::default(), &[0, 0], &[5, 3]).starts_with("goal:"));
        let cut = ThetaOptions {
            corner_cutting: true,
            radius: 1.0,
            ..Default::default()
        };
        assert!(err(&cut, &[0, 0], &[1, 1]).starts_with("radius:"));
        assert!(theta_star(
            &walled,
            &[0, 0],
            &[1, 1, 1],
            &ThetaOptions::default(),
            &mut ws,
            &never
        )
        .is_err());
    }

    /// The paper's Lazy Theta* expands a repaired node at once, and on this 3D grid (found by
    /// the property below) returns a path longer than the octile optimum; putting the repaired
    /// node back onto the open list does not.
    #[test]
    fn reinserting_repaired_nodes_keeps_the_octile_bound() {
        let grid = random_grid(&[9, 8, 7], 37, 14958423555496439043);
        let d = grid.dims();
        let free: Vec<[i64; 3]> = (0..grid.cell_count())
            .map(|i| [i / (d[1] * d[2]), (i / d[2]) % d[1], i % d[2]].map(|v| v as i64))
            .filter(|&c| !grid.is_blocked(c))
            .collect();
        let (s, t) = (free[0], free[free.len() - 1]);
        let octile = astar(
            &grid,
            &s,
            &t,
            &SearchOptions {
                corner_cutting: true,
                ..Default::default()
            },
            &mut Workspace::default(),
            &Interrupt::never(),
        )
        .unwrap()
        .cost;
        let lazy = |reinsert_repaired| {
            let o = ThetaOptions {
                lazy: true,
                corner_cutting: true,
                reinsert_repaired,
                ..Default::default()
            };
            plan(&grid, &s, &t, o).cost
        };
        assert!(lazy(false) > octile + 1e-6, "{} vs {octile}", lazy(false));
        assert!(lazy(true) <= octile + 1e-9, "{} vs {octile}", lazy(true));
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, max_global_rejects: 100_000, ..ProptestConfig::default() })]

        /// Every segment is free (exact test, or the radius kept), the ends are the query's,
        /// and the length never exceeds the octile optimum on the grid the nodes live on.
        #[test]
        fn paths_are_free_and_no_longer_than_octile_astar(
            three_d in any::<bool>(),
            seed in any::<u64>(),
            percent in 0u64..45,
            lazy in any::<bool>(),
            corner_cutting in any::<bool>(),
            radius in prop_oneof![Just(0.0), 0.1f64..1.6],
        ) {
            let shape: Vec<usize> = if three_d { vec![9, 8, 7] } else { vec![23, 19] };
            let grid = random_grid(&shape, percent, seed);
            let radius = if corner_cutting { 0.0 } else { radius };
            let rg = RadiusGrid::new(&grid, radius, false, &Interrupt::never()).unwrap();
            let d = grid.dims();
            let free: Vec<Vec<i64>> = (0..grid.cell_count())
                .map(|i| vec![(i / (d[1] * d[2])) as i64, ((i / d[2]) % d[1]) as i64, (i % d[2]) as i64])
                .filter(|c| !rg.planning().is_blocked([c[0], c[1], c[2]]))
                .map(|c| c[..grid.ndim()].to_vec())
                .collect();
            prop_assume!(free.len() >= 2);
            let (s, t) = (&free[0], &free[free.len() - 1]);
            let o = ThetaOptions { lazy, corner_cutting, radius, ..Default::default() };
            let r = plan(&grid, s, t, o);
            let a = rg.astar(s, t, &SearchOptions { corner_cutting, ..Default::default() },
                &mut Workspace::default(), &Interrupt::never()).unwrap();
            prop_assert_eq!(r.status, a.status);
            if r.status == SearchStatus::Found {
                prop_assert_eq!(r.path.first().map(|c| c.map(|v| v as i64)[..grid.ndim()].to_vec()), Some(s.clone()));
                prop_assert_eq!(r.path.last().map(|c| c.map(|v| v as i64)[..grid.ndim()].to_vec()), Some(t.clone()));
                let pts = polyline(&r.path);
                if radius > 0.0 {
                    let c = path_clearance(&grid, &pts, &Interrupt::never()).unwrap();
                    prop_assert!(c >= radius - 1e-9, "clearance {} < {}", c, radius);
                } else {
                    for w in pts.windows(2) {
                        prop_assert!(line_of_sight(&grid, w[0], w[1], corner_cutting), "{:?}", w);
                    }
                }
                prop_assert!((length(&r.path) - r.cost).abs() < 1e-9);
                prop_assert!(r.cost <= a.cost + 1e-9, "{} > A* {}", r.cost, a.cost);
            }
        }
    }
}
