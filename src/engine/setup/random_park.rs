//! LAMMPS's Park–Miller minimal standard generator (random_park.cpp): `set`'s and
//! `velocity`'s per-atom draws and the insertion fixes (pour, deposit, LIGGGHTS's
//! insertion and distributions) draw from it in LAMMPS's and LIGGGHTS's order.

#[derive(Clone, Debug)]
pub(crate) struct RanPark {
    seed: i32,
    save: Option<f64>,
}

impl RanPark {
    const IA: i32 = 16807;
    const IM: i32 = 2147483647;
    const IQ: i32 = 127773;
    const IR: i32 = 2836;

    pub(crate) fn new(seed: i32) -> Self {
        RanPark { seed, save: None }
    }

    /// `RanPark::state()`: the current seed (what LIGGGHTS's fixes write to a restart).
    pub(crate) fn state(&self) -> i32 {
        self.seed
    }

    /// LAMMPS `RanPark::reset(ibase, coord)`: a one-at-a-time hash of the seed's and the
    /// coordinates' bytes (as signed chars), 27 bits kept, then five warm-up draws.
    pub(crate) fn reset(ibase: i32, coord: [f64; 3]) -> Self {
        let mut hash: u32 = 0;
        let mut mix = |b: u8| {
            hash = hash.wrapping_add(b as i8 as i32 as u32);
            hash = hash.wrapping_add(hash << 10);
            hash ^= hash >> 6;
        };
        for b in ibase.to_le_bytes() {
            mix(b);
        }
        for c in coord {
            for b in c.to_le_bytes() {
                mix(b);
            }
        }
        hash = hash.wrapping_add(hash << 3);
        hash ^= hash >> 11;
        hash = hash.wrapping_add(hash << 15);
        let mut seed = (hash & 0x7ffffff) as i32;
        if seed == 0 {
            seed = 1;
        }
        let mut r = RanPark { seed, save: None };
        for _ in 0..5 {
            r.uniform();
        }
        r
    }

    pub(crate) fn uniform(&mut self) -> f64 {
        let k = self.seed / Self::IQ;
        self.seed = Self::IA * (self.seed - k * Self::IQ) - Self::IR * k;
        if self.seed < 0 {
            self.seed += Self::IM;
        }
        (1.0 / Self::IM as f64) * self.seed as f64
    }

    pub(crate) fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.save.take() {
            return s;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.save = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }
}
