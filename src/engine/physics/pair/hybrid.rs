//! `pair_style hybrid` and `hybrid/overlay` over the granular sub-styles (`granular`,
//! `gran/hooke`, `gran/hooke/history`, `gran/hertz/history`), with LAMMPS 29 Sep 2021's
//! semantics (pair_hybrid.cpp, pair_hybrid_overlay.cpp, neighbor.cpp `morph_skip`).
//!
//! What decides the bits:
//! - the sub-styles run one after the other, in `pair_style` order, each over the whole
//!   of its own list, adding into the same force and torque arrays;
//! - a sub-style that does not own every type pair gets a skip list: the parent half
//!   size list (the one a single granular style would use) with the pairs of other
//!   styles dropped, order kept (`NPairSkipSize`); one that owns every pair uses it as is;
//! - each sub-style sums its own virial (and per-atom virial) from zero, which the
//!   hybrid then adds up; only if every sub-style can use F·r (gran/hooke, newton on)
//!   does the hybrid take the global virial as F·r of the total force instead.
//!
//! Contact history lives in the run's one per-slot buffer: `hybrid` gives every
//! sub-style the same slots (its pairs are disjoint), `hybrid/overlay` gives each its
//! own range of every slot.

use std::sync::Mutex;

use crate::diag::Diagnostic;
use crate::engine::physics::contact::stability::ContactLaw;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::pair::classic::{ClassicKind, ClassicPair};
use crate::engine::physics::pair::{constructor, ForceCall, Pair, PairInit};
use crate::engine::physics::particles::ForceAccum;
use crate::engine::setup::args;
use crate::engine::state::world::World;
use crate::script::command::Command;

/// The registry rows of the hybrid pair styles.
pub(crate) const REGISTRY: &[crate::registry::Entry] = {
    use crate::registry::{e, Kind::PairStyle, Support::Partial};
    &[
        e(
            "hybrid",
            PairStyle,
            Partial,
            "sub-styles granular and gran/*; pair_coeff I J style [k] ..., none; skip lists as LAMMPS 2021 builds them",
        ),
        e(
            "hybrid/overlay",
            PairStyle,
            Partial,
            "sub-styles granular and gran/*; each sub-style keeps its own contact history",
        ),
    ]
};

/// The constructor rows (joined in [`super::STYLES`]).
pub(crate) const STYLES: &[(&str, super::PairNew)] =
    &[("hybrid", new_hybrid), ("hybrid/overlay", new_overlay)];

fn new_hybrid(cmd: &Command, world: &World) -> Result<Box<dyn Pair>, Diagnostic> {
    Ok(Box::new(PairHybrid::new(cmd, world, false)?))
}

fn new_overlay(cmd: &Command, world: &World) -> Result<Box<dyn Pair>, Diagnostic> {
    Ok(Box::new(PairHybrid::new(cmd, world, true)?))
}

/// The sub-styles a hybrid may hold: LAMMPS's granular ones.
const SUB_STYLES: &[&str] = &[
    "granular",
    "gran/hooke",
    "gran/hooke/history",
    "gran/hertz/history",
];

#[derive(Debug)]
struct Sub {
    keyword: String,
    /// 1..=M when the keyword appears M > 1 times, else 0 (LAMMPS `multiple`).
    multiple: usize,
    pair: Box<dyn Pair>,
    /// Set by init: the type pairs this style skips (index i*(n+1)+j), None if none.
    ijskip: Option<Vec<bool>>,
    /// Set by init: (offset in a history slot, values per contact).
    hist: (usize, usize),
}

impl Clone for Sub {
    fn clone(&self) -> Self {
        Sub {
            keyword: self.keyword.clone(),
            multiple: self.multiple,
            pair: self.pair.clone_box(),
            ijskip: self.ijskip.clone(),
            hist: self.hist,
        }
    }
}

/// One sub-style's skip list (derived again when the parent list is rebuilt) and the
/// history of its slots.
#[derive(Debug, Default)]
struct SubList {
    list: NeighList,
    /// The parent slot of each entry of `list`.
    slots: Vec<usize>,
    hist: Vec<f64>,
    touch: Vec<bool>,
}

/// The evaluation's scratch: the skip lists of the parent list of `generation`.
#[derive(Debug, Default)]
struct Scratch {
    generation: Option<u64>,
    subs: Vec<SubList>,
    vatom: Vec<[f64; 6]>,
    touch_or: Vec<bool>,
}

