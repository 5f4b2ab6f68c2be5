//! Contact history saved across a neighbour rebuild (`FixNeighHistory::pre_exchange` /
//! `post_neighbor`), looked up by owner tag.
//!
//! The table holds, for each owner tag, its (partner tag, offset into the saved values)
//! entries in the order they were saved, which is what the restore's "first entry with
//! this partner" lookup depends on. It is built once per rebuild from a flat list: a
//! counting sort by tag when the tags are dense (the usual case: 1..=natoms), otherwise a
//! stable sort. A `HashMap` of `Vec`s did the same with one hash and one allocation per
//! owner; it was ~95 of the ~1140 instructions per atom-step of the paper deck's shear
//! phase (one rebuild per ~20 steps there).

use std::collections::HashMap;

use super::Physics;

/// Saved entries grouped by owner tag, each group in insertion order.
#[derive(Clone, Debug, Default)]
pub struct PartnerTable {
    /// Dense: `rows[first[t - lo]..first[t - lo + 1]]` are tag t's entries.
    dense: bool,
    lo: i64,
    /// The distinct owner tags, ascending. Sparse: group k is `rows[first[k]..first[k+1]]`.
    keys: Vec<i64>,
    first: Vec<usize>,
    rows: Vec<(i64, usize)>,
    /// `rows` as (partner, code) u32 pairs when every one fits (half the memory; a
    /// reneighbouring's table holds two entries per touching contact).
    compact: Option<Vec<[u32; 2]>>,
}

/// One owner's entries, in save order.
#[derive(Clone, Copy, Debug)]
pub enum Group<'a> {
    Wide(&'a [(i64, usize)]),
    Compact(&'a [[u32; 2]]),
}

impl Group<'_> {
    pub fn is_empty(&self) -> bool {
        match self {
            Group::Wide(r) => r.is_empty(),
            Group::Compact(r) => r.is_empty(),
        }
    }

    /// The code of the first entry with partner tag `partner`.
    pub fn find(&self, partner: i64) -> Option<usize> {
        match self {
            Group::Wide(r) => r.iter().find(|e| e.0 == partner).map(|e| e.1),
            Group::Compact(r) => {
                let p = u32::try_from(partner).ok()?;
                r.iter().find(|e| e[0] == p).map(|e| e[1] as usize)
            }
        }
    }

    /// The (partner tag, code) entries.
    pub fn to_vec(self) -> Vec<(i64, usize)> {
        match self {
            Group::Wide(r) => r.to_vec(),
            Group::Compact(r) => r.iter().map(|e| (i64::from(e[0]), e[1] as usize)).collect(),
        }
    }
}

impl PartnerTable {
    /// From (owner tag, partner tag, value offset) entries in save order.
    pub fn new(entries: &[(i64, i64, usize)]) -> Self {
        let Some(lo) = entries.iter().map(|e| e.0).min() else {
            return PartnerTable::default();
        };
        let hi = entries.iter().map(|e| e.0).max().unwrap_or(lo);
        let span = hi.abs_diff(lo);
        if span <= 4 * entries.len() as u64 + 1024 {
            // Counting sort by tag: stable, O(entries + span).
            let span = span as usize;
            let mut first = vec![0usize; span + 2];
            for e in entries {
                first[(e.0 - lo) as usize + 1] += 1;
            }
            for t in 0..=span {
                first[t + 1] += first[t];
            }
            let mut fill = first.clone();
            let mut rows = vec![(0i64, 0usize); entries.len()];
            for e in entries {
                let slot = &mut fill[(e.0 - lo) as usize];
                rows[*slot] = (e.1, e.2);
                *slot += 1;
            }
            let keys = (0..=span)
                .filter(|&t| first[t + 1] > first[t])
                .map(|t| lo + t as i64)
                .collect();
            return PartnerTable {
                dense: true,
                lo,
                keys,
                first,
                rows,
                compact: None,
            };
        }
        let mut order: Vec<usize> = (0..entries.len()).collect();
        // stable: equal tags keep their save order
        order.sort_by_key(|&k| entries[k].0);
        let mut keys = Vec::new();
        let mut first = Vec::new();
        let mut rows = Vec::with_capacity(entries.len());
        for &k in &order {
            let e = entries[k];
            if keys.last() != Some(&e.0) {
                keys.push(e.0);
                first.push(rows.len());
            }
            rows.push((e.1, e.2));
        }
        first.push(rows.len());
        PartnerTable {
            dense: false,
            lo,
            keys,
            first,
            rows,
            compact: None,
        }
    }

