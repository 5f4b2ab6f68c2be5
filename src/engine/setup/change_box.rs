//! `change_box` for orthogonal boxes, with LAMMPS 29 Sep 2021 semantics (change_box.cpp):
//! the operations run in order; each `x|y|z final|delta|scale` and `boundary` re-derives
//! the shrink-wrap margins (`set_initial_box`); `remap` maps the group's atoms from the
//! box saved at the start (or at the last `set` / `remap`) to the current one; at the end
//! the box is shrink-wrapped again and every atom is wrapped into the periodic axes.

use crate::diag::Diagnostic;
use crate::engine::physics::pbc;
use crate::engine::setup::args::{err_at, illegal, parse_f64};
use crate::engine::setup::Handler;
use crate::engine::state::system::Face;
use crate::engine::state::world::BoxError;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::{Command, Env, Word};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "change_box",
    Cmd,
    Partial,
    "x/y/z final, delta, scale; boundary, ortho, set, remap, units; volume and triclinic refused",
)];

pub(crate) const COMMANDS: &[(&str, Handler)] = &[("change_box", Engine::cmd_change_box)];

#[derive(Clone, Copy, Debug)]
enum Op {
    Final(usize, f64, f64),
    Delta(usize, f64, f64),
    Scale(usize, f64),
    /// Index of the first of the three boundary words.
    Boundary(usize),
    Ortho,
    Set,
    Remap,
}

/// The box state atoms are remapped from (LAMMPS `save_box_state`): lo and 1/length.
#[derive(Clone, Copy)]
struct Saved {
    lo: [f64; 3],
    h_inv: [f64; 3],
}

impl Engine {
    /// `change_box group-ID parameter args ... [units box|lattice]`.
    pub(crate) fn cmd_change_box(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        self.world.domain_or_err(cmd, "Change_box")?;
        if cmd.args.len() < 2 {
            return Err(illegal(cmd, &cmd.name, "expected group-ID and parameters"));
        }
        let group = &cmd.args[0];
        let groupbit = self
            .world
            .group_bit(&group.text)
            .ok_or_else(|| err_at(group, "Could not find change_box group ID"))?;
        let (ops, lattice_units) = parse_ops(cmd, self.world.dimension)?;
        if ops.iter().any(|o| matches!(o, Op::Ortho)) && !self.dumps.is_empty() {
            return Err(err_at(
                &cmd.name,
                "Cannot change box ortho/triclinic with dumps defined",
            ));
        }
        env.out.message("Changing box ...");
        let scale = if lattice_units {
            self.lattice.spacing
        } else {
            [1.0; 3]
        };
        let move_atoms = ops.iter().any(|o| !matches!(o, Op::Ortho));
        let err = |e: BoxError| err_at(&cmd.name, e.to_string());

        // atoms into the current box, the box to the atoms, then remember it
        if let Some(d) = self.world.domain.clone() {
            pbc(&mut self.world.atoms, &d, None);
        }
        self.world.reset_box().map_err(err)?;
        self.apply_box_ops(cmd, env, ops, scale, groupbit)?;
        if self
            .world
            .domain
            .as_ref()
            .is_some_and(|d| d.shrink_wrapped())
        {
            self.world.reset_box().map_err(err)?;
        }
        if !move_atoms {
            return Ok(());
        }
        // Domain::remap of every atom (not pbc: the box may have moved far), then the box
        // follows the atoms; one process keeps atoms outside non-periodic faces (the next
        // run's exchange drops them, as LAMMPS does)
        if let Some(d) = self.world.domain.clone() {
            let atoms = &mut self.world.atoms;
            for i in 0..atoms.len() {
                let (x, image) =
                    crate::engine::setup::datafile::remap(&d, atoms.x[i], atoms.image[i]);
                atoms.x[i] = x;
                atoms.image[i] = image;
            }
        }
        self.world.reset_box().map_err(err)?;
        Ok(())
    }

    /// The box parameters in order (LAMMPS applies each, then re-sets the box).
    fn apply_box_ops(
        &mut self,
        cmd: &Command,
        env: &mut Env,
        ops: Vec<Op>,
        scale: [f64; 3],
        groupbit: u32,
    ) -> Result<(), Diagnostic> {
        let dimension = self.world.dimension;
        let a = &cmd.args;
        let mut saved = self.box_state();
        for op in ops {
            match op {
                Op::Final(axis, lo, hi) => {
                    self.edit_box(|d| {
                        d.lo[axis] = scale[axis] * lo;
                        d.hi[axis] = scale[axis] * hi;
                    });
                    self.changed_box(cmd, env)?;
                }
                Op::Delta(axis, dlo, dhi) => {
                    self.edit_box(|d| {
                        d.lo[axis] += scale[axis] * dlo;
                        d.hi[axis] += scale[axis] * dhi;
                    });
                    self.changed_box(cmd, env)?;
                }
                Op::Scale(axis, f) => {
                    self.edit_box(|d| {
                        let mid = 0.5 * (d.lo[axis] + d.hi[axis]);
                        let delta = d.lo[axis] - mid;
                        d.lo[axis] = mid + f * delta;
                        let delta = d.hi[axis] - mid;
                        d.hi[axis] = mid + f * delta;
                    });
                    self.changed_box(cmd, env)?;
                }
                Op::Boundary(first) => {
                    let b = crate::engine::setup::settings::parse_boundary(cmd, first)?;
                    if dimension == 2 && b[2][0] != Face::Periodic {
                        return Err(err_at(
                            &a[first + 2],
                            "Cannot change box z boundary to nonperiodic for a 2d simulation",
                        ));
                    }
                    self.boundary = b;
                    self.edit_box(|d| d.boundary = b);
                    // Domain::set_boundary: no image counts on non-periodic axes
                    let atoms = &mut self.world.atoms;
                    let mut reset = false;
                    for img in &mut atoms.image {
                        for (axis, faces) in b.iter().enumerate() {
                            if faces[0] != Face::Periodic && img[axis] != 0 {
                                img[axis] = 0;
                                reset = true;
                            }
                        }
                    }
                    if reset {
                        env.out
                            .message("WARNING: Resetting image flags for non-periodic dimensions");
                    }
                    self.world.set_initial_box();
                }
                Op::Ortho => {
                    self.world.set_initial_box();
                    if let Some(m) = self.box_message("  ") {
                        env.out.message(&m);
                    }
                }
                Op::Set => saved = self.box_state(),
                Op::Remap => {
                    // x2lamda with the saved box, lamda2x with the current one
                    let now = self.box_state();
                    let Some(d) = self.world.domain.as_ref() else {
                        break;
                    };
                    let h = [d.len(0), d.len(1), d.len(2)];
                    let atoms = &mut self.world.atoms;
                    for i in 0..atoms.len() {
                        if atoms.mask[i] & groupbit == 0 {
                            continue;
                        }
                        for c in 0..3 {
                            let lamda = saved.h_inv[c] * (atoms.x[i][c] - saved.lo[c]);
                            atoms.x[i][c] = h[c] * lamda + now.lo[c];
                        }
                    }
                    saved = now;
                }
            }
        }
        Ok(())
    }

