//! `dump custom/vtk` against Debian's liggghts 3.8.0 (golden/liggghts_vtk*, decks
//! lammps_decks/liggghts/in.vtk): every VTK file lmp-rs writes, the snapshots and their
//! bounding boxes, is byte for byte the one liggghts wrote, with the same names; and a
//! real VTK reader (Kitware's vtk wheel, installed by tools/vtk-reader) opens them.

use crate::support::golden as common;
use common::Case;
use std::path::Path;

fn cases() -> Vec<Case> {
    common::cases("liggghts", Some(("log.liggghts", "log.lmp-rs")))
}

/// Every `.vtk` file of the golden: (name, bytes).
fn vtk_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("golden dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".vtk"))
        .map(|n| {
            let b = std::fs::read(dir.join(&n)).expect("read vtk");
            (n, b)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn liggghts_vtk_files_byte_identical() {
    common::check_cases(
        &cases(),
        |n| n.starts_with("liggghts_vtk"),
        "no liggghts vtk golden",
        |c| {
            let tmp = common::run_lmp_rs(c)?;
            let gold = vtk_files(&c.dir);
            let ours = vtk_files(tmp.path());
            if gold.len() < 4 {
                return Err(format!("{}: golden has {} vtk files", c.name, gold.len()));
            }
            let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
            if names(&gold) != names(&ours) {
                return Err(format!(
                    "{}: files {:?} vs {:?}",
                    c.name,
                    names(&gold),
                    names(&ours)
                ));
            }
            for ((n, g), (_, o)) in gold.iter().zip(&ours) {
                if g != o {
                    let line = g
                        .split(|&b| b == b'\n')
                        .zip(o.split(|&b| b == b'\n'))
                        .position(|(a, b)| a != b)
                        .unwrap_or(0);
                    return Err(format!("{}: {n} differs at line {}", c.name, line + 1));
                }
            }
            Ok(format!(
                "{}: {} vtk files byte-identical",
                c.name,
                gold.len()
            ))
        },
    );
}

/// The files open in VTK's own legacy readers: the polydata has one vertex per atom and
/// the arrays liggghts names, the values are the file's, the box file is the box.
#[test]
fn vtk_files_open_in_a_real_vtk_reader() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::process::Command::new(repo.join("tools/vtk-reader"))
        .output()
        .expect("tools/vtk-reader runs");
    assert!(
        out.status.success(),
        "tools/vtk-reader failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let python = String::from_utf8_lossy(&out.stdout).trim().to_string();
    let case = cases()
        .into_iter()
        .find(|c| c.name == "liggghts_vtk")
        .expect("golden liggghts_vtk");
    let tmp = common::run_lmp_rs(&case).expect("lmp-rs runs the vtk deck");
    let script = r#"
import sys
from vtkmodules.vtkIOLegacy import vtkPolyDataReader, vtkRectilinearGridReader
r = vtkPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()
p = r.GetOutput(); pd = p.GetPointData()
names = [pd.GetAbstractArray(i).GetName() for i in range(pd.GetNumberOfArrays())]
ids = pd.GetAbstractArray('id')
v = pd.GetArray('v')
print(p.GetNumberOfPoints(), p.GetNumberOfVerts(), ','.join(names))
print(ids.GetValue(0), ids.GetValue(p.GetNumberOfPoints() - 1), repr(v.GetComponent(1, 2)))
g = vtkRectilinearGridReader(); g.SetFileName(sys.argv[2]); g.Update()
print(' '.join(repr(b) for b in g.GetOutput().GetBounds()))
"#;
    let run = std::process::Command::new(&python)
        .arg("-c")
        .arg(script)
        .arg(tmp.path().join("vtk_3000.vtk"))
        .arg(tmp.path().join("vtk_boundingBox_3000.vtk"))
        .output()
        .expect("python runs");
    let text = String::from_utf8_lossy(&run.stdout).to_string();
    assert!(
        run.status.success(),
        "vtk reader failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0], "125 125 id,type,mass,i,v,f,radius,diameter,omega,tq,c_rad,speed",
        "points, vertices and arrays"
    );
    // the values as the file prints them (%.11g for doubles)
    let file = std::fs::read_to_string(tmp.path().join("vtk_3000.vtk")).expect("vtk");
    let after = |key: &str| -> Vec<String> {
        let at = file.find(key).expect("array header");
        file[at + key.len()..]
            .lines()
            .next()
            .expect("values")
            .split(' ')
            .map(String::from)
            .collect()
    };
    let v = after("\nv 3 125 double\n");
    let vz1: f64 = v[5].parse().expect("number");
    let mut w = lines[1].split(' ');
    assert_eq!(w.next(), Some("1"));
    assert_eq!(w.next(), Some("125"));
    let read_vz1: f64 = w.next().expect("vz").parse().expect("number");
    assert_eq!(read_vz1, vz1, "the reader's v[1].z is the file's");
    let b: Vec<f64> = lines[2]
        .split(' ')
        .map(|x| x.parse().expect("bound"))
        .collect();
    assert_eq!(&b[..4], &[-0.044, 0.044, -0.044, 0.044], "box x and y");
    assert!(b[4] < b[5] && b[5] > 0.0, "shrink-wrapped z {b:?}");
}