    /// Refills the table with the (owner tag, partner tag, code) entries `each`
    /// produces, in save order, reusing its buffers; `each` is called twice and must
    /// produce the same entries both times. With `dense`, every owner tag lies in
    /// `lo..=hi` and the entries are counted, then placed (no list of all entries is
    /// kept: at a reneighbouring that list was the largest transient, 24 B per entry).
    pub fn refill(
        &mut self,
        lo: i64,
        hi: i64,
        dense: bool,
        each: impl Fn(&mut dyn FnMut(i64, i64, usize)),
    ) {
        if !dense || hi < lo {
            let mut entries = Vec::new();
            each(&mut |o, j, k| entries.push((o, j, k)));
            *self = PartnerTable::new(&entries);
            return;
        }
        let span = hi.abs_diff(lo) as usize;
        // Counts at [t + 2], prefix sums: [t + 1] is where tag t's group starts and is
        // its cursor while filling, after which [t] is the start and [t + 1] the end.
        let first = &mut self.first;
        first.clear();
        first.resize(span + 3, 0);
        let mut fits = true;
        each(&mut |o, j, k| {
            if let Some(c) = first.get_mut(o.abs_diff(lo) as usize + 2) {
                *c += 1;
            }
            fits &= u32::try_from(j).is_ok() && u32::try_from(k).is_ok();
        });
        for t in 2..span + 3 {
            first[t] += first[t - 1];
        }
        let n = first[span + 2];
        let mut compact = self.compact.take().unwrap_or_default();
        if fits {
            self.rows = Vec::new();
            compact.clear();
            compact.resize(n, [0, 0]);
            each(&mut |o, j, k| {
                if let Some(c) = first.get_mut(o.abs_diff(lo) as usize + 1) {
                    if let Some(r) = compact.get_mut(*c) {
                        *r = [j as u32, k as u32];
                    }
                    *c += 1;
                }
            });
            self.compact = Some(compact);
        } else {
            let rows = &mut self.rows;
            rows.clear();
            rows.resize(n, (0, 0));
            each(&mut |o, j, k| {
                if let Some(c) = first.get_mut(o.abs_diff(lo) as usize + 1) {
                    if let Some(r) = rows.get_mut(*c) {
                        *r = (j, k);
                    }
                    *c += 1;
                }
            });
        }
        first.pop();
        // dense: the owner tags are found from `first` when asked for
        self.keys.clear();
        self.dense = true;
        self.lo = lo;
    }

    /// From a map of owner tag to entries (restart files).
    pub fn from_map(map: &HashMap<i64, Vec<(i64, usize)>>) -> Self {
        let entries: Vec<(i64, i64, usize)> = map
            .iter()
            .flat_map(|(&t, v)| v.iter().map(move |&(j, k)| (t, j, k)))
            .collect();
        PartnerTable::new(&entries)
    }

    /// The owner tags that have entries, ascending.
    pub fn keys(&self) -> Vec<i64> {
        if !self.dense {
            return self.keys.clone();
        }
        (0..self.first.len().saturating_sub(1))
            .filter(|&t| self.first[t + 1] > self.first[t])
            .map(|t| self.lo + t as i64)
            .collect()
    }

    /// The entries of owner `tag`, in save order (empty when it has none).
    pub fn get(&self, tag: i64) -> Group<'_> {
        let empty = Group::Wide(&[]);
        let g = if self.dense {
            match tag.checked_sub(self.lo) {
                Some(d) if d >= 0 && (d as u64) < self.first.len().saturating_sub(1) as u64 => {
                    d as usize
                }
                _ => return empty,
            }
        } else {
            match self.keys.binary_search(&tag) {
                Ok(g) => g,
                Err(_) => return empty,
            }
        };
        let (Some(&s), Some(&e)) = (self.first.get(g), self.first.get(g + 1)) else {
            return empty;
        };
        match &self.compact {
            Some(c) => Group::Compact(c.get(s..e).unwrap_or(&[])),
            None => Group::Wide(self.rows.get(s..e).unwrap_or(&[])),
        }
    }
}

