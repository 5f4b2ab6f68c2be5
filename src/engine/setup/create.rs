//! `create_box` and `create_atoms` (create_box.cpp, create_atoms.cpp): the box from a
//! region's extent, and atoms on lattice sites in LAMMPS's k, j, i, basis order.

use crate::diag::Diagnostic;
use crate::engine::geometry::region::Region;
use crate::engine::setup::args::{err_at, illegal, parse_f64, parse_i64};
use crate::engine::setup::create_random::{Random, Site, DEFAULT_MAXTRY};
use crate::engine::setup::lattice::{Lattice, LatticeStyle};
use crate::engine::setup::Handler;
use crate::engine::state::system::{Domain, Face};
use crate::engine::version::LogLayout;
use crate::engine::Engine;
use crate::io::printf::{c_format, FmtArg};
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::Word;
use crate::script::command::{Command, Env};

pub(crate) const REGISTRY: &[Entry] = &[
    e(
        "create_box",
        Cmd,
        Partial,
        "orthogonal; bond/angle keywords refused",
    ),
    e(
        "create_atoms",
        Cmd,
        Partial,
        "box, region, single, random (overlap, maxtry: 2025 only); basis, units, remap; mol/var refused",
    ),
];

pub(crate) const COMMANDS: &[(&str, Handler)] = &[
    ("create_box", Engine::cmd_create_box),
    ("create_atoms", Engine::cmd_create_atoms),
];

/// fmt's `{:.8}` for a double as LAMMPS's box/lattice messages print it: 2021's {fmt}
/// keeps trailing zeros (`%#.8g`), 2025's prints the shortest digits (`%.8g`, §7).
pub(crate) fn fmt8(x: f64, log: LogLayout) -> String {
    let spec = match log {
        LogLayout::Lammps2021 => "%#.8g",
        LogLayout::Lammps2025 => "%.8g",
    };
    c_format(spec, &[FmtArg::Float(x)]).unwrap_or_else(|_| format!("{x}"))
}

impl Engine {
    pub(crate) fn box_message(&self, prefix: &str) -> Option<String> {
        let d = self.world.domain.as_ref()?;
        let log = self.world.lammps.semantics().log_layout;
        let fmt8 = |x: f64| fmt8(x, log);
        Some(format!(
            "{prefix}orthogonal box = ({} {} {}) to ({} {} {})",
            fmt8(d.lo[0]),
            fmt8(d.lo[1]),
            fmt8(d.lo[2]),
            fmt8(d.hi[0]),
            fmt8(d.hi[1]),
            fmt8(d.hi[2])
        ))
    }

    /// `create_box N region-ID`.
    pub(crate) fn cmd_create_box(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let n_w = cmd.arg(0, "number of atom types")?;
        let r_w = cmd.arg(1, "region ID")?;
        if self.world.domain.is_some() {
            return Err(err_at(
                &cmd.name,
                "Cannot create_box after simulation box is defined",
            ));
        }
        self.require_atom_style(&cmd.name)?;
        if self.world.dimension == 2 && self.boundary[2][0] != Face::Periodic {
            return Err(err_at(
                &cmd.name,
                "Cannot run 2d simulation with nonperiodic Z dimension",
            ));
        }
        let region = self
            .regions
            .iter()
            .find(|r| r.id == r_w.text)
            .ok_or_else(|| err_at(r_w, "Create_box region ID does not exist"))?;
        let (lo, hi) = region
            .extent()
            .ok_or_else(|| err_at(r_w, "Create_box region does not support a bounding box"))?;
        let ntypes = parse_i64(n_w)?;
        if ntypes <= 0 {
            return Err(err_at(n_w, "Invalid atom type count in create_box command"));
        }
        if let Some(extra) = cmd.args.get(2) {
            return Err(err_at(
                extra,
                format!(
                    "create_box keyword {} is not supported by lmp-rs yet",
                    extra.text
                ),
            ));
        }
        for axis in 0..3 {
            if lo[axis] >= hi[axis] {
                return Err(err_at(r_w, "Box bounds are invalid or missing"));
            }
        }
        self.world.domain = Some(Domain {
            dimension: self.world.dimension,
            lo,
            hi,
            boundary: self.boundary,
        });
        self.world.ntypes = ntypes as usize;
        if let Some(m) = self.box_message("Created ") {
            env.out.message(&m);
        }
        // shrink-wrap margins after the message (LAMMPS prints the region's box)
        self.world.set_initial_box();
        env.out.message("  1 by 1 by 1 MPI processor grid");
        Ok(())
    }

