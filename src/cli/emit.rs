//! `lmp-rs emit -in FILE -o DIR [--data] [--dialect lammps|liggghts] [-lammps 2021|2025]`:
//! write a deck (and a data file) that real LAMMPS (of that release) or LIGGGHTS runs
//! with the same results.

use super::{
    interpreter, parse_run_args, read_input, take_flag, usage_error, CliError, RunArgs, EXIT_ERROR,
};
use crate::emit::{Dialect, EmitOptions, Recorder};
use crate::engine::version::LammpsVersion;
use crate::engine::Engine;
use crate::io::log_streams::Output;

pub(super) fn emit(args: &[String]) -> i32 {
    let mut rest = args.to_vec();
    let parsed = (|| -> Result<(String, bool, Dialect, RunArgs), CliError> {
        let dir = take_flag(&mut rest, &["-o", "--out"], true)?.ok_or("emit needs -o DIR")?;
        let data = take_flag(&mut rest, &["--data", "-data"], false)?.is_some();
        let dialect = match take_flag(&mut rest, &["--dialect", "-dialect"], true)?.as_deref() {
            None | Some("lammps") => Dialect::Lammps,
            Some("liggghts") if data => {
                return Err("--data is not available with --dialect liggghts".into())
            }
            Some("liggghts") => Dialect::Liggghts,
            Some(other) => return Err(format!("unknown dialect {other} (lammps, liggghts)").into()),
        };
        let a = parse_run_args(&rest)?;
        if a.input.is_none() {
            return Err("emit needs -in FILE".into());
        }
        Ok((dir, data, dialect, a))
    })();
    let (dir, data, dialect, a) = match parsed {
        Ok(p) => p,
        Err(e) => return usage_error(&e),
    };
    let (name, text) = match read_input(&a) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    let mut interp = match interpreter(&a, Output::default(), false) {
        Ok(i) => i,
        Err(d) => {
            eprintln!("ERROR: {}", d.message);
            return EXIT_ERROR;
        }
    };
    if dialect == Dialect::Liggghts && a.lammps != LammpsVersion::Lammps2021 {
        return usage_error(
            &"-lammps chooses a LAMMPS release; --dialect liggghts writes for LIGGGHTS 3.8".into(),
        );
    }
    // The deck means what it means under 2021 (the recorder runs it so); `-lammps` is the
    // release the deck is written for.
    let mut engine = Engine::new(true);
    engine.world.wall_law = a.wall_law;
    engine.world.lammps = LammpsVersion::Lammps2021;
    let mut rec = Recorder::new(
        &mut engine,
        EmitOptions {
            data,
            target: a.lammps,
        },
    );
    let result = interp.run_str(&name, &text, &mut rec);
    for w in &rec.warnings {
        eprint!("{}", interp.sources().render(w));
    }
    if let Err(d) = result {
        eprint!("{}", interp.sources().render(&d));
        return EXIT_ERROR;
    }
    let vars: Vec<String> = a
        .vars
        .iter()
        .map(|(n, v)| format!("-var {n} {}", v.join(" ")))
        .collect();
    if let Err(d) = dialect.check(&rec) {
        eprint!("{}", interp.sources().render(&d));
        return EXIT_ERROR;
    }
    let dialect_note = dialect.header_note(a.lammps);
    let header = format!(
        "Emitted by lmp-rs {} from {name} {}\n{dialect_note}",
        env!("CARGO_PKG_VERSION"),
        vars.join(" ")
    );
    let deck_name = dialect.deck_name();
    let (deck, datafile) = match rec.finish(&header, dialect) {
        Ok(x) => x,
        Err(d) => {
            eprint!("{}", interp.sources().render(&d));
            return EXIT_ERROR;
        }
    };
    let write = || -> std::io::Result<()> {
        std::fs::create_dir_all(&dir)?;
        std::fs::write(format!("{dir}/{deck_name}"), &deck)?;
        if let Some(d) = &datafile {
            crate::io::data_file::write_atomic(&format!("{dir}/data.lammps"), d)?;
        }
        Ok(())
    };
    match write() {
        Ok(()) => {
            println!(
                "wrote {dir}/{deck_name}{}",
                if datafile.is_some() {
                    " and data.lammps"
                } else {
                    ""
                }
            );
            0
        }
        Err(e) => {
            eprintln!("ERROR: cannot write to {dir}: {e}");
            EXIT_ERROR
        }
    }
}
