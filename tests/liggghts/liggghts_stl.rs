//! The STL reader (src/io/stl.rs) on random and mutated bytes: it never panics, every
//! refusal names the file and a line or facet, and every facet it returns has finite
//! coordinates. Seeded, so a failure reproduces.

use lmp_rs::io::stl;

/// xorshift64*: a reproducible stream without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const ASCII: &str = "solid fuzz\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0 # a comment\n   vertex 0 1 &\n0\n  endloop\n endfacet\nendsolid fuzz\n";

fn binary_seed() -> Vec<u8> {
    let mut b = b"binary header".to_vec();
    b.resize(80, b' ');
    b.extend_from_slice(&2u32.to_le_bytes());
    for f in [
        [0.0f32, 0., 0., 1., 0., 0., 0., 1., 0.],
        [1., 0., 0., 1., 1., 0., 0., 1., 0.],
    ] {
        b.extend_from_slice(&[0u8; 12]);
        for x in f {
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

/// Words and bytes a mutation splices in: the keywords, numbers LIGGGHTS reads in odd
/// ways, NaN and infinities, NUL, invalid UTF-8, line ends.
const PIECES: &[&[u8]] = &[
    b"solid",
    b"endsolid",
    b"facet",
    b"normal",
    b"endfacet",
    b"outer",
    b"loop",
    b"endloop",
    b"vertex",
    b" nan ",
    b" -inf ",
    b" 1e400 ",
    b" 0x1p3 ",
    b" 1.5e-3abc ",
    b"&\n",
    b"\n",
    b"\r\n",
    b"#",
    b"\"",
    b"\0",
    b"\xff\xfe",
    b" ",
    b"\t",
    b"-",
    b"1",
    b"\x7f\x7f\x7f\x7f",
];

fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(6) {
        let at = rng.below(b.len() + 1);
        match rng.below(5) {
            0 if !b.is_empty() => {
                let end = (at + 1 + rng.below(16)).min(b.len());
                b.drain(at.min(end)..end);
            }
            1 => {
                let p = PIECES[rng.below(PIECES.len())];
                b.splice(at..at, p.iter().copied());
            }
            2 if at < b.len() => b[at] = rng.next() as u8,
            3 => b.truncate(at),
            _ => {
                // duplicate a slice (a facet twice, a line twice)
                let from = rng.below(b.len() + 1);
                let end = (from + rng.below(64)).min(b.len());
                let piece: Vec<u8> = b[from..end].to_vec();
                b.splice(at..at, piece);
            }
        }
    }
    b
}

fn judge(bytes: &[u8]) -> Result<(), String> {
    match stl::parse(bytes, "fuzz.stl") {
        Ok(f) => {
            for facet in &f.facets {
                if facet.nodes.iter().flatten().any(|x| !x.is_finite()) {
                    return Err(format!("a facet with a non-finite coordinate: {facet:?}"));
                }
                if facet.line == 0 {
                    return Err("facet line 0".into());
                }
            }
            Ok(())
        }
        Err(e) => {
            let s = e.to_string();
            let placed = e.place.starts_with("line ") || e.place.starts_with("facet ");
            if !s.starts_with("fuzz.stl: ") || !placed || e.message.is_empty() {
                return Err(format!("an error without file and place: {s:?}"));
            }
            Ok(())
        }
    }
}

#[test]
fn stl_reader_survives_random_and_mutated_bytes() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let seeds = [ASCII.as_bytes().to_vec(), binary_seed()];
    let mut refused = 0;
    let mut accepted = 0;
    for round in 0..20_000 {
        let bytes = if round % 10 == 0 {
            let n = rng.below(400);
            (0..n).map(|_| rng.next() as u8).collect()
        } else {
            mutate(&mut rng, &seeds[round % 2])
        };
        let r = std::panic::catch_unwind(|| judge(&bytes));
        match r {
            Ok(Ok(())) => {}
            Ok(Err(e)) => panic!(
                "round {round}: {e}\ninput: {:?}",
                String::from_utf8_lossy(&bytes)
            ),
            Err(_) => panic!("round {round}: the reader panicked on {bytes:?}"),
        }
        match stl::parse(&bytes, "fuzz.stl") {
            Ok(_) => accepted += 1,
            Err(_) => refused += 1,
        }
    }
    // the mutations must reach both outcomes, or the test proves little
    assert!(
        accepted > 1000 && refused > 1000,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn stl_seeds_read_as_liggghts_reads_them() {
    let a = stl::parse(ASCII.as_bytes(), "a.stl").expect("the ASCII seed reads");
    assert_eq!(a.facets.len(), 2);
    assert_eq!(a.facets[1].nodes[2], [0.0, 1.0, 0.0]);
    let b = stl::parse(&binary_seed(), "b.stl").expect("the binary seed reads");
    assert!(b.binary);
    assert_eq!(b.facets.len(), 2);
    // a first line not starting with `solid` makes the file binary, even if it is text
    let e = stl::parse(b"facet normal 0 0 1\n", "t.stl").expect_err("too short for binary");
    assert_eq!(
        e.to_string(),
        "t.stl: facet 1: Corrupt STL file: Error in reading binary STL file."
    );
}