/// Contact history saved before a rebuild: for each owner tag, (partner tag, values).
pub(super) type Partners = HashMap<i64, Vec<(i64, usize)>>;

/// Contact history saved across a rebuild: per owner tag, (partner tag, code) entries,
/// code = offset into `values` << 1, | 1 for the partner side's view (the values
/// negated, except a rescale variant's contact radius, value 3).
#[derive(Debug, Default)]
pub(super) struct SavedHistory {
    pub(super) table: PartnerTable,
    pub(super) values: Vec<f64>,
    pub(super) rescale: bool,
}

impl SavedHistory {
    /// The values of entry `code` into `dst` (one contact's worth).
    pub(super) fn values_into(&self, code: usize, dst: &mut [f64]) {
        decode_values(&self.values, code, self.rescale, dst);
    }
}

/// See [`SavedHistory`]: the values an entry's code names.
pub(super) fn decode_values(values: &[f64], code: usize, rescale: bool, dst: &mut [f64]) {
    let k = code >> 1;
    let Some(src) = values.get(k..k + dst.len()) else {
        return;
    };
    if code & 1 == 0 {
        dst.copy_from_slice(src);
    } else {
        for (c, (d, &v)) in dst.iter_mut().zip(src).enumerate() {
            *d = if rescale && c == 3 { v } else { -v };
        }
    }
}

impl Physics {
    /// `FixNeighHistory::pre_exchange`: every touching slot's values go into per-owner
    /// partner lists keyed by tag; the partner side gets the negated values (rescale
    /// variants keep the sign of the stored contact radius). The table's codes point into
    /// the current `hist` (see [`SavedHistory`]); nothing is copied.
    pub(super) fn save_history(&self) -> PartnerTable {
        let mut table = PartnerTable::default();
        self.save_history_into(&mut table);
        table
    }

    /// [`Physics::save_history`] into `table`'s buffers.
    pub(super) fn save_history_into(&self, table: &mut PartnerTable) {
        let rs = &self.run;
        let dnum = rs.dnum;
        let p = &rs.p;
        let nlocal = p.nlocal;
        if rs.list.first.len() != nlocal + 1 || nlocal == 0 {
            *table = PartnerTable::default();
            return;
        }
        let key = |i: usize| rs.new_tags.as_ref().map_or(p.tag[i], |t| t[i]);
        // Newton on: ghost partners go to the owner, under its current ID.
        let owners = (rs.new_tags.is_some() && rs.newton).then(|| rs.comm.owners(p));
        let touching = |slot: usize| rs.touch.get(slot).copied().unwrap_or(false);
        let slots = |i: usize| rs.list.first[i]..rs.list.first[i + 1];
        let each = |emit: &mut dyn FnMut(i64, i64, usize)| {
            for i in 0..nlocal {
                for slot in slots(i) {
                    if !touching(slot) {
                        continue;
                    }
                    let j = rs.list.j[slot] as usize;
                    emit(key(i), p.tag[j], (slot * dnum) << 1);
                    if j < nlocal {
                        emit(key(j), p.tag[i], (slot * dnum) << 1 | 1);
                    }
                }
            }
            // the ghost partners' entries arrive after the owners' own (reverse comm)
            if rs.newton {
                for i in 0..nlocal {
                    for slot in slots(i) {
                        let j = rs.list.j[slot] as usize;
                        if j < nlocal || !touching(slot) {
                            continue;
                        }
                        let owner = owners.as_ref().map_or(j, |o| o[j]);
                        emit(key(owner), p.tag[i], (slot * dnum) << 1 | 1);
                    }
                }
            }
        };
        let (mut lo, mut hi) = (i64::MAX, i64::MIN);
        for i in 0..nlocal {
            lo = lo.min(key(i));
            hi = hi.max(key(i));
        }
        let dense = hi.abs_diff(lo) <= 4 * nlocal as u64 + 1024;
        table.refill(lo, hi, dense, each);
    }