#[derive(Debug)]
pub struct PairHybrid {
    overlay: bool,
    subs: Vec<Sub>,
    ntypes: usize,
    /// (ntypes+1)², i ≤ j: the pair was given a pair_coeff (LAMMPS `setflag`).
    setflag: Vec<bool>,
    /// (ntypes+1)², i ≤ j: the sub-styles of the pair (LAMMPS `nmap`/`map`).
    map: Vec<Vec<usize>>,
    stride: usize,
    beyond: bool,
    rescale: bool,
    scratch: Mutex<Scratch>,
}

impl Clone for PairHybrid {
    fn clone(&self) -> Self {
        PairHybrid {
            overlay: self.overlay,
            subs: self.subs.clone(),
            ntypes: self.ntypes,
            setflag: self.setflag.clone(),
            map: self.map.clone(),
            stride: self.stride,
            beyond: self.beyond,
            rescale: self.rescale,
            scratch: Mutex::new(Scratch::default()),
        }
    }
}

/// A word that ends a sub-style's settings: the name of a pair style (`none` is not
/// one: LAMMPS hands it to the sub-style as a setting).
fn is_style_name(w: &str) -> bool {
    w != "none"
        && (constructor(w).is_some()
            || crate::registry::find(crate::registry::Kind::PairStyle, w).is_some()
            || w.starts_with("hybrid"))
}

impl PairHybrid {
    /// `pair_style hybrid[/overlay] style1 args1 style2 args2 ...` (LAMMPS `settings`).
    fn new(cmd: &Command, world: &World, overlay: bool) -> Result<Self, Diagnostic> {
        let a = &cmd.args[1..];
        if a.is_empty() {
            return Err(args::missing(cmd, "sub-styles").with_help(
                "pair_style hybrid style1 args ... (LAMMPS: Illegal pair_style command)",
            ));
        }
        let mut subs: Vec<Sub> = Vec::new();
        let mut k = 0;
        while k < a.len() {
            let w = &a[k];
            if w.text.starts_with("hybrid") {
                return Err(Diagnostic::error_at(
                    w.span,
                    "Pair style hybrid cannot have hybrid as an argument",
                ));
            }
            if w.text == "none" {
                return Err(Diagnostic::error_at(
                    w.span,
                    "Pair style hybrid cannot have none as an argument",
                ));
            }
            let new = constructor(&w.text).filter(|_| SUB_STYLES.contains(&w.text.as_str()));
            let Some(new) = new else {
                return Err(Diagnostic::error_at(
                    w.span,
                    format!("Unrecognized pair style '{}'", w.text),
                )
                .with_help(format!(
                    "lmp-rs's pair_style hybrid takes the sub-styles {}",
                    SUB_STYLES.join(", ")
                )));
            };
            let mut end = k + 1;
            while end < a.len() && !is_style_name(&a[end].text) {
                end += 1;
            }
            let sub_cmd = Command {
                name: cmd.name.clone(),
                args: a[k..end].to_vec(),
                span: cmd.span,
                text: cmd.text.clone(),
            };
            subs.push(Sub {
                keyword: w.text.clone(),
                multiple: 0,
                pair: new(&sub_cmd, world)?,
                ijskip: None,
                hist: (0, 0),
            });
            k = end;
        }
        for i in 0..subs.len() {
            let same = |j: usize| subs[j].keyword == subs[i].keyword;
            let count = (0..subs.len()).filter(|&j| same(j)).count();
            let rank = (0..=i).filter(|&j| same(j)).count();
            subs[i].multiple = if count > 1 { rank } else { 0 };
        }
        let n1 = world.ntypes + 1;
        Ok(PairHybrid {
            overlay,
            subs,
            ntypes: world.ntypes,
            setflag: vec![false; n1 * n1],
            map: vec![Vec::new(); n1 * n1],
            stride: 0,
            beyond: false,
            rescale: false,
            scratch: Mutex::new(Scratch::default()),
        })
    }

    /// The sub-style `pair_coeff` names (`None`: the word `none`) and how many words
    /// (style, index) it took.
    fn coeff_target(&self, cmd: &Command) -> Result<(Option<usize>, usize), Diagnostic> {
        let a = &cmd.args;
        let w = &a[2];
        for (m, s) in self.subs.iter().enumerate() {
            if s.keyword != w.text {
                continue;
            }
            if s.multiple == 0 {
                return Ok((Some(m), 1));
            }
            let Some(kw) = a.get(3) else {
                return Err(
                    Diagnostic::error_at(w.span, "Incorrect args for pair coefficients").with_help(
                        format!(
                            "{} is used more than once: give its index after the name",
                            w.text
                        ),
                    ),
                );
            };
            if args::int(kw, "sub-style index")? == s.multiple as i64 {
                return Ok((Some(m), 2));
            }
        }
        if w.text == "none" {
            return Ok((None, 1));
        }
        let msg = if self.overlay {
            "Pair coeff for hybrid has invalid style".to_string()
        } else {
            format!("Pair coeff for hybrid has invalid style: {}", w.text)
        };
        Err(Diagnostic::error_at(w.span, msg))
    }

