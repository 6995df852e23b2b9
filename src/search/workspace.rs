//! Search state sized to what a search touches: node records live in pages (16x16 tiles in 2D,
//! 8x8x8 bricks in 3D) allocated on first touch, so a short query on a 20000^2 grid or a 500^3
//! voxel map pays for the region it explores, not for a record per cell.
use crate::error::{CoreError, Result};
use crate::grid::OccupancyGrid;
use crate::memory;
use std::sync::{Mutex, OnceLock};

use super::astar::OpenEntry;
use super::open_list::OpenList;

const NO_PAGE: u32 = u32::MAX;
pub(crate) const NO_PARENT: u8 = u8::MAX;
/// What a failed allocation of a found path names.
pub(crate) const PATH: &str = "search path";
/// g of a node not reached yet.
pub(crate) const UNREACHED: f64 = f64::INFINITY;
const SIGN: u64 = 1 << 63;

/// Tiles per chunk of the page table (`CHUNK_BITS` bits of the tile number).
const CHUNK_BITS: u32 = 10;
const CHUNK: usize = 1 << CHUNK_BITS;

/// Node records in pages of `1 << bits` cells, one page per tile (2D) or brick (3D) of the
/// padded grid. A record is g (its sign bit set once the node is closed, so that one comparison
/// `new_g >= g` rejects both closed and not-improved neighbours), the move it was reached by,
/// the slot of its parent (`link`, for searches that set it: jump-point search reads its chain
/// back off the links) and the number of the search that wrote it: a record of an earlier search
/// reads as unreached, so a reset is one increment (warthog's stamped search nodes) and pages
/// stay mapped between searches (freed by `trim`).
/// The page table has two levels, a directory over chunks of `CHUNK` tiles and the chunks a
/// search touched, so that a short query on a huge grid pays for neither a record nor a table
/// entry per tile (a 20000^2 grid has 1.6 million tiles, a 6.3 MB flat table).
#[derive(Debug, Default)]
pub(crate) struct PagedNodes {
    shape: [usize; 3],
    shift: [u32; 3],
    tiles: [usize; 3],
    /// Per chunk of tiles: its first entry in `table`, or `NO_PAGE`.
    directory: Vec<u32>,
    /// The touched chunks' entries: per tile its page, or `NO_PAGE`.
    table: Vec<u32>,
    /// Padded coordinates of each page's first cell.
    origin: Vec<[u32; 3]>,
    records: Vec<Record>,
    /// The current search's number (never 0, the stamp of a fresh record).
    search: u16,
}

/// A node's record, 16 bytes, so that one cache line holds four of them whole.
#[derive(Debug, Clone, Copy)]
struct Record {
    g: f64,
    link: u32,
    stamp: u16,
    parent: u8,
}

const FRESH: Record = Record {
    g: UNREACHED,
    link: 0,
    stamp: 0,
    parent: NO_PARENT,
};

impl PagedNodes {
    /// Prepares for a search on a grid of padded shape `padded`: records of earlier searches
    /// read as unreached from now on.
    fn reset(&mut self, padded: [usize; 3]) -> Result<()> {
        if self.shape != padded || self.directory.is_empty() {
            self.shape = padded;
            self.shift = if padded[2] == 1 { [4, 4, 0] } else { [3, 3, 3] };
            self.tiles = std::array::from_fn(|k| ((padded[k] - 1) >> self.shift[k]) + 1);
            let chunks = self.tiles.iter().product::<usize>().div_ceil(CHUNK);
            // An empty directory after a failed allocation makes the next reset try again.
            self.directory = Vec::new();
            self.directory = memory::filled("search pages", chunks, NO_PAGE)?;
            self.table.clear();
            self.origin.clear();
            self.records.clear();
        }
        self.search = self.search.wrapping_add(1);
        if self.search == 0 {
            // Once in 65535 searches: every stamp back to 0, so none equals a new number.
            self.records.iter_mut().for_each(|r| r.stamp = 0);
            self.search = 1;
        }
        Ok(())
    }

