//! `dump image` against Debian's lmp: both programs draw the same deck, and the pictures
//! must show the same scene: the same pixels covered (atoms and box against the
//! background) and the same colour where both cover a pixel. lmp-rs shades with its own
//! light, so pixel values are not compared.

use std::path::Path;
use std::process::Command;

use crate::support::{LMP, LMP_RS};

/// The files `program` writes for `deck`, by name.
fn pictures(program: &str, deck: &str, names: &[&str]) -> Vec<Vec<u8>> {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("in.deck"), deck).expect("deck");
    let out = Command::new(program)
        .args(["-in", "in.deck", "-log", "none", "-screen", "none"])
        .current_dir(dir.path())
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    assert!(
        out.status.success(),
        "{program} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    names
        .iter()
        .map(|n| {
            std::fs::read(dir.path().join(n)).unwrap_or_else(|e| panic!("{program}: {n}: {e}"))
        })
        .collect()
}

/// Width, height and RGB bytes of a binary PPM.
fn ppm(bytes: &[u8]) -> (usize, usize, &[u8]) {
    let mut fields = Vec::new();
    let mut at = 0;
    while fields.len() < 4 {
        while bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        let start = at;
        while !bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        fields.push(
            std::str::from_utf8(&bytes[start..at])
                .expect("ascii header")
                .to_string(),
        );
    }
    assert_eq!(fields[0], "P6");
    let (w, h): (usize, usize) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    let data = &bytes[at + 1..];
    assert_eq!(data.len(), w * h * 3, "PPM size");
    (w, h, data)
}

/// (covered-pixel overlap: intersection over union, colour agreement where both cover).
fn likeness(a: &[u8], b: &[u8], background: [u8; 3]) -> (f64, f64) {
    let (pa, pb) = (ppm(a), ppm(b));
    assert_eq!((pa.0, pa.1), (pb.0, pb.1), "picture sizes");
    let (mut both, mut either, mut same, mut compared) = (0, 0, 0, 0);
    for (x, y) in pa.2.chunks(3).zip(pb.2.chunks(3)) {
        let (cx, cy) = (x != background, y != background);
        if cx || cy {
            either += 1;
        }
        if cx && cy {
            both += 1;
            // the hue: which channel leads (highlights, near white, say nothing)
            let lead = |p: &[u8]| (0..3).max_by_key(|&k| p[k]).unwrap_or(0);
            if x.iter().min() < Some(&200) && y.iter().min() < Some(&200) {
                compared += 1;
                if lead(x) == lead(y) {
                    same += 1;
                }
            }
        }
    }
    (
        both as f64 / either.max(1) as f64,
        same as f64 / compared.max(1) as f64,
    )
}

#[test]
fn dump_image_shows_lammps_scene() {
    // a 3-D lattice of two types (LAMMPS's default view, colours, box), then a 2-D pack
    // coloured by an attribute with its own size, zoom and colours
    let deck3d = "atom_style sphere\nlattice sc 1.0\nregion b block 0 4 0 4 0 4\n\
                  create_box 2 b\ncreate_atoms 1 box\nset type 1 diameter 0.8\n\
                  set group all type/fraction 2 0.5 1234\n\
                  dump d1 all image 10 img.*.ppm type diameter\ndump_modify d1 pad 3\nrun 10\n";
    let deck2d = "dimension 2\natom_style sphere\nboundary p p p\nlattice sq 1.0\n\
                  region b block 0 12 0 6 -0.5 0.5\ncreate_box 2 b\ncreate_atoms 1 box\n\
                  set group all type/fraction 2 0.3 4321\nset type 2 diameter 0.6\n\
                  velocity all create 1.0 87287 loop geom\n\
                  dump d2 all image 5 pic.*.ppm vx diameter size 400 240 zoom 1.6 box yes 0.05\n\
                  dump_modify d2 backcolor white boxcolor black\nrun 5\n";
    for (deck, names, background) in [
        (deck3d, ["img.000.ppm", "img.010.ppm"], [0u8, 0, 0]),
        (deck2d, ["pic.0.ppm", "pic.5.ppm"], [255, 255, 255]),
    ] {
        let theirs = pictures(LMP, deck, &names);
        let ours = pictures(LMP_RS, deck, &names);
        for ((t, o), name) in theirs.iter().zip(&ours).zip(names) {
            let (cover, colour) = likeness(t, o, background);
            eprintln!("{name}: covered-pixel overlap {cover:.3}, colour agreement {colour:.3}");
            assert!(
                cover > 0.98,
                "{name}: covered pixels overlap only {cover:.3}"
            );
            assert!(colour > 0.95, "{name}: colours agree on only {colour:.3}");
        }
    }
    // the measure tells scenes apart: a zoom 10 % off, or the other colour map
    let theirs = pictures(LMP, deck2d, &["pic.0.ppm"]);
    for (from, to) in [("zoom 1.6", "zoom 1.45"), ("vx diameter", "vy diameter")] {
        let other = pictures(LMP_RS, &deck2d.replace(from, to), &["pic.0.ppm"]);
        let (cover, colour) = likeness(&theirs[0], &other[0], [255, 255, 255]);
        eprintln!("{to}: covered-pixel overlap {cover:.3}, colour agreement {colour:.3}");
        assert!(
            cover < 0.9 || colour < 0.9,
            "{to} passes for the same scene"
        );
    }
}

/// PNG and JPEG files by suffix, readable at the size asked for; `dump movie` refused in
/// Debian lmp's words (its build has no FFmpeg).
#[test]
fn dump_image_formats_and_movie() {
    let deck = |line: &str| {
        format!(
            "atom_style sphere\nlattice sc 1.0\nregion b block 0 2 0 2 0 2\ncreate_box 1 b\n\
             create_atoms 1 box\n{line}\nrun 0\n"
        )
    };
    let files = pictures(
        LMP_RS,
        &deck("dump a all image 1 a.png type type size 64 48\ndump b all image 1 b.jpg type type"),
        &["a.png", "b.jpg"],
    );
    let png = png::Decoder::new(std::io::Cursor::new(&files[0]))
        .read_info()
        .expect("a PNG");
    assert_eq!((png.info().width, png.info().height), (64, 48));
    assert_eq!(&files[1][..3], &[0xFF, 0xD8, 0xFF], "a JPEG");
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(
        dir.path().join("in.deck"),
        deck("dump m all movie 1 m.mpg type type"),
    )
    .unwrap();
    let error_of = |program: &str| {
        let out = Command::new(program)
            .args(["-in", "in.deck", "-log", "none"])
            .current_dir(dir.path())
            .output()
            .expect("runs");
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        assert!(
            text.contains("Support for writing movies not included"),
            "{program}: {text}"
        );
        out.status.success()
    };
    assert!(!error_of(LMP));
    assert!(!error_of(LMP_RS));
    assert!(!Path::new(&dir.path().join("m.mpg")).exists());
}