    fn box_state(&self) -> Saved {
        let d = self.world.domain.as_ref();
        let mut s = Saved {
            lo: [0.0; 3],
            h_inv: [1.0; 3],
        };
        if let Some(d) = d {
            for k in 0..3 {
                s.lo[k] = d.lo[k];
                s.h_inv[k] = 1.0 / d.len(k);
            }
        }
        s
    }

    fn edit_box(&mut self, f: impl FnOnce(&mut crate::engine::state::system::Domain)) {
        if let Some(d) = self.world.domain.as_mut() {
            f(d);
        }
    }

    /// After an x/y/z operation: shrink-wrap margins from the new box, then print it.
    fn changed_box(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        if let Some(d) = &self.world.domain {
            if (0..3).any(|k| d.lo[k] >= d.hi[k]) {
                return Err(err_at(&cmd.name, "Box bounds are invalid or missing"));
            }
        }
        self.world.set_initial_box();
        if let Some(m) = self.box_message("  ") {
            env.out.message(&m);
        }
        Ok(())
    }
}

/// The box parameters in order, and whether `units lattice` (the default) applies.
fn parse_ops(cmd: &Command, dimension: usize) -> Result<(Vec<Op>, bool), Diagnostic> {
    let a = &cmd.args;
    let num = |k: usize| -> Result<f64, Diagnostic> {
        parse_f64(
            a.get(k)
                .ok_or_else(|| illegal(cmd, &a[k - 1], "missing value"))?,
        )
    };
    let mut ops = Vec::new();
    let mut k = 1;
    while k < a.len() {
        let w = &a[k];
        match w.text.as_str() {
            "x" | "y" | "z" => {
                let axis = match w.text.as_str() {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                if dimension == 2 && axis == 2 {
                    return Err(err_at(
                        w,
                        "Cannot change_box in z dimension for 2d simulation",
                    ));
                }
                let style = a
                    .get(k + 1)
                    .ok_or_else(|| illegal(cmd, w, "missing final, delta or scale"))?;
                match style.text.as_str() {
                    "final" => {
                        ops.push(Op::Final(axis, num(k + 2)?, num(k + 3)?));
                        k += 4;
                    }
                    "delta" => {
                        ops.push(Op::Delta(axis, num(k + 2)?, num(k + 3)?));
                        k += 4;
                    }
                    "scale" => {
                        ops.push(Op::Scale(axis, num(k + 2)?));
                        k += 3;
                    }
                    "volume" => {
                        return Err(err_at(
                            style,
                            "change_box volume is not supported by lmp-rs yet",
                        ))
                    }
                    _ => return Err(illegal(cmd, style, "expected final, delta or scale")),
                }
            }
            "boundary" => {
                // validated here, applied in order below
                crate::engine::setup::settings::parse_boundary(cmd, k + 1)?;
                ops.push(Op::Boundary(k + 1));
                k += 4;
            }
            "ortho" => {
                ops.push(Op::Ortho);
                k += 1;
            }
            "set" => {
                ops.push(Op::Set);
                k += 1;
            }
            "remap" => {
                ops.push(Op::Remap);
                k += 1;
            }
            "xy" | "xz" | "yz" | "triclinic" => {
                return Err(err_at(
                    w,
                    format!(
                        "change_box {} is not supported by lmp-rs yet (orthogonal boxes only)",
                        w.text
                    ),
                ))
            }
            _ => break,
        }
    }
    if ops.is_empty() {
        return Err(illegal(cmd, &a[k.min(a.len() - 1)], "no box parameter"));
    }
    let mut lattice_units = true;
    while k < a.len() {
        let w = &a[k];
        if w.text != "units" {
            return Err(illegal(cmd, w, &format!("unknown keyword '{}'", w.text)));
        }
        let u: &Word = a
            .get(k + 1)
            .ok_or_else(|| illegal(cmd, w, "missing box or lattice"))?;
        lattice_units = match u.text.as_str() {
            "box" => false,
            "lattice" => true,
            _ => return Err(illegal(cmd, u, "units must be box or lattice")),
        };
        k += 2;
    }
    Ok((ops, lattice_units))
}
