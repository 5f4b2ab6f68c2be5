//! `-perturb SEED`: the rounding-level nudge that makes one replica of an ensemble
//! (`lmp-rs verify --ensemble K`). Each coordinate of each atom moves to the neighbouring
//! double above or below it; the direction is a hash of (SEED, atom id, axis), so it does
//! not depend on the order atoms are stored in. In 2-D the z coordinates stay put. Atoms
//! inserted during a run move the same way at the end of the step that made them.

use crate::engine::state::system::Atoms;

/// splitmix64: a well-mixed 64-bit hash of one word.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The neighbouring double of `x` above (`up`) or below it; 0 and non-finite values stay.
fn step_ulp(x: f64, up: bool) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    if up {
        x.next_up()
    } else {
        x.next_down()
    }
}

/// Move each coordinate of each atom by one ulp, in `dimension` axes.
pub fn by_one_ulp(atoms: &mut Atoms, dimension: usize, seed: u64) {
    by_one_ulp_above(atoms, dimension, seed, None);
}

/// [`by_one_ulp`] of the atoms whose ID is above `upto` (all when None): the atoms
/// inserted since the last perturbation, whose IDs are above every earlier one.
pub fn by_one_ulp_above(atoms: &mut Atoms, dimension: usize, seed: u64, upto: Option<i64>) {
    for (x, &tag) in atoms.x.iter_mut().zip(&atoms.tag) {
        if upto.is_some_and(|u| tag <= u) {
            continue;
        }
        for (axis, c) in x.iter_mut().enumerate().take(dimension) {
            let h = mix(mix(seed ^ mix(tag as u64)) ^ axis as u64);
            *c = step_ulp(*c, h & 1 == 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_coordinate_moves_one_ulp_and_the_seed_picks_the_direction() {
        let mut a = Atoms::default();
        for t in 1..=64 {
            a.push_default(t, 1, [t as f64 * 0.37, -1.5 * t as f64, 0.25]);
        }
        let before = a.x.clone();
        by_one_ulp(&mut a, 2, 7);
        let mut ups = 0;
        for (b, x) in before.iter().zip(&a.x) {
            for axis in 0..2 {
                let moved = x[axis];
                assert!(moved == b[axis].next_up() || moved == b[axis].next_down());
                ups += (moved > b[axis]) as usize;
            }
            assert_eq!(x[2], b[2], "2-D keeps z");
        }
        assert!(
            (40..=88).contains(&ups),
            "directions are mixed: {ups} of 128 up"
        );
        // the same seed gives the same replica; another seed another one
        let mut again = Atoms::default();
        let mut other = Atoms::default();
        for t in 1..=64 {
            again.push_default(t, 1, before[t as usize - 1]);
            other.push_default(t, 1, before[t as usize - 1]);
        }
        by_one_ulp(&mut again, 2, 7);
        by_one_ulp(&mut other, 2, 8);
        assert_eq!(again.x, a.x);
        assert_ne!(other.x, a.x);
    }
}