    /// `create_atoms T box | region R | single x y z [units box|lattice] [remap yes|no] [basis i t]`.
    pub(crate) fn cmd_create_atoms(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let t0 = std::time::Instant::now();
        let domain = self.world.domain_or_err(cmd, "Create_atoms")?.clone();
        let lat = self.lattice.clone();
        {
            use LatticeStyle::*;
            let bad = if self.world.dimension == 2 {
                matches!(lat.style, Sc | Bcc | Fcc | Hcp | Diamond)
            } else {
                matches!(lat.style, Sq | Sq2 | Hex)
            };
            if bad {
                return Err(err_at(
                    &cmd.name,
                    "Lattice style incompatible with simulation dimension",
                ));
            }
        }
        let t_w = cmd.arg(0, "atom type")?;
        let style_w = cmd.arg(1, "create_atoms style (box, region or single)")?;
        let (mut style, iarg) = self.create_style(cmd, style_w)?;
        let ntype = parse_i64(t_w)?;
        let opts = self.create_options(cmd, iarg, ntype, lat.basis.len())?;
        if let CreateStyle::Random(r) = &mut style {
            r.overlap = opts.overlap;
            r.maxtry = opts.maxtry.unwrap_or(DEFAULT_MAXTRY);
        }
        if ntype <= 0 || ntype as usize > self.world.ntypes {
            return Err(err_at(t_w, "Invalid atom type in create_atoms command"));
        }
        let (created, failed) = self.create_sites(&style, &opts, &lat, &domain, style_w, ntype)?;
        if failed > 0 {
            if let CreateStyle::Random(r) = &style {
                env.out.message(&format!(
                    "WARNING: Only inserted {} particles out of {} (src/src/create_atoms.cpp:937)",
                    created.len(),
                    r.n
                ));
            }
        }
        let mut next = self.world.atoms.tag.iter().copied().max().unwrap_or(0);
        let count = created.len();
        for (x, t) in created {
            next += 1;
            self.world.atoms.push_default(next, t, x);
        }
        self.natoms_ref = self.world.atoms.len();
        env.out.message(&format!("Created {count} atoms"));
        let prefix = if opts.lattice_units {
            "  using lattice units in "
        } else {
            "  using box units in "
        };
        if let Some(m) = self.box_message(prefix) {
            env.out.message(&m);
        }
        let secs =
            c_format("%.3f", &[FmtArg::Float(t0.elapsed().as_secs_f64())]).unwrap_or_default();
        env.out
            .message(&format!("  create_atoms CPU = {secs} seconds"));
        match opts.refused {
            Some(d) => Err(d),
            None => Ok(()),
        }
    }

