//! `compute ID group chunk/atom bin/1d|bin/2d|bin/3d|type ...`: a chunk ID per atom (0 for
//! an atom in no chunk) and, as its scalar, the number of chunks. The facts follow LAMMPS
//! 2021's compute_chunk_atom.cpp: bins start at a bin boundary at or below the lower bound
//! and end at one at or above the upper bound, an atom below the first bin is clamped
//! into it under `discard mixed` while one above the last is dropped, `units reduced` sends
//! every local atom through x2lamda and lamda2x (which can round its coordinates), and the
//! bins are laid out once per compute when the box cannot change size.
//!
//! `fix ave/chunk` drives the compute through [`Engine::chunk_setup`] and
//! [`Engine::chunk_ids`], and locks the number of chunks across an averaging epoch.

use std::collections::BTreeMap;

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, parse_f64};
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};
use crate::script::command::Word;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "chunk/atom",
    K,
    Partial,
    "bin/1d, bin/2d, bin/3d, type; region, nchunk, discard, compress, bound, units, \
     ids every; no bin/sphere, bin/cylinder, molecule, c_/f_/v_ chunks, limit",
)];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Origin {
    Lower,
    Center,
    Upper,
    Coord(f64),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scale {
    Box,
    Lattice,
    Reduced,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Discard {
    No,
    Mixed,
    Yes,
}

/// Who holds the lock on the number of chunks: a fix ID and its step range (-1: forever).
#[derive(Clone, Debug)]
struct Lock {
    fix: String,
    start: i64,
    stop: i64,
}

#[derive(Clone, Debug)]
pub(crate) struct ChunkAtom {
    /// Bin axes (0 = x) of bin/Nd; empty for `type`.
    dims: Vec<usize>,
    origin: Vec<Origin>,
    delta: Vec<f64>,
    invdelta: Vec<f64>,
    /// `bound` per axis (x, y, z): None = the box face (LAMMPS's lower/upper flags).
    bound_lo: [Option<f64>; 3],
    bound_hi: [Option<f64>; 3],
    scale: Scale,
    discard: Discard,
    /// `nchunk` given by the deck; else decided at each run's init.
    nchunk_set: bool,
    once: bool,
    pub(crate) compress: bool,
    region: Option<String>,
    // state between evaluations
    pub(crate) nchunk: usize,
    offset: Vec<f64>,
    nlayers: Vec<usize>,
    /// Bin centres, one row per bin (LAMMPS `coord`).
    pub(crate) coord: Vec<Vec<f64>>,
    /// The volume of one bin (or the box for `type`).
    pub(crate) volume: f64,
    /// Compressed chunks: original ID -> new ID, and the original IDs in order.
    hash: BTreeMap<i64, usize>,
    pub(crate) chunk_id: Vec<i64>,
    invoked_setup: Option<i64>,
    invoked_ichunk: Option<i64>,
    ichunk: Vec<i64>,
    exclude: Vec<bool>,
    lock: Option<Lock>,
}

impl ChunkAtom {
    /// Number of bin coordinates per chunk (LAMMPS `ncoord`).
    pub(crate) fn ncoord(&self) -> usize {
        self.dims.len()
    }
}

fn illegal(w: &Word) -> Diagnostic {
    err_at(w, "Illegal compute chunk/atom command")
}

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let args = a.args;
    let first = args.first().ok_or_else(|| illegal(a.style_w))?;
    let ndim = match first.text.as_str() {
        "bin/1d" => 1,
        "bin/2d" => 2,
        "bin/3d" => 3,
        "type" => 0,
        "bin/sphere" | "bin/cylinder" | "molecule" => {
            return Err(err_at(
                first,
                format!(
                    "compute chunk/atom {} is not supported by lmp-rs yet",
                    first.text
                ),
            ))
        }
        t if t.starts_with("c_") || t.starts_with("f_") || t.starts_with("v_") => {
            return Err(err_at(
                first,
                "compute chunk/atom chunks from c_, f_ or v_ values are not supported by lmp-rs yet",
            ))
        }
        _ => return Err(illegal(first)),
    };
    let dimension = engine.world.domain.as_ref().map_or(3, |d| d.dimension);
    let mut c = ChunkAtom {
        dims: Vec::new(),
        origin: Vec::new(),
        delta: Vec::new(),
        invdelta: Vec::new(),
        bound_lo: [None; 3],
        bound_hi: [None; 3],
        scale: Scale::Lattice,
        discard: if ndim > 0 {
            Discard::Mixed
        } else {
            Discard::Yes
        },
        nchunk_set: false,
        once: false,
        compress: false,
        region: None,
        nchunk: 0,
        offset: Vec::new(),
        nlayers: Vec::new(),
        coord: Vec::new(),
        volume: 1.0,
        hash: BTreeMap::new(),
        chunk_id: Vec::new(),
        invoked_setup: None,
        invoked_ichunk: None,
        ichunk: Vec::new(),
        exclude: Vec::new(),
        lock: None,
    };
    let mut i = 1;
    for _ in 0..ndim {
        let w = |k: usize| args.get(i + k).ok_or_else(|| illegal(first));
        let axis = match w(0)?.text.as_str() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return Err(illegal(w(0)?)),
        };
        if axis == 2 && dimension == 2 {
            return Err(err_at(
                w(0)?,
                "Cannot use compute chunk/atom bin z for 2d model",
            ));
        }
        c.origin.push(match w(1)?.text.as_str() {
            "lower" => Origin::Lower,
            "center" => Origin::Center,
            "upper" => Origin::Upper,
            _ => Origin::Coord(parse_f64(w(1)?)?),
        });
        c.delta.push(parse_f64(w(2)?)?);
        c.dims.push(axis);
        i += 3;
    }
    parse_keywords(engine, a, &mut c, &args[i..])?;
    let bad = c.delta.iter().any(|d| *d <= 0.0)
        || (ndim >= 2 && c.dims[0] == c.dims[1])
        || (ndim == 3 && (c.dims[1] == c.dims[2] || c.dims[0] == c.dims[2]));
    if bad {
        return Err(illegal(first));
    }
    if !c.nchunk_set {
        c.once = (ndim > 0 && c.scale == Scale::Reduced) || ndim == 0;
        if c.compress {
            c.once = false;
        }
    }
    // the lattice spacings in force now scale the bins (LAMMPS does it in the constructor)
    let sp = match c.scale {
        Scale::Lattice => engine.lattice.spacing,
        _ => [1.0; 3],
    };
    for m in 0..ndim {
        let s = sp[c.dims[m]];
        c.delta[m] *= s;
        c.invdelta.push(1.0 / c.delta[m]);
        if let Origin::Coord(o) = c.origin[m] {
            c.origin[m] = Origin::Coord(o * s);
        }
        let d = c.dims[m];
        c.bound_lo[d] = c.bound_lo[d].map(|v| v * s);
        c.bound_hi[d] = c.bound_hi[d].map(|v| v * s);
    }
    Ok(Box::new(c))
}

