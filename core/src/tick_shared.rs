//! Quantities that several plugins derive from the same tick's observation, shared
//! through the observation instead of computed once per plugin.
//!
//! The ZMP and capture-point indicators both need the ground frame, the soles in it
//! and the support polygon of the tick. [`TickShared::with`] computes such a value
//! for the first plugin that asks and lends it to every later plugin of the tick
//! that asks with an equal key (the arguments, besides the observation, the value
//! depends on: a plugin's config, the sole poses it read). The [`crate::Pipeline`]
//! owns the store: it starts a new generation at every tick and again after the
//! sensors stage (the sensors write the attitude estimate that such values read), so
//! a value never outlives the observation it was derived from. An observation built
//! by hand (a unit test, a tool) has a store that shares nothing: every call
//! computes afresh, so a caller that changes the observation between calls can never
//! read a stale value.
//!
//! Allocation: a slot is allocated the first time a kind of value is asked for in a
//! run and reused (overwritten in place) at every later tick, so steady-state ticks
//! do not allocate.

use std::any::{Any, TypeId};
use std::cell::RefCell;
use std::fmt;

/// One shared value: its kind (`TypeId` of `(K, V)`), the generation it was
/// computed in, and the `(key, value)` pair.
struct Slot {
    kind: TypeId,
    generation: u64,
    value: Box<dyn Any + Send>,
}

/// The per-tick store of shared derived quantities (see the module docs). Lives in
/// [`crate::Observation::shared`].
pub struct TickShared {
    /// Whether values are kept at all (only in a pipeline's observation).
    enabled: bool,
    /// The current generation (advanced by the pipeline).
    generation: u64,
    slots: RefCell<Vec<Slot>>,
}

impl TickShared {
    /// A store that shares values within a generation (what the pipeline uses).
    pub fn sharing() -> Self {
        Self {
            enabled: true,
            generation: 1,
            slots: RefCell::new(Vec::new()),
        }
    }

    /// Whether this store keeps values (false for a default store: every
    /// [`TickShared::with`] computes afresh).
    pub fn is_sharing(&self) -> bool {
        self.enabled
    }

    /// Starts a new generation: every value kept so far is stale. Called by the
    /// pipeline whenever the observation's inputs to shared values change.
    pub fn next_generation(&mut self) {
        self.generation = self.generation.wrapping_add(1);
    }

    /// Calls `f` with the value of kind `V` for `key` in this generation: the one a
    /// previous call of the generation computed with an equal key, else
    /// `compute()` (kept for the rest of the generation when the store is sharing).
    ///
    /// `compute` must be a function of the observation and `key` alone; that is what
    /// makes lending one plugin's result to another exact. A nested call (from
    /// `compute` or `f`) computes afresh rather than sharing.
    pub fn with<K, V, R>(&self, key: &K, compute: impl FnOnce() -> V, f: impl FnOnce(&V) -> R) -> R
    where
        K: PartialEq + Clone + Send + 'static,
        V: Send + 'static,
    {
        if !self.enabled {
            return f(&compute());
        }
        let Ok(mut slots) = self.slots.try_borrow_mut() else {
            return f(&compute());
        };
        let kind = TypeId::of::<(K, V)>();
        let generation = self.generation;
        // One scan: this generation's value for `key`, else a stale slot of the kind
        // to overwrite (no allocation), else a new slot.
        let mut stale = None;
        for (i, s) in slots.iter().enumerate() {
            if s.kind != kind {
                continue;
            }
            if s.generation != generation {
                stale = stale.or(Some(i));
            } else if let Some((k, v)) = s.value.downcast_ref::<(K, V)>()
                && k == key
            {
                return f(v);
            }
        }
        let value = (key.clone(), compute());
        let i = match stale {
            Some(i) => {
                *slots[i]
                    .value
                    .downcast_mut::<(K, V)>()
                    .expect("kind checked") = value;
                slots[i].generation = generation;
                i
            }
            None => {
                slots.push(Slot {
                    kind,
                    generation,
                    value: Box::new(value),
                });
                slots.len() - 1
            }
        };
        let (_, v) = slots[i]
            .value
            .downcast_ref::<(K, V)>()
            .expect("kind checked");
        f(v)
    }
}

impl Default for TickShared {
    /// A store that shares nothing (see [`TickShared::with`]).
    fn default() -> Self {
        Self {
            enabled: false,
            generation: 0,
            slots: RefCell::new(Vec::new()),
        }
    }
}

impl Clone for TickShared {
    /// An empty store of the same kind: values are never shared between observations.
    fn clone(&self) -> Self {
        Self {
            enabled: self.enabled,
            generation: self.generation,
            slots: RefCell::new(Vec::new()),
        }
    }
}

impl fmt::Debug for TickShared {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("TickShared")
            .field("sharing", &self.enabled)
            .field("generation", &self.generation)
            .field("slots", &self.slots.try_borrow().map_or(0, |s| s.len()))
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// Within a generation an equal key is computed once, an unequal key again, a
    /// new generation computes again; a default store computes at every call.
    #[test]
    fn shares_within_a_generation_only() {
        let calls = Cell::new(0);
        let compute = |x: u32| {
            calls.set(calls.get() + 1);
            x * 10
        };
        let mut s = TickShared::sharing();
        assert_eq!(s.with(&1u32, || compute(1), |v| *v), 10);
        assert_eq!(s.with(&1u32, || compute(1), |v| *v), 10);
        assert_eq!(calls.get(), 1);
        assert_eq!(s.with(&2u32, || compute(2), |v| *v), 20);
        assert_eq!(calls.get(), 2);
        s.next_generation();
        assert_eq!(s.with(&1u32, || compute(1), |v| *v), 10);
        assert_eq!(calls.get(), 3);
        // A stale slot is overwritten, not added to.
        assert_eq!(s.slots.borrow().len(), 2);

        let d = TickShared::default();
        assert!(!d.is_sharing());
        d.with(&1u32, || compute(1), |_| ());
        d.with(&1u32, || compute(1), |_| ());
        assert_eq!(calls.get(), 5);
    }

    /// Values of different kinds with equal keys do not mix, and a clone shares
    /// nothing with its original.
    #[test]
    fn kinds_are_separate_and_clones_empty() {
        let s = TickShared::sharing();
        assert_eq!(s.with(&7u32, || 1.5f64, |v| *v), 1.5);
        assert_eq!(s.with(&7u32, || "x".to_string(), |v| v.clone()), "x");
        assert_eq!(s.with(&7u32, || 2.5f64, |v| *v), 1.5);
        let c = s.clone();
        assert!(c.is_sharing());
        assert_eq!(c.with(&7u32, || 2.5f64, |v| *v), 2.5);
    }

    /// A call nested in `compute` computes afresh instead of panicking on the
    /// borrowed store.
    #[test]
    fn nested_calls_compute_afresh() {
        let s = TickShared::sharing();
        let v = s.with(&1u8, || s.with(&2u8, || 3i64, |v| *v) + 1, |v| *v);
        assert_eq!(v, 4);
    }
}