    /// The create_atoms style and the index of the first keyword after its arguments.
    fn create_style(
        &self,
        cmd: &Command,
        style_w: &Word,
    ) -> Result<(CreateStyle, usize), Diagnostic> {
        Ok(match style_w.text.as_str() {
            "box" => (CreateStyle::Box, 2),
            "region" => {
                let r = cmd.arg(2, "region ID")?;
                let ri = self
                    .regions
                    .iter()
                    .position(|x| x.id == r.text)
                    .ok_or_else(|| err_at(r, "Create_atoms region ID does not exist"))?;
                (CreateStyle::Region(ri), 3)
            }
            "single" => {
                let x = [
                    parse_f64(cmd.arg(2, "x coordinate")?)?,
                    parse_f64(cmd.arg(3, "y coordinate")?)?,
                    parse_f64(cmd.arg(4, "z coordinate")?)?,
                ];
                (CreateStyle::Single(x), 5)
            }
            "random" => {
                let n_w = cmd.arg(2, "number of atoms")?;
                let seed_w = cmd.arg(3, "random seed")?;
                let r = cmd.arg(4, "region ID or NULL")?;
                let region = if r.text == "NULL" {
                    None
                } else {
                    Some(
                        self.regions
                            .iter()
                            .position(|x| x.id == r.text)
                            .ok_or_else(|| err_at(r, "Create_atoms region ID does not exist"))?,
                    )
                };
                let n = parse_i64(n_w)?;
                let seed = parse_i64(seed_w)?;
                if n < 0 {
                    return Err(illegal(cmd, n_w, "the number of atoms must be >= 0"));
                }
                if seed <= 0 || seed > i64::from(i32::MAX) {
                    return Err(illegal(cmd, seed_w, "the seed must be a positive integer"));
                }
                (
                    CreateStyle::Random(Random {
                        n: n as usize,
                        seed: seed as i32,
                        region,
                        overlap: None,
                        maxtry: DEFAULT_MAXTRY,
                        bounded: self.world.lammps.semantics().create_atoms_overlap,
                    }),
                    5,
                )
            }
            _ => {
                return Err(illegal(
                    cmd,
                    style_w,
                    "style must be box, region, single or random",
                ))
            }
        })
    }

