include lammps_decks/frontend/errors/parts/cycle_b.inc