fn parse_keywords(
    engine: &Engine,
    a: &StyleArgs,
    c: &mut ChunkAtom,
    words: &[Word],
) -> Result<(), Diagnostic> {
    let mut discard_set = false;
    let mut i = 0;
    while i < words.len() {
        let kw = &words[i];
        let v = |k: usize| words.get(i + k).ok_or_else(|| illegal(kw));
        match kw.text.as_str() {
            "region" => {
                let r = v(1)?;
                if !engine.regions.iter().any(|x| x.id == r.text) {
                    return Err(err_at(r, "Region ID for compute chunk/atom does not exist"));
                }
                c.region = Some(r.text.clone());
                i += 2;
            }
            "nchunk" => {
                c.once = match v(1)?.text.as_str() {
                    "once" => true,
                    "every" => false,
                    _ => return Err(illegal(v(1)?)),
                };
                c.nchunk_set = true;
                i += 2;
            }
            "ids" => {
                match v(1)?.text.as_str() {
                    "every" => {}
                    "once" | "nfreq" => {
                        return Err(err_at(
                            v(1)?,
                            "compute chunk/atom ids once|nfreq is not supported by lmp-rs yet",
                        ))
                    }
                    _ => return Err(illegal(v(1)?)),
                }
                i += 2;
            }
            "compress" => {
                c.compress = match v(1)?.text.as_str() {
                    "yes" => true,
                    "no" => false,
                    _ => return Err(illegal(v(1)?)),
                };
                i += 2;
            }
            "discard" => {
                c.discard = match v(1)?.text.as_str() {
                    "mixed" => Discard::Mixed,
                    "no" => Discard::No,
                    "yes" => Discard::Yes,
                    _ => return Err(illegal(v(1)?)),
                };
                discard_set = true;
                i += 2;
            }
            "bound" => {
                let axis = match v(1)?.text.as_str() {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    _ => return Err(illegal(v(1)?)),
                };
                let (lo, hi) = (v(2)?, v(3)?);
                c.bound_lo[axis] = match lo.text.as_str() {
                    "lower" => None,
                    _ => Some(parse_f64(lo)?),
                };
                c.bound_hi[axis] = match hi.text.as_str() {
                    "upper" => None,
                    _ => Some(parse_f64(hi)?),
                };
                i += 4;
            }
            "units" => {
                c.scale = match v(1)?.text.as_str() {
                    "box" => Scale::Box,
                    "lattice" => Scale::Lattice,
                    "reduced" => Scale::Reduced,
                    _ => return Err(illegal(v(1)?)),
                };
                i += 2;
            }
            "pbc" => {
                match v(1)?.text.as_str() {
                    "yes" | "no" => {}
                    _ => return Err(illegal(v(1)?)),
                }
                i += 2;
            }
            "limit" => {
                return Err(err_at(
                    kw,
                    "compute chunk/atom limit is not supported by lmp-rs yet",
                ))
            }
            _ => return Err(illegal(kw)),
        }
    }
    if !discard_set {
        c.discard = if c.dims.is_empty() {
            Discard::Yes
        } else {
            Discard::Mixed
        };
    }
    if c.dims.is_empty() && c.discard == Discard::Mixed {
        return Err(err_at(
            a.style_w,
            "Compute chunk/atom without bins cannot use discard mixed",
        ));
    }
    Ok(())
}

