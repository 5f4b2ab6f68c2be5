//! `run N [upto] [start a] [stop b] [pre yes|no] [post yes|no]`: the run loop and the
//! output schedule (output.cpp): dumps then thermo at setup, thermo every N steps and
//! always at the last step, dumps every N steps; LAMMPS's vflag rules decide when the
//! physics must tally the global and per-atom virial.

use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support row of `run` (registry, `lmp-rs styles`).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "run",
    Command,
    Partial,
    "N, upto, start, stop, pre, post; every refused",
)];

use std::collections::BTreeSet;
use std::time::Instant;

use super::compute::Reads;
use super::output::thermo::{format_row, Lost, ThermoValue};
use super::physics::ForceFlags;
use super::setup::args::{err_at, illegal, parse_i64, parse_yes_no};
use super::Engine;
use crate::diag::Diagnostic;
use crate::io::printf::fmt_shortest;
use crate::script::command::{Command, Env, Word};

/// Per-atom bytes of the sphere arrays lmp-rs keeps (for the memory line).
const BYTES_PER_ATOM: f64 = (8 + 8 + 4 + 5 * 24 + 8 + 8 + 12) as f64;

/// The keywords of one `run` command, checked.
struct RunArgs {
    nsteps: i64,
    pre: bool,
    post: bool,
    start: Option<i64>,
    stop: Option<i64>,
}

/// A run error without a place of its own, placed at the `run` word.
fn at(name: &Word) -> impl Fn(String) -> Diagnostic + '_ {
    move |e| err_at(name, e)
}

/// The same for an error that is already a [`Diagnostic`] (without a span).
fn place(name: &Word) -> impl Fn(Diagnostic) -> Diagnostic + '_ {
    move |d| d.with_span(name.span)
}

impl Engine {
    /// IDs of the computes an output evaluates, with what they depend on.
    fn close_over(&self, mut ids: BTreeSet<String>, all: bool) -> BTreeSet<String> {
        if all {
            return self.computes.iter().map(|c| c.id.clone()).collect();
        }
        loop {
            let mut more = Vec::new();
            for id in &ids {
                if let Some(ci) = self.find_compute(id) {
                    match self.computes[ci].style.reads() {
                        Reads::Computes(read) => more.extend(read),
                        Reads::Any => return self.computes.iter().map(|c| c.id.clone()).collect(),
                    }
                }
            }
            let before = ids.len();
            ids.extend(more);
            if ids.len() == before {
                return ids;
            }
        }
    }

