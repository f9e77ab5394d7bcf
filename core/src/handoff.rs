//! A wait-free single-producer / single-consumer hand-off of the latest value.
//!
//! Used where one side must never wait for the other: an inference worker
//! publishing a neural stage's result to the tick, a simulator publishing the
//! contact state to a sensor model, a driver thread publishing device samples.
//! It is a triple buffer: the producer always has a slot to write, the consumer
//! always has a slot to read, and one atomic swap passes a slot between them.
//! Neither side allocates, locks or spins after [`handoff`] returns.

use crate::time::Time;
use std::cell::UnsafeCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

const INDEX_MASK: u8 = 0b011;
const FRESH: u8 = 0b100;

/// A value with the time it was produced.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Stamped<T> {
    /// When the producer published it.
    pub stamp: Time,
    /// The value.
    pub value: T,
}

struct Shared<T> {
    slots: [UnsafeCell<Stamped<T>>; 3],
    /// Index of the middle slot (neither side's), plus `FRESH` if it holds an unread value.
    middle: AtomicU8,
}

// SAFETY: each slot is accessed by at most one side at a time: the producer owns
// `write` exclusively, the consumer owns `read` exclusively, and the middle slot
// is only touched after an atomic swap hands it over with acquire/release ordering.
unsafe impl<T: Send> Sync for Shared<T> {}

/// The producing end. Exactly one exists per hand-off; it is `Send` but not `Clone`.
pub struct Publisher<T> {
    shared: Arc<Shared<T>>,
    write: u8,
}

/// The consuming end. Exactly one exists per hand-off.
pub struct Subscriber<T> {
    shared: Arc<Shared<T>>,
    read: u8,
    ever_received: bool,
}

/// The latest value as seen by the consumer.
#[derive(Debug)]
pub struct Latest<'a, T> {
    /// The value and its stamp.
    pub item: &'a Stamped<T>,
    /// Whether it was published since the previous `latest` call.
    pub fresh: bool,
    /// `now - stamp`.
    pub age: Time,
    /// Whether the producer has ever published (otherwise `item` is the initial value).
    pub ever_received: bool,
}

/// Create a hand-off whose three slots start as clones of `initial`.
/// Allocates once, here; publishing and reading never allocate.
pub fn handoff<T: Clone + Send>(initial: T) -> (Publisher<T>, Subscriber<T>) {
    let slot = || {
        UnsafeCell::new(Stamped {
            stamp: Time::ZERO,
            value: initial.clone(),
        })
    };
    let shared = Arc::new(Shared {
        slots: [slot(), slot(), slot()],
        middle: AtomicU8::new(1),
    });
    (
        Publisher {
            shared: Arc::clone(&shared),
            write: 0,
        },
        Subscriber {
            shared,
            read: 2,
            ever_received: false,
        },
    )
}

impl<T> std::fmt::Debug for Publisher<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Publisher<{}>", std::any::type_name::<T>())
    }
}

impl<T> std::fmt::Debug for Subscriber<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Subscriber<{}>", std::any::type_name::<T>())
    }
}

impl<T: Send> Publisher<T> {
    /// Fill the write slot in place with `fill` and publish it stamped `stamp`.
    /// The slot holds an older value (not necessarily the last published one): overwrite
    /// every field. Wait-free and real-time safe as long as `fill` is.
    pub fn publish_with(&mut self, stamp: Time, fill: impl FnOnce(&mut T)) {
        // SAFETY: `write` is owned exclusively by the producer (see `Shared`).
        let slot = unsafe { &mut *self.shared.slots[self.write as usize].get() };
        slot.stamp = stamp;
        fill(&mut slot.value);
        let previous = self
            .shared
            .middle
            .swap(self.write | FRESH, Ordering::AcqRel);
        self.write = previous & INDEX_MASK;
    }

    /// Publish a value by moving it in (drops the slot's old value).
    pub fn publish(&mut self, stamp: Time, value: T) {
        self.publish_with(stamp, |slot| *slot = value);
    }
}

impl<T: Send> Subscriber<T> {
    /// The newest published value, with its age at `now`. Wait-free and real-time safe.
    pub fn latest(&mut self, now: Time) -> Latest<'_, T> {
        let fresh = self.shared.middle.load(Ordering::Relaxed) & FRESH != 0;
        if fresh {
            let previous = self.shared.middle.swap(self.read, Ordering::AcqRel);
            self.read = previous & INDEX_MASK;
            self.ever_received = true;
        }
        // SAFETY: `read` is owned exclusively by the consumer (see `Shared`).
        let item = unsafe { &*self.shared.slots[self.read as usize].get() };
        Latest {
            item,
            fresh,
            age: now.saturating_sub(item.stamp),
            ever_received: self.ever_received,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latest_value_wins_and_freshness_is_reported() {
        let (mut tx, mut rx) = handoff(0_u32);
        assert!(!rx.latest(Time::ZERO).ever_received);
        tx.publish(Time::from_millis(1), 1);
        tx.publish(Time::from_millis(2), 2);
        let l = rx.latest(Time::from_millis(5));
        assert!(l.fresh && l.ever_received);
        assert_eq!(l.item.value, 2);
        assert_eq!(l.age, Time::from_millis(3));
        let l = rx.latest(Time::from_millis(6));
        assert!(!l.fresh);
        assert_eq!(l.item.value, 2);
    }

    #[test]
    fn threads_see_monotonic_values() {
        let (mut tx, mut rx) = handoff([0_u64; 8]);
        let producer = std::thread::spawn(move || {
            for i in 1..=20_000_u64 {
                tx.publish_with(Time::from_nanos(i), |v| v.fill(i));
            }
        });
        let mut last = 0;
        while last < 20_000 {
            let l = rx.latest(Time::ZERO);
            let v = l.item.value;
            // A torn read would mix two publications inside one slot.
            assert!(v.iter().all(|&x| x == v[0]), "torn read: {v:?}");
            assert!(v[0] >= last, "went backwards: {} after {last}", v[0]);
            last = v[0];
            if producer.is_finished() && !l.fresh {
                break;
            }
        }
        producer.join().unwrap();
        assert_eq!(rx.latest(Time::ZERO).item.value[0], 20_000);
    }
}