    fn allocate(&mut self, ntypes: usize) {
        if self.ntypes != ntypes || self.setflag.is_empty() {
            let n1 = ntypes + 1;
            self.ntypes = ntypes;
            self.setflag = vec![false; n1 * n1];
            self.map = vec![Vec::new(); n1 * n1];
        }
    }

    /// LAMMPS `init_style`'s skip flags of sub-style `m`, from the map before mixing: a
    /// pair is kept if mapped to `m`, or unset with both I,I and J,J mapped to `m` only.
    fn skip_flags(&self, m: usize) -> Option<Vec<bool>> {
        let n = self.ntypes;
        let n1 = n + 1;
        let mut ijskip = vec![true; n1 * n1];
        let only = |t: usize| self.map[t * n1 + t].as_slice() == [m];
        for i in 1..=n {
            for j in i..=n {
                let mapped = &self.map[i * n1 + j];
                if mapped.contains(&m) || (mapped.is_empty() && only(i) && only(j)) {
                    ijskip[i * n1 + j] = false;
                    ijskip[j * n1 + i] = false;
                }
            }
        }
        let any = (1..=n).any(|i| (1..=n).any(|j| ijskip[i * n1 + j]));
        any.then_some(ijskip)
    }

    /// The history layout of the sub-styles after their init: hybrid shares the slots,
    /// overlay gives each its own range.
    fn lay_out_history(&mut self) -> Result<(), Diagnostic> {
        let (mut stride, mut beyond, mut rescale) = (0, false, false);
        let mut with_history = 0;
        for s in &mut self.subs {
            let (dnum, b, r) = s.pair.history_layout();
            let offset = if self.overlay { stride } else { 0 };
            s.hist = (offset, dnum);
            stride = if self.overlay {
                stride + dnum
            } else {
                stride.max(dnum)
            };
            beyond |= b;
            rescale |= r;
            with_history += usize::from(dnum > 0);
        }
        if rescale && with_history > 1 {
            return Err(Diagnostic::error(
                "pair_style hybrid: a granular sub-style with a rescale tangential model beside another sub-style with contact history is not supported by lmp-rs yet",
            ));
        }
        (self.stride, self.beyond, self.rescale) = (stride, beyond, rescale);
        Ok(())
    }
}

