//! `fix move/mesh`, `fix mesh/surface/stress` and `surface_vel` refusals: each edit of
//! lammps_decks/liggghts/in.mesh is run by Debian's liggghts 3.8.0 and by lmp-rs, and
//! lmp-rs must stop with liggghts's words (liggghts_mesh::both_refuse). The numbers
//! themselves are checked against goldens (liggghts_golden.rs, in.mesh_move).

use crate::liggghts_mesh::both_refuse;

const NVE: &str = "fix 1 all nve/sphere";

fn with_mover(mover: &str) -> String {
    format!("{NVE}\nfix mv all move/mesh {mover}")
}

#[test]
fn move_mesh_words_are_liggghts_errors() {
    for mover in [
        "mesh nope linear 0.0 0.0 0.1",
        "mesh cad spin 0.0 0.0 0.1",
        "mesh cad linear 0.0 0.1",
        "mesh cad wiggle amplitude 0.0 0.0 0.001 periode 0.1",
        "mesh cad rotate origin 0.0 0.0 0.0 axes 0.0 0.0 1.0 period 1.0",
        "mesh cad rotate origin 0.0 0.0 0.0 axis 0.0 0.0 1.0",
        "mesh cad riggle origin 0.0 0.0 0.0 axis 1.0 0.0 0.0 period 1.0 amplitud 5.0",
        "mesh cad rotate/variable origin 0.0 0.0 0.0 axis 0.0 0.0 1.0 omega v_nope",
        "mesh cad linear/variable v_nope v_nope v_nope",
        "meshes cad linear 0.0 0.0 0.1",
        "mesh cad",
    ] {
        both_refuse(NVE, &with_mover(mover), None, &[]);
    }
}

#[test]
fn move_mesh_on_a_conveyor_is_liggghts_error() {
    both_refuse(
        "move 0.0 0.0 ${dz}",
        "move 0.0 0.0 ${dz} surface_vel 0.1 0.0 0.0\nfix mv all move/mesh mesh cad linear 0.0 0.0 0.1",
        None,
        &[],
    );
}

/// A mesh a wall uses cannot be unfixed (FixMeshSurface::pre_delete checks that first).
#[test]
fn unfixing_a_walled_mesh_is_liggghts_error() {
    both_refuse(
        NVE,
        &format!("{}\nunfix cad", with_mover("mesh cad linear 0.0 0.0 0.01")),
        None,
        &[],
    );
}

#[test]
fn mesh_surface_stress_words_are_liggghts_errors() {
    // (liggghts's own errors of the stress keywords, `wear archard`, `stress maybe`, go
    // through error->one, whose line MPI_Abort loses: nothing to compare)
    for tail in [
        "reference_point 0.0 0.0 0.0",
        "wear finnie",
        "curvature_tolerant yes bogus",
    ] {
        both_refuse(
            "fix cad all mesh/surface file",
            "fix cad all mesh/surface/stress file",
            None,
            &["rot", &format!("0.0 {tail}")],
        );
    }
}

#[test]
fn surface_vel_words_are_liggghts_errors() {
    both_refuse(
        "move 0.0 0.0 ${dz}",
        "move 0.0 0.0 ${dz} surface_vel 0.1 0.0",
        None,
        &[],
    );
}

/// A mesh a fix move/mesh moves cannot be unfixed before its mover (FixMesh::pre_delete).
#[test]
fn unfixing_a_moving_mesh_is_liggghts_error() {
    both_refuse(
        "fix mwall all",
        "fix mv all move/mesh mesh cad linear 0.0 0.0 0.01\nunfix cad\nfix mwall all",
        None,
        &[],
    );
}