    fn thermo_computes(&self) -> BTreeSet<String> {
        let mut ids = BTreeSet::new();
        let mut all = false;
        for f in &self.thermo.fields {
            match &f.value {
                ThermoValue::Keyword(k) => match *k {
                    "temp" | "ke" | "etotal" => {
                        ids.insert(self.thermo_temp_id.clone());
                    }
                    "press" | "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
                        ids.insert("thermo_press".to_string());
                    }
                    "pe" => {
                        ids.insert("thermo_pe".to_string());
                    }
                    _ => {}
                },
                ThermoValue::Compute(id, _) => {
                    ids.insert(id.clone());
                }
                // fixes evaluate no compute; a variable may reference any
                ThermoValue::Fix(..) | ThermoValue::FixArray(..) => {}
                ThermoValue::Variable(_) => all = true,
            }
        }
        self.close_over(ids, all)
    }

    fn dump_computes(&self, di: usize) -> BTreeSet<String> {
        let d = &self.dumps[di];
        self.close_over(d.compute_ids().into_iter().collect(), d.uses_variables())
    }

    fn flags_for(&self, ids: &BTreeSet<String>) -> ForceFlags {
        let mut f = ForceFlags::default();
        for id in ids {
            if let Some(ci) = self.find_compute(id) {
                let c = &self.computes[ci];
                f.virial_global |= c.needs_virial_global();
                f.virial_atom |= c.needs_virial_atom();
            }
        }
        f
    }

    /// At setup LAMMPS marks every compute as wanted on the first step.
    fn setup_flags(&self) -> ForceFlags {
        let all: BTreeSet<String> = self.computes.iter().map(|c| c.id.clone()).collect();
        self.flags_for(&all)
    }

    fn step_flags(&self, step: i64, next_thermo: i64) -> ForceFlags {
        let mut ids = BTreeSet::new();
        if step == next_thermo {
            ids.extend(self.thermo_computes());
        }
        for di in 0..self.dumps.len() {
            if step % self.dumps[di].every == 0 {
                ids.extend(self.dump_computes(di));
            }
        }
        // fix ave/time's addstep_compute: its computes on its sample steps
        for a in &self.ave_times {
            if a.next_sample() == step {
                let (cs, uses_vars) = a.inputs();
                ids.extend(self.close_over(cs, uses_vars));
            }
        }
        let chunk_inputs = self
            .ave_chunks
            .iter()
            .map(|a| (a.next_sample(), a.inputs()));
        let atom_inputs = self.ave_atoms.iter().map(|a| (a.next_sample(), a.inputs()));
        for (next, (cs, uses_vars)) in chunk_inputs.chain(atom_inputs) {
            if next == step {
                ids.extend(self.close_over(cs, uses_vars));
            }
        }
        self.flags_for(&ids)
    }

    fn next_thermo_after(&self, step: i64) -> i64 {
        if self.thermo_every > 0 {
            let n = (step / self.thermo_every) * self.thermo_every + self.thermo_every;
            n.min(self.laststep)
        } else {
            self.laststep
        }
    }

    fn thermo_line(&mut self, env: &mut Env) -> Result<(), Diagnostic> {
        self.clear_compute_caches();
        self.lost_check(env)?;
        let values = self.thermo_values(&mut env.vars)?;
        let row = format_row(&self.thermo, &values)?;
        env.out.message(&row);
        Ok(())
    }

    /// `run ...`
    pub(crate) fn cmd_run(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        let ra = self.parse_run(cmd)?;
        let nt = self.world.ntimestep;
        self.firststep = nt;
        self.laststep = nt + ra.nsteps;
        self.beginstep = ra.start.unwrap_or(nt);
        self.endstep = ra.stop.unwrap_or(self.laststep);

        if self.dry_run {
            return self.run_check_mode(cmd, env, ra.pre);
        }
        let do_setup = ra.pre || !self.first_run_done;
        self.physics.begin_run();
        self.physics.set_deform_by_caller(true);
        self.physics
            .set_run_span(self.firststep, self.beginstep, self.endstep);
        self.in_run = true;
        crate::io::signal::set_in_run(true);
        let result = (|| -> Result<(), Diagnostic> {
            self.thermo.log_layout = self.world.lammps.semantics().log_layout;
            if do_setup {
                self.thermo.liggghts =
                    super::physics::pair::liggghts::is_liggghts_deck(&self.physics);
                self.run_setup(cmd, env)?;
                self.observers_init()
                    .and_then(|_| self.dumps_init())
                    .map_err(|d| d.with_span(cmd.name.span))?;
                // Modify::setup: computes first (chunk/atom lays out its bins), then the
                // fixes (ave/time, ave/chunk, ave/atom sample when their step is due)
                self.chunk_run_setup()
                    .map_err(|d| d.with_span(cmd.name.span))?;
                self.observers_end_of_step(&mut env.vars, true)
                    .map_err(|d| d.with_span(cmd.name.span))?;
            }
            let t0 = Instant::now();
            self.run_timer = Some(t0);
            self.setup_output(cmd, env, do_setup)?;
            self.run_loop(cmd, env, ra.nsteps)?;
            self.run_finish(cmd, env, &ra, t0.elapsed().as_secs_f64())
        })();
        self.in_run = false;
        crate::io::signal::set_in_run(false);
        self.in_setup_output = false;
        self.run_timer = None;
        result
    }

    /// `N [upto] [start a] [stop b] [pre yes|no] [post yes|no]`, checked against the
    /// current step as Run::command does.
    fn parse_run(&self, cmd: &Command) -> Result<RunArgs, Diagnostic> {
        let n_w = cmd.arg(0, "number of steps")?;
        if self.world.domain.is_none() {
            return Err(err_at(
                &cmd.name,
                "Run command before simulation box is defined",
            ));
        }
        // LIGGGHTS 3.8 reads N with ATOBIGINT (atoll): a leading integer, the rest ignored
        let liggghts = super::physics::pair::liggghts::is_liggghts_deck(&self.physics);
        let n_input = match parse_i64(n_w) {
            Err(_) if liggghts => atoll(&n_w.text),
            r => r?,
        };
        let (mut upto, mut pre, mut post) = (false, true, true);
        let (mut start, mut stop) = (None, None);
        let mut i = 1;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            match kw.text.as_str() {
                "upto" => {
                    upto = true;
                    i += 1;
                }
                "start" | "stop" => {
                    let v = parse_i64(cmd.arg(i + 1, "step")?)?;
                    if kw.text == "start" {
                        start = Some((v, &cmd.args[i + 1]));
                    } else {
                        stop = Some((v, &cmd.args[i + 1]));
                    }
                    i += 2;
                }
                "pre" => {
                    pre = parse_yes_no(cmd, cmd.arg(i + 1, "yes or no")?)?;
                    i += 2;
                }
                "post" => {
                    post = parse_yes_no(cmd, cmd.arg(i + 1, "yes or no")?)?;
                    i += 2;
                }
                "every" => return Err(err_at(kw, "run every is not supported by lmp-rs yet")),
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
        }
        let nt = self.world.ntimestep;
        let nsteps = if upto {
            let delta = n_input - nt;
            if delta < 0 || delta > i64::from(i32::MAX) {
                return Err(err_at(n_w, "Invalid run command upto value"));
            }
            delta
        } else {
            if n_input < 0 || n_input > i64::from(i32::MAX) {
                return Err(err_at(n_w, "Invalid run command N value"));
            }
            n_input
        };
        if let Some((s, w)) = start {
            if s < 0 {
                return Err(err_at(w, "Invalid run command start/stop value"));
            }
            if s > nt {
                return Err(err_at(w, "Run command start value is after start of run"));
            }
        }
        if let Some((s, w)) = stop {
            if s < 0 {
                return Err(err_at(w, "Invalid run command start/stop value"));
            }
            if s < nt + nsteps {
                return Err(err_at(w, "Run command stop value is before end of run"));
            }
        }
        Ok(RunArgs {
            nsteps,
            pre,
            post,
            start: start.map(|s| s.0),
            stop: stop.map(|s| s.0),
        })
    }

    /// Check mode: the physics setup is built (so its init errors surface), nothing is
    /// integrated and no output is written.
    fn run_check_mode(
        &mut self,
        cmd: &Command,
        env: &mut Env,
        pre: bool,
    ) -> Result<(), Diagnostic> {
        self.check_atom_style_dialect()?;
        if pre || !self.first_run_done {
            self.init_computes();
            self.check_local_computes()
                .map_err(|d| d.with_span(cmd.name.span))?;
            let flags = self.setup_flags();
            self.physics.apply_restart_fixes();
            self.feed_step_variables(env, self.world.ntimestep)
                .map_err(|e| err_at(&cmd.name, e.to_string()))?;
            self.physics_setup(flags, &mut env.vars)
                .map_err(|d| d.with_span(cmd.name.span))?;
            self.check_thermo_init(&env.vars)
                .and_then(|_| self.check_stl_dumps_init())
                .map_err(|d| d.with_span(cmd.name.span))?;
            self.check_coord_computes()
                .and_then(|_| self.ave_chunk_init())
                .and_then(|_| self.ave_atom_init())
                .and_then(|_| self.dumps_init())
                .map_err(|d| d.with_span(cmd.name.span))?;
            // atoms the setup dropped outside the box (the first thermo line's check)
            self.thermo.liggghts = super::physics::pair::liggghts::is_liggghts_deck(&self.physics);
            self.lost_check(env)
                .map_err(|d| d.with_span(cmd.name.span))?;
            // the first thermo line: its variables must parse and resolve every name they
            // use; check mode's values are placeholders, so errors that depend on a value
            // (a division by zero) do not count
            if let Err(d) = self.thermo_values(&mut env.vars) {
                if !depends_on_values(&d.message) {
                    return Err(d.with_span(cmd.name.span));
                }
            }
            self.first_run_done = true;
        }
        self.world.ntimestep = self.laststep;
        Ok(())
    }

    /// `-perturb SEED`: the atoms not perturbed yet move one ulp (all of them the first
    /// time there are atoms; later the ones inserted since, by their higher IDs).
    fn perturb_new_atoms(&mut self) {
        let Some(seed) = self.world.perturb else {
            return;
        };
        let w = &mut self.world;
        if w.atoms.is_empty() {
            return;
        }
        crate::engine::setup::perturb::by_one_ulp_above(
            &mut w.atoms,
            w.dimension,
            seed,
            w.perturbed_upto,
        );
        let top = w.atoms.tag.iter().copied().max().unwrap_or(0);
        w.perturbed_upto = Some(w.perturbed_upto.map_or(top, |u| u.max(top)));
    }

    /// lmp->init() and Verlet::setup: Verlet::init warns first, Neighbor::init prints
    /// its list info, then Verlet::setup announces itself (screen only).
    fn run_setup(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        let place = place(&cmd.name);
        self.perturb_new_atoms();
        self.check_atom_style_dialect()?;
        // every granular pair style adds an internal fix (NEIGH_HISTORY dummy)
        let pair = self.physics.neighbor_info(&self.world).pair_style;
        if self.physics.fix_count() == 0 && pair.is_none() {
            env.out
                .message("WARNING: No fixes defined, atoms won't move");
        }
        self.init_computes();
        self.msd_init().map_err(|d| d.with_span(cmd.name.span))?;
        self.check_local_computes()
            .map_err(|d| d.with_span(cmd.name.span))?;
        let flags = self.setup_flags();
        for note in self.physics.apply_restart_fixes() {
            env.out.message(&note);
        }
        self.feed_step_variables(env, self.world.ntimestep)
            .map_err(|e| err_at(&cmd.name, e.to_string()))?;
        self.physics_setup(flags, &mut env.vars)
            .map_err(|d| d.with_span(cmd.name.span))?;
        self.check_thermo_init(&env.vars)
            .and_then(|_| self.check_stl_dumps_init())
            .map_err(|d| d.with_span(cmd.name.span))?;
        self.check_coord_computes()
            .map_err(|d| d.with_span(cmd.name.span))?;
        self.stability_setup(env);
        self.fault_check(true).map_err(&place)?;
        self.print_init_lines(env);
        if !self.thermo.liggghts {
            self.print_neighbor_info(env)
                .map_err(|d| d.with_span(cmd.name.span))?;
        }
        self.setup_comm_warnings(env);
        env.out
            .message(&crate::engine::physics::parallel::thread_plan(
                self.world.atoms.len(),
            ));
        if !self.thermo.liggghts {
            env.out.screen_line("Setting up Verlet run ...");
            env.out
                .screen_line(&format!("  Unit style    : {}", self.world.units.name));
            env.out
                .screen_line(&format!("  Current step  : {}", self.world.ntimestep));
            env.out.screen_line(&format!(
                "  Time step     : {}",
                fmt_shortest(self.world.dt)
            ));
        }
        self.note_virial(flags);
        self.first_run_done = true;
        self.thermo.init_norm = None;
        let norm = self.thermo_norm();
        let box_change = self
            .world
            .domain
            .as_ref()
            .is_some_and(|d| d.shrink_wrapped());
        self.thermo.volume_for_box_change(box_change);
        self.thermo.init(norm);
        Ok(())
    }

    /// Atom::setup_sort_bins and CommBrick::setup's warnings.
    fn setup_comm_warnings(&mut self, env: &mut Env) {
        // Atom::setup_sort_bins: no bin size to sort with turns sorting off for
        // good (later runs with a pair style do not sort either)
        let cut = self.physics.neighbor_info(&self.world).cutneighmax;
        if self.world.sort_every > 0 && self.world.sort_binsize == 0.0 && cut == 0.0 {
            self.world.sort_every = 0;
            env.out.message(
                "WARNING: No pairwise cutoff or binsize set. Atom sorting therefore disabled.",
            );
        }
        // CommBrick::setup → Comm::get_comm_cutoff
        let user = self.world.comm_cutoff;
        if user > 0.0 && cut > user {
            env.out.message(&format!(
                "WARNING: Communication cutoff adjusted to {}",
                fmt_shortest(cut)
            ));
        }
        if cut.max(user) == 0.0 {
            env.out.message("WARNING: Communication cutoff is 0.0. No ghost atoms will be generated. Atoms may get lost.");
        }
    }

    /// Output::setup: dumps first, then the memory line and the thermo header/line.
    fn setup_output(
        &mut self,
        cmd: &Command,
        env: &mut Env,
        do_setup: bool,
    ) -> Result<(), Diagnostic> {
        let place = place(&cmd.name);
        self.in_setup_output = true;
        let step = self.world.ntimestep;
        for di in 0..self.dumps.len() {
            let d = &self.dumps[di];
            let due = step % d.every == 0 && d.last_dump != Some(step);
            let first = d.last_dump.is_none() && d.first;
            if due || first {
                self.write_dump(di, &mut env.vars).map_err(&place)?;
            }
        }
        if do_setup {
            let mb = self.world.atoms.len() as f64 * BYTES_PER_ATOM / (1024.0 * 1024.0);
            let now = std::time::SystemTime::now();
            let mut lines = self
                .thermo
                .layout()
                .setup_lines(now, mb)
                .map_err(|d| d.with_span(cmd.name.span))?;
            // LIGGGHTS's FixInsert::setup prints between "Setting up run" and the memory
            let notes = self.physics.take_setup_notes();
            let at = if self.thermo.liggghts {
                2.min(lines.len())
            } else {
                0
            };
            lines.splice(at..at, notes);
            for l in lines {
                match l.strip_prefix(crate::engine::physics::SCREEN_ONLY) {
                    Some(s) => env.out.screen_line(s),
                    None => env.out.message(&l),
                }
            }
        }
        env.out.message(&self.thermo.header());
        self.thermo_line(env).map_err(&place)?;
        self.in_setup_output = false;
        Ok(())
    }

    /// The steps: physics, then restart files, dumps and thermo when they are due.
    fn run_loop(&mut self, cmd: &Command, env: &mut Env, nsteps: i64) -> Result<(), Diagnostic> {
        let (at, place) = (at(&cmd.name), place(&cmd.name));
        let mut next_thermo = self.next_thermo_after(self.world.ntimestep);
        let progress = progress_bar(nsteps, self.world.ntimestep);
        for _ in 0..nsteps {
            let next = self.world.ntimestep + 1;
            if next % 64 == 0 {
                progress.set_position((next - self.firststep) as u64);
            }
            let flags = self.step_flags(next, next_thermo);
            self.feed_step_variables(env, next)
                .map_err(|e| at(e.to_string()))?;
            self.physics_step(flags, &mut env.vars)
                .map_err(|d| d.with_span(cmd.name.span))?;
            if self.world.ntimestep != next {
                return Err(err_at(
                    &cmd.name,
                    "internal error: physics step did not advance the timestep by one",
                ));
            }
            self.note_virial(flags);
            // fix pour books its atoms into atom->natoms (the lost-atom reference)
            let (added, warnings) = self.physics.take_inserted();
            self.natoms_ref += added;
            if added > 0 {
                self.perturb_new_atoms();
                self.msd_new_atoms();
            }
            for w in warnings {
                env.out.message(&w);
            }
            // Modify::end_of_step in fix order: fix deform between the observing fixes
            let split = self.physics.deform_observers_before().unwrap_or(u64::MAX);
            self.observers_end_of_step_in(&mut env.vars, false, |s| s <= split)
                .map_err(&place)?;
            self.physics.deform_end_of_step(&mut self.world);
            self.observers_end_of_step_in(&mut env.vars, false, |s| s > split)
                .map_err(&place)?;
            let output = next == next_thermo || self.dumps.iter().any(|d| next % d.every == 0);
            self.fault_check(output).map_err(&place)?;
            self.restart_due(next).map_err(&place)?;
            for di in 0..self.dumps.len() {
                let d = &self.dumps[di];
                // a step already dumped (e.g. before a reset_timestep) is not repeated
                if next % d.every == 0 && d.last_dump != Some(next) {
                    self.write_dump(di, &mut env.vars).map_err(&place)?;
                }
            }
            if next == next_thermo {
                self.thermo_line(env).map_err(&place)?;
                next_thermo = self.next_thermo_after(next);
            }
            if let Some(sig) = crate::io::signal::pending() {
                return Err(self.interrupted(sig, env, &cmd.name));
            }
        }
        progress.finish_and_clear();
        Ok(())
    }

    /// Verlet::cleanup and Finish::end: the loop time, Performance and the statistics.
    fn run_finish(
        &mut self,
        cmd: &Command,
        env: &mut Env,
        ra: &RunArgs,
        loop_time: f64,
    ) -> Result<(), Diagnostic> {
        let nsteps = ra.nsteps;
        // Verlet::cleanup → update_time
        self.atime += (self.world.ntimestep - self.atimestep) as f64 * self.world.dt;
        self.atimestep = self.world.ntimestep;
        let now = std::time::SystemTime::now();
        let natoms = self.world.atoms.len();
        let lines = self
            .thermo
            .layout()
            .loop_lines(loop_time, nsteps, natoms, now)
            .map_err(|d| d.with_span(cmd.name.span))?;
        for l in lines {
            env.out.message(&l);
        }
        if ra.post
            && nsteps > 0
            && self.world.dt != 0.0
            && self.world.units.name == "lj"
            && loop_time > 0.0
        {
            let t_step = loop_time / nsteps as f64;
            let step_t = 1.0 / t_step;
            let tau_day = 24.0 * 3600.0 / t_step * self.world.dt;
            let line = self
                .thermo
                .layout()
                .performance_line(tau_day, step_t, natoms)
                .map_err(|d| d.with_span(cmd.name.span))?;
            env.out.message(&line);
        }
        if ra.post {
            self.print_run_summary(env)
                .map_err(|d| d.with_span(cmd.name.span))?;
        }
        self.flush_dumps();
        Ok(())
    }

    /// SIGINT/SIGTERM arrived: the step in progress has finished; dumps are flushed and
    /// the atoms are saved as a data file, then the run stops with an error naming it.
    /// (No extra thermo line: the virials it may need were not tallied on this step.)
    fn interrupted(
        &mut self,
        sig: i32,
        env: &mut Env,
        at: &crate::script::command::Word,
    ) -> Diagnostic {
        let step = self.world.ntimestep;
        self.flush_dumps();
        let restart = format!("interrupted.{step}.restart");
        let resumable = match self.write_restart_file(&restart) {
            Ok(()) => {
                format!("; state saved to {restart} (read_restart continues the run exactly)")
            }
            Err(e) => format!("; could not write {restart}: {e}"),
        };
        env.out
            .message(&format!("Restart file written on signal {sig}: {restart}"));
        let name = format!("interrupted.{step}.data");
        let saved = match &self.world.domain {
            Some(d) => crate::io::data_file::write_atomic(
                &name,
                &crate::io::data_file::write(&super::setup::datafile::snapshot(&self.world, d)),
            )
            .map(|_| format!("; atoms also saved to {name} (read_data restores positions and velocities, not contact history)"))
            .unwrap_or_else(|e| format!("; could not write {name}: {e}")),
            None => String::new(),
        };
        env.out.flush();
        err_at(
            at,
            format!("Run interrupted by signal {sig} after step {step}{resumable}{saved}"),
        )
    }

    /// Thermo's lost-atom check (LAMMPS `Thermo::lost_check`), per `thermo_modify lost`.
    fn lost_check(&mut self, env: &mut Env) -> Result<(), Diagnostic> {
        let n = self.world.atoms.len();
        // more atoms than before means a fix (pour, deposit) added them, which LAMMPS
        // books into atom->natoms itself; only fewer atoms are lost ones
        if n >= self.natoms_ref {
            self.natoms_ref = n;
            self.note_tags();
            return Ok(());
        }
        let lost = if self.thermo.liggghts && !self.thermo.lost_set {
            Lost::Ignore
        } else {
            self.thermo.lost
        };
        let ids = self.lost_ids();
        let mut msg = format!("Lost atoms: original {} current {n}", self.natoms_ref);
        // warn keeps LAMMPS's exact text (logs are compared with lmp's)
        if !ids.is_empty() && lost == Lost::Error {
            let list: Vec<String> = ids.iter().take(10).map(|t| t.to_string()).collect();
            let more = if ids.len() > 10 { " ..." } else { "" };
            msg.push_str(&format!(
                " (atom ID {}{more} left the box by step {}{})",
                list.join(" "),
                self.world.ntimestep,
                self.unsafe_timestep()
                    .map(|c| format!("; likely cause: {c}"))
                    .unwrap_or_default()
            ));
        }
        match lost {
            Lost::Ignore => {}
            Lost::Error => return Err(Diagnostic::error(msg)),
            Lost::Warn => {
                if !self.lost_warned {
                    env.out
                        .message(&format!("WARNING: {msg} (src/thermo.cpp:445)"));
                    self.lost_warned = true;
                }
            }
        }
        // thermo stores the new total as the reference (atom->natoms = lost_check())
        self.natoms_ref = n;
        Ok(())
    }

    fn note_virial(&mut self, flags: ForceFlags) {
        let step = self.world.ntimestep;
        if flags.virial_global {
            self.virial_global_step = Some(step);
        }
        if flags.virial_atom {
            self.virial_atom_step = Some(step);
        }
    }
}