impl Pair for PairHybrid {
    fn name(&self) -> &'static str {
        if self.overlay {
            "hybrid/overlay"
        } else {
            "hybrid"
        }
    }

    /// LAMMPS deletes the old sub-styles and their coefficients.
    fn restyle(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        *self = PairHybrid::new(cmd, world, self.overlay)?;
        Ok(())
    }

    fn coeff(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        let a = &cmd.args;
        if a.len() < 3 {
            return Err(args::missing(cmd, "I J sub-style")
                .with_help("LAMMPS: Incorrect args for pair coefficients"));
        }
        self.allocate(world.ntypes);
        let (ilo, ihi) = args::type_range(&a[0], self.ntypes)?;
        let (jlo, jhi) = args::type_range(&a[1], self.ntypes)?;
        let (target, used) = self.coeff_target(cmd)?;
        if let Some(m) = target {
            let mut sub_args = vec![a[0].clone(), a[1].clone()];
            sub_args.extend(a[2 + used..].iter().cloned());
            let sub_cmd = Command {
                name: cmd.name.clone(),
                args: sub_args,
                span: cmd.span,
                text: cmd.text.clone(),
            };
            self.subs[m].pair.coeff(&sub_cmd, world)?;
        }
        // the sub-style's own pair_coeff set every pair I <= J of the ranges
        let n1 = self.ntypes + 1;
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                let k = i * n1 + j;
                self.setflag[k] = true;
                match target {
                    None => self.map[k].clear(),
                    Some(m) if self.overlay => {
                        if !self.map[k].contains(&m) {
                            self.map[k].push(m);
                        }
                    }
                    Some(m) => self.map[k] = vec![m],
                }
                count += 1;
            }
        }
        if count == 0 {
            return Err(Diagnostic::error_at(
                a[1].span,
                "Incorrect args for pair coefficients",
            ));
        }
        Ok(())
    }

    fn init(&mut self, ctx: &PairInit) -> Result<Vec<f64>, Diagnostic> {
        self.allocate(ctx.world.ntypes);
        let n = self.ntypes;
        let n1 = n + 1;
        for (m, s) in self.subs.iter().enumerate() {
            let used = (1..=n).any(|i| (i..=n).any(|j| self.map[i * n1 + j].contains(&m)));
            if !used {
                return Err(Diagnostic::error("Pair hybrid sub-style is not used")
                    .with_help(format!("give `pair_coeff I J {}` for some pair", s.keyword)));
            }
        }
        let skips: Vec<Option<Vec<bool>>> =
            (0..self.subs.len()).map(|m| self.skip_flags(m)).collect();
        for (s, skip) in self.subs.iter_mut().zip(skips) {
            s.ijskip = skip;
        }
        // init_one: an unset pair mixes only when I,I and J,J have the same single style
        for i in 1..=n {
            for j in i..=n {
                if self.setflag[i * n1 + j] {
                    continue;
                }
                let (mi, mj) = (&self.map[i * n1 + i], &self.map[j * n1 + j]);
                if mi.len() != 1 || mj.len() != 1 || mi[0] != mj[0] {
                    return Err(Diagnostic::error(format!(
                        "All pair coeffs are not set (types {i} {j})"
                    ))
                    .with_help(format!("add `pair_coeff {i} {j} <sub-style> ...`")));
                }
                self.map[i * n1 + j] = vec![mi[0]];
            }
        }
        let mut cutsq = vec![0.0; n1 * n1];
        for m in 0..self.subs.len() {
            let mut used = vec![false; n1 * n1];
            for i in 1..=n {
                for j in i..=n {
                    if self.map[i * n1 + j].contains(&m) {
                        used[i * n1 + j] = true;
                        used[j * n1 + i] = true;
                    }
                }
            }
            let sub = self.subs[m].pair.init_subset(ctx, &used)?;
            for (k, c) in cutsq.iter_mut().enumerate() {
                if used[k] {
                    *c = f64::max(*c, sub.get(k).copied().unwrap_or(0.0));
                }
            }
        }
        self.lay_out_history()?;
        Ok(cutsq)
    }

    fn compute(&self, call: ForceCall) {
        let ForceCall {
            p,
            list,
            hist,
            touch,
            dt,
            history_update,
            newton,
            freeze_bit,
            twod,
            acc,
            kernel: _,
        } = call;
        // F·r only when no sub-style forbids it (LAMMPS `no_virial_fdotr_compute`)
        let fdotr_ok = self.subs.iter().all(|s| {
            s.pair
                .as_any()
                .downcast_ref::<ClassicPair>()
                .is_some_and(|c| c.kind == ClassicKind::Hooke)
        });
        let fdotr = fdotr_ok && newton && acc.virial_global;
        if fdotr {
            acc.virial_global = false;
        }
        let mut guard = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let scr = &mut *guard;
        let single = self.subs.len() == 1;
        let mut total_virial = [0.0f64; 6];
        let mut total_vatom = if acc.virial_atom && !single {
            std::mem::take(&mut acc.vatom)
        } else {
            Vec::new()
        };
        let direct =
            single && self.subs[0].ijskip.is_none() && self.subs[0].hist == (0, self.stride);
        // no history anywhere: the run keeps no touch flags
        let has_touch = touch.len() == list.j.len() && self.stride > 0;
        // a new parent list: derive the skip lists and take the history the rebuild
        // restored; else each skip list's history is still the one it left last time
        let mut fresh = false;
        if !direct {
            if scr.generation != Some(list.generation) || scr.subs.len() != self.subs.len() {
                fresh = true;
                scr.subs.resize_with(self.subs.len(), SubList::default);
                for (s, sl) in self.subs.iter().zip(scr.subs.iter_mut()) {
                    derive(sl, s, list, p.type_.as_slice(), p.nlocal, self.ntypes);
                }
                scr.generation = Some(list.generation);
            }
            if has_touch && self.overlay {
                scr.touch_or.clear();
                scr.touch_or.resize(touch.len(), false);
            }
        }
        for (m, s) in self.subs.iter().enumerate() {
            if !single {
                acc.virial = [0.0; 6];
                if acc.virial_atom {
                    scr.vatom.clear();
                    scr.vatom.resize(total_vatom.len(), [0.0; 6]);
                    std::mem::swap(&mut acc.vatom, &mut scr.vatom);
                }
            }
            let run =
                |list: &NeighList, hist: &mut [f64], touch: &mut [bool], acc: &mut ForceAccum| {
                    run_sub(
                        s.pair.as_ref(),
                        ForceCall {
                            p,
                            list,
                            hist,
                            touch,
                            dt,
                            history_update,
                            newton,
                            freeze_bit,
                            twod,
                            acc,
                            kernel: None,
                        },
                    )
                };
            if direct {
                run(list, hist, touch, &mut *acc);
            } else {
                let sl = &mut scr.subs[m];
                let (off, dnum) = s.hist;
                let with_history = dnum > 0 && has_touch;
                let stride = self.stride;
                if with_history && fresh {
                    for ((&slot, h), t) in sl
                        .slots
                        .iter()
                        .zip(sl.hist.chunks_exact_mut(dnum))
                        .zip(sl.touch.iter_mut())
                    {
                        let src = &hist[slot * stride + off..][..dnum];
                        h.iter_mut().zip(src).for_each(|(d, s)| *d = *s);
                        *t = touch[slot];
                    }
                }
                run(&sl.list, &mut sl.hist, &mut sl.touch, &mut *acc);
                // the parent's copy stays current: the next rebuild saves from it
                if with_history {
                    for ((&slot, h), &t) in sl
                        .slots
                        .iter()
                        .zip(sl.hist.chunks_exact(dnum))
                        .zip(&sl.touch)
                    {
                        let dst = &mut hist[slot * stride + off..][..dnum];
                        dst.iter_mut().zip(h).for_each(|(d, s)| *d = *s);
                        // hybrid's pairs are disjoint; overlay's touch if any style does
                        if self.overlay {
                            scr.touch_or[slot] |= t;
                        } else {
                            touch[slot] = t;
                        }
                    }
                }
            }
            if !single {
                for (t, v) in total_virial.iter_mut().zip(acc.virial) {
                    *t += v;
                }
                if acc.virial_atom {
                    std::mem::swap(&mut acc.vatom, &mut scr.vatom);
                    for (t, v) in total_vatom.iter_mut().zip(&scr.vatom) {
                        for c in 0..6 {
                            t[c] += v[c];
                        }
                    }
                }
            }
        }
        if !direct && has_touch && self.overlay {
            touch.copy_from_slice(&scr.touch_or);
        }
        if !single {
            acc.virial = total_virial;
            if acc.virial_atom {
                acc.vatom = total_vatom;
            }
        }
        if fdotr {
            acc.virial_global = true;
            acc.virial_fdotr(p);
        }
    }

    fn history_layout(&self) -> (usize, bool, bool) {
        (self.stride, self.beyond, self.rescale)
    }

    fn contact_law(&self, i: usize, j: usize, r_star: f64) -> Option<ContactLaw> {
        let n1 = self.ntypes + 1;
        let (a, b) = (i.min(j), i.max(j));
        let m = *self.map.get(a * n1 + b)?.first()?;
        self.subs[m].pair.contact_law(i, j, r_star)
    }

    fn lammps_only(&self) -> Option<&'static str> {
        Some("pair_style hybrid (LAMMPS)")
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn clone_box(&self) -> Box<dyn Pair> {
        Box::new(self.clone())
    }
}

