//! `dump image` against Debian's lmp: both programs draw the same deck, and the pictures
//! must show the same scene: the same pixels covered (atoms and box against the
//! background) and the same colour where both cover a pixel. lmp-rs shades with its own
//! light, so pixel values are not compared.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{lmp_2025, LMP, LMP_RS};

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

/// PNG and JPEG files by suffix, readable at the size asked for.
#[test]
fn dump_image_formats() {
    let files = pictures(
        LMP_RS,
        &small_deck(
            "dump a all image 1 a.*.png type type size 64 48\ndump b all image 1 b.*.jpg type type",
        ),
        &["a.0.png", "b.0.jpg"],
    );
    let png = png::Decoder::new(std::io::Cursor::new(&files[0]))
        .read_info()
        .expect("a PNG");
    assert_eq!((png.info().width, png.info().height), (64, 48));
    assert_eq!(&files[1][..3], &[0xFF, 0xD8, 0xFF], "a JPEG");
}

fn small_deck(line: &str) -> String {
    format!(
        "atom_style sphere\nlattice sc 1.0\nregion b block 0 2 0 2 0 2\ncreate_box 1 b\n\
         create_atoms 1 box\n{line}\nrun 0\n"
    )
}

/// Everything `program` printed for `deck`, and whether it succeeded.
fn outcome(program: &Path, deck: &str, dir: &Path) -> (String, bool) {
    std::fs::write(dir.join("in.deck"), deck).expect("deck");
    let out = Command::new(program)
        .args(["-in", "in.deck", "-log", "none"])
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", program.display()));
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (text, out.status.success())
}

/// A picture dump without `*` in its name: each release refuses it at the run, in its
/// own words, and so does lmp-rs under each.
#[test]
fn dump_image_needs_one_file_per_snapshot() {
    let deck = small_deck("dump a all image 1 a.ppm type type");
    let cases: [(PathBuf, Vec<&str>, &str); 2] = [
        (
            PathBuf::from(LMP),
            vec![],
            "Dump image requires one snapshot per file",
        ),
        (
            lmp_2025(),
            vec!["-lammps", "2025"],
            "Dump image requires file name with '*' requesting one snapshot per file",
        ),
    ];
    for (reference, flags, words) in cases {
        let dir = tempfile::tempdir().expect("tempdir");
        let (text, ok) = outcome(&reference, &deck, dir.path());
        assert!(
            !ok && text.contains(words),
            "{}: {text}",
            reference.display()
        );
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("in.deck"), &deck).expect("deck");
        let out = Command::new(LMP_RS)
            .args(
                flags
                    .iter()
                    .copied()
                    .chain(["-in", "in.deck", "-log", "none"]),
            )
            .current_dir(dir.path())
            .output()
            .expect("runs");
        let text = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}");
        assert!(text.contains(words), "lmp-rs {flags:?}: {text}");
    }
}

/// Frames in a movie file, as ffprobe decodes them.
fn movie_frames(path: &Path) -> usize {
    let out = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_read_frames", "-of", "csv=p=0"])
        .arg(path)
        .output()
        .expect("ffprobe runs (tools/test installs ffmpeg)");
    let text = String::from_utf8_lossy(&out.stdout);
    text.trim()
        .parse()
        .unwrap_or_else(|_| panic!("ffprobe: {text} {}", String::from_utf8_lossy(&out.stderr)))
}

