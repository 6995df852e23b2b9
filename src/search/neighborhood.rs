//! Moves of the search: 8-connected in 2D, 26-connected in 3D, and the paper's five-direction
//! rule (Table 1).
use crate::grid::OccupancyGrid;
use std::f64::consts::SQRT_2;

/// Which neighbours a node expands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Neighborhood {
    /// All 8 (2D) or 26 (3D) neighbours.
    Full,
    /// Paper, method 1, Table 1: the five of the eight 2D directions centred on the goal
    /// direction. `strict` keeps the paper's behaviour (no path when the pruned search fails);
    /// otherwise the search falls back to the full neighbourhood.
    FiveDirection { strict: bool },
}

/// One move: its displacement, cost, storage offset, and the storage offsets of the cells of
/// its bounding box that must be free when corners may not be cut.
#[derive(Debug, Clone, Copy)]
pub struct Move {
    pub delta: [i32; 3],
    pub cost: f64,
    pub offset: isize,
    pub guards: [isize; 6],
    pub guard_count: usize,
}

/// The paper's 2D numbering O1..O8 (Table 1), row by row with O2 = +y (north).
pub const PAPER_DIRECTIONS: [[i32; 2]; 8] = [
    [-1, 1],
    [0, 1],
    [1, 1],
    [-1, 0],
    [1, 0],
    [-1, -1],
    [0, -1],
    [1, -1],
];

/// Table 1's directions (as indices into `PAPER_DIRECTIONS`) in clockwise order from O2.
const CLOCKWISE: [usize; 8] = [1, 2, 4, 7, 6, 5, 3, 0];

/// The moves of a grid: in 2D in the order O1..O8, in 3D all 26 displacements.
pub fn moves(grid: &OccupancyGrid, corner_cutting: bool) -> Vec<Move> {
    let deltas: Vec<[i32; 3]> = if grid.ndim() == 2 {
        PAPER_DIRECTIONS.iter().map(|d| [d[0], d[1], 0]).collect()
    } else {
        let mut v = Vec::with_capacity(26);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if (dx, dy, dz) != (0, 0, 0) {
                        v.push([dx, dy, dz]);
                    }
                }
            }
        }
        v
    };
    deltas
        .into_iter()
        .map(|delta| {
            let axes = delta.iter().filter(|&&c| c != 0).count();
            let mut guards = [0isize; 6];
            let mut guard_count = 0;
            if !corner_cutting && axes > 1 {
                // Every proper, non-empty sub-displacement of a diagonal: its bounding box.
                for mask in 1..7u8 {
                    let sub: [i32; 3] =
                        std::array::from_fn(|k| if mask >> k & 1 == 1 { delta[k] } else { 0 });
                    if sub != [0, 0, 0]
                        && sub != delta
                        && (0..3).all(|k| sub[k] == 0 || sub[k] == delta[k])
                    {
                        let o = grid.offset(sub);
                        if !guards[..guard_count].contains(&o) {
                            guards[guard_count] = o;
                            guard_count += 1;
                        }
                    }
                }
            }
            let cost = match axes {
                1 => 1.0,
                2 => SQRT_2,
                _ => 3f64.sqrt(),
            };
            Move {
                delta,
                cost,
                offset: grid.offset(delta),
                guards,
                guard_count,
            }
        })
        .collect()
}

/// Bit set of the moves legal from the cell at storage index `here`: target free and, when the
/// moves carry guards, every cell of the bounding box free.
#[inline]
pub fn legal_moves(cells: &[u8], here: usize, moves: &[Move]) -> u32 {
    let free = |o: isize| cells[here.wrapping_add_signed(o)] == 0;
    moves
        .iter()
        .enumerate()
        .filter(|(_, m)| free(m.offset) && m.guards[..m.guard_count].iter().all(|&o| free(o)))
        .fold(0u32, |bits, (i, _)| bits | 1 << i)
}

