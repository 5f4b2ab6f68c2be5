//! `c_ID[*]`-style wildcards of thermo, dump and compute reduce arguments.

use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::script::command::Word;

impl Engine {
    /// LAMMPS `utils::expand_args`: `c_ID[*]`, `c_ID[2*]`, `c_ID[*3]`, `c_ID[2*4]` (and
    /// `f_ID[*]` of a fix's global vector, in thermo) become one word per index. `global` (thermo) expands a global vector first; otherwise,
    /// and as a fallback, a per-atom array's columns. Other words pass through.
    pub(crate) fn expand_wildcards(
        &self,
        words: &[Word],
        global: bool,
    ) -> Result<Vec<Word>, Diagnostic> {
        let mut out = Vec::with_capacity(words.len());
        for w in words {
            let t = w.text.as_str();
            let expanded = (|| {
                let (kind, rest) = match t.get(..2)? {
                    "c_" => ('c', &t[2..]),
                    "f_" => ('f', &t[2..]),
                    _ => return None,
                };
                let open = rest.find('[')?;
                let close = rest[open..].find(']')? + open;
                let wc = &rest[open + 1..close];
                if !wc.contains('*') || !wc.chars().all(|c| c.is_ascii_digit() || c == '*') {
                    return None;
                }
                let id = &rest[..open];
                let tail = &rest[close + 1..];
                if kind == 'f' {
                    // a fix's global vector (thermo); lmp-rs fixes have no per-atom arrays
                    let n = self.fix_vector_len(id);
                    return (global && n > 0)
                        .then(|| (kind, id.to_string(), wc.to_string(), tail.to_string(), n));
                }
                let c = &self.computes[self.find_compute(id)?];
                let nmax = if global && c.vector_len() > 0 {
                    c.vector_len()
                } else {
                    match (c.peratom_cols(), c.local_cols()) {
                        (Some(n), _) | (None, Some(n)) if n > 0 => n,
                        _ => return None,
                    }
                };
                Some((kind, id.to_string(), wc.to_string(), tail.to_string(), nmax))
            })();
            match expanded {
                None => out.push(w.clone()),
                Some((kind, id, wc, tail, nmax)) => {
                    let range = Word {
                        text: wc,
                        ..w.clone()
                    };
                    let (lo, hi) = crate::engine::setup::args::bounds(&range, 1, nmax as i64)?;
                    for k in lo..=hi {
                        out.push(Word {
                            text: format!("{kind}_{id}[{k}]{tail}"),
                            ..w.clone()
                        });
                    }
                }
            }
        }
        Ok(out)
    }
}