impl ComputeStyle for ChunkAtom {
    fn name(&self) -> &'static str {
        "chunk/atom"
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn scalar(
        &self,
        engine: &mut Engine,
        at: Invocation,
        _vars: Option<&mut crate::script::vars::variables::Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        engine.chunk_setup(at.idx)?;
        engine.chunk_ids(at.idx)?;
        Ok(Some(engine.chunk_state(at.idx)?.nchunk as f64))
    }
    fn peratom(
        &self,
        engine: &mut Engine,
        at: Invocation,
        _col: usize,
    ) -> Result<Option<Vec<f64>>, Diagnostic> {
        engine.chunk_setup(at.idx)?;
        let ids = engine.chunk_ids(at.idx)?;
        Ok(Some(ids.iter().map(|&k| k as f64).collect()))
    }
    compute_style_any!();
}

impl Engine {
    pub(crate) fn chunk_state(&self, idx: usize) -> Result<&ChunkAtom, Diagnostic> {
        self.computes
            .get(idx)
            .and_then(|c| c.get::<ChunkAtom>())
            .ok_or_else(|| Diagnostic::error("Fix ave/chunk does not use chunk/atom compute"))
    }

    fn chunk_state_mut(&mut self, idx: usize) -> Result<&mut ChunkAtom, Diagnostic> {
        self.computes
            .get_mut(idx)
            .and_then(|c| c.style.as_any_mut().downcast_mut::<ChunkAtom>())
            .ok_or_else(|| Diagnostic::error("Fix ave/chunk does not use chunk/atom compute"))
    }

    /// Each run's init and setup (`ComputeChunkAtom::init` and `setup`): without `nchunk`,
    /// bins are laid out once when the box cannot change size; a once compute lays them
    /// out now if it has not yet.
    pub(crate) fn chunk_run_setup(&mut self) -> Result<(), Diagnostic> {
        let box_changes = self
            .world
            .domain
            .as_ref()
            .is_some_and(|d| d.shrink_wrapped());
        for idx in 0..self.computes.len() {
            let Some(c) = self.computes[idx]
                .style
                .as_any_mut()
                .downcast_mut::<ChunkAtom>()
            else {
                continue;
            };
            if !c.dims.is_empty() && !c.nchunk_set && !c.compress && c.scale != Scale::Reduced {
                if box_changes {
                    c.once = false;
                } else {
                    if !c.once && c.invoked_setup.is_some() {
                        c.invoked_setup = None;
                    }
                    c.once = true;
                }
            }
            if let Some(r) = &c.region {
                if !self.regions.iter().any(|x| &x.id == r) {
                    return Err(Diagnostic::error(
                        "Region ID for compute chunk/atom does not exist",
                    ));
                }
            }
            c.invoked_ichunk = None;
            if c.once {
                self.chunk_setup(idx)?;
            }
        }
        Ok(())
    }

