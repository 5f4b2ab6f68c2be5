print "tail: skipped because scanning for the label"
label tail_label
print "tail: reached label, once=${once}"
variable t loop 2
label tl
print "tail loop ${t}"
next t
jump SELF tl
print "tail: end"