    /// The keywords `basis`, `units`, `remap` from word `iarg` on.
    fn create_options(
        &self,
        cmd: &Command,
        mut iarg: usize,
        ntype: i64,
        nbasis: usize,
    ) -> Result<CreateOptions, Diagnostic> {
        let mut o = CreateOptions {
            basistype: vec![ntype; nbasis],
            lattice_units: true,
            remap: false,
            overlap: None,
            maxtry: None,
            refused: None,
        };
        let has_overlap = self.world.lammps.semantics().create_atoms_overlap;
        while iarg < cmd.args.len() {
            let kw = &cmd.args[iarg];
            match kw.text.as_str() {
                "basis" => {
                    let ib = parse_i64(cmd.arg(iarg + 1, "basis index")?)?;
                    let it = parse_i64(cmd.arg(iarg + 2, "basis type")?)?;
                    if ib <= 0 || ib as usize > nbasis || it <= 0 || it as usize > self.world.ntypes
                    {
                        return Err(err_at(kw, "Invalid basis setting in create_atoms command"));
                    }
                    o.basistype[(ib - 1) as usize] = it;
                    iarg += 3;
                }
                "units" => {
                    let v = cmd.arg(iarg + 1, "units value")?;
                    o.lattice_units = match v.text.as_str() {
                        "box" => false,
                        "lattice" => true,
                        _ => return Err(illegal(cmd, v, "units must be box or lattice")),
                    };
                    iarg += 2;
                }
                "remap" => {
                    let v = cmd.arg(iarg + 1, "remap value")?;
                    o.remap = crate::engine::setup::args::parse_yes_no(cmd, v)?;
                    iarg += 2;
                }
                "overlap" | "maxtry" if has_overlap => {
                    let v = cmd.arg(iarg + 1, &format!("{} value", kw.text))?;
                    if kw.text == "overlap" {
                        let d = parse_f64(v)?;
                        if d <= 0.0 {
                            return Err(err_at(
                                v,
                                format!("Illegal create_atoms overlap value: {}", v.text),
                            ));
                        }
                        o.overlap = Some(d);
                    } else {
                        let n = parse_i64(v)?;
                        if n <= 0 {
                            return Err(err_at(
                                v,
                                format!("Illegal create_atoms maxtry value {}", v.text),
                            ));
                        }
                        o.maxtry = Some(n as usize);
                    }
                    iarg += 2;
                }
                "overlap" | "maxtry" => {
                    return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))
                        .with_help("LAMMPS 29 Sep 2021 has no overlap/maxtry keywords; a later release does (lmp-rs -lammps 2025)"))
                }
                "mol" | "var" | "set" | "rotate" | "ratio" | "subset" => {
                    let refused = err_at(
                        kw,
                        format!(
                            "create_atoms keyword {} is not supported by lmp-rs yet",
                            kw.text
                        ),
                    );
                    if !self.dry_run {
                        return Err(refused);
                    }
                    o.refused.get_or_insert(refused);
                    // LAMMPS's value counts: mol ID seed, var NAME, set DIM NAME,
                    // rotate THETA RX RY RZ, ratio FRAC SEED, subset N SEED
                    iarg += match kw.text.as_str() {
                        "var" => 2,
                        "rotate" => 5,
                        _ => 3,
                    };
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
        }
        Ok(o)
    }

    /// The new atoms' positions and types.
    fn create_sites(
        &self,
        style: &CreateStyle,
        o: &CreateOptions,
        lat: &Lattice,
        domain: &Domain,
        style_w: &Word,
        ntype: i64,
    ) -> Result<(Vec<Site>, usize), Diagnostic> {
        let is_lattice_style = matches!(style, CreateStyle::Box | CreateStyle::Region(_));
        if is_lattice_style && lat.basis.is_empty() {
            return Err(err_at(
                style_w,
                "Cannot create atoms with undefined lattice",
            ));
        }
        // insertion subdomain; for lattice styles shifted inward on periodic axes so a
        // site on the upper periodic face is not created twice
        let mut sublo = domain.lo;
        let mut subhi = domain.hi;
        if is_lattice_style {
            for axis in 0..3 {
                if domain.periodic(axis) {
                    let eps = domain.len(axis) * 1.0e-6;
                    sublo[axis] -= eps;
                    subhi[axis] -= 2.0 * eps;
                }
            }
        }
        let inside = |x: &[f64; 3]| (0..3).all(|k| x[k] >= sublo[k] && x[k] < subhi[k]);
        match style {
            CreateStyle::Random(r) => {
                let region = r.region.and_then(|ri| self.regions.get(ri));
                r.sites(domain, region, &self.world.atoms, ntype as usize, style_w)
            }
            &CreateStyle::Single(mut x) => {
                let mut created = Vec::new();
                if o.lattice_units {
                    x[0] *= lat.spacing[0];
                    x[1] *= lat.spacing[1];
                    x[2] *= lat.spacing[2];
                }
                if o.remap {
                    x = remap_into(domain, x);
                }
                if inside(&x) {
                    created.push((x, ntype as usize));
                }
                Ok((created, 0))
            }
            CreateStyle::Box | CreateStyle::Region(_) => {
                let region = match style {
                    &CreateStyle::Region(ri) => self.regions.get(ri).cloned(),
                    _ => None,
                };
                lattice_sites(lat, domain, region.as_ref(), &o.basistype, inside, style_w)
                    .map(|v| (v, 0))
            }
        }
    }
}

/// Where `create_atoms` puts atoms.
enum CreateStyle {
    Box,
    /// The index into the engine's regions.
    Region(usize),
    Single([f64; 3]),
    Random(Random),
}

/// The keywords of `create_atoms`.
struct CreateOptions {
    basistype: Vec<i64>,
    lattice_units: bool,
    remap: bool,
    /// `overlap D`, `maxtry N` (LAMMPS 2025's random style).
    overlap: Option<f64>,
    maxtry: Option<usize>,
    /// A keyword lmp-rs does not implement, met by `check`: it creates the atoms without
    /// it and reports the refusal afterwards, so that later commands see atoms instead of
    /// failing with false follow-on errors ("Set command with no atoms existing").
    refused: Option<Diagnostic>,
}