    /// `setup_chunks()`: the number of chunks now (laying out the bins unless locked).
    pub(crate) fn chunk_setup(&mut self, idx: usize) -> Result<usize, Diagnostic> {
        let step = self.world.ntimestep;
        let domain = self
            .world
            .domain
            .clone()
            .ok_or_else(|| Diagnostic::error("compute chunk/atom before the box exists"))?;
        let ntypes = self.world.ntypes;
        let c = self.chunk_state_mut(idx)?;
        if c.invoked_setup == Some(step) {
            return Ok(c.nchunk);
        }
        if c.lock.is_some() || (c.once && c.invoked_setup.is_some()) {
            // reduced bins change volume with the box even while their number is held
            if !c.dims.is_empty() && c.scale == Scale::Reduced && domain.shrink_wrapped() {
                c.volume = bin_volume(c, &domain);
            }
            return Ok(c.nchunk);
        }
        c.invoked_setup = Some(step);
        if c.dims.is_empty() {
            c.volume = domain.volume();
        } else {
            c.nchunk = setup_bins(c, &domain)?;
            c.volume = bin_volume(c, &domain);
        }
        self.chunk_assign(idx)?;
        let c = self.chunk_state_mut(idx)?;
        if c.dims.is_empty() {
            c.nchunk = ntypes;
        }
        if c.compress {
            c.hash.clear();
            for (k, &id) in c.ichunk.iter().enumerate() {
                if !c.exclude[k] {
                    c.hash.entry(id).or_insert(0);
                }
            }
            c.nchunk = c.hash.len();
            c.chunk_id = c.hash.keys().copied().collect();
            for (n, v) in c.hash.values_mut().enumerate() {
                *v = n + 1;
            }
        }
        Ok(c.nchunk)
    }

    /// `compute_ichunk()`: each local atom's chunk (0: none), once per step.
    pub(crate) fn chunk_ids(&mut self, idx: usize) -> Result<Vec<i64>, Diagnostic> {
        let step = self.world.ntimestep;
        let c = self.chunk_state(idx)?;
        if c.invoked_ichunk == Some(step) {
            return Ok(c.ichunk.clone());
        }
        if c.invoked_setup.is_none_or(|s| step > s) || c.invoked_ichunk.is_none() {
            self.chunk_assign(idx)?;
        }
        let c = self.chunk_state_mut(idx)?;
        c.invoked_ichunk = Some(step);
        let nchunk = c.nchunk as i64;
        for k in 0..c.ichunk.len() {
            if c.exclude[k] {
                continue;
            }
            if c.compress {
                match c.hash.get(&c.ichunk[k]) {
                    Some(&n) => c.ichunk[k] = n as i64,
                    None if c.dims.is_empty() && c.discard == Discard::No => c.ichunk[k] = nchunk,
                    None => c.exclude[k] = true,
                }
            } else if c.ichunk[k] < 1 || c.ichunk[k] > nchunk {
                match c.discard {
                    Discard::No => c.ichunk[k] = nchunk,
                    _ => c.exclude[k] = true,
                }
            }
        }
        for k in 0..c.ichunk.len() {
            if c.exclude[k] {
                c.ichunk[k] = 0;
            }
        }
        Ok(c.ichunk.clone())
    }