/// Frame `n` of a movie, decoded to a binary PPM.
fn movie_frame(path: &Path, n: usize) -> Vec<u8> {
    let out = Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(path)
        .args(["-vf", &format!("select=eq(n\\,{n})"), "-frames:v", "1"])
        .args(["-f", "image2pipe", "-c:v", "ppm", "-"])
        .output()
        .expect("ffmpeg runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// Mean absolute difference of two PPMs' bytes, 0-255.
fn mean_abs_difference(a: &[u8], b: &[u8]) -> f64 {
    let (pa, pb) = (ppm(a), ppm(b));
    assert_eq!((pa.0, pa.1), (pb.0, pb.1), "picture sizes");
    let sum: u64 =
        pa.2.iter()
            .zip(pb.2)
            .map(|(x, y)| x.abs_diff(*y) as u64)
            .sum();
    sum as f64 / pa.2.len() as f64
}

/// `dump movie`: lmp-rs pipes its pictures into ffmpeg as LAMMPS built with FFmpeg does.
/// The movie holds one frame per snapshot at the default 24 frames per second (ffmpeg
/// repeats each twice at framerate 12), and each frame is the dump image of its step up
/// to the encoder's loss. Debian's lmp has no FFmpeg and refuses the dump.
#[test]
fn dump_movie_holds_the_dump_images() {
    let deck = |extra: &str| {
        format!(
            "units lj\natom_style sphere\nlattice sc 1.0\nregion b block 0 4 0 4 0 4\n\
             create_box 2 b\ncreate_atoms 1 box\nset type 1 type/fraction 2 0.5 77\n\
             velocity all create 3.0 4928\nfix 1 all nve\n\
             dump d all image 10 img.*.ppm type type size 320 240\n\
             dump m all movie 10 movie.mp4 type type size 320 240\n{extra}run 100\n"
        )
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let (text, ok) = outcome(Path::new(LMP), &deck(""), dir.path());
    assert!(
        !ok && text.contains("Support for writing movies not included"),
        "{text}"
    );
    let (text, ok) = outcome(Path::new(LMP_RS), &deck(""), dir.path());
    assert!(ok, "{text}");
    let movie = dir.path().join("movie.mp4");
    assert_eq!(movie_frames(&movie), 11, "steps 0, 10, ..., 100");
    let still = |step: usize| std::fs::read(dir.path().join(format!("img.{step}.ppm"))).unwrap();
    for (frame, step) in [(0, 0), (5, 50), (10, 100)] {
        let own = mean_abs_difference(&movie_frame(&movie, frame), &still(step));
        // the same step against a moved scene: what a wrong frame would score
        let other = mean_abs_difference(&movie_frame(&movie, frame), &still(100 - step));
        assert!(
            own < 4.0,
            "frame {frame} differs from its step by {own:.2} on average"
        );
        if step != 50 {
            assert!(
                other > 2.0 * own,
                "frame {frame}: own {own:.2}, other step {other:.2}"
            );
        }
    }
    let (text, ok) = outcome(
        Path::new(LMP_RS),
        &deck("dump_modify m framerate 12\n"),
        dir.path(),
    );
    assert!(ok, "{text}");
    assert_eq!(
        movie_frames(&movie),
        22,
        "24 frames per second of a 12 per second input"
    );
}

/// The movie's own refusals: a name for several files or a compressor, a frame rate
/// out of (0.1, 24], and no ffmpeg to run.
#[test]
fn dump_movie_refusals() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (line, words) in [
        (
            "dump m all movie 1 m.*.mp4 type type",
            "Invalid dump movie filename",
        ),
        (
            "dump m all movie 1 m.mp4.gz type type",
            "Invalid dump movie filename",
        ),
        (
            "dump m all movie 1 m.mp4 type type\ndump_modify m framerate 30",
            "Illegal dump_modify framerate command",
        ),
        (
            "dump m all movie 1 m.mp4 type type\ndump_modify m bitrate 0",
            "Illegal dump_modify command",
        ),
    ] {
        let (text, ok) = outcome(Path::new(LMP), &small_deck(line), dir.path());
        assert!(!ok && text.contains(words), "lmp on {line}: {text}");
        let (text, ok) = outcome(Path::new(LMP_RS), &small_deck(line), dir.path());
        assert!(!ok && text.contains(words), "lmp-rs on {line}: {text}");
    }
    std::fs::write(
        dir.path().join("in.deck"),
        small_deck("dump m all movie 1 m.mp4 type type"),
    )
    .expect("deck");
    let out = Command::new(LMP_RS)
        .args(["-in", "in.deck", "-log", "none"])
        .current_dir(dir.path())
        .env("PATH", dir.path())
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(
        text.contains("Failed to open FFmpeg pipeline to file m.mp4"),
        "{text}"
    );
}