/// Map a point into the periodic box (LAMMPS `Domain::remap` without image bookkeeping).
fn remap_into(d: &Domain, mut x: [f64; 3]) -> [f64; 3] {
    for k in 0..3 {
        if !d.periodic(k) {
            continue;
        }
        let len = d.len(k);
        if x[k] < d.lo[k] {
            x[k] += len;
        }
        if x[k] >= d.hi[k] {
            x[k] -= len;
        }
        x[k] = x[k].max(d.lo[k]);
    }
    x
}

/// CreateAtoms::add_lattice: the lattice sites (in LAMMPS's k, j, i, basis order) in
/// the box or the region's extent, kept if inside the region and the insertion box.
fn lattice_sites(
    lat: &Lattice,
    domain: &Domain,
    region: Option<&Region>,
    basistype: &[i64],
    inside: impl Fn(&[f64; 3]) -> bool,
    style_w: &Word,
) -> Result<Vec<([f64; 3], usize)>, Diagnostic> {
    let mut created: Vec<([f64; 3], usize)> = Vec::new();
    let nbasis = lat.basis.len();
    let mut blo = domain.lo;
    let mut bhi = domain.hi;
    if let Some((rlo, rhi)) = region.and_then(|r| r.extent()) {
        for k in 0..3 {
            if rlo[k] > blo[k] {
                blo[k] = if rlo[k] > bhi[k] { bhi[k] } else { rlo[k] };
            }
            if rhi[k] < bhi[k] {
                bhi[k] = if rhi[k] < blo[k] { blo[k] } else { rhi[k] };
            }
        }
    }
    let mut lmin = [1.0e30f64; 3];
    let mut lmax = [-1.0e30f64; 3];
    for corner in 0..8 {
        let p = [
            if corner & 1 == 0 { blo[0] } else { bhi[0] },
            if corner & 2 == 0 { blo[1] } else { bhi[1] },
            if corner & 4 == 0 { blo[2] } else { bhi[2] },
        ];
        let q = lat.box2lattice(p);
        for k in 0..3 {
            lmin[k] = lmin[k].min(q[k]);
            lmax[k] = lmax[k].max(q[k]);
        }
    }
    // C++ static_cast<int> truncates toward zero, and gives INT_MIN out of range on x86
    // (a 1e30 box then makes hi < lo: no sites, as in LAMMPS); one extra cell each side
    let c_int = |v: f64| -> i32 {
        if v > -2147483649.0 && v < 2147483648.0 {
            v as i32
        } else {
            i32::MIN
        }
    };
    let lo_i =
        |v: f64| -> i64 { i64::from(c_int(v).wrapping_sub(1).wrapping_sub(i32::from(v < 0.0))) };
    let hi_i = |v: f64| -> i64 { i64::from(c_int(v).wrapping_add(1)) };
    let (ilo, ihi) = (lo_i(lmin[0]), hi_i(lmax[0]));
    let (jlo, jhi) = (lo_i(lmin[1]), hi_i(lmax[1]));
    let (klo, khi) = (lo_i(lmin[2]), hi_i(lmax[2]));
    let span = |lo: i64, hi: i64| (hi - lo + 1).max(0) as f64;
    let ncells = span(ilo, ihi) * span(jlo, jhi) * span(klo, khi);
    if ncells * nbasis as f64 > 2.0e9 {
        return Err(err_at(
            style_w,
            "Create_atoms lattice size overflow on 1 or more procs",
        ));
    }
    for k in klo..=khi {
        for j in jlo..=jhi {
            for i in ilo..=ihi {
                for (m, b) in lat.basis.iter().enumerate() {
                    let x = lat.lattice2box([i as f64 + b[0], j as f64 + b[1], k as f64 + b[2]]);
                    if let Some(r) = region {
                        if !r.matches(x) {
                            continue;
                        }
                    }
                    if !inside(&x) {
                        continue;
                    }
                    created.push((x, basistype[m] as usize));
                }
            }
        }
    }
    Ok(created)
}
