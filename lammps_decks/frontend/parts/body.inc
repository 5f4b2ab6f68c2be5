# included from in.loops and in.include
print "  body: j=${j}"