/// A progress bar for runs long enough to want one; hidden unless stderr is a terminal
/// (indicatif draws nothing then), so logs and pipes never see it.
fn progress_bar(nsteps: i64, first: i64) -> indicatif::ProgressBar {
    use std::io::IsTerminal as _;
    if nsteps < 10_000 || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(nsteps as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {percent:>3}% step {msg} ({per_sec}, eta {eta})",
    ) {
        bar.set_style(style);
    }
    bar.set_message(format!("{first}+"));
    bar
}

impl Engine {
    /// `atom_style granular` is LIGGGHTS's: a deck whose pair style is LAMMPS's is a LAMMPS
    /// deck, and LAMMPS refuses the name at that line.
    fn check_atom_style_dialect(&self) -> Result<(), Diagnostic> {
        let Some(at) = self.granular_atom_style_at else {
            return Ok(());
        };
        let liggghts = super::physics::pair::liggghts::is_liggghts_deck(&self.physics);
        if liggghts || self.physics.neighbor_info(&self.world).pair_style.is_none() {
            return Ok(());
        }
        Err(
            Diagnostic::error_at(at, "Unrecognized atom style 'granular'").with_help(
                "`granular` is LIGGGHTS's atom style; this deck's pair style is LAMMPS's, and \
                 LAMMPS knows the style as `sphere`",
            ),
        )
    }
}

/// Formula errors that come from a value (which check mode only has placeholders for), not
/// from the formula's text or the names it uses.
fn depends_on_values(message: &str) -> bool {
    const VALUE_ERRORS: &[&str] = &[
        "Divide by",
        "Modulo",
        "Sqrt of",
        "Log of",
        "Arccos of",
        "Arcsin of",
        "Invalid power expression",
        "NaN",
        "is too large",
        "is not current",
    ];
    VALUE_ERRORS.iter().any(|e| message.contains(e))
}

/// C's `atoll`: optional leading whitespace and sign, then digits; 0 when there are none.
fn atoll(s: &str) -> i64 {
    let t = s.trim_start();
    let (neg, digits) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let end = digits
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(digits.len());
    let v = digits[..end].parse::<i64>().unwrap_or(0);
    if neg {
        -v
    } else {
        v
    }
}