    /// Cells per page.
    #[inline(always)]
    fn page_len(&self) -> usize {
        1 << (self.shift[0] + self.shift[1] + self.shift[2])
    }

    /// The record slot of the cell at padded coordinates `q`, its page allocated (fallibly) on
    /// first touch.
    #[inline(always)]
    pub fn slot(&mut self, q: [u32; 3]) -> Result<usize> {
        let s = self.shift;
        let tile = ((q[0] >> s[0]) as usize * self.tiles[1] + (q[1] >> s[1]) as usize)
            * self.tiles[2]
            + (q[2] >> s[2]) as usize;
        let chunk = self.directory[tile >> CHUNK_BITS];
        let mut page = if chunk == NO_PAGE {
            NO_PAGE
        } else {
            self.table[chunk as usize + (tile & (CHUNK - 1))]
        };
        if page == NO_PAGE {
            page = self.new_page(tile, q)?;
        }
        let m = s.map(|b| (1u32 << b) - 1);
        let local = ((q[0] & m[0]) << (s[1] + s[2])) | ((q[1] & m[1]) << s[2]) | (q[2] & m[2]);
        let slot = ((page as usize) << (s[0] + s[1] + s[2])) | local as usize;
        self.touch(slot);
        Ok(slot)
    }

    /// Makes the record in `slot` this search's: unreached if an earlier search wrote it.
    #[inline(always)]
    fn touch(&mut self, slot: usize) {
        let r = &mut self.records[slot];
        if r.stamp != self.search {
            *r = Record {
                stamp: self.search,
                ..FRESH
            };
        }
    }

    /// Allocates the page of `tile` (holding `q`), and its chunk of the table if need be: every
    /// buffer grows by `try_reserve` before anything changes, so a failed allocation is
    /// `OutOfMemory` and leaves the store consistent.
    #[cold]
    fn new_page(&mut self, tile: usize, q: [u32; 3]) -> Result<u32> {
        let s = self.shift;
        let mut chunk = self.directory[tile >> CHUNK_BITS];
        if chunk == NO_PAGE {
            memory::reserve("search pages", &mut self.table, CHUNK)?;
            chunk = self.table.len() as u32;
            self.directory[tile >> CHUNK_BITS] = chunk;
            self.table.resize(self.table.len() + CHUNK, NO_PAGE);
        }
        let cells = self.page_len();
        memory::reserve("search nodes", &mut self.records, cells)?;
        memory::reserve("search pages", &mut self.origin, 1)?;
        let page = self.origin.len() as u32;
        self.table[chunk as usize + (tile & (CHUNK - 1))] = page;
        self.origin
            .push(std::array::from_fn(|k| q[k] >> s[k] << s[k]));
        self.records.resize(self.records.len() + cells, FRESH);
        Ok(page)
    }

    /// Padded coordinates of the cell in `slot`.
    #[inline(always)]
    pub fn coords(&self, slot: usize) -> [u32; 3] {
        let s = self.shift;
        let o = self.origin[slot >> (s[0] + s[1] + s[2])];
        let local = slot as u32;
        [
            o[0] | (local >> (s[1] + s[2])) & ((1 << s[0]) - 1),
            o[1] | (local >> s[2]) & ((1 << s[1]) - 1),
            o[2] | local & ((1 << s[2]) - 1),
        ]
    }

    /// Log2 of the page's side along each axis.
    #[inline(always)]
    pub fn shift(&self) -> [u32; 3] {
        self.shift
    }

    /// g of the node in `slot`, negative zero or below once closed (a slot of a page already
    /// allocated, from `slot` or found next to one inside its page).
    #[inline(always)]
    pub fn g(&mut self, slot: usize) -> &mut f64 {
        self.touch(slot);
        &mut self.records[slot].g
    }

    #[inline(always)]
    pub fn parent(&mut self, slot: usize) -> &mut u8 {
        &mut self.records[slot].parent
    }

    /// The slot of the parent of the node in `slot`, for searches that set it.
    #[inline(always)]
    pub fn link(&mut self, slot: usize) -> &mut u32 {
        &mut self.records[slot].link
    }

