//! Transport delay of the wire-temperature input, exact for any step sequence.
//!
//! The input is piecewise constant: it can only change at the start of an `advance` call.
//! Each change at time t_i is stored as (t_i + D, value) and becomes the delayed value at
//! exactly that time. Unchanged inputs store nothing, so memory depends on the number of
//! changes in one delay window, not on the step sizes.
//!
//! The ring buffer has [`DELAY_CAPACITY`] = N slots, allocated at construction; stepping
//! never allocates. The line is exact as long as no window of length D holds more than N
//! changes. If a change arrives while all N slots are pending, one pending entry is dropped:
//! the one (never the next due, never the newest) whose removal leaves the smallest gap
//! between its neighbours. Its value is skipped and the value before it lasts until the entry
//! after it. Among the N + 1 times in one window some two adjacent gaps sum to at most
//! D / ⌊N/2⌋, and a gap made by merging is only widened while it stays below that, so every
//! such gap is at most [`max_jitter`]`(D)` = D / ⌊N/2⌋ (195 µs at D = 0.4 s). Hence the
//! delayed value at time t is always the input applied at some time in
//! [t − D − D/⌊N/2⌋, t − D]: never early, at most that much late, and the newest input is
//! never lost.

use std::fmt;

/// Number of pending input changes the delay line holds without merging.
pub const DELAY_CAPACITY: usize = 4096;

/// Largest lateness (s) of the delayed value once the line has had to merge, for delay `delay`
/// (s): D / ⌊N/2⌋. Zero lateness while fewer than N changes fall in one window.
pub fn max_jitter(delay: f64) -> f64 {
    delay / (DELAY_CAPACITY / 2) as f64
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Entry {
    /// time at which the value becomes the delayed input, s
    pub due: f64,
    /// temperature, °C
    pub value: f64,
}

/// Fixed-capacity FIFO of pending input changes.
#[derive(Clone, PartialEq)]
pub(crate) struct DelayLine {
    buf: Box<[Entry]>,
    head: usize,
    len: usize,
    /// delayed value in force now, °C
    current: f64,
    /// latest input value seen (pending or applied), °C
    last_input: f64,
    /// number of merges so far (diagnostic)
    merges: u64,
}

impl fmt::Debug for DelayLine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("DelayLine")
            .field("pending", &self.len)
            .field("current", &self.current)
            .field("last_input", &self.last_input)
            .field("merges", &self.merges)
            .finish()
    }
}

impl DelayLine {
    /// A line that has held `value` forever.
    pub fn new(value: f64) -> DelayLine {
        DelayLine {
            buf: vec![
                Entry {
                    due: 0.0,
                    value: 0.0
                };
                DELAY_CAPACITY
            ]
            .into_boxed_slice(),
            head: 0,
            len: 0,
            current: value,
            last_input: value,
            merges: 0,
        }
    }

    /// Rebuilds a line from its parts (used by snapshot loading, which checks them first).
    pub fn from_parts(
        current: f64,
        last_input: f64,
        merges: u64,
        pending: &[Entry],
    ) -> Option<DelayLine> {
        if pending.len() > DELAY_CAPACITY {
            return None;
        }
        let mut line = DelayLine::new(current);
        line.last_input = last_input;
        line.merges = merges;
        line.buf[..pending.len()].copy_from_slice(pending);
        line.len = pending.len();
        Some(line)
    }

    fn slot(&self, i: usize) -> usize {
        (self.head + i) % DELAY_CAPACITY
    }

    /// i-th pending entry (0 = next due).
    pub fn get(&self, i: usize) -> Entry {
        self.buf[self.slot(i)]
    }