    /// `assign_chunk_ids()`: group, region and the style's raw chunk of each atom.
    fn chunk_assign(&mut self, idx: usize) -> Result<(), Diagnostic> {
        let group = self.computes[idx].group.clone();
        let bit = self.group_bit_of(&group)?;
        let domain = self
            .world
            .domain
            .clone()
            .ok_or_else(|| Diagnostic::error("compute chunk/atom before the box exists"))?;
        let c = self.chunk_state(idx)?.clone();
        let region = match &c.region {
            Some(r) => Some(
                self.regions
                    .iter()
                    .find(|x| &x.id == r)
                    .cloned()
                    .ok_or_else(|| {
                        Diagnostic::error("Region ID for compute chunk/atom does not exist")
                    })?,
            ),
            None => None,
        };
        let atoms = &mut self.world.atoms;
        let n = atoms.len();
        let mut exclude: Vec<bool> = (0..n)
            .map(|i| {
                atoms.mask[i] & bit == 0 || region.as_ref().is_some_and(|r| !r.matches(atoms.x[i]))
            })
            .collect();
        let mut ichunk = vec![0i64; n];
        if c.dims.is_empty() {
            for i in 0..n {
                if !exclude[i] {
                    ichunk[i] = atoms.type_[i] as i64;
                }
            }
        } else {
            let reduced = c.scale == Scale::Reduced;
            if reduced {
                to_lamda(&mut atoms.x, &domain);
            }
            for i in 0..n {
                if exclude[i] {
                    continue;
                }
                let mut ibin = 0i64;
                for m in 0..c.dims.len() {
                    match bin_of(&c, m, atoms.x[i][c.dims[m]], &domain) {
                        Some(b) => ibin = ibin * c.nlayers[m] as i64 + b,
                        None => {
                            exclude[i] = true;
                            break;
                        }
                    }
                }
                if !exclude[i] {
                    ichunk[i] = ibin + 1;
                }
            }
            if reduced {
                from_lamda(&mut atoms.x, &domain);
            }
        }
        let c = self.chunk_state_mut(idx)?;
        c.ichunk = ichunk;
        c.exclude = exclude;
        Ok(())
    }

    /// `lock()`: hold the number of chunks from `start` to `stop` (-1: for ever).
    pub(crate) fn chunk_lock(
        &mut self,
        idx: usize,
        fix: &str,
        start: i64,
        stop: i64,
    ) -> Result<(), Diagnostic> {
        let c = self.chunk_state_mut(idx)?;
        match &mut c.lock {
            None => {
                c.lock = Some(Lock {
                    fix: fix.to_string(),
                    start,
                    stop,
                })
            }
            Some(l) if l.start != start || l.stop != stop => {
                return Err(Diagnostic::error(
                    "Two fix commands using same compute chunk/atom command in incompatible ways",
                ))
            }
            // the last caller holds the lock, so it is the one that releases it
            Some(l) => l.fix = fix.to_string(),
        }
        Ok(())
    }

    pub(crate) fn chunk_unlock(&mut self, idx: usize, fix: &str) {
        if let Ok(c) = self.chunk_state_mut(idx) {
            if c.lock.as_ref().is_some_and(|l| l.fix == fix) {
                c.lock = None;
            }
        }
    }
}

/// The bin (from 0) of coordinate `x` along bin axis `m`, after the periodic remap and the
/// discard rule; None drops the atom.
fn bin_of(
    c: &ChunkAtom,
    m: usize,
    x: f64,
    domain: &crate::engine::state::system::Domain,
) -> Option<i64> {
    let d = c.dims[m];
    let (lo, hi, prd) = match c.scale {
        Scale::Reduced => (0.0, 1.0, 1.0),
        _ => (domain.lo[d], domain.hi[d], domain.len(d)),
    };
    let mut xr = x;
    if domain.periodic(d) {
        if xr < lo {
            xr += prd;
        }
        if xr >= hi {
            xr -= prd;
        }
    }
    let mut ibin = ((xr - c.offset[m]) * c.invdelta[m]) as i64;
    if xr < c.offset[m] {
        ibin -= 1;
    }
    let last = c.nlayers[m] as i64 - 1;
    match c.discard {
        // LAMMPS tests its lower/upper flags, whose values make the lower face clamp and
        // the upper face discard
        Discard::Mixed => {
            if c.bound_lo[d].is_none() {
                ibin = ibin.max(0);
            } else if ibin < 0 {
                return None;
            }
            if ibin > last {
                return None;
            }
        }
        Discard::No => ibin = ibin.max(0).min(last),
        Discard::Yes => {
            if ibin < 0 || ibin > last {
                return None;
            }
        }
    }
    Some(ibin)
}