    /// Closes the node in `slot`, returning its g, or None when it was closed already.
    #[inline(always)]
    pub fn close(&mut self, slot: usize) -> Option<f64> {
        let g = &mut self.records[slot].g;
        let bits = g.to_bits();
        if bits & SIGN != 0 {
            return None;
        }
        *g = f64::from_bits(bits | SIGN);
        Some(f64::from_bits(bits))
    }

    /// The g of a closed or open node (its sign cleared).
    #[inline]
    pub fn cost(&self, slot: usize) -> f64 {
        self.records[slot].g.abs()
    }

    pub fn bytes(&self) -> usize {
        self.records.capacity() * std::mem::size_of::<Record>()
            + self.origin.capacity() * std::mem::size_of::<[u32; 3]>()
            + (self.directory.capacity() + self.table.capacity()) * std::mem::size_of::<u32>()
    }

    /// Frees the pages and the table's chunks (keeping the directory) when everything held
    /// exceeds `cap` bytes.
    fn trim(&mut self, cap: usize) {
        if self.bytes() > cap {
            self.directory.fill(NO_PAGE);
            *self = Self {
                shape: self.shape,
                shift: self.shift,
                tiles: self.tiles,
                directory: std::mem::take(&mut self.directory),
                search: self.search,
                ..Self::default()
            };
        }
    }
}

/// Reusable search memory: node pages and the open list.
#[derive(Debug, Default)]
pub struct Workspace {
    pub(crate) nodes: PagedNodes,
    pub(crate) open: OpenList<OpenEntry>,
    /// JPS+'s records (`jps_plus.rs`).
    pub(crate) plus: super::jps_plus::PlusNodes,
}

impl Workspace {
    /// Prepares for a search on `grid` in constant time (the records are stamped).
    pub(crate) fn prepare(
        &mut self,
        grid: &OccupancyGrid,
    ) -> Result<(&mut PagedNodes, &mut OpenList<OpenEntry>)> {
        self.nodes.reset(grid.padded_dims())?;
        Ok((&mut self.nodes, &mut self.open))
    }

    /// `prepare` for a search that records parent links (`PagedNodes::link`); every record has
    /// room for one, so this is `prepare` by the name the searches that use links call.
    pub(crate) fn prepare_linked(
        &mut self,
        grid: &OccupancyGrid,
    ) -> Result<(&mut PagedNodes, &mut OpenList<OpenEntry>)> {
        self.prepare(grid)
    }

    /// Bytes of search memory held: node pages, page table and open list.
    pub(crate) fn bytes(&self) -> usize {
        self.nodes.bytes() + self.open.capacity_bytes() + self.plus.bytes()
    }

    /// Drops the node pages and the open list's storage beyond `cap` bytes each.
    fn trim(&mut self, cap: usize) {
        self.nodes.trim(cap);
        if self.open.capacity_bytes() > cap {
            self.open = OpenList::default();
        }
    }
}

/// Search memory kept with a grid so that repeated and parallel queries reuse it. Bounded: it
/// keeps at most one workspace per thread of the parallel pool, and after each query a
/// workspace keeps its node pages and its open list only while each holds at most 64 MiB or, on
/// a larger grid, as many bytes as the grid has cells; beyond that they are freed. Dropped with
/// the grid. A workspace whose query ran out of memory is dropped, not kept: what it holds is
/// freed before the error reaches the caller, who can then go on.
#[derive(Debug, Default)]
pub struct WorkspacePool {
    free: Mutex<Vec<Workspace>>,
}

/// The memory a workspace may keep between queries on any grid (a 2048^2 search fits).
const MIN_KEPT: usize = 64 << 20;