/// `legal_moves` for every stored cell of a 2D grid (border cells get 0).
pub fn move_table(grid: &OccupancyGrid, moves: &[Move]) -> Vec<u8> {
    let cells = grid.cells();
    let [px, py, _] = grid.padded_dims();
    let mut table = vec![0u8; cells.len()];
    for x in 1..px - 1 {
        for y in 1..py - 1 {
            let i = x * py + y;
            if cells[i] == 0 {
                table[i] = legal_moves(cells, i, moves) as u8;
            }
        }
    }
    table
}

/// The angle alpha of Table 1: clockwise from the O2 (+y) direction to the vector (dx, dy), in
/// degrees in [0, 360).
pub fn goal_angle(dx: f64, dy: f64) -> f64 {
    let a = dx.atan2(dy).to_degrees();
    if a < 0.0 {
        a + 360.0
    } else {
        a
    }
}

/// Table 1: bit i is set when direction O(i+1) is kept for a goal at angle `alpha` (degrees).
/// Each row keeps the five directions centred on the goal direction's 45-degree sector.
pub fn five_direction_mask(alpha: f64) -> u8 {
    let sector = (((alpha + 22.5) / 45.0).floor() as i64).rem_euclid(8) as usize;
    (0..5).fold(0u8, |m, k| m | 1 << CLOCKWISE[(sector + 8 + k - 2) % 8])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kept(alpha: f64) -> Vec<usize> {
        let m = five_direction_mask(alpha);
        (0..8).filter(|i| m >> i & 1 == 1).map(|i| i + 1).collect()
    }

    #[test]
    fn table_one_rows() {
        let rows: [(f64, [usize; 5]); 8] = [
            (337.5, [1, 2, 3, 4, 5]),
            (22.5, [1, 2, 3, 5, 8]),
            (67.5, [2, 3, 5, 7, 8]),
            (112.5, [3, 5, 6, 7, 8]),
            (157.5, [4, 5, 6, 7, 8]),
            (202.5, [1, 4, 6, 7, 8]),
            (247.5, [1, 2, 4, 6, 7]),
            (292.5, [1, 2, 3, 4, 6]),
        ];
        for (alpha, want) in rows {
            assert_eq!(kept(alpha), want.to_vec(), "alpha {alpha}");
            let upper = (alpha + 44.999) % 360.0;
            assert_eq!(kept(upper), want.to_vec(), "alpha {upper}");
        }
        assert_eq!(kept(0.0), vec![1, 2, 3, 4, 5]);
    }

    #[test]
    fn angle_is_clockwise_from_north() {
        assert_eq!(goal_angle(0.0, 1.0), 0.0);
        assert_eq!(goal_angle(1.0, 0.0), 90.0);
        assert_eq!(goal_angle(0.0, -1.0), 180.0);
        assert_eq!(goal_angle(-1.0, 0.0), 270.0);
    }

    #[test]
    fn guards_are_bounding_boxes() {
        let g2 = OccupancyGrid::empty(&[4, 4]).unwrap();
        let m = moves(&g2, false);
        assert_eq!(m.len(), 8);
        assert_eq!(
            m.iter().map(|m| m.guard_count).collect::<Vec<_>>(),
            vec![2, 0, 2, 0, 0, 2, 0, 2]
        );
        let g3 = OccupancyGrid::empty(&[4, 4, 4]).unwrap();
        let m3 = moves(&g3, false);
        assert_eq!(m3.len(), 26);
        let by_axes = |n: usize| {
            m3.iter()
                .filter(move |m| m.delta.iter().filter(|&&c| c != 0).count() == n)
        };
        assert!(by_axes(1).all(|m| m.guard_count == 0));
        assert!(by_axes(2).all(|m| m.guard_count == 2));
        assert!(by_axes(3).all(|m| m.guard_count == 6));
        assert!(moves(&g3, true).iter().all(|m| m.guard_count == 0));
    }
}
