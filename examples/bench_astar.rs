//! Quick timing of the core search without Python:
//! `cargo run --release --example bench_astar -- SIZE [DIMS] [RUNS]` (random 20% grid, corner to corner).
use _core::grid::OccupancyGrid;
use _core::search::{astar, SearchOptions, Workspace};
use _core::Interrupt;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2048);
    let dims = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2usize);
    let runs = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(3usize);
    let shape = vec![n; dims];
    let cells = n.pow(dims as u32);
    let mut x = 88172645463325252u64;
    let flags: Vec<bool> = (0..cells)
        .map(|i| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            i != 0 && i != cells - 1 && x % 100 < 20
        })
        .collect();
    let g = OccupancyGrid::from_blocked(&shape, flags).expect("valid shape");
    let goal = vec![n as i64 - 1; dims];
    let mut ws = Workspace::default();
    for corner_cutting in [false, true] {
        let options = SearchOptions {
            corner_cutting,
            ..Default::default()
        };
        for _ in 0..runs {
            let r = astar(
                &g,
                &vec![0; dims],
                &goal,
                &options,
                &mut ws,
                &Interrupt::never(),
            )
            .expect("valid query");
            println!(
                "cc={corner_cutting} {:?} cost {:.3} expanded {} {:.1} ms {:.1} ns/expansion",
                r.status,
                r.cost,
                r.expanded,
                r.elapsed_s * 1e3,
                r.elapsed_s / r.expanded as f64 * 1e9
            );
        }
    }
}
