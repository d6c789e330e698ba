//! The fuzzer's random arguments: value references (most of them the model's, some past
//! it), array sizes (wrong now and then where the standard has them), values (NaN,
//! infinities, huge and tiny numbers), and pointers that are null now and then.

use std::ptr;

use super::common::rng::Rng;

const VALUES: [f64; 16] = [
    0.0, 1.0, -1.0, 0.5, 1e-3, -0.3, 1.5707963267948966, 1.6, 2.0, 115.0, 1e6, -1e6, 1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
];

/// The random arguments.
pub struct Gen {
    pub rng: Rng,
    pub n_variables: u32,
    /// Arrays come with their sizes (the standard's SIZED_ARRAYS).
    pub sized: bool,
    /// Unknowns (outputs, then derivatives) and knowns (states, then Real inputs) of the
    /// directional derivatives, by value reference.
    pub unknown_vrs: Vec<u32>,
    pub known_vrs: Vec<u32>,
    pub n_outputs: usize,
    pub mode_vr: u32,
    /// The other Integer variables a host sets most: steer-by-wire's clutch (an input) and
    /// architecture (a fixed parameter).
    pub clutch_vr: u32,
    pub architecture_vr: u32,
    /// The Strings: `assist.boostTable` and `sbw.ratioTable`, the parameters that name a
    /// table file.
    pub string_vrs: Vec<u32>,
}

impl Gen {
    /// A String's value reference most of the time, else any.
    pub fn string_or_any_vr(&mut self) -> u32 {
        if self.rng.chance(70) {
            let strings = self.string_vrs.clone();
            self.rng.pick(&strings)
        } else {
            self.vr()
        }
    }

    pub fn vr(&mut self) -> u32 {
        if self.rng.chance(85) {
            self.rng.below(self.n_variables as usize) as u32
        } else {
            // Past the table, FMI 3.0's time (1000), and the largest.
            self.rng.pick(&[self.n_variables, self.n_variables + 1, 1000, u32::MAX])
        }
    }

    pub fn vrs(&mut self) -> Vec<u32> {
        let n = self.rng.below(4);
        (0..n).map(|_| self.vr()).collect()
    }

    /// Value references and the array size: wrong 5 % of the time where the standard has
    /// array sizes.
    pub fn vrs_and_n(&mut self) -> (Vec<u32>, usize) {
        let vrs = self.vrs();
        let n = self.size(vrs.len(), 5);
        (vrs, n)
    }

    /// `n`, or `percent` per cent of the time (where the standard has array sizes) one or
    /// two more.
    pub fn size(&mut self, n: usize, percent: u64) -> usize {
        if self.sized && self.rng.chance(percent) {
            n + self.rng.pick(&[1, 2])
        } else {
            n
        }
    }

    pub fn value(&mut self) -> f64 {
        if self.rng.chance(20) {
            self.rng.unit()
        } else {
            self.rng.pick(&VALUES)
        }
    }

    /// A pointer to `items`, or null 3 % of the time when items are expected.
    pub fn ptr<T>(&mut self, items: &[T]) -> *const T {
        if !items.is_empty() && self.rng.chance(3) {
            ptr::null()
        } else {
            items.as_ptr()
        }
    }

    pub fn ptr_mut<T>(&mut self, items: &mut [T]) -> *mut T {
        if !items.is_empty() && self.rng.chance(3) {
            ptr::null_mut()
        } else {
            items.as_mut_ptr()
        }
    }

    /// A pointer to one value, null 3 % of the time.
    pub fn out<T>(&mut self, value: &mut T) -> *mut T {
        if self.rng.chance(3) {
            ptr::null_mut()
        } else {
            value as *mut T
        }
    }
}