impl WorkspacePool {
    /// Runs `f` with a workspace from the pool on `grid`, returning it afterwards (trimmed;
    /// dropped if `f` ran out of memory).
    pub fn with<R>(
        &self,
        grid: &OccupancyGrid,
        f: impl FnOnce(&mut Workspace) -> Result<R>,
    ) -> Result<R> {
        let mut ws = self
            .free
            .lock()
            .map(|mut v| v.pop())
            .unwrap_or_default()
            .unwrap_or_default();
        let r = f(&mut ws);
        if matches!(r, Err(CoreError::OutOfMemory(_))) {
            return r;
        }
        ws.trim(grid.cells().len().max(MIN_KEPT));
        if let Ok(mut v) = self.free.lock() {
            if v.len() < threads() && v.try_reserve(1).is_ok() {
                v.push(ws);
            }
        }
        r
    }

    /// Bytes held by the kept workspaces.
    pub fn bytes(&self) -> usize {
        self.free
            .lock()
            .map(|v| v.iter().map(Workspace::bytes).sum())
            .unwrap_or(0)
    }
}

/// The threads that may hold a workspace at once: the cores (the size of rayon's default pool),
/// read without starting that pool, so that a single query never spawns threads.
fn threads() -> usize {
    static THREADS: OnceLock<usize> = OnceLock::new();
    *THREADS.get_or_init(|| {
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.parse().ok())
            .filter(|&n: &usize| n > 0)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pages_round_trip_coordinates() {
        for padded in [[35, 19, 1], [10, 11, 12]] {
            let mut nodes = PagedNodes::default();
            nodes.reset(padded).unwrap();
            for x in 0..padded[0] as u32 {
                for y in 0..padded[1] as u32 {
                    for z in 0..padded[2] as u32 {
                        let slot = nodes.slot([x, y, z]).unwrap();
                        assert_eq!(nodes.coords(slot), [x, y, z]);
                        assert_eq!(*nodes.g(slot), UNREACHED);
                    }
                }
            }
            let cells: usize = padded.iter().product();
            assert!(nodes.records.len() >= cells && nodes.records.len() < 8 * cells);
        }
    }

    #[test]
    fn a_reset_makes_every_record_unreached_and_keeps_links() {
        let mut nodes = PagedNodes::default();
        nodes.reset([40, 40, 1]).unwrap();
        let cells: Vec<[u32; 3]> = (0..40).map(|i| [i, (i * 7) % 40, 0]).collect();
        for (i, &q) in cells.iter().enumerate() {
            let slot = nodes.slot(q).unwrap();
            *nodes.g(slot) = i as f64;
            *nodes.parent(slot) = 3;
            *nodes.link(slot) = i as u32;
            nodes.close(slot);
        }
        for (i, &q) in cells.iter().enumerate() {
            let slot = nodes.slot(q).unwrap();
            assert_eq!((nodes.cost(slot), *nodes.link(slot)), (i as f64, i as u32));
        }
        let pages = nodes.origin.len();
        nodes.reset([40, 40, 1]).unwrap();
        for &q in &cells {
            let slot = nodes.slot(q).unwrap();
            assert_eq!(
                (*nodes.g(slot), *nodes.parent(slot)),
                (UNREACHED, NO_PARENT)
            );
        }
        // The pages stay mapped: the same cells need no new page.
        assert_eq!(nodes.origin.len(), pages);
        nodes.search = u16::MAX;
        nodes.reset([40, 40, 1]).unwrap();
        let slot = nodes.slot(cells[0]).unwrap();
        assert_eq!(*nodes.g(slot), UNREACHED);
    }

    #[test]
    fn the_pool_is_bounded_and_trimmed() {
        let grid = OccupancyGrid::empty(&[9000, 9000]).unwrap();
        let pool = WorkspacePool::default();
        pool.with(&grid, |ws| {
            let (nodes, _) = ws.prepare(&grid).unwrap();
            for x in 1..9000 {
                for y in (1..9000).step_by(16) {
                    nodes.slot([x, y, 0]).unwrap();
                }
            }
            assert!(ws.bytes() > grid.cells().len());
            Ok(())
        })
        .unwrap();
        assert!(pool.bytes() <= grid.cells().len().max(MIN_KEPT) + (9002usize / 16 + 1).pow(2) * 8);
        for _ in 0..10 {
            pool.with(&grid, |_| Ok(())).unwrap();
        }
        assert!(pool.free.lock().unwrap().len() <= threads());
    }
}