    /// [`Physics::save_history`] before a rebuild: the table and the history it points
    /// into (swapped with the spare buffer, which becomes the new history); hand it
    /// back with [`Physics::keep_history`] after the restore.
    pub(super) fn take_history(&mut self) -> SavedHistory {
        let mut saved = std::mem::take(&mut self.run.saved);
        self.save_history_into(&mut saved.table);
        std::mem::swap(&mut saved.values, &mut self.run.hist);
        saved.rescale = self.run.rescale;
        // `hist` is not the list's until the restore: an error before it leaves the
        // state for a fresh setup.
        self.run.ready = false;
        saved
    }

    /// Keeps the buffers of a restored history for the next save.
    pub(super) fn keep_history(&mut self, saved: Option<SavedHistory>) {
        if let Some(s) = saved {
            self.run.saved = s;
        }
    }

    /// `FixNeighHistory::post_neighbor`: restore values for slots touching at build time
    /// (every slot for JKR), zero the rest.
    pub(super) fn restore_history(&mut self, saved: Option<&SavedHistory>) {
        let rs = &mut self.run;
        let dnum = rs.dnum;
        let nslots = rs.list.j.len();
        rs.hist.clear();
        rs.hist.resize(nslots * dnum, 0.0);
        rs.touch.clear();
        rs.touch.resize(nslots, false);
        let Some(saved) = saved else {
            return;
        };
        let p = &rs.p;
        for i in 0..p.nlocal {
            let plist = saved.table.get(p.tag[i]);
            if plist.is_empty() {
                continue;
            }
            for slot in rs.list.first[i]..rs.list.first[i + 1] {
                if !(rs.list.touch_bit[slot] || rs.beyond_contact) {
                    continue;
                }
                let jtag = p.tag[rs.list.j[slot] as usize];
                if let Some(code) = plist.find(jtag) {
                    rs.touch[slot] = true;
                    saved.values_into(code, &mut rs.hist[slot * dnum..slot * dnum + dnum]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both layouts give each tag its entries in save order, and nothing for others.
    #[test]
    pub(super) fn groups_in_save_order() {
        let entries = [
            (5, 1, 0),
            (3, 9, 1),
            (5, 2, 2),
            (3, 9, 3),
            (7, 4, 4),
            (5, 1, 5),
        ];
        let sparse: Vec<_> = entries
            .iter()
            .map(|&(t, j, k)| (t * 1_000_000_000, j, k))
            .collect();
        for (table, scale) in [
            (PartnerTable::new(&entries), 1),
            (PartnerTable::new(&sparse), 1_000_000_000),
        ] {
            assert_eq!(table.get(5 * scale).to_vec(), [(1, 0), (2, 2), (1, 5)]);
            assert_eq!(table.get(3 * scale).to_vec(), [(9, 1), (9, 3)]);
            assert_eq!(table.get(7 * scale).to_vec(), [(4, 4)]);
            assert_eq!(table.keys(), [3 * scale, 5 * scale, 7 * scale]);
            assert_eq!(table.get(3 * scale).find(9), Some(1));
            for t in [0, 4, 6, 8, -1] {
                assert!(table.get(t * scale).is_empty());
            }
            assert!(table.get(i64::MIN).is_empty() && table.get(i64::MAX).is_empty());
        }
        for dense in [true, false] {
            let mut t = PartnerTable::new(&sparse);
            t.refill(3, 7, dense, |emit| {
                for &(o, j, k) in &entries {
                    emit(o, j, k);
                }
            });
            assert_eq!(t.get(5).to_vec(), [(1, 0), (2, 2), (1, 5)]);
            assert_eq!(t.get(3).to_vec(), [(9, 1), (9, 3)]);
            assert_eq!(t.get(7).to_vec(), [(4, 4)]);
            let found = (t.get(5).find(1), t.get(5).find(2), t.get(5).find(3));
            assert_eq!(found, (Some(0), Some(2), None));
            assert!(t.get(4).is_empty() && t.get(8).is_empty() && t.get(2).is_empty());
            assert_eq!(t.keys(), [3, 5, 7]);
        }
        let mut map = HashMap::new();
        map.insert(2i64, vec![(8i64, 1usize), (6, 0)]);
        assert_eq!(
            PartnerTable::from_map(&map).get(2).to_vec(),
            [(8, 1), (6, 0)]
        );
        assert!(PartnerTable::new(&[]).get(0).is_empty());
    }
}
