variable level string one
print "nested level ${level}"
include lammps_decks/frontend/parts/body.inc
variable level string two