/// `bin_volumes()` of bin/Nd: the box volume times each bin axis's share of its length.
fn bin_volume(c: &ChunkAtom, domain: &crate::engine::state::system::Domain) -> f64 {
    let mut v = domain.volume();
    for m in 0..c.dims.len() {
        let prd = match c.scale {
            Scale::Reduced => 1.0,
            _ => domain.len(c.dims[m]),
        };
        v *= c.delta[m] / prd;
    }
    v
}

/// `setup_xyz_bins()`: offsets, layer counts and bin centres; the number of bins.
fn setup_bins(
    c: &mut ChunkAtom,
    domain: &crate::engine::state::system::Domain,
) -> Result<usize, Diagnostic> {
    let (mut binlo, mut binhi) = match c.scale {
        Scale::Reduced => ([0.0; 3], [1.0; 3]),
        _ => (domain.lo, domain.hi),
    };
    for d in 0..3 {
        if let Some(v) = c.bound_lo[d] {
            binlo[d] = v;
        }
        if let Some(v) = c.bound_hi[d] {
            binhi[d] = v;
        }
    }
    let ndim = c.dims.len();
    c.offset = vec![0.0; ndim];
    c.nlayers = vec![0; ndim];
    let mut nbins = 1usize;
    for m in 0..ndim {
        let d = c.dims[m];
        let origin = match c.origin[m] {
            Origin::Lower => binlo[d],
            Origin::Upper => binhi[d],
            Origin::Center => 0.5 * (binlo[d] + binhi[d]),
            Origin::Coord(o) => o,
        };
        let (delta, inv) = (c.delta[m], c.invdelta[m]);
        let lo = if origin < binlo[d] {
            let n = ((binlo[d] - origin) * inv) as i32;
            origin + n as f64 * delta
        } else {
            let n = ((origin - binlo[d]) * inv) as i32;
            let lo = origin - n as f64 * delta;
            if lo > binlo[d] {
                lo - delta
            } else {
                lo
            }
        };
        let hi = if origin < binhi[d] {
            let n = ((binhi[d] - origin) * inv) as i32;
            let hi = origin + n as f64 * delta;
            if hi < binhi[d] {
                hi + delta
            } else {
                hi
            }
        } else {
            let n = ((origin - binhi[d]) * inv) as i32;
            origin - n as f64 * delta
        };
        if lo > hi {
            return Err(Diagnostic::error(
                "Invalid bin bounds in compute chunk/atom",
            ));
        }
        c.offset[m] = lo;
        c.nlayers[m] = ((hi - lo) * inv + 0.5) as i32 as usize;
        nbins *= c.nlayers[m];
    }
    // centres in the order of the bin IDs: the first axis slowest
    let mut coord = Vec::with_capacity(nbins);
    let mut idx = vec![0usize; ndim];
    for _ in 0..nbins {
        coord.push(
            (0..ndim)
                .map(|m| c.offset[m] + (idx[m] as f64 + 0.5) * c.delta[m])
                .collect(),
        );
        for m in (0..ndim).rev() {
            idx[m] += 1;
            if idx[m] < c.nlayers[m] {
                break;
            }
            idx[m] = 0;
        }
    }
    c.coord = coord;
    Ok(nbins)
}

/// Domain::x2lamda of an orthogonal box: (x - lo) · (1/prd), per axis.
fn to_lamda(x: &mut [[f64; 3]], domain: &crate::engine::state::system::Domain) {
    let inv: [f64; 3] = std::array::from_fn(|d| 1.0 / domain.len(d));
    for p in x.iter_mut() {
        for d in 0..3 {
            p[d] = inv[d] * (p[d] - domain.lo[d]);
        }
    }
}

/// Domain::lamda2x of an orthogonal box: prd · λ + lo, per axis.
fn from_lamda(x: &mut [[f64; 3]], domain: &crate::engine::state::system::Domain) {
    for p in x.iter_mut() {
        for d in 0..3 {
            p[d] = domain.len(d) * p[d] + domain.lo[d];
        }
    }
}
