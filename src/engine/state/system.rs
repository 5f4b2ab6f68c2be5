//! Particle storage (structure of arrays, local atoms in LAMMPS's local order) and the
//! simulation domain.

/// Unit style constants that matter to granular runs (LAMMPS `update.cpp`, `force.cpp`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Units {
    pub name: &'static str,
    /// force·time/mass to velocity.
    pub ftm2v: f64,
    /// mass·velocity² to energy.
    pub mvv2e: f64,
    /// pressure·volume conversion.
    pub nktv2p: f64,
    pub boltz: f64,
    /// Default timestep and neighbour skin of the style.
    pub dt: f64,
    pub skin: f64,
}

impl Units {
    pub fn lj() -> Self {
        Units {
            name: "lj",
            ftm2v: 1.0,
            mvv2e: 1.0,
            nktv2p: 1.0,
            boltz: 1.0,
            dt: 0.005,
            skin: 0.3,
        }
    }
    pub fn si() -> Self {
        Units {
            name: "si",
            ftm2v: 1.0,
            mvv2e: 1.0,
            nktv2p: 1.0,
            boltz: 1.3806504e-23,
            dt: 1.0e-8,
            skin: 0.001,
        }
    }
}

/// Boundary style of one box face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Face {
    Periodic,
    Fixed,
    Shrink,
    ShrinkMin,
}

impl Face {
    pub fn letter(self) -> char {
        match self {
            Face::Periodic => 'p',
            Face::Fixed => 'f',
            Face::Shrink => 's',
            Face::ShrinkMin => 'm',
        }
    }
}

/// An orthogonal simulation box.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub dimension: usize,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// `boundary[axis][0]` is the lo face, `[1]` the hi face.
    pub boundary: [[Face; 2]; 3],
}

impl Domain {
    pub fn periodic(&self, axis: usize) -> bool {
        self.boundary[axis][0] == Face::Periodic
    }
    /// Some face is shrink-wrapped (`s` or `m`; LAMMPS `nonperiodic == 2`): the box
    /// follows the atoms at every reneighbouring.
    pub fn shrink_wrapped(&self) -> bool {
        self.boundary
            .iter()
            .flatten()
            .any(|f| matches!(f, Face::Shrink | Face::ShrinkMin))
    }
    pub fn len(&self, axis: usize) -> f64 {
        self.hi[axis] - self.lo[axis]
    }
    /// LAMMPS `vol`: area Lx·Ly in 2-d.
    pub fn volume(&self) -> f64 {
        if self.dimension == 2 {
            self.len(0) * self.len(1)
        } else {
            self.len(0) * self.len(1) * self.len(2)
        }
    }
}

/// Per-atom arrays for `atom_style sphere`. Index = local index. Serialized as they are
/// into restart files (restart.rs).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Atoms {
    pub tag: Vec<i64>,
    pub type_: Vec<usize>,
    /// Group membership bits: bit g set when the atom is in group g (bit 0 = `all`).
    pub mask: Vec<u32>,
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub f: Vec<[f64; 3]>,
    pub omega: Vec<[f64; 3]>,
    pub torque: Vec<[f64; 3]>,
    pub radius: Vec<f64>,
    pub rmass: Vec<f64>,
    pub image: Vec<[i32; 3]>,
}

impl Atoms {
    pub fn len(&self) -> usize {
        self.tag.len()
    }
    pub fn is_empty(&self) -> bool {
        self.tag.is_empty()
    }

    /// Append an atom with LAMMPS's sphere defaults (diameter 1, density 1: radius 0.5,
    /// mass 4π/3·0.125), as `create_atoms` makes it.
    pub fn push_default(&mut self, tag: i64, type_: usize, x: [f64; 3]) {
        self.tag.push(tag);
        self.type_.push(type_);
        self.mask.push(1);
        self.x.push(x);
        self.v.push([0.0; 3]);
        self.f.push([0.0; 3]);
        self.omega.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.radius.push(0.5);
        self.rmass
            .push(4.0 * std::f64::consts::PI / 3.0 * 0.5 * 0.5 * 0.5);
        self.image.push([0; 3]);
    }

    /// Reorder every per-atom array by `perm` (new index k holds old atom perm[k]).
    pub fn permute(&mut self, perm: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[usize]) {
            let old = std::mem::take(v);
            v.extend(perm.iter().map(|&i| old[i]));
        }
        apply(&mut self.tag, perm);
        apply(&mut self.type_, perm);
        apply(&mut self.mask, perm);
        apply(&mut self.x, perm);
        apply(&mut self.v, perm);
        apply(&mut self.f, perm);
        apply(&mut self.omega, perm);
        apply(&mut self.torque, perm);
        apply(&mut self.radius, perm);
        apply(&mut self.rmass, perm);
        apply(&mut self.image, perm);
    }
}
