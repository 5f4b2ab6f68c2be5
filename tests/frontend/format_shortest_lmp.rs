//! fmt_shortest against the real `lmp` (LAMMPS 29 Sep 2021, fmt 7.1.3): a deck sets atom
//! velocities and angular velocities to chosen doubles, runs `write_data`, and every number
//! in the Velocities section must equal fmt_shortest of the double we set. A missing `lmp`
//! fails the test.

use lmp_rs::io::printf::fmt_shortest;
use std::process::Command;

fn chosen_values() -> Vec<f64> {
    let mut v: Vec<f64> = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        2500.0,
        0.1,
        1.0 / 3.0,
        0.004726588911448249,
        1e-4,
        1e-5,
        9.999999999999999e-5,
        0.00010000000000000002,
        1e15,
        1.5e15,
        9999999999999998.0,
        1e16,
        1e16 + 2.0,
        1.5e20,
        1e21,
        1e22,
        1e23,
        1e-300,
        5e-324,
        2.2250738585072014e-308,
        f64::MAX,
        f64::MIN_POSITIVE,
        9007199254740992.0,
        9007199254740993.0,
        1152921504606846976.0,
        123456789012345680.0,
        375000.00000000006,
        43.1389691969773,
        -1.228316880382317e-06,
        0.6713897762314183,
        -0.017220848902600876,
    ];
    for e in -30..=30 {
        let p = 10f64.powi(e);
        v.push(p);
        v.push(-2.5 * p);
        v.push(p * (1.0 + f64::EPSILON));
        v.push(p * (1.0 - f64::EPSILON));
        v.push(std::f64::consts::PI * p);
    }
    // splitmix64 over raw bit patterns (finite only: LAMMPS cannot read inf/nan words).
    let mut state: u64 = 12345;
    while v.len() < 3000 {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        let x = f64::from_bits(z);
        if x.is_finite() {
            v.push(x);
            // and a moderate one, where plain notation is used
            let unit = (z >> 11) as f64 / (1u64 << 53) as f64;
            v.push(unit * 10f64.powi((z % 24) as i32 - 6));
            // 1e14..1e16 with a fractional part: ties between two shortest candidates.
            v.push((unit * 1e16).floor() + [0.25, 0.75, 0.125, 0.5][(z % 4) as usize]);
        }
    }
    v.truncate(3000);
    v
}

#[test]
fn fmt_shortest_matches_lmp_write_data() {
    let values = chosen_values();
    let atoms = values.len() / 6;
    let dir = tempfile::tempdir().expect("temp dir");
    let data = dir.path().join("out.data");
    let mut deck = String::from(
        "units si\natom_style sphere\nregion b block -1 1 -1 1 -1 1 units box\ncreate_box 1 b\n",
    );
    for _ in 0..atoms {
        deck.push_str("create_atoms 1 single 0 0 0 units box\n");
    }
    // `{:e}` round-trips, so strtod in LAMMPS gets exactly our double.
    for (i, six) in values.chunks(6).enumerate() {
        let id = i + 1;
        let w: Vec<String> = six.iter().map(|x| format!("{x:e}")).collect();
        deck.push_str(&format!(
            "set atom {id} vx {} vy {} vz {}\nset atom {id} omega {} {} {}\n",
            w[0], w[1], w[2], w[3], w[4], w[5]
        ));
    }
    deck.push_str(&format!("write_data {} noinit\n", data.display()));
    let deck_path = dir.path().join("in.deck");
    std::fs::write(&deck_path, deck).expect("write deck");
    let status = Command::new(crate::support::LMP)
        .current_dir(dir.path())
        .args(["-log", "none", "-screen", "none", "-in"])
        .arg(&deck_path)
        .status()
        .expect("this test needs the real LAMMPS binary `lmp` on PATH");
    assert!(status.success(), "lmp failed: {status:?}");
    let text = std::fs::read_to_string(&data).expect("lmp wrote no data file");
    let velocities = text
        .split_once("Velocities\n\n")
        .expect("data file has a Velocities section")
        .1;
    let mut checked = 0;
    let mut bad = Vec::new();
    for line in velocities.lines().filter(|l| !l.trim().is_empty()) {
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words.len(), 7, "unexpected Velocities line {line:?}");
        let id: usize = words[0].parse().expect("atom id");
        for (k, word) in words[1..].iter().enumerate() {
            let x = values[(id - 1) * 6 + k];
            let ours = fmt_shortest(x);
            if ours != *word {
                bad.push(format!("{x:e}: lmp {word:?}, ours {ours:?}"));
            }
            checked += 1;
        }
    }
    assert_eq!(checked, atoms * 6, "not every value was written");
    assert!(bad.is_empty(), "{} differ:\n{}", bad.len(), bad.join("\n"));
}

#[test]
fn fmt_shortest_non_finite() {
    // fmt 7 spells these like C; the sign bit decides (LAMMPS cannot produce them from a
    // deck, so this follows fmt's write_nonfinite rather than an lmp run).
    assert_eq!(fmt_shortest(f64::INFINITY), "inf");
    assert_eq!(fmt_shortest(f64::NEG_INFINITY), "-inf");
    assert_eq!(fmt_shortest(f64::NAN), "nan");
    assert_eq!(fmt_shortest(-f64::NAN), "-nan");
}