/// One sub-style's compute. The classic styles run their pair loop directly: the
/// hybrid, not the sub-style, decides whether the virial is F·r.
fn run_sub(pair: &dyn Pair, mut call: ForceCall) {
    match pair.as_any().downcast_ref::<ClassicPair>() {
        Some(c) => call.half_list(c, ClassicPair::compute),
        None => pair.compute(call),
    }
}

/// Sub-style `s`'s skip list from the parent `list` (NPairSkipSize: the parent's order,
/// atoms of skipped types empty), with room for its history.
fn derive(sl: &mut SubList, s: &Sub, list: &NeighList, type_: &[usize], nlocal: usize, n: usize) {
    let n1 = n + 1;
    let l = &mut sl.list;
    l.first.clear();
    l.j.clear();
    l.touch_bit.clear();
    sl.slots.clear();
    for i in 0..nlocal {
        l.first.push(l.j.len());
        let ti = type_[i];
        for slot in list.first[i]..list.first[i + 1] {
            let j = list.j[slot];
            let keep = match &s.ijskip {
                None => true,
                Some(sk) => !sk[ti * n1 + type_[j as usize]],
            };
            if keep {
                l.j.push(j);
                l.touch_bit.push(list.touch_bit[slot]);
                sl.slots.push(slot);
            }
        }
    }
    l.first.push(l.j.len());
    l.generation = list.generation;
    sl.hist.clear();
    sl.hist.resize(sl.slots.len() * s.hist.1, 0.0);
    sl.touch.clear();
    sl.touch.resize(sl.slots.len(), false);
}
