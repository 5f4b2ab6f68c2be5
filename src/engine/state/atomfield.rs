//! Per-atom attributes by their LAMMPS keyword, as `dump custom`, `compute property/atom`
//! and `compute reduce` name them.

use crate::engine::state::world::World;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtomField {
    Id,
    Type,
    Mass,
    Radius,
    Diameter,
    /// Position component 0..3.
    X(usize),
    /// Unwrapped position (x + image·L).
    Xu(usize),
    /// Image flag.
    Image(usize),
    V(usize),
    F(usize),
    Omega(usize),
    Torque(usize),
}

impl AtomField {
    /// Parse a keyword; `allow_unwrapped` covers xu/ix which `compute reduce` does not take.
    pub fn parse(name: &str) -> Option<Self> {
        let axis = |c: u8| match c {
            b'x' => Some(0),
            b'y' => Some(1),
            b'z' => Some(2),
            _ => None,
        };
        let last = name.as_bytes().last().copied().unwrap_or(b' ');
        Some(match name {
            "id" => AtomField::Id,
            "type" => AtomField::Type,
            "mass" => AtomField::Mass,
            "radius" => AtomField::Radius,
            "diameter" => AtomField::Diameter,
            "x" | "y" | "z" => AtomField::X(axis(last)?),
            "xu" | "yu" | "zu" => AtomField::Xu(axis(name.as_bytes()[0])?),
            "ix" | "iy" | "iz" => AtomField::Image(axis(last)?),
            "vx" | "vy" | "vz" => AtomField::V(axis(last)?),
            "fx" | "fy" | "fz" => AtomField::F(axis(last)?),
            "omegax" | "omegay" | "omegaz" => AtomField::Omega(axis(last)?),
            "tqx" | "tqy" | "tqz" => AtomField::Torque(axis(last)?),
            _ => return None,
        })
    }

    /// Whether the value is an integer (printed with `%d` in dumps).
    pub fn is_int(self) -> bool {
        matches!(self, AtomField::Id | AtomField::Type | AtomField::Image(_))
    }

    /// Value for local atom `i` (caller guarantees `i < world.atoms.len()`).
    pub fn value(self, world: &World, i: usize) -> f64 {
        let a = &world.atoms;
        let get3 = |v: &Vec<[f64; 3]>, k: usize| v.get(i).map(|p| p[k]).unwrap_or(0.0);
        match self {
            AtomField::Id => a.tag.get(i).copied().unwrap_or(0) as f64,
            AtomField::Type => a.type_.get(i).copied().unwrap_or(0) as f64,
            AtomField::Mass => a.rmass.get(i).copied().unwrap_or(0.0),
            AtomField::Radius => a.radius.get(i).copied().unwrap_or(0.0),
            AtomField::Diameter => 2.0 * a.radius.get(i).copied().unwrap_or(0.0),
            AtomField::X(k) => get3(&a.x, k),
            AtomField::Xu(k) => {
                let img = a.image.get(i).map(|m| m[k]).unwrap_or(0) as f64;
                let len = world.domain.as_ref().map(|d| d.len(k)).unwrap_or(0.0);
                get3(&a.x, k) + img * len
            }
            AtomField::Image(k) => a.image.get(i).map(|m| m[k]).unwrap_or(0) as f64,
            AtomField::V(k) => get3(&a.v, k),
            AtomField::F(k) => get3(&a.f, k),
            AtomField::Omega(k) => get3(&a.omega, k),
            AtomField::Torque(k) => get3(&a.torque, k),
        }
    }

    /// Integer value for `%d` formats.
    pub fn int_value(self, world: &World, i: usize) -> i64 {
        let a = &world.atoms;
        match self {
            AtomField::Id => a.tag.get(i).copied().unwrap_or(0),
            AtomField::Type => a.type_.get(i).copied().unwrap_or(0) as i64,
            AtomField::Image(k) => a.image.get(i).map(|m| m[k]).unwrap_or(0) as i64,
            other => other.value(world, i) as i64,
        }
    }
}