    /// Number of pending entries.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn current(&self) -> f64 {
        self.current
    }

    pub fn last_input(&self) -> f64 {
        self.last_input
    }

    pub fn merges(&self) -> u64 {
        self.merges
    }

    /// Registers the input `value` applied from time `now`; it becomes due at `now + delay`.
    /// `now` must not decrease between calls.
    pub fn push(&mut self, now: f64, delay: f64, value: f64) {
        if value == self.last_input {
            return;
        }
        self.last_input = value;
        let due = now + delay;
        if self.len == DELAY_CAPACITY {
            self.merge_closest(due);
        }
        let s = self.slot(self.len);
        self.buf[s] = Entry { due, value };
        self.len += 1;
    }

    /// Frees one slot: drops the entry i (0 < i < len) that minimises the gap between its
    /// neighbours, counting the new entry (due at `due`) as the last element.
    fn merge_closest(&mut self, due: f64) {
        let mut best = 1;
        let mut best_gap = f64::INFINITY;
        for i in 1..self.len {
            let next = if i + 1 < self.len {
                self.get(i + 1).due
            } else {
                due
            };
            let gap = next - self.get(i - 1).due;
            if gap < best_gap {
                best_gap = gap;
                best = i;
            }
        }
        for i in best..self.len - 1 {
            let (to, from) = (self.slot(i), self.slot(i + 1));
            self.buf[to] = self.buf[from];
        }
        self.len -= 1;
        self.merges += 1;
    }

    /// Due time of the next pending change, if any.
    pub fn next_due(&self) -> Option<f64> {
        if self.len > 0 {
            Some(self.buf[self.head].due)
        } else {
            None
        }
    }

    /// Applies the next change if it is due at or before `now`; returns its value.
    pub fn pop_due(&mut self, now: f64) -> Option<f64> {
        match self.next_due() {
            Some(due) if due <= now => {
                let value = self.buf[self.head].value;
                self.head = (self.head + 1) % DELAY_CAPACITY;
                self.len -= 1;
                self.current = value;
                Some(value)
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unchanged_inputs_take_no_room_and_values_come_out_on_time() {
        let mut d = DelayLine::new(20.0);
        for k in 0..10_000 {
            d.push(k as f64 * 1e-3, 0.4, 20.0);
        }
        assert_eq!(d.len(), 0);
        d.push(1.0, 0.4, 30.0);
        assert_eq!(d.pop_due(1.3999), None);
        assert_eq!(d.current(), 20.0);
        assert_eq!(d.pop_due(1.4), Some(30.0));
    }

    #[test]
    fn overflow_drops_the_entry_leaving_the_smallest_gap_and_keeps_the_newest() {
        let mut d = DelayLine::new(0.0);
        for k in 0..DELAY_CAPACITY {
            d.push(k as f64, 1e9, 1.0 + k as f64);
        }
        // entries 10, 11, 12 bunched together: dropping 11 leaves the smallest gap
        d.buf[d.slot(11)].due = d.get(10).due + 0.2;
        d.buf[d.slot(12)].due = d.get(10).due + 0.4;
        d.push(DELAY_CAPACITY as f64, 1e9, -1.0);
        assert_eq!(d.len(), DELAY_CAPACITY);
        assert_eq!(d.merges(), 1);
        assert_eq!(d.get(11).value, 13.0, "entry 11 (value 12) was dropped");
        assert_eq!(d.get(0).value, 1.0);
        assert_eq!(d.get(DELAY_CAPACITY - 1).value, -1.0);
        for i in 1..d.len() {
            assert!(d.get(i).due > d.get(i - 1).due);
        }
    }

    #[test]
    fn a_long_burst_decimates_evenly() {
        // 20 000 changes 1e-5 s apart with D = 0.4 s: far more than fit in one window
        let mut d = DelayLine::new(0.0);
        let dt = 1e-5;
        for k in 0..20_000 {
            d.push(k as f64 * dt, 0.4, 1.0 + k as f64);
        }
        assert!(d.merges() > 0);
        let mut prev = d.get(0).due;
        assert_eq!(d.get(0).value, 1.0);
        for i in 1..d.len() {
            let e = d.get(i);
            assert!(
                e.due - prev <= max_jitter(0.4) + dt,
                "gap {} at {i}",
                e.due - prev
            );
            prev = e.due;
        }
        assert_eq!(d.get(d.len() - 1).value, 20_000.0);
    }
}
