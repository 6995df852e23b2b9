//! Fallible allocation of the core's large buffers: a failed allocation is
//! `CoreError::OutOfMemory` naming what was being allocated and its size, never an abort.
use crate::error::{Allocation, CoreError, Result};

/// The error for `n` items of `T` named `what` that could not be allocated.
/// Allocates nothing itself (see `Allocation`).
pub fn out_of_memory<T>(what: &'static str, n: usize) -> CoreError {
    CoreError::OutOfMemory(Allocation {
        what,
        items: n,
        item_bytes: std::mem::size_of::<T>(),
    })
}

/// An empty vector with room for `n` items.
pub fn with_capacity<T>(what: &'static str, n: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| out_of_memory::<T>(what, n))?;
    Ok(v)
}

/// `vec![value; n]`, fallibly.
pub fn filled<T: Clone>(what: &'static str, n: usize, value: T) -> Result<Vec<T>> {
    let mut v = with_capacity(what, n)?;
    v.resize(n, value);
    Ok(v)
}

/// The items of `items` (at most `n` of them, the usual exact length) collected into a vector
/// allocated once, fallibly.
pub fn collect<T>(
    what: &'static str,
    n: usize,
    items: impl IntoIterator<Item = T>,
) -> Result<Vec<T>> {
    let mut v = with_capacity(what, n)?;
    v.extend(items.into_iter().take(n));
    Ok(v)
}

/// Makes room for `additional` more items in `v`, fallibly (growth beyond what was reserved).
pub fn reserve<T>(what: &'static str, v: &mut Vec<T>, additional: usize) -> Result<()> {
    v.try_reserve(additional)
        .map_err(|_| out_of_memory::<T>(what, v.len().saturating_add(additional)))
}

/// `v.push(item)`, fallibly: growth (amortised doubling, as `push` grows) by `try_reserve`.
#[inline(always)]
pub fn push<T>(what: &'static str, v: &mut Vec<T>, item: T) -> Result<()> {
    if v.len() == v.capacity() {
        reserve(what, v, 1)?;
    }
    v.push(item);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_name_the_buffer_and_its_size() {
        assert_eq!(filled("grid", 3, 1u8).unwrap(), vec![1, 1, 1]);
        let e = with_capacity::<u64>("search nodes", usize::MAX / 4).unwrap_err();
        assert!(
            matches!(&e, CoreError::OutOfMemory(m) if m.to_string().starts_with("search nodes:"))
        );
        let e = with_capacity::<u8>("grid", isize::MAX as usize).unwrap_err();
        assert!(
            e.to_string().contains(&format!("{} bytes", isize::MAX)),
            "{e}"
        );
        assert_eq!(
            collect("flags", 2, [true, false, true]).unwrap(),
            [true, false]
        );
        let mut v = vec![0u8];
        assert!(reserve("open list", &mut v, usize::MAX).is_err());
        push("path", &mut v, 7).unwrap();
        assert_eq!(v, [0, 7]);
    }
}
