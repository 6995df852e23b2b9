//! Search state that repeated queries reuse without paying for the whole grid each time: dense
//! records with generation stamps for 2D grids, and bricks allocated on first touch for 3D
//! grids, so a query on a 500^3 grid pays for the region it explores, not for 125 million
//! voxels, and a short query on a large voxel map does not first initialise a record per voxel.
use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::interrupt::STRIDE;
use crate::memory;
use std::sync::Mutex;

use super::astar::OpenEntry;
use super::open_list::OpenList;

const NO_PAGE: u32 = u32::MAX;
pub(crate) const NO_PARENT: u8 = u8::MAX;

/// Per-cell search record.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Node {
    pub g: f64,
    stamp: u32,
    pub parent: u8,
    pub closed: bool,
}

const FRESH: Node = Node {
    g: f64::INFINITY,
    stamp: 0,
    parent: NO_PARENT,
    closed: false,
};

/// Where a search keeps its node records.
pub(crate) trait NodeStore {
    /// The record of the cell at storage index `idx` (padded coordinates `q`).
    fn node(&mut self, idx: usize, q: [u32; 3]) -> &mut Node;
    fn bytes(&self) -> usize;
    /// Room, allocated fallibly, for the records the next `STRIDE` expansions may add.
    fn reserve(&mut self) -> Result<()> {
        Ok(())
    }
}

/// One record per cell, invalidated in O(1) between searches by a generation stamp.
#[derive(Debug, Default)]
pub(crate) struct DenseNodes {
    stamp: u32,
    nodes: Vec<Node>,
}

impl DenseNodes {
    fn reset(&mut self, cells: usize) -> Result<()> {
        if self.nodes.len() != cells {
            // The old records go first, so that the peak is one store, not two.
            self.nodes = Vec::new();
            self.nodes = memory::filled("search nodes", cells, FRESH)?;
            self.stamp = 0;
        }
        if self.stamp == u32::MAX {
            self.nodes.fill(FRESH);
            self.stamp = 0;
        }
        self.stamp += 1;
        Ok(())
    }
}

impl NodeStore for DenseNodes {
    #[inline(always)]
    fn node(&mut self, idx: usize, _q: [u32; 3]) -> &mut Node {
        let stamp = self.stamp;
        let n = &mut self.nodes[idx];
        if n.stamp != stamp {
            *n = Node { stamp, ..FRESH };
        }
        n
    }

    fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>()
    }
}

/// Records in bricks (8x8x8 cells) allocated on first touch, so that memory follows the
/// explored region; only the touched bricks are cleared between searches.
#[derive(Debug, Default)]
pub(crate) struct BrickNodes {
    shape: [usize; 3],
    bricks: [usize; 3],
    pages: Vec<u32>,
    touched: Vec<u32>,
    nodes: Vec<Node>,
}

const SHIFT: u32 = 3;
const BRICK: usize = 1 << (3 * SHIFT);

impl BrickNodes {
    fn reset(&mut self, padded: [usize; 3]) -> Result<()> {
        if self.shape != padded || self.pages.is_empty() {
            self.shape = padded;
            self.bricks = padded.map(|n| (n >> SHIFT) + 1);
            // Empty pages after a failed allocation make the next reset try again.
            self.pages = Vec::new();
            self.pages = memory::filled("search bricks", self.bricks.iter().product(), NO_PAGE)?;
            self.touched.clear();
        }
        for &b in &self.touched {
            self.pages[b as usize] = NO_PAGE;
        }
        self.touched.clear();
        self.nodes.clear();
        Ok(())
    }
}

impl NodeStore for BrickNodes {
    #[inline(always)]
    fn node(&mut self, _idx: usize, q: [u32; 3]) -> &mut Node {
        let brick = ((q[0] >> SHIFT) as usize * self.bricks[1] + (q[1] >> SHIFT) as usize)
            * self.bricks[2]
            + (q[2] >> SHIFT) as usize;
        let mut page = self.pages[brick];
        if page == NO_PAGE {
            page = (self.nodes.len() / BRICK) as u32;
            self.nodes.resize(self.nodes.len() + BRICK, FRESH);
            self.pages[brick] = page;
            self.touched.push(brick as u32);
        }
        let m = (1 << SHIFT) - 1;
        let offset = (((q[0] & m) << (2 * SHIFT)) | ((q[1] & m) << SHIFT) | (q[2] & m)) as usize;
        &mut self.nodes[page as usize * BRICK + offset]
    }

    fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>() + self.pages.len() * 4
    }

    /// An expansion touches at most 8 bricks; the room kept grows with the store up to the
    /// bricks of `STRIDE` such expansions, so the infallible growth in `node` is rare and small.
    fn reserve(&mut self) -> Result<()> {
        let room = self
            .nodes
            .len()
            .clamp(64 * BRICK, 8 * STRIDE as usize * BRICK);
        memory::reserve("search bricks", &mut self.nodes, room)
    }
}

/// Reusable search memory: node records and the open list.
#[derive(Debug, Default)]
pub struct Workspace {
    dense: DenseNodes,
    bricks: BrickNodes,
    pub(crate) open: OpenList<OpenEntry>,
}

/// The node store a search on `grid` uses, reset for a new query.
pub(crate) enum Store<'a> {
    Dense(&'a mut DenseNodes),
    Bricks(&'a mut BrickNodes),
}

impl Workspace {
    /// Prepares for a search on `grid`, clearing only what the previous search touched.
    pub(crate) fn prepare(
        &mut self,
        grid: &OccupancyGrid,
    ) -> Result<(Store<'_>, &mut OpenList<OpenEntry>)> {
        let padded = grid.padded_dims();
        let cells: usize = padded.iter().product();
        let store = if grid.ndim() == 2 {
            self.dense.reset(cells)?;
            Store::Dense(&mut self.dense)
        } else {
            self.bricks.reset(padded)?;
            Store::Bricks(&mut self.bricks)
        };
        Ok((store, &mut self.open))
    }
}

/// Workspaces kept with a grid so that repeated and parallel queries reuse their memory.
#[derive(Debug, Default)]
pub struct WorkspacePool {
    free: Mutex<Vec<Workspace>>,
}

impl WorkspacePool {
    /// Runs `f` with a workspace from the pool, returning it afterwards.
    pub fn with<R>(&self, f: impl FnOnce(&mut Workspace) -> R) -> R {
        let mut ws = self
            .free
            .lock()
            .map(|mut v| v.pop())
            .unwrap_or_default()
            .unwrap_or_default();
        let r = f(&mut ws);
        if let Ok(mut v) = self.free.lock() {
            v.push(ws);
        }
        r
    }
}
